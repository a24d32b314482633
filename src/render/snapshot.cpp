#include "render/snapshot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/format.h"
#include "render/draw.h"

namespace fuselab {

CameraView overhead_view(const std::vector<SceneItem>& scene, const OverheadOptions& o) {
  double x0 = o.x_min_m, y0 = o.y_min_m, x1 = o.x_max_m, y1 = o.y_max_m;
  if (!(x1 > x0 && y1 > y0)) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    x0 = y0 = inf;
    x1 = y1 = -inf;
    for (const auto& it : scene) {
      if (it.geometry.type == GeometryType::kPlane) continue;
      const Aabb a = geometry_aabb(it.geometry, it.X_WG);
      x0 = std::min(x0, a.min.x());
      y0 = std::min(y0, a.min.y());
      x1 = std::max(x1, a.max.x());
      y1 = std::max(y1, a.max.y());
    }
    if (!(x1 >= x0)) x0 = y0 = -5, x1 = y1 = 5;  // nothing to frame
    x0 -= o.margin_m;
    y0 -= o.margin_m;
    x1 += o.margin_m;
    y1 += o.margin_m;
  }
  double ppm = o.px_per_m;
  const double longest = std::max(x1 - x0, y1 - y0);
  if (longest * ppm > o.max_size_px) ppm = o.max_size_px / longest;
  CameraView v = CameraView::overhead(x0, y0, x1, y1, ppm);
  v.width = std::clamp(v.width, 1, kMaxImageSize);
  v.height = std::clamp(v.height, 1, kMaxImageSize);
  return v;
}

Vec2 overhead_pixel(const CameraView& v, Vec2 p) {
  return {(p.x - v.x_min_m) / (v.x_max_m - v.x_min_m) * v.width, (v.y_max_m - p.y) / (v.y_max_m - v.y_min_m) * v.height};
}

Rgba overlay_color(int index) {
  static const Rgba colors[] = {{0.85f, 0.1f, 0.1f, 1}, {0.1f, 0.6f, 0.1f, 1},  {0.1f, 0.3f, 0.9f, 1},
                                {0.9f, 0.55f, 0.0f, 1}, {0.6f, 0.1f, 0.7f, 1},  {0.0f, 0.6f, 0.6f, 1},
                                {0.2f, 0.2f, 0.2f, 1},  {0.75f, 0.4f, 0.5f, 1}};
  const int n = static_cast<int>(sizeof colors / sizeof colors[0]);
  return colors[((index % n) + n) % n];
}

double marker_radius_px(const SnapshotOverlay& ov, double px_per_m) {
  return (ov.robot_radius_m > 0 ? ov.robot_radius_m : 0.3) * px_per_m + 4.0;
}

double scale_bar_m(double px_per_m) {
  for (const double m : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0})
    if (m * px_per_m >= 40.0) return m;
  return 100.0;
}

namespace {

// Where a ray from o along the unit vector u leaves the disc (c, r): the distance along the ray, 0
// when o is outside the disc.
double exit_disc(Vec2 o, Vec2 u, Vec2 c, double r) {
  const Vec2 d = o - c;
  const double b = dot(u, d), q = dot(d, d) - r * r;
  if (q >= 0) return 0.0;
  return -b + std::sqrt(std::max(0.0, b * b - q));
}

// The segment a → b with the part inside the disc (c, r) taken out: none, one or two pieces.
std::vector<std::pair<Vec2, Vec2>> outside_disc(Vec2 a, Vec2 b, Vec2 c, double r) {
  const Vec2 ab = b - a, ac = a - c;
  const double A = dot(ab, ab), B = 2 * dot(ab, ac), C = dot(ac, ac) - r * r;
  const double disc = B * B - 4 * A * C;
  if (A <= 0 || disc <= 0) return C < 0 ? std::vector<std::pair<Vec2, Vec2>>{} : std::vector<std::pair<Vec2, Vec2>>{{a, b}};
  const double s = std::sqrt(disc), t0 = (-B - s) / (2 * A), t1 = (-B + s) / (2 * A);
  std::vector<std::pair<Vec2, Vec2>> out;
  if (t0 > 0) out.push_back({a, a + ab * std::min(1.0, t0)});
  if (t1 < 1) out.push_back({a + ab * std::max(0.0, t1), b});
  return out;
}

// Text on a translucent white box, top-left at (x, y).
void label(Image& img, int x, int y, const std::string& text, const Rgba& color, int scale) {
  const int w = 6 * scale * static_cast<int>(text.size()) + 2 * scale, h = 7 * scale + 4 * scale;
  fill_rect(img, x - 2 * scale, y - 2 * scale, x + w, y + h - 2 * scale, {1, 1, 1, 0.75f});
  draw_text(img, x, y, text, color, scale);
}

}  // namespace

Image overhead_snapshot(Renderer& renderer, const std::vector<SceneItem>& scene, const OverheadOptions& options,
                        const SnapshotOverlay& ov) {
  const CameraView view = overhead_view(scene, options);
  Image img = renderer.render(scene, view, Shading::kFlat);
  const double ppm = view.width / (view.x_max_m - view.x_min_m);
  auto px = [&](Vec2 p) { return overhead_pixel(view, p); };
  const int scale = img.width >= 600 ? 2 : 1;
  // The robot's disc, in pixels: what starts at the robot starts at its edge.
  const Vec2 robot_px = ov.robot_W ? px(ov.robot_W->position()) : Vec2{};
  const double robot_r_px = ov.robot_W ? ov.robot_radius_m * ppm : 0.0;
  auto from_robot = [&](Vec2 o, Vec2 e) {  // o → e, starting where it leaves the robot's disc
    const Vec2 d = e - o;
    const double len = d.norm();
    if (len <= 0 || robot_r_px <= 0) return std::optional<Vec2>(o);
    const double t = exit_disc(o, d / len, robot_px, robot_r_px);
    if (t >= len) return std::optional<Vec2>();
    return std::optional<Vec2>(o + d * (t / len));
  };

  if (ov.goal) {
    const Vec2 g = px(ov.goal->xy_W);
    const double r = ov.goal->radius_m * ppm;
    Rgba fill = kGoalColor;
    fill[3] = 0.25f;
    draw_disc(img, g.x, g.y, r, fill);
    draw_ring(img, g.x, g.y, r, 3.0, kGoalColor);
    label(img, static_cast<int>(g.x + 0.71 * r) + 4, static_cast<int>(g.y - 0.71 * r) - 9 * scale, "GOAL", {0, 0, 0, 1}, scale);
  }
  if (ov.laser) {
    const LaserOverlay& l = *ov.laser;
    const Vec2 o = px(l.origin_W.position());
    const std::size_t n = std::min(l.bearing_rad.size(), l.range_m.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double r = l.range_m[i];
      const double a = l.origin_W.yaw + l.bearing_rad[i];
      const Vec2 e = px({l.origin_W.x + r * std::cos(a), l.origin_W.y + r * std::sin(a)});
      Rgba c = l.color;
      if (r >= l.max_range_m) c[3] *= 0.4f;
      const std::optional<Vec2> s = from_robot(o, e);
      if (l.rays && s) draw_line(img, s->x, s->y, e.x, e.y, c, 1.0);
      Rgba dot = c;
      dot[3] = std::min(1.0f, c[3] * 2.5f);
      if (r < l.max_range_m && s) draw_disc(img, e.x, e.y, 1.5, dot);
    }
  }
  for (std::size_t i = 1; i < ov.trajectory_W.size(); ++i) {
    const Vec2 a = px(ov.trajectory_W[i - 1]), b = px(ov.trajectory_W[i]);
    if (robot_r_px > 0) {
      for (const auto& piece : outside_disc(a, b, robot_px, robot_r_px))
        draw_line(img, piece.first.x, piece.first.y, piece.second.x, piece.second.y, ov.trajectory_color, 2.0);
    } else {
      draw_line(img, a.x, a.y, b.x, b.y, ov.trajectory_color, 2.0);
    }
  }
  if (ov.ptz) {
    const PtzOverlay& p = *ov.ptz;
    const Vec2 o = px(p.camera_W.position());
    const Rgba c{0.95f, 0.6f, 0.0f, 0.8f};
    for (double s : {-0.5, 0.5}) {
      const double a = p.camera_W.yaw + s * p.hfov_rad;
      const Vec2 e = px({p.camera_W.x + p.range_m * std::cos(a), p.camera_W.y + p.range_m * std::sin(a)});
      if (const std::optional<Vec2> b = from_robot(o, e)) draw_line(img, b->x, b->y, e.x, e.y, c, 1.5);
    }
  }
  const double ring_px = marker_radius_px(ov, ppm);
  if (ov.markers && !ov.trajectory_W.empty()) {
    const Vec2 s = px(ov.trajectory_W.front()), e = px(ov.trajectory_W.back());
    draw_ring(img, s.x, s.y, ring_px, 3.0, kStartColor);
    draw_ring(img, e.x, e.y, ring_px, 3.0, kEndColor);
    const int dx = static_cast<int>(0.71 * ring_px) + 4;
    label(img, static_cast<int>(s.x) + dx, static_cast<int>(s.y) + dx, "START", kStartColor, scale);
    label(img, static_cast<int>(e.x) + dx, static_cast<int>(e.y) - dx - 7 * scale, "END", kEndColor, scale);
  }
  if (ov.robot_W) {
    const Pose2& r = *ov.robot_W;
    const Vec2 o = robot_px;
    const Vec2 h = px(r.transform_point({ov.robot_radius_m + 0.2, 0.0}));
    if (const std::optional<Vec2> b = from_robot(o, h)) draw_line(img, b->x, b->y, h.x, h.y, {0, 0, 0, 1}, 2.0);
    for (const auto& a : ov.vectors) {
      const Vec2 d = r.rotate({a.vector_R.x * ov.arrow_m_per_unit, a.vector_R.y * ov.arrow_m_per_unit});
      const Vec2 d_px{d.x * ppm, -d.y * ppm};
      const double len = d_px.norm();
      if (len <= 0) continue;
      const Vec2 b = o + d_px * (robot_r_px / len);  // from the robot's edge, |d| long
      const Vec2 e = b + d_px;
      draw_arrow(img, b.x, b.y, e.x, e.y, a.color, 2.5, std::max(6.0, 0.15 * ppm));
    }
  }
  if (!ov.title.empty()) {
    fill_rect(img, 0, 0, 12 + 6 * scale * static_cast<int>(ov.title.size()), 8 + 9 * scale, {1, 1, 1, 0.7f});
    draw_text(img, 6, 4, ov.title, {0, 0, 0, 1}, scale);
  }
  if (ov.legend && !ov.vectors.empty()) {
    const int line_h = 10 * scale;
    int widest = 0;
    for (const auto& a : ov.vectors) widest = std::max(widest, static_cast<int>(a.name.size()));
    const int box_w = 6 * scale * widest + 30 * scale;
    const int box_h = line_h * static_cast<int>(ov.vectors.size()) + 6 * scale;
    const int y0 = img.height - box_h - 4;
    fill_rect(img, 4, y0, 4 + box_w, y0 + box_h, {1, 1, 1, 0.75f});
    for (std::size_t i = 0; i < ov.vectors.size(); ++i) {
      const int y = y0 + 3 * scale + line_h * static_cast<int>(i);
      fill_rect(img, 8, y, 8 + 14 * scale, y + 7 * scale, ov.vectors[i].color);
      draw_text(img, 8 + 18 * scale, y, ov.vectors[i].name, {0, 0, 0, 1}, scale);
    }
  }
  if (ov.scale_bar) {
    // [x1 − L, x1) × [y, y + 3·scale) black, ticks up at both ends, the length under it.
    const double bar_m = scale_bar_m(ppm);
    const int len = static_cast<int>(std::lround(bar_m * ppm));
    const std::string text = format_double(bar_m) + " M";
    const int text_w = 6 * scale * static_cast<int>(text.size());
    const int box_w = std::max(len, text_w) + 12 * scale, box_h = 22 * scale;
    const int bx1 = img.width - 4, by1 = img.height - 4, bx0 = bx1 - box_w, by0 = by1 - box_h;
    if (bx0 >= 0 && by0 >= 0) {
      fill_rect(img, bx0, by0, bx1, by1, {1, 1, 1, 0.85f});
      const int x1 = bx1 - 6 * scale, x0 = x1 - len, y = by0 + 6 * scale, h = 3 * scale;
      fill_rect(img, x0, y, x1, y + h, {0, 0, 0, 1});
      fill_rect(img, x0, y - 3 * scale, x0 + scale, y + h, {0, 0, 0, 1});
      fill_rect(img, x1 - scale, y - 3 * scale, x1, y + h, {0, 0, 0, 1});
      draw_text(img, x1 - text_w, y + h + 3 * scale, text, {0, 0, 0, 1}, scale);
    }
  }
  if (ov.ptz && !ov.ptz->frame.empty()) {
    const Image& f = ov.ptz->frame;
    const int caption_h = 11 * scale;
    if (f.width + 8 <= img.width && f.height + 8 + caption_h <= img.height) {
      const int x = img.width - f.width - 4;
      blit(img, f, x, 4);
      label(img, x + 2 * scale, 4 + f.height + 4 * scale, "PTZ CAMERA", {0, 0, 0, 1}, scale);
    }
  }
  return img;
}

}  // namespace fuselab
