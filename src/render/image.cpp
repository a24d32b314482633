#include "render/image.h"

#include <png.h>

#include <cstring>

#include "core/error.h"
#include "core/files.h"

namespace fuselab {

void check_image_size(int width, int height, const std::string& what) {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize)
    throw InputError(what, 0,
                     "unsupported image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " (each side must be 1..4096 pixels)");
}

Image::Image(int w, int h, std::array<std::uint8_t, 3> fill) : width(w), height(h) {
  check_image_size(w, h);
  rgb.resize(3 * static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill[0];
    rgb[i + 1] = fill[1];
    rgb[i + 2] = fill[2];
  }
}

namespace {

void png_append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), n);
}
void png_flush_noop(png_structp) {}
[[noreturn]] void png_fail(png_structp, png_const_charp msg) { throw RunError(std::string("libpng: ") + msg); }
void png_warn_quiet(png_structp, png_const_charp) {}

struct PngReader {
  const std::string* data;
  std::size_t pos = 0;
};
void png_read_mem(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<PngReader*>(png_get_io_ptr(png));
  if (r->pos + n > r->data->size()) png_error(png, "truncated file");
  std::memcpy(out, r->data->data() + r->pos, n);
  r->pos += n;
}

}  // namespace

std::string encode_png(const Image& image) {
  check_image_size(image.width, image.height);
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_fail, png_warn_quiet);
  if (!png) throw RunError("libpng: cannot create a writer");
  png_infop info = png_create_info_struct(png);
  try {
    if (!info) throw RunError("libpng: cannot create an info struct");
    png_set_write_fn(png, &out, png_append, png_flush_noop);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // The "up" filter alone and zlib level 3: 2.4 ms for a 568×376 paper snapshot, 23 KB; libpng's
    // default (every filter tried on every row, level 6) took 7.3 ms for 17 KB. Pixels are the same.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_compression_level(png, 3);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) png_write_row(png, const_cast<png_bytep>(image.at(0, y)));
    png_write_end(png, nullptr);
  } catch (...) {
    png_destroy_write_struct(&png, &info);
    throw;
  }
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const std::filesystem::path& path, const Image& image) { write_file_atomic(path, encode_png(image)); }

Image read_png(const std::filesystem::path& path) {
  const std::string data = read_file(path);
  if (data.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(data.data()), 0, 8) != 0)
    throw InputError(path.string(), 0, "not a PNG file");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, png_fail, png_warn_quiet);
  if (!png) throw RunError("libpng: cannot create a reader");
  png_infop info = png_create_info_struct(png);
  PngReader reader{&data};
  Image img;
  try {
    if (!info) throw RunError("libpng: cannot create an info struct");
    png_set_read_fn(png, &reader, png_read_mem);
    png_read_info(png, info);
    const int w = static_cast<int>(png_get_image_width(png, info));
    const int h = static_cast<int>(png_get_image_height(png, info));
    const int type = png_get_color_type(png, info);
    if (png_get_bit_depth(png, info) != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA))
      throw InputError(path.string(), 0, "only 8-bit RGB or RGBA PNG files are read");
    if (type == PNG_COLOR_TYPE_RGBA) png_set_strip_alpha(png);
    png_read_update_info(png, info);
    img = Image(w, h);
    for (int y = 0; y < h; ++y) png_read_row(png, img.at(0, y), nullptr);
  } catch (const RunError& e) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path.string(), 0, std::string("corrupt PNG: ") + e.what());
  } catch (...) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace fuselab
