#include <spanshade_raster/error.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade_raster/span_capture.hpp>

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace spanshade::raster {
namespace {

constexpr std::uint64_t kRecordBytes = 72;
constexpr std::uint64_t kTriangleBytes = 36;
constexpr std::uint64_t kFrameHeaderBytes = 32;

class Writer {
 public:
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(v >> (8 * i) & 0xff));
  }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
  void record(const SpanRecord& r) {
    u32(static_cast<std::uint32_t>(r.y));
    u32(static_cast<std::uint32_t>(r.x0));
    u32(static_cast<std::uint32_t>(r.count));
    for (float f : r.n0) f32(f);
    for (float f : r.dn) f32(f);
    for (float f : r.p0) f32(f);
    for (float f : r.dp) f32(f);
    u32(r.triangle);
  }
  std::string out;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& what) : bytes_(bytes), what_(what) {}
  std::uint64_t left() const { return bytes_.size() - at_; }
  void need(std::uint64_t n, const char* part) const {
    if (left() < n) fail(what_, std::string("truncated capture: ") + part + " runs past the end of the file");
  }
  std::uint32_t u32() {
    need(4, "a field");
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(bytes_[at_ + i]);
    at_ += 4;
    return v;
  }
  std::uint64_t u64() {
    const std::uint64_t lo = u32();
    return lo | static_cast<std::uint64_t>(u32()) << 32;
  }
  float f32() {
    const std::uint32_t u = u32();
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
  std::string raw(std::size_t n) {
    need(n, "the header");
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }

 private:
  const std::string& bytes_;
  const std::string& what_;
  std::size_t at_ = 0;
};

void check_records(const std::vector<SpanRecord>& records, const Frame& f, const char* kind, const std::string& what) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    const SpanRecord& r = records[i];
    const std::string at = std::string(kind) + " " + std::to_string(i);
    if (r.y < 0 || r.y >= f.height || r.x0 < 0 || r.count < 1 || r.x0 > f.width - r.count) {
      fail(what, at + " (row " + std::to_string(r.y) + ", x " + std::to_string(r.x0) + ", " + std::to_string(r.count) +
                     " pixels) lies outside the " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                     " image");
    }
    if (r.triangle >= f.triangle_count)
      fail(what, at + " names triangle " + std::to_string(r.triangle) + " of " + std::to_string(f.triangle_count));
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(r.n0[c]) || !std::isfinite(r.dn[c])) fail(what, at + " has a NaN or infinite normal");
    }
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(r.p0[c]) || !std::isfinite(r.dp[c])) fail(what, at + " has a NaN or infinite position");
    }
    if (i > 0 && r.y < records[i - 1].y) fail(what, at + " is out of row order");
  }
}

}  // namespace

std::string encode_capture(const std::vector<Frame>& frames) {
  Writer w;
  w.out.append(kCaptureMagic, sizeof kCaptureMagic);
  w.u32(kCaptureVersion);
  w.u32(static_cast<std::uint32_t>(frames.size()));
  for (const Frame& f : frames) {
    w.u32(static_cast<std::uint32_t>(f.width));
    w.u32(static_cast<std::uint32_t>(f.height));
    w.u32(f.triangle_count);
    w.u32(0);
    w.u64(f.spans.size());
    w.u64(f.visible.size());
    for (const TriangleNormals& t : f.triangle_normals)
      for (const glm::vec3& n : t.n)
        for (int c = 0; c < 3; ++c) w.f32(n[c]);
    for (const SpanRecord& r : f.spans) w.record(r);
    for (const SpanRecord& r : f.visible) w.record(r);
  }
  return w.out;
}

std::vector<Frame> decode_capture(const std::string& bytes, const std::string& what) {
  Reader in(bytes, what);
  if (bytes.size() < 16 || in.raw(8) != std::string(kCaptureMagic, 8))
    fail(what, "not a spanshade span capture (bad magic)");
  const std::uint32_t version = in.u32();
  if (version != kCaptureVersion) {
    fail(what, "capture version " + std::to_string(version) + " (this build reads version " +
                   std::to_string(kCaptureVersion) + ")");
  }
  const std::uint32_t frame_count = in.u32();
  if (frame_count > in.left() / kFrameHeaderBytes)
    fail(what, "truncated capture: " + std::to_string(frame_count) + " frames declared");
  std::vector<Frame> frames(frame_count);
  for (std::uint32_t fi = 0; fi < frame_count; ++fi) {
    Frame& f = frames[fi];
    const std::uint32_t w = in.u32(), h = in.u32();
    try {
      check_image_size(w, h);
    } catch (const Error& e) {
      fail(what, std::string("frame ") + std::to_string(fi) + ": " + e.what());
    }
    f.width = static_cast<std::int32_t>(w);
    f.height = static_cast<std::int32_t>(h);
    f.triangle_count = in.u32();
    if (in.u32() != 0) fail(what, "frame " + std::to_string(fi) + ": reserved field is not zero");
    const std::uint64_t spans = in.u64(), visible = in.u64();
    // Declared sizes against what is left of the file, before any allocation (each product < 2^70 is
    // avoided by dividing instead of multiplying).
    if (f.triangle_count > in.left() / kTriangleBytes || spans > in.left() / kRecordBytes ||
        visible > in.left() / kRecordBytes ||
        f.triangle_count * kTriangleBytes + (spans + visible) * kRecordBytes > in.left()) {
      fail(what, "truncated capture: frame " + std::to_string(fi) + " declares " + std::to_string(f.triangle_count) +
                     " triangles, " + std::to_string(spans) + " spans and " + std::to_string(visible) +
                     " visible runs, more than the file holds");
    }
    f.triangle_normals.resize(f.triangle_count);
    for (TriangleNormals& t : f.triangle_normals) {
      for (glm::vec3& n : t.n) {
        for (int c = 0; c < 3; ++c) n[c] = in.f32();
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) {
          fail(what, "frame " + std::to_string(fi) + ": a triangle normal is NaN or infinite");
        }
      }
    }
    auto read_records = [&](std::uint64_t n, std::vector<SpanRecord>* out) {
      out->resize(n);
      for (SpanRecord& r : *out) {
        r.y = static_cast<std::int32_t>(in.u32());
        r.x0 = static_cast<std::int32_t>(in.u32());
        r.count = static_cast<std::int32_t>(in.u32());
        for (float& v : r.n0) v = in.f32();
        for (float& v : r.dn) v = in.f32();
        for (float& v : r.p0) v = in.f32();
        for (float& v : r.dp) v = in.f32();
        r.triangle = in.u32();
      }
    };
    read_records(spans, &f.spans);
    read_records(visible, &f.visible);
    const std::string frame_what = what + ": frame " + std::to_string(fi);
    check_records(f.spans, f, "span", frame_what);
    check_records(f.visible, f, "visible run", frame_what);
    std::vector<bool> covered(static_cast<std::size_t>(w) * h, false);
    for (const SpanRecord& r : f.visible) {
      for (int k = 0; k < r.count; ++k) {
        const std::size_t at = static_cast<std::size_t>(r.y) * w + static_cast<std::size_t>(r.x0 + k);
        if (covered[at])
          fail(frame_what,
               "visible runs overlap at pixel (" + std::to_string(r.x0 + k) + ", " + std::to_string(r.y) + ")");
        covered[at] = true;
      }
    }
  }
  if (in.left() != 0) fail(what, std::to_string(in.left()) + " unexpected bytes after the last frame");
  return frames;
}

void write_capture(const std::string& path, const std::vector<Frame>& frames) {
  const std::string bytes = encode_capture(frames);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) fail(path, std::string("cannot create: ") + std::strerror(errno));
  if (std::fwrite(bytes.data(), 1, bytes.size(), f.get()) != bytes.size() || std::fflush(f.get()) != 0) {
    const std::string why = std::strerror(errno);
    f.reset();
    std::remove(path.c_str());
    fail(path, "cannot write: " + why);
  }
}

std::vector<Frame> read_capture(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(path, "cannot read: not a regular file");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxCaptureBytes) fail(path, "capture file too large");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  if (!bytes.empty() && std::fread(&bytes[0], 1, bytes.size(), f.get()) != bytes.size()) {
    fail(path, "cannot read the whole file");
  }
  return decode_capture(bytes, path);
}

}  // namespace spanshade::raster
