// draw_line against the definition it draws: every pixel whose centre lies within width/2 of the
// segment (at least half a pixel), blended once, and no other pixel. The reference visits every pixel
// of the image and measures its centre's distance to the segment directly; draw_line only visits the
// pixels of each row near the segment's line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "render/draw.h"
#include "render/image.h"

namespace fuselab {
namespace {

Image blank(int w, int h) { return Image(w, h, {200, 200, 200}); }

// Distance from (px, py) to the segment (x0, y0)–(x1, y1), from the endpoints and the foot of the
// perpendicular.
double segment_distance(double px, double py, double x0, double y0, double x1, double y1) {
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
}

Image reference(int w, int h, double x0, double y0, double x1, double y1, const Rgba& c, double width) {
  Image im = blank(w, h);
  const double r = std::max(0.5, 0.5 * width);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (segment_distance(x + 0.5, y + 0.5, x0, y0, x1, y1) <= r) blend_pixel(im, x, y, c);
  return im;
}

int differing_pixels(const Image& a, const Image& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    n += a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2];
  return n;
}

int changed_pixels(const Image& a) { return differing_pixels(a, blank(a.width, a.height)); }

struct Segment {
  double x0, y0, x1, y1, width;
};

TEST(DrawLine, MatchesEveryPixelWithinHalfTheWidthOfTheSegment) {
  const Rgba c{0.9f, 0.1f, 0.2f, 0.6f};
  std::vector<Segment> cases = {
      {10, 10, 150, 90, 1},      // diagonal
      {5, 40.3, 155, 40.3, 3},   // horizontal
      {80.2, 2, 80.2, 97, 2},    // vertical
      {3, 50, 157, 50.4, 1},     // almost horizontal
      {70, 3, 70.3, 96, 1.5},    // almost vertical
      {60, 60, 60, 60, 7},       // a point: a disc
      {-40, -20, 200, 130, 2},   // through the image, both ends outside
      {-30, 20, -5, 80, 4},      // wholly outside
      {150, 5, 20, 95, 0.2},     // thinner than a pixel: half a pixel
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> px(-20, 180), py(-20, 120), pw(0.1, 9);
  for (int k = 0; k < 300; ++k) cases.push_back({px(rng), py(rng), px(rng), py(rng), pw(rng)});
  for (const auto& s : cases) {
    Image im = blank(160, 100);
    draw_line(im, s.x0, s.y0, s.x1, s.y1, c, s.width);
    const Image want = reference(160, 100, s.x0, s.y0, s.x1, s.y1, c, s.width);
    EXPECT_EQ(differing_pixels(im, want), 0) << s.x0 << "," << s.y0 << " - " << s.x1 << "," << s.y1 << " w " << s.width;
  }
}

TEST(DrawLine, ALineCoversItsLengthTimesItsWidth) {
  // a 3 px wide (r = 1.5) horizontal line from x = 20 to 120 on y = 50.5: the rows with centres 49.5,
  // 50.5, 51.5 (distance 1, 0, 1) and the 100 columns with centres 20.5 … 119.5; beyond each end the
  // caps add 18.5 and 19.5 on the middle row (0.5 and 1.5 from the end) and 19.5 on the rows above
  // and below (√1.25 = 1.12; 18.5 there is √3.25 = 1.80 away): 4 a side
  Image im = blank(160, 100);
  draw_line(im, 20, 50.5, 120, 50.5, {0, 0, 0, 1}, 3);
  EXPECT_EQ(changed_pixels(im), 3 * 100 + 2 * 4);
}

}  // namespace
}  // namespace fuselab
