// Small mesh files written on the fly for the loader and CLI tests: a unit cube in every format the loader
// reads, and a temporary directory that cleans up after itself.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace spanshade::test {

class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/spanshade-test-XXXXXX";
    const char* made = mkdtemp(tmpl);
    path_ = made ? made : "";
  }
  ~TempDir() {
    if (!path_.empty()) std::system(("rm -rf '" + path_ + "'").c_str());
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(file(name), std::ios::binary) << bytes;
    return file(name);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Little- or big-endian binary fields.
struct Bytes {
  bool big = false;
  std::string out;
  void u8(unsigned v) { out.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(v >> (8 * (big ? 3 - i : i)) & 0xff));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
  void u16(unsigned v) {
    out.push_back(static_cast<char>(big ? v >> 8 : v & 0xff));
    out.push_back(static_cast<char>(big ? v & 0xff : v >> 8));
  }
};

// The unit cube [0,1]^3: 8 corners, 6 faces as counter-clockwise (outward) quads.
inline const float kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
inline const int kCubeQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

inline std::string cube_obj_quads() {
  std::string s = "# cube with quads, groups and a missing material library\nmtllib nowhere.mtl\n";
  for (const auto& v : kCube)
    s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (int f = 0; f < 6; ++f) {
    s += "g side" + std::to_string(f) + "\nusemtl none\nf";
    for (int k : kCubeQuads[f]) s += " " + std::to_string(k + 1);
    s += "\n";
  }
  return s;
}

// OBJ with v/vt/vn (or v//vn) corners and negative (relative) indices: each face lists its own four
// vertices right before it, so -4..-1 name them.
inline std::string cube_obj_relative(bool with_texcoords) {
  std::string s = "vt 0 0\nvn 0 0 0\n";  // a zero file normal: replaced by a computed one
  for (int f = 0; f < 6; ++f) {
    for (int k : kCubeQuads[f]) {
      const auto& v = kCube[k];
      s += "v " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
    }
    s += "f";
    for (int k = -4; k <= -1; ++k) s += " " + std::to_string(k) + (with_texcoords ? "/1/1" : "//1");
    s += "\n";
  }
  return s;
}

inline std::string cube_ply_header(const std::string& format, int faces) {
  return "ply\nformat " + format +
         " 1.0\ncomment unit cube\nelement vertex 8\nproperty float x\nproperty float y\n"
         "property float z\nelement face " +
         std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

inline std::string cube_ply_ascii() {
  std::string s = cube_ply_header("ascii", 6);
  for (const auto& v : kCube)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (const auto& q : kCubeQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]) + "\n";
  return s;
}

inline std::string cube_ply_binary(bool big) {
  Bytes b;
  b.big = big;
  b.out = cube_ply_header(big ? "binary_big_endian" : "binary_little_endian", 12);
  for (const auto& v : kCube) b.f32(v[0]), b.f32(v[1]), b.f32(v[2]);
  for (const auto& q : kCubeQuads) {
    b.u8(3), b.i32(q[0]), b.i32(q[1]), b.i32(q[2]);
    b.u8(3), b.i32(q[0]), b.i32(q[2]), b.i32(q[3]);
  }
  return b.out;
}

inline std::string cube_off() {
  std::string s = "OFF\n# unit cube\n8 6 12\n";
  for (const auto& v : kCube)
    s += std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
  for (const auto& q : kCubeQuads)
    s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
         std::to_string(q[3]) + "\n";
  return s;
}

// STL repeats every corner (no shared vertices): the loader must weld.
inline std::string cube_stl_ascii() {
  std::string s = "solid cube\n";
  for (const auto& q : kCubeQuads) {
    const int tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : tris) {
      s += " facet normal 0 0 0\n  outer loop\n";
      for (int k : t)
        s += "   vertex " + std::to_string(kCube[k][0]) + " " + std::to_string(kCube[k][1]) + " " +
             std::to_string(kCube[k][2]) + "\n";
      s += "  endloop\n endfacet\n";
    }
  }
  return s + "endsolid cube\n";
}

inline std::string stl_binary(const std::vector<std::vector<float>>& triangles /* 9 floats each */) {
  Bytes b;
  b.out.assign(80, ' ');
  b.out.replace(0, 10, "binary stl");
  b.u32(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) b.f32(0.0f);
    for (float f : t) b.f32(f);
    b.u16(0);
  }
  return b.out;
}

inline std::string cube_stl_binary() {
  std::vector<std::vector<float>> tris;
  for (const auto& q : kCubeQuads) {
    const int t2[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : t2) {
      std::vector<float> v;
      for (int k : t) v.insert(v.end(), {kCube[k][0], kCube[k][1], kCube[k][2]});
      tris.push_back(v);
    }
  }
  return stl_binary(tris);
}

}  // namespace spanshade::test
