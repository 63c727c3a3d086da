#include <spanshade_raster/error.hpp>
#include <spanshade_raster/png_io.hpp>
#include <spanshade_raster/rasterizer.hpp>

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

namespace spanshade::raster {
namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

// libpng reports errors by longjmp; its message is kept for the Error thrown afterwards.
void on_png_error(png_structp png, png_const_charp message) {
  auto* out = static_cast<std::string*>(png_get_error_ptr(png));
  if (out) *out = message;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// Packed r | g << 8 | b << 16 | a << 24 to bytes R, G, B, A whatever the host byte order.
void unpack_row(const std::uint32_t* in, int n, png_byte* out) {
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) out[4 * i + c] = static_cast<png_byte>(in[i] >> (8 * c) & 0xff);
  }
}

// The libpng calls proper, each behind its own setjmp (nothing here is modified between setjmp and a
// longjmp, so nothing can be clobbered). False if libpng reported an error.
bool encode(png_structp png, png_infop info, std::FILE* f, const Image& image) {
  std::vector<png_byte> row(static_cast<std::size_t>(image.width) * 4);
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    unpack_row(image.rgba.data() + static_cast<std::size_t>(y) * image.width, image.width, row.data());
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  return true;
}

bool decode(png_structp png, png_infop info, std::FILE* f, Image* image) {
  std::vector<png_byte> row;
  if (setjmp(png_jmpbuf(png)) != 0) return false;
  png_init_io(png, f);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  if (w > static_cast<png_uint_32>(kMaxImageSide) || h > static_cast<png_uint_32>(kMaxImageSide) ||
      static_cast<long long>(w) * h > kMaxImagePixels) {
    png_error(png, "image too large");  // longjmps to the setjmp above, like libpng's own errors
  }
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  image->width = static_cast<int>(w);
  image->height = static_cast<int>(h);
  image->rgba.resize(static_cast<std::size_t>(w) * h);
  row.resize(static_cast<std::size_t>(w) * 4);
  for (png_uint_32 y = 0; y < h; ++y) {
    png_read_row(png, row.data(), nullptr);
    for (png_uint_32 x = 0; x < w; ++x) {
      std::uint32_t p = 0;
      for (int c = 0; c < 4; ++c) p |= static_cast<std::uint32_t>(row[4 * x + c]) << (8 * c);
      image->rgba[static_cast<std::size_t>(y) * w + x] = p;
    }
  }
  return true;
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    fail(path, "cannot write an empty or inconsistent image");
  }
  File f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f) fail(path, std::string("cannot create: ") + std::strerror(errno));
  std::string message;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  const bool ok = png != nullptr && info != nullptr && encode(png, info, f.get(), image);
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  const bool flushed = std::fflush(f.get()) == 0 && !std::ferror(f.get());
  f.reset();
  if (!ok || !flushed) {
    std::remove(path.c_str());
    fail(path, "cannot write PNG: " + (message.empty() ? std::string(std::strerror(errno)) : message));
  }
}

Image read_png(const std::string& path) {
  File f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  std::string message;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  Image image;
  const bool ok = png != nullptr && info != nullptr && decode(png, info, f.get(), &image);
  png_destroy_read_struct(png ? &png : nullptr, info ? &info : nullptr, nullptr);
  if (!ok) fail(path, "cannot read PNG: " + message);
  return image;
}

}  // namespace spanshade::raster
