// Span capture files: rasterized frames saved so that benchmarks can replay exactly the spans a real
// rasterizer produced, without rasterizing again.
//
// Format, version 2, every number little-endian:
//   file   := magic "SPSHSPAN" (8 bytes) | version u32 (= 2) | frame_count u32 | frame*
//   frame  := width u32 | height u32 | triangle_count u32 | reserved u32 (= 0)
//             | span_count u64 | visible_count u64
//             | triangle_count x (9 x f32: the view-space unit vertex normals n[0].xyz n[1].xyz n[2].xyz)
//             | span_count x record | visible_count x record
//   record := y i32 | x0 i32 | count i32 | n0 3 x f32 | dn 3 x f32 | p0 4 x f32 | dp 4 x f32
//             | triangle u32                                                          (72 bytes)
// (Version 1 had no positions, p0 and dp: such files are refused, since point lights and a local viewer
// would shade them wrong.)
// The reader checks everything: magic, version, sizes against the file's length (no allocation beyond
// it), image size limits, every record inside the image with count >= 1, triangle in range, finite
// floats, records sorted by row, visible runs inside no more than one run per pixel, no trailing bytes.
#pragma once

#include <spanshade_raster/frame.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace spanshade::raster {

inline constexpr char kCaptureMagic[8] = {'S', 'P', 'S', 'H', 'S', 'P', 'A', 'N'};
inline constexpr std::uint32_t kCaptureVersion = 2;
inline constexpr std::uint64_t kMaxCaptureBytes = 2ull << 30;

// Serializes frames to bytes / parses bytes (`what` names the source in errors). Throws Error.
std::string encode_capture(const std::vector<Frame>& frames);
std::vector<Frame> decode_capture(const std::string& bytes, const std::string& what);

// File versions. write_capture writes to `path` directly (stage it for atomic output). Throw Error.
void write_capture(const std::string& path, const std::vector<Frame>& frames);
std::vector<Frame> read_capture(const std::string& path);

}  // namespace spanshade::raster
