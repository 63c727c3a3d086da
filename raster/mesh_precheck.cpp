// Header checks before assimp (see mesh_precheck.hpp for why): each declared count must fit in the bytes
// the file actually has, counting the fewest bytes one element could take.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/mesh_precheck.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>
#include <vector>

namespace spanshade::raster {
namespace {

std::string to_lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Parses a non-negative decimal count; false for anything else (signs, junk, more than 2^40).
bool parse_count(const std::string& text, std::uint64_t* out) {
  if (text.empty() || text.size() > 13) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  *out = v;
  return true;
}

int ply_type_size(const std::string& type) {
  static const char* const one[] = {"char", "uchar", "int8", "uint8"};
  static const char* const two[] = {"short", "ushort", "int16", "uint16"};
  static const char* const four[] = {"int", "uint", "float", "int32", "uint32", "float32"};
  static const char* const eight[] = {"double", "float64"};
  for (const char* t : one)
    if (type == t) return 1;
  for (const char* t : two)
    if (type == t) return 2;
  for (const char* t : four)
    if (type == t) return 4;
  for (const char* t : eight)
    if (type == t) return 8;
  return 0;
}

// Binary PLY: walks the body, list by list, so that a file cut short anywhere is reported as truncated
// (assimp would read past the data and report a confusing index error instead).
template <class Element>
void walk_binary_ply(const std::string& path, const std::string& bytes, std::size_t at, bool big,
                     const std::vector<Element>& elements) {
  for (const Element& e : elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const auto& p : e.props) {
        std::uint64_t n = 1;
        if (p.list_count_size > 0) {
          if (bytes.size() - at < static_cast<std::size_t>(p.list_count_size))
            at = bytes.size() + 1;
          else {
            n = 0;
            for (int k = 0; k < p.list_count_size; ++k) {
              const int b = big ? k : p.list_count_size - 1 - k;
              n = n << 8 | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
            }
            at += static_cast<std::size_t>(p.list_count_size);
          }
        }
        if (at > bytes.size() || n * static_cast<std::uint64_t>(p.size) > bytes.size() - at) {
          fail(path, "truncated file: the data of '" + e.name + "' element " + std::to_string(i) +
                         " runs past the end of the file");
        }
        at += static_cast<std::size_t>(n * static_cast<std::uint64_t>(p.size));
      }
    }
  }
}

void precheck_ply(const std::string& path, const std::string& bytes) {
  const std::size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 && bytes.compare(0, 3, "PLY") != 0) {
    fail(path, "not a PLY file (it does not start with 'ply')");
  }
  if (end == std::string::npos || end > (1u << 16)) fail(path, "malformed PLY header: no 'end_header' line");
  std::size_t body = bytes.find('\n', end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  const std::uint64_t body_bytes = bytes.size() - body;

  std::istringstream header(bytes.substr(0, end));
  std::string line, format;
  struct Property {
    int size;
    int list_count_size;
  };  // list_count_size > 0 for lists (size = item size)
  struct Element {
    std::string name;
    std::uint64_t count;
    std::uint64_t min_bytes;
    std::vector<Property> props;
  };
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") {
      words >> format;
    } else if (word == "element") {
      Element e{};
      std::string count;
      words >> e.name >> count;
      if (!parse_count(count, &e.count))
        fail(path, "malformed PLY header: element '" + e.name + "' has count '" + count + "'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail(path, "malformed PLY header: a property before any element");
      std::string type, item;
      words >> type;
      if (type == "list") words >> type >> item;  // the least a list can take is its count
      const int size = ply_type_size(type);
      if (size == 0) fail(path, "malformed PLY header: unknown property type '" + type + "'");
      if (!item.empty() && ply_type_size(item) == 0)
        fail(path, "malformed PLY header: unknown property type '" + item + "'");
      elements.back().props.push_back(item.empty() ? Property{size, 0} : Property{ply_type_size(item), size});
      // ASCII: at least one digit and one separator per property.
      elements.back().min_bytes += format == "ascii" ? 2 : static_cast<std::uint64_t>(size);
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    fail(path, "malformed PLY header: unknown format '" + format + "'");
  }
  std::uint64_t need = 0;
  for (const Element& e : elements) {
    need += e.count * e.min_bytes;  // counts < 2^44, min_bytes small: no overflow
    if (need > body_bytes + 1) {
      fail(path, "the header declares " + std::to_string(e.count) + " '" + e.name + "' elements, more than the " +
                     std::to_string(body_bytes) + " bytes after the header can hold (truncated file or absurd count)");
    }
  }
  if (format != "ascii") walk_binary_ply(path, bytes, body, format == "binary_big_endian", elements);
}

void precheck_off(const std::string& path, const std::string& bytes) {
  // "OFF" (or COFF, NOFF, ...), optionally with the counts on the same line, '#' comments anywhere.
  std::istringstream in(bytes.substr(0, std::min<std::size_t>(bytes.size(), 4096)));
  std::vector<std::string> tokens;
  std::string line;
  std::size_t consumed = 0;
  while (tokens.size() < 4 && std::getline(in, line)) {
    consumed += line.size() + 1;
    const std::size_t hash = line.find('#');
    std::istringstream words(line.substr(0, hash));
    std::string w;
    while (words >> w) tokens.push_back(w);
  }
  if (tokens.empty() || tokens[0].size() < 3 || tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0) {
    fail(path, "not an OFF file (it does not start with 'OFF')");
  }
  std::uint64_t nv = 0, nf = 0;
  if (tokens.size() < 3 || !parse_count(tokens[1], &nv) || !parse_count(tokens[2], &nf)) {
    fail(path, "malformed OFF header: expected vertex and face counts after 'OFF'");
  }
  const std::uint64_t body_bytes = bytes.size() > consumed ? bytes.size() - consumed : 0;
  // Least text per vertex "0 0 0\n" (6 bytes), per face "3 0 1 2\n" (8), the last newline optional.
  if (nv * 6 + nf * 8 > body_bytes + 1) {
    fail(path, "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, more than the file's " + std::to_string(body_bytes) +
                   " remaining bytes can hold (truncated file or absurd count)");
  }
}

void precheck_stl(const std::string& path, const std::string& bytes) {
  const bool says_solid = to_lower(bytes.substr(0, 5)) == "solid";
  if (bytes.size() < 84) {
    if (says_solid) return;  // a (tiny) ASCII STL: assimp parses and judges it
    fail(path, "truncated binary STL: " + std::to_string(bytes.size()) + " bytes, less than its 84-byte header");
  }
  std::uint32_t count = 0;  // little-endian facet count after the 80-byte header
  for (int i = 3; i >= 0; --i) count = count << 8 | static_cast<unsigned char>(bytes[80 + i]);
  const std::uint64_t expected = 84 + 50ull * count;
  // Some binary exporters start their header with "solid" too; a file of exactly the binary size is binary.
  if (says_solid && expected != bytes.size()) return;
  if (expected != bytes.size()) {
    fail(path, "binary STL header declares " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                   " bytes) but the file has " + std::to_string(bytes.size()) +
                   " bytes (truncated file or absurd count)");
  }
}

}  // namespace

void precheck_mesh_header(const std::string& path, const std::string& ext, const std::string& bytes) {
  if (ext == "ply") precheck_ply(path, bytes);
  if (ext == "off") precheck_off(path, bytes);
  if (ext == "stl") precheck_stl(path, bytes);
}

}  // namespace spanshade::raster
