// fuselab render WORLD.sdf --pose X,Y,YAW_DEG [--pan DEG] [--tilt DEG] [--zoom F] [--overhead] --out FILE.png
#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/angles.h"
#include "core/error.h"
#include "render/image.h"
#include "sim/scene_builder.h"

namespace fuselab::app {

namespace {

struct RenderOptions {
  std::string world, pose, out;
  double pan_deg = 0, tilt_deg = 0, zoom = 1;
  int width = 0, height = 0;
  bool overhead = false;
  RobotOptions ro;
};

int run_render(const RenderOptions& o) {
  const Pose2 p = parse_pose(o.pose, "--pose");
  Loaded in = load_inputs(o.world, o.ro);
  if (!in.world.bounds().contains_xy(p.x, p.y)) throw InputError("--pose", 0, "the pose is outside the world's bounds");
  PtzCamera ptz(in.config.camera);
  if (!std::isfinite(o.pan_deg)) throw InputError("--pan", 0, "must be a finite number of degrees");
  if (!std::isfinite(o.tilt_deg)) throw InputError("--tilt", 0, "must be a finite number of degrees");
  const double pan = deg_to_rad(o.pan_deg), tilt = deg_to_rad(o.tilt_deg);
  if (pan < in.config.camera.pan_min_rad - 1e-12 || pan > in.config.camera.pan_max_rad + 1e-12)
    throw InputError("--pan", 0, "outside the camera's pan range");
  if (tilt < in.config.camera.tilt_min_rad - 1e-12 || tilt > in.config.camera.tilt_max_rad + 1e-12)
    throw InputError("--tilt", 0, "outside the camera's tilt range");
  if (!(o.zoom >= 1.0) || !std::isfinite(o.zoom)) throw InputError("--zoom", 0, "the zoom factor must be >= 1, got " + std::to_string(o.zoom));
  try {
    ptz.set_target_zoom(o.zoom);
  } catch (const InputError& e) {
    throw InputError("--zoom", 0, e.message());
  }
  ptz.snap_to_targets();
  const int w = o.width > 0 ? o.width : in.config.camera.width, h = o.height > 0 ? o.height : in.config.camera.height;
  if (o.width < 0 || o.height < 0) throw InputError("--width", 0, "image sizes must be positive");
  try {
    check_image_size(w, h);
  } catch (const InputError& e) {
    throw InputError("--width", 0, e.message());
  }
  Simulation sim(in.world, in.robot, in.config, p, o.ro.seed);
  const RobotModel& m = sim.robot().model();
  sim.robot().set_kinematic_position(m.joint_index(in.config.mounts.ptz_pan_joint), pan);
  sim.robot().set_kinematic_position(m.joint_index(in.config.mounts.ptz_tilt_joint), tilt);
  sim.sense_now();
  Renderer renderer;
  SimulationScene scene(in.world);
  Image img;
  if (o.overhead) {
    img = overhead_snapshot_of(sim, scene, renderer, "", overhead_px_per_m_to_fit(in.world, o.width, o.height));
  } else {
    img = renderer.render(scene.update(sim), CameraView::perspective(camera_pose(sim), ptz.hfov_rad(), w, h));
  }
  write_png(o.out, img);
  return 0;
}

}  // namespace

void register_render(CLI::App& app, Action& action) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* c = app.add_subcommand("render", "draw the PTZ camera's view (or an overhead view) offscreen to a PNG");
  c->add_option("world", o->world, "SDF world")->required();
  c->add_option("--pose", o->pose, "robot pose X,Y,YAW_DEG in the world")->required();
  c->add_option("--pan", o->pan_deg, "pan, counter-clockwise positive (left), degrees (VC-C4: -98..98)");
  c->add_option("--tilt", o->tilt_deg, "tilt, positive up, degrees (VC-C4: -30..88)");
  c->add_option("--zoom", o->zoom, "zoom factor F >= 1: horizontal fov 2 atan(tan(22.5°)/F)");
  c->add_option("--width", o->width, "image width (default: the camera config's; --overhead: 40 px/m)");
  c->add_option("--height", o->height,
                "image height (default: the camera config's; --overhead: the world with a 0.5 m margin fits both)");
  c->add_flag("--overhead", o->overhead, "an orthographic view from above instead of the camera");
  c->add_option("--out", o->out, "output PNG")->required();
  o->ro.add_to(*c);
  c->callback([&action, o] {
    action = [o] { return run_render(*o); };
  });
}

}  // namespace fuselab::app
