#include "render/image.h"

#include <libdeflate.h>
#include <png.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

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

// The image's colours in the order they first appear, and each pixel's index into them; false when
// it has more than 256 colours. An overhead snapshot has 120-190.
bool palette_of(const Image& image, std::vector<png_color>& palette, std::vector<png_byte>& index) {
  constexpr std::uint32_t kEmpty = 0xffffffffu;  // colours are 24-bit
  constexpr std::size_t kSlots = 1024;           // open addressing, at most 256 of them in use
  std::array<std::uint32_t, kSlots> key;
  std::array<png_byte, kSlots> value{};
  key.fill(kEmpty);
  palette.clear();
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  index.resize(n);
  std::uint32_t last = kEmpty;
  png_byte last_index = 0;
  constexpr std::size_t kRun = 4;
  std::uint8_t run[3 * kRun];  // the last colour kRun times: a run is skipped kRun pixels at a time
  for (std::size_t i = 0; i < n;) {
    const std::uint8_t* p = &image.rgb[3 * i];
    if (i + kRun <= n && last != kEmpty && std::memcmp(p, run, sizeof run) == 0) {
      std::memset(&index[i], last_index, kRun);
      i += kRun;
      continue;
    }
    const std::uint32_t c = std::uint32_t{p[0]} << 16 | std::uint32_t{p[1]} << 8 | p[2];
    if (c != last) {  // runs of one colour are most of a snapshot: look up only where the colour changes
      std::size_t s = (c * 2654435761u) >> 22;  // the multiplicative hash's top 10 bits
      while (key[s] != c && key[s] != kEmpty) s = (s + 1) & (kSlots - 1);
      if (key[s] == kEmpty) {
        if (palette.size() == 256) return false;
        key[s] = c;
        value[s] = static_cast<png_byte>(palette.size());
        palette.push_back(png_color{p[0], p[1], p[2]});
      }
      last = c;
      last_index = value[s];
      for (std::size_t k = 0; k < kRun; ++k) std::memcpy(run + 3 * k, p, 3);
    }
    index[i++] = last_index;
  }
  return true;
}

// PNG's chunk: length, type, data, and the CRC-32 of type and data (big-endian integers).
void append_u32(std::string& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
  out.append(b, 4);
}
void append_chunk(std::string& out, const char type[4], const std::uint8_t* data, std::size_t n) {
  append_u32(out, static_cast<std::uint32_t>(n));
  const std::size_t at = out.size();
  out.append(type, 4);
  if (n > 0) out.append(reinterpret_cast<const char*>(data), n);
  append_u32(out, libdeflate_crc32(0, out.data() + at, n + 4));
}

// One level-3 compressor per thread, made at its first PNG (a compressor is a few hundred KB of tables).
libdeflate_compressor& thread_compressor() {
  struct Free {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
  };
  thread_local const std::unique_ptr<libdeflate_compressor, Free> c(libdeflate_alloc_compressor(3));
  if (!c) throw RunError("libdeflate: cannot allocate a compressor");
  return *c;
}

}  // namespace

std::string encode_png(const Image& image) {
  check_image_size(image.width, image.height);
  const std::size_t w = static_cast<std::size_t>(image.width), h = static_cast<std::size_t>(image.height);
  // At most 256 colours: a palette and a byte a pixel, a third of the data to deflate (a 1000×662
  // snapshot: 29 KB instead of 53 KB). The pixels are the same.
  std::vector<png_color> palette;
  std::vector<png_byte> index;
  const bool indexed = palette_of(image, palette, index);
  // Every row behind its filter byte: none for indices, which have no gradients; "up" (the byte
  // above subtracted) for RGB.
  const std::size_t row = indexed ? w : 3 * w;
  std::vector<std::uint8_t> raw((row + 1) * h);
  for (std::size_t y = 0; y < h; ++y) {
    std::uint8_t* out = &raw[y * (row + 1)];
    if (indexed) {
      out[0] = 0;
      std::memcpy(out + 1, &index[y * w], w);
    } else {
      out[0] = 2;
      const std::uint8_t* cur = image.at(0, static_cast<int>(y));
      if (y == 0) std::memcpy(out + 1, cur, row);
      else {
        const std::uint8_t* up = image.at(0, static_cast<int>(y) - 1);
        for (std::size_t i = 0; i < row; ++i) out[1 + i] = static_cast<std::uint8_t>(cur[i] - up[i]);
      }
    }
  }
  // libdeflate's level 3 (one call over the whole buffer): about twice as fast as zlib's level 3 through
  // libpng, and smaller (a snapshot: 1.3 ms and 27 KB against 2.9 ms and 33 KB).
  libdeflate_compressor& c = thread_compressor();
  std::vector<std::uint8_t> z(libdeflate_zlib_compress_bound(&c, raw.size()));
  const std::size_t zn = libdeflate_zlib_compress(&c, raw.data(), raw.size(), z.data(), z.size());
  if (zn == 0) throw RunError("libdeflate: the image did not fit its bound");

  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::uint8_t ihdr[13];
  for (int k = 0; k < 4; ++k) ihdr[k] = static_cast<std::uint8_t>(w >> (24 - 8 * k)), ihdr[4 + k] = static_cast<std::uint8_t>(h >> (24 - 8 * k));
  ihdr[8] = 8;                   // bit depth
  ihdr[9] = indexed ? 3 : 2;     // colour type: palette, or RGB
  ihdr[10] = ihdr[11] = ihdr[12] = 0;  // deflate, adaptive filtering, no interlace
  append_chunk(out, "IHDR", ihdr, sizeof ihdr);
  if (indexed) {
    std::vector<std::uint8_t> plte;
    for (const png_color& p : palette) plte.insert(plte.end(), {p.red, p.green, p.blue});
    append_chunk(out, "PLTE", plte.data(), plte.size());
  }
  append_chunk(out, "IDAT", z.data(), zn);
  append_chunk(out, "IEND", nullptr, 0);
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
    if (type == PNG_COLOR_TYPE_PALETTE) {
      if (png_get_valid(png, info, PNG_INFO_tRNS)) throw InputError(path.string(), 0, "a PNG palette with transparency is not read");
      png_set_palette_to_rgb(png);  // any bit depth: one 8-bit RGB triple a pixel
    } else if (png_get_bit_depth(png, info) != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA)) {
      throw InputError(path.string(), 0, "only 8-bit RGB or RGBA and palette PNG files are read");
    }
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
