#pragma once
/// \file An RGB8 image with rows top-down, and PNG output (libpng).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fuselab {

/// Largest accepted image edge (unit: pixels).
inline constexpr int kMaxImageSize = 4096;

/// Throws InputError("image", 0, …) unless 1 ≤ width, height ≤ 4096 (`what` names the source in the message).
void check_image_size(int width, int height, const std::string& what = "image size");

/// RGB, 8 bits a channel, row 0 at the top, tightly packed (3·width bytes a row).
struct Image {
  int width = 0;   ///< (unit: pixels)
  int height = 0;  ///< (unit: pixels)
  std::vector<std::uint8_t> rgb;  ///< 3·width·height bytes

  Image() = default;
  /// A width×height image filled with `fill` (size checked: InputError when out of 1..4096).
  Image(int width, int height, std::array<std::uint8_t, 3> fill = {0, 0, 0});

  bool empty() const { return width == 0 || height == 0; }
  /// Pointer to pixel (x, y), x to the right, y down. No bounds check.
  std::uint8_t* at(int x, int y) { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  const std::uint8_t* at(int x, int y) const { return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x); }
  /// Pixel (x, y) as {r, g, b}.
  std::array<std::uint8_t, 3> pixel(int x, int y) const {
    const std::uint8_t* p = at(x, y);
    return {p[0], p[1], p[2]};
  }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
};

/// The PNG file bytes of `image` (8-bit RGB, no interlace). Throws RunError on a libpng failure.
std::string encode_png(const Image& image);

/// Writes `image` as a PNG, whole (core/files.h write_file_atomic).
void write_png(const std::filesystem::path& path, const Image& image);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped); InputError(path, 0, …) when it is not one.
Image read_png(const std::filesystem::path& path);

}  // namespace fuselab
