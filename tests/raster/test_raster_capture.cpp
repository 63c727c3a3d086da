// Span capture files: a frame survives the round trip bit for bit, and every kind of damage is refused
// with a clear error. Also PNG round trip and staged (all-or-nothing) outputs.
#include <spanshade_raster/error.hpp>
#include <spanshade_raster/png_io.hpp>
#include <spanshade_raster/procedural.hpp>
#include <spanshade_raster/rasterizer.hpp>
#include <spanshade_raster/span_capture.hpp>
#include <spanshade_raster/staged_output.hpp>

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "mesh_files.hpp"

namespace spanshade::test {
namespace {

using raster::Frame;

Frame small_frame() { return raster::capture_frame(raster::make_torus(300), raster::View{1}, 48, 40); }

void expect_equal(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.triangle_count, b.triangle_count);
  ASSERT_EQ(std::memcmp(a.triangle_normals.data(), b.triangle_normals.data(),
                        a.triangle_normals.size() * sizeof(raster::TriangleNormals)),
            0);
  ASSERT_EQ(a.spans.size(), b.spans.size());
  ASSERT_EQ(a.visible.size(), b.visible.size());
  for (std::size_t i = 0; i < a.spans.size(); ++i)
    ASSERT_EQ(std::memcmp(&a.spans[i], &b.spans[i], sizeof(raster::SpanRecord)), 0) << i;
  for (std::size_t i = 0; i < a.visible.size(); ++i)
    ASSERT_EQ(std::memcmp(&a.visible[i], &b.visible[i], sizeof(raster::SpanRecord)), 0) << i;
}

TEST(RasterCapture, RoundTrip) {
  const Frame f = small_frame();
  ASSERT_GT(f.spans.size(), 10u);
  EXPECT_NEAR(f.mean_span_length(), static_cast<double>(f.span_pixels()) / static_cast<double>(f.spans.size()), 1e-12);
  TempDir dir;
  raster::write_capture(dir.file("f.cap"), {f, f});
  const std::vector<Frame> back = raster::read_capture(dir.file("f.cap"));
  ASSERT_EQ(back.size(), 2u);
  expect_equal(f, back[0]);
  expect_equal(f, back[1]);
}

void expect_refused(const std::string& bytes, const std::string& problem) {
  try {
    raster::decode_capture(bytes, "capture.bin");
    ADD_FAILURE() << "accepted; expected '" << problem << "'";
  } catch (const raster::Error& e) {
    EXPECT_NE(std::string(e.what()).find("capture.bin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos)
        << "expected '" << problem << "' in: " << e.what();
  }
}

void put_u32(std::string* s, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) (*s)[at + i] = static_cast<char>(v >> (8 * i) & 0xff);
}

TEST(RasterCapture, DamageIsRefused) {
  const Frame f = small_frame();
  const std::string good = raster::encode_capture({f});
  const std::size_t frame_at = 16, normals_at = frame_at + 32;
  const std::size_t spans_at = normals_at + 36 * f.triangle_count;
  const std::size_t record = 72;
  const std::size_t visible_at = spans_at + record * f.spans.size();
  std::string s;

  expect_refused("", "bad magic");
  s = good, s[0] = 'X', expect_refused(s, "bad magic");
  s = good, put_u32(&s, 8, 1), expect_refused(s, "capture version 1");  // no positions
  s = good, put_u32(&s, 8, 3), expect_refused(s, "capture version 3");
  for (std::size_t cut : {std::size_t{20}, normals_at + 5, spans_at + record - 1, good.size() - 1}) {
    expect_refused(good.substr(0, cut), "truncated capture");
  }
  s = good + "x", expect_refused(s, "unexpected bytes after the last frame");
  s = good, put_u32(&s, 12, 0xffffffffu), expect_refused(s, "frames declared");
  s = good, put_u32(&s, frame_at, 100000), expect_refused(s, "too large");
  s = good, put_u32(&s, frame_at + 16, 0xffffffffu), expect_refused(s, "more than the file holds");
  s = good, put_u32(&s, spans_at, 40), expect_refused(s, "lies outside");              // y = height
  s = good, put_u32(&s, spans_at + 8, 0), expect_refused(s, "lies outside");           // count 0
  s = good, put_u32(&s, spans_at + 8, 0x7fffffff), expect_refused(s, "lies outside");  // x0 + count overflows
  s = good, put_u32(&s, spans_at + 68, f.triangle_count), expect_refused(s, "names triangle");
  s = good, put_u32(&s, spans_at + 12, 0x7fc00000u), expect_refused(s, "NaN or infinite normal");
  s = good, put_u32(&s, spans_at + 36, 0x7f800000u), expect_refused(s, "NaN or infinite position");  // p0.x
  s = good, put_u32(&s, spans_at + 64, 0x7fc00000u), expect_refused(s, "NaN or infinite position");  // dp.w
  s = good, put_u32(&s, normals_at, 0x7f800000u), expect_refused(s, "NaN or infinite");
  s = good, put_u32(&s, spans_at + record, 0), expect_refused(s, "out of row order");
  // Two visible runs on the same pixels.
  s = good;
  s.replace(visible_at + record, record, good.substr(visible_at, record));
  expect_refused(s, "overlap");
  EXPECT_THROW(raster::read_capture("/nonexistent/capture.bin"), raster::Error);
}

TEST(RasterPng, RoundTrip) {
  raster::Image img;
  img.width = 5, img.height = 3;
  for (int i = 0; i < 15; ++i) img.rgba.push_back(0xff000000u | static_cast<std::uint32_t>(i * 0x010203));
  TempDir dir;
  raster::write_png(dir.file("a.png"), img);
  const raster::Image back = raster::read_png(dir.file("a.png"));
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_THROW(raster::write_png(dir.file("no/such/dir/a.png"), img), raster::Error);
  EXPECT_THROW(raster::read_png(dir.write("bad.png", "not a png")), raster::Error);
}

bool exists(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0;
}

TEST(RasterStagedOutputs, AllOrNothing) {
  TempDir dir;
  {
    raster::StagedOutputs out;
    dir.write(out.stage(dir.file("a.txt")).substr(dir.path().size() + 1), "a");
    EXPECT_FALSE(exists(dir.file("a.txt")));
  }  // not committed: the temporary is gone and a.txt never appeared
  EXPECT_FALSE(exists(dir.file("a.txt")));
  {
    raster::StagedOutputs out;
    dir.write(out.stage(dir.file("b.txt")).substr(dir.path().size() + 1), "b");
    out.commit();
  }
  EXPECT_TRUE(exists(dir.file("b.txt")));
}

}  // namespace
}  // namespace spanshade::test
