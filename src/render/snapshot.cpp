#include "render/snapshot.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

Image overhead_snapshot(Renderer& renderer, const std::vector<SceneItem>& scene, const OverheadOptions& options,
                        const SnapshotOverlay& ov) {
  const CameraView view = overhead_view(scene, options);
  Image img = renderer.render(scene, view);
  const double ppm = view.width / (view.x_max_m - view.x_min_m);
  auto px = [&](Vec2 p) { return overhead_pixel(view, p); };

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
      if (l.rays) draw_line(img, o.x, o.y, e.x, e.y, c, 1.0);
      Rgba dot = c;
      dot[3] = std::min(1.0f, c[3] * 2.5f);
      if (r < l.max_range_m) draw_disc(img, e.x, e.y, 1.5, dot);
    }
  }
  for (std::size_t i = 1; i < ov.trajectory_W.size(); ++i) {
    const Vec2 a = px(ov.trajectory_W[i - 1]), b = px(ov.trajectory_W[i]);
    draw_line(img, a.x, a.y, b.x, b.y, ov.trajectory_color, 2.0);
  }
  if (ov.ptz) {
    const PtzOverlay& p = *ov.ptz;
    const Vec2 o = px(p.camera_W.position());
    const Rgba c{0.95f, 0.6f, 0.0f, 0.8f};
    for (double s : {-0.5, 0.5}) {
      const double a = p.camera_W.yaw + s * p.hfov_rad;
      const Vec2 e = px({p.camera_W.x + p.range_m * std::cos(a), p.camera_W.y + p.range_m * std::sin(a)});
      draw_line(img, o.x, o.y, e.x, e.y, c, 1.5);
    }
  }
  if (ov.robot_W) {
    const Pose2& r = *ov.robot_W;
    const Vec2 o = px(r.position());
    draw_disc(img, o.x, o.y, 3.0, {0, 0, 0, 1});
    const Vec2 h = px(r.transform_point({0.35, 0.0}));
    draw_line(img, o.x, o.y, h.x, h.y, {0, 0, 0, 1}, 2.0);
    for (const auto& a : ov.vectors) {
      const Vec2 d = r.rotate({a.vector_R.x * ov.arrow_m_per_unit, a.vector_R.y * ov.arrow_m_per_unit});
      const Vec2 e = px({r.x + d.x, r.y + d.y});
      draw_arrow(img, o.x, o.y, e.x, e.y, a.color, 2.5, std::max(6.0, 0.15 * ppm));
    }
  }
  const int scale = img.width >= 600 ? 2 : 1;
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
  if (ov.ptz && !ov.ptz->frame.empty()) {
    const Image& f = ov.ptz->frame;
    if (f.width + 8 <= img.width && f.height + 8 <= img.height) blit(img, f, img.width - f.width - 4, 4);
  }
  return img;
}

}  // namespace fuselab
