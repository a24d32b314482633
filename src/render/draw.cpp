#include "render/draw.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>

namespace fuselab {
namespace {

std::uint8_t mix(std::uint8_t dst, float src, float a) {
  const float v = (1.0f - a) * dst + a * 255.0f * std::clamp(src, 0.0f, 1.0f);
  // std::lround of a float in [0, 255], without the library call: v + 0.5 is exact in double, and
  // truncating a non-negative double is its floor
  return static_cast<std::uint8_t>(static_cast<int>(static_cast<double>(std::clamp(v, 0.0f, 255.0f)) + 0.5));
}

// Column bytes, bit 0 at the top (the classic 5×7 LCD font).
struct Glyph {
  char c;
  std::uint8_t cols[5];
};
const Glyph kFont[] = {
    {'0', {0x3E, 0x51, 0x49, 0x45, 0x3E}}, {'1', {0x00, 0x42, 0x7F, 0x40, 0x00}}, {'2', {0x42, 0x61, 0x51, 0x49, 0x46}},
    {'3', {0x21, 0x41, 0x45, 0x4B, 0x31}}, {'4', {0x18, 0x14, 0x12, 0x7F, 0x10}}, {'5', {0x27, 0x45, 0x45, 0x45, 0x39}},
    {'6', {0x3C, 0x4A, 0x49, 0x49, 0x30}}, {'7', {0x01, 0x71, 0x09, 0x05, 0x03}}, {'8', {0x36, 0x49, 0x49, 0x49, 0x36}},
    {'9', {0x06, 0x49, 0x49, 0x29, 0x1E}}, {'A', {0x7E, 0x11, 0x11, 0x11, 0x7E}}, {'B', {0x7F, 0x49, 0x49, 0x49, 0x36}},
    {'C', {0x3E, 0x41, 0x41, 0x41, 0x22}}, {'D', {0x7F, 0x41, 0x41, 0x22, 0x1C}}, {'E', {0x7F, 0x49, 0x49, 0x49, 0x41}},
    {'F', {0x7F, 0x09, 0x09, 0x09, 0x01}}, {'G', {0x3E, 0x41, 0x49, 0x49, 0x7A}}, {'H', {0x7F, 0x08, 0x08, 0x08, 0x7F}},
    {'I', {0x00, 0x41, 0x7F, 0x41, 0x00}}, {'J', {0x20, 0x40, 0x41, 0x3F, 0x01}}, {'K', {0x7F, 0x08, 0x14, 0x22, 0x41}},
    {'L', {0x7F, 0x40, 0x40, 0x40, 0x40}}, {'M', {0x7F, 0x02, 0x0C, 0x02, 0x7F}}, {'N', {0x7F, 0x04, 0x08, 0x10, 0x7F}},
    {'O', {0x3E, 0x41, 0x41, 0x41, 0x3E}}, {'P', {0x7F, 0x09, 0x09, 0x09, 0x06}}, {'Q', {0x3E, 0x41, 0x51, 0x21, 0x5E}},
    {'R', {0x7F, 0x09, 0x19, 0x29, 0x46}}, {'S', {0x46, 0x49, 0x49, 0x49, 0x31}}, {'T', {0x01, 0x01, 0x7F, 0x01, 0x01}},
    {'U', {0x3F, 0x40, 0x40, 0x40, 0x3F}}, {'V', {0x1F, 0x20, 0x40, 0x20, 0x1F}}, {'W', {0x3F, 0x40, 0x38, 0x40, 0x3F}},
    {'X', {0x63, 0x14, 0x08, 0x14, 0x63}}, {'Y', {0x07, 0x08, 0x70, 0x08, 0x07}}, {'Z', {0x61, 0x51, 0x49, 0x45, 0x43}},
    {'-', {0x08, 0x08, 0x08, 0x08, 0x08}}, {'_', {0x40, 0x40, 0x40, 0x40, 0x40}}, {'.', {0x00, 0x60, 0x60, 0x00, 0x00}},
    {'=', {0x14, 0x14, 0x14, 0x14, 0x14}}, {':', {0x00, 0x36, 0x36, 0x00, 0x00}}, {'/', {0x20, 0x10, 0x08, 0x04, 0x02}},
    {'+', {0x08, 0x08, 0x3E, 0x08, 0x08}}, {' ', {0x00, 0x00, 0x00, 0x00, 0x00}},
};

const Glyph* glyph(char c) {
  const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == u) return &g;
  return nullptr;
}

}  // namespace

void blend_pixel(Image& img, int x, int y, const Rgba& c) {
  if (!img.inside(x, y)) return;
  std::uint8_t* p = img.at(x, y);
  for (int k = 0; k < 3; ++k) p[k] = mix(p[k], c[static_cast<std::size_t>(k)], c[3]);
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, const Rgba& color, double width_px) {
  // Every pixel whose centre is within width/2 of the segment, visited once.
  const double r = std::max(0.5, 0.5 * width_px);
  const int bx0 = std::max(0, static_cast<int>(std::floor(std::min(x0, x1) - r)));
  const int bx1 = std::min(img.width - 1, static_cast<int>(std::ceil(std::max(x0, x1) + r)));
  const int by0 = std::max(0, static_cast<int>(std::floor(std::min(y0, y1) - r)));
  const int by1 = std::min(img.height - 1, static_cast<int>(std::ceil(std::max(y0, y1) + r)));
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  // A pixel within r of the segment is within r of its line: on row y that is the x interval where
  // |dx·(py − y0) − dy·(px − x0)| ≤ r·len, one pixel wider each side for rounding. Only that interval
  // is tested (a long diagonal laser ray's bounding box is mostly empty); the test itself is the same.
  const double r_len = r * std::sqrt(len2);
  for (int y = by0; y <= by1; ++y) {
    int xa = bx0, xb = bx1;
    if (std::abs(dy) > 1e-9 * std::sqrt(len2)) {
      const double c = dx * (y + 0.5 - y0) + dy * x0;  // |c − dy·px| ≤ r·len
      const double p_lo = (c - r_len) / dy, p_hi = (c + r_len) / dy;
      xa = static_cast<int>(std::max<double>(bx0, std::floor(std::min(p_lo, p_hi) - 0.5) - 1));
      xb = static_cast<int>(std::min<double>(bx1, std::ceil(std::max(p_lo, p_hi) - 0.5) + 1));
    }
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = px - t * dx, ey = py - t * dy;
      if (ex * ex + ey * ey <= r * r) blend_pixel(img, x, y, color);
    }
  }
}

void draw_disc(Image& img, double cx, double cy, double radius_px, const Rgba& color) {
  draw_line(img, cx, cy, cx, cy, color, 2.0 * radius_px);
}

void draw_ring(Image& img, double cx, double cy, double radius_px, double width_px, const Rgba& color) {
  const double h = 0.5 * width_px, outer = radius_px + h;
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - outer))), x1 = std::min(img.width - 1, static_cast<int>(std::ceil(cx + outer)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - outer))), y1 = std::min(img.height - 1, static_cast<int>(std::ceil(cy + outer)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - radius_px) <= h) blend_pixel(img, x, y, color);
}

void draw_arrow(Image& img, double x0, double y0, double x1, double y1, const Rgba& color, double width_px,
                double head_px) {
  draw_line(img, x0, y0, x1, y1, color, width_px);
  const double a = std::atan2(y1 - y0, x1 - x0), s = 0.45;
  const double len = std::hypot(x1 - x0, y1 - y0);
  const double h = std::min(head_px, 0.6 * len);
  if (h <= 0) return;
  draw_line(img, x1, y1, x1 - h * std::cos(a - s), y1 - h * std::sin(a - s), color, width_px);
  draw_line(img, x1, y1, x1 - h * std::cos(a + s), y1 - h * std::sin(a + s), color, width_px);
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, const Rgba& color) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) blend_pixel(img, x, y, color);
}

int draw_text(Image& img, int x, int y, const std::string& text, const Rgba& color, int scale) {
  int cx = x;
  for (char ch : text) {
    const Glyph* g = glyph(ch);
    if (g)
      for (int col = 0; col < 5; ++col)
        for (int row = 0; row < 7; ++row)
          if (g->cols[col] & (1u << row))
            fill_rect(img, cx + col * scale, y + row * scale, cx + (col + 1) * scale, y + (row + 1) * scale, color);
    cx += 6 * scale;
  }
  return cx - x;
}

void blit(Image& dst, const Image& src, int x, int y, const Rgba& frame) {
  for (int sy = 0; sy < src.height; ++sy)
    for (int sx = 0; sx < src.width; ++sx) {
      if (!dst.inside(x + sx, y + sy)) continue;
      const std::uint8_t* s = src.at(sx, sy);
      std::uint8_t* d = dst.at(x + sx, y + sy);
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
    }
  const double x0 = x - 0.5, y0 = y - 0.5, x1 = x + src.width + 0.5, y1 = y + src.height + 0.5;
  draw_line(dst, x0, y0, x1, y0, frame);
  draw_line(dst, x0, y1, x1, y1, frame);
  draw_line(dst, x0, y0, x0, y1, frame);
  draw_line(dst, x1, y0, x1, y1, frame);
}

}  // namespace fuselab
