// Rendering costs: PTZ-camera frames at 320×240 and 640×480 in a corridor-like scene of 50 boxes,
// and one overhead snapshot. Run: fuselab_bench --benchmark_filter=Render
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/angles.h"
#include "render/renderer.h"
#include "render/snapshot.h"

namespace fuselab {
namespace {

// Two walls of 25 boxes each (1 m long, 0.2 m thick, 1 m high) 2 m apart along +x, plus a beacon.
std::vector<SceneItem> corridor_scene() {
  std::vector<SceneItem> s;
  for (int side = -1; side <= 1; side += 2)
    for (int i = 0; i < 25; ++i) {
      SceneItem b;
      b.geometry.box_size = {1.0, 0.2, 1.0};
      b.X_WG.translation() << 0.5 + i, side * 1.0, 0.5;
      b.color = {0.6f + 0.01f * i, 0.6f, 0.55f, 1.0f};
      s.push_back(b);
    }
  SceneItem f;
  f.geometry.type = GeometryType::kCylinder;
  f.geometry.radius = 0.1;
  f.geometry.length = 0.45;
  f.fiducial_id = 27;
  f.X_WG.translation() << 6, 0.3, 0.3;
  s.push_back(f);
  return s;
}

void camera_fps(benchmark::State& state) {
  static thread_local Renderer renderer;
  const auto scene = corridor_scene();
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() << 0.1, 0, 0.33;
  const CameraView v = CameraView::perspective(X_WC, deg_to_rad(45), static_cast<int>(state.range(0)),
                                               static_cast<int>(state.range(1)));
  Image img;
  for (auto _ : state) {
    renderer.render_into(scene, v, img);
    benchmark::DoNotOptimize(img.rgb.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(camera_fps)->Name("Render/camera")->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMicrosecond)->UseRealTime();

void overhead(benchmark::State& state) {
  static thread_local Renderer renderer;
  const auto scene = corridor_scene();
  OverheadOptions o;  // the scene's bounds + 1 m at 40 px/m: 1120 × 200 pixels
  SnapshotOverlay ov;
  ov.robot_W = Pose2{2, 0, 0};
  for (int i = 0; i < 200; ++i) ov.trajectory_W.push_back({0.01 * i, 0.1 * std::sin(0.05 * i)});
  LaserOverlay l;
  l.origin_W = {2, 0, 0};
  for (int i = 0; i <= 180; ++i) {
    l.bearing_rad.push_back(deg_to_rad(i - 90));
    l.range_m.push_back(std::min(8.0, 1.0 / std::max(0.13, std::abs(std::sin(deg_to_rad(i - 90))))));
  }
  ov.laser = l;
  ov.vectors = {{"avoid", {-0.5, 0.2}, overlay_color(0)}, {"wander", {1.0, 0.0}, overlay_color(1)}};
  for (auto _ : state) {
    Image img = overhead_snapshot(renderer, scene, o, ov);
    benchmark::DoNotOptimize(img.rgb.data());
  }
}
BENCHMARK(overhead)->Name("Render/overhead_snapshot")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fuselab
