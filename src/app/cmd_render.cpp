// fuselab render WORLD.sdf --pose X,Y,YAW_DEG [--pan DEG] [--tilt DEG] [--zoom F] [--overhead] --out FILE.png
#include "app/commands.h"
#include "app/common.h"
#include "core/angles.h"
#include "core/error.h"
#include "render/image.h"
#include "sim/scene_builder.h"

namespace fuselab::app {

void register_render(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("render", "draw the PTZ camera's view (or an overhead view) offscreen to a PNG");
  static std::string world, pose, out;
  static double pan_deg = 0, tilt_deg = 0, zoom = 1;
  static int width = 0, height = 0;
  static bool overhead = false;
  static RobotOptions ro;
  c->add_option("world", world, "SDF world")->required();
  c->add_option("--pose", pose, "robot pose X,Y,YAW_DEG in the world")->required();
  c->add_option("--pan", pan_deg, "pan, counter-clockwise positive (left), degrees (VC-C4: -98..98)");
  c->add_option("--tilt", tilt_deg, "tilt, positive up, degrees (VC-C4: -30..88)");
  c->add_option("--zoom", zoom, "zoom factor F >= 1: horizontal fov 2 atan(tan(22.5°)/F)");
  c->add_option("--width", width, "image width (default: the camera config's; --overhead: 40 px/m)");
  c->add_option("--height", height,
                "image height (default: the camera config's; --overhead: the world with a 0.5 m margin fits both)");
  c->add_flag("--overhead", overhead, "an orthographic view from above instead of the camera");
  c->add_option("--out", out, "output PNG")->required();
  ro.add_to(*c);
  c->callback([&action] {
    action = [] {
      const Pose2 p = parse_pose(pose, "--pose");
      Loaded in = load_inputs(world, ro);
      if (!in.world.bounds().contains_xy(p.x, p.y)) throw InputError("--pose", 0, "the pose is outside the world's bounds");
      PtzCamera ptz(in.config.camera);
      if (!std::isfinite(pan_deg)) throw InputError("--pan", 0, "must be a finite number of degrees");
      if (!std::isfinite(tilt_deg)) throw InputError("--tilt", 0, "must be a finite number of degrees");
      const double pan = deg_to_rad(pan_deg), tilt = deg_to_rad(tilt_deg);
      if (pan < in.config.camera.pan_min_rad - 1e-12 || pan > in.config.camera.pan_max_rad + 1e-12)
        throw InputError("--pan", 0, "outside the camera's pan range");
      if (tilt < in.config.camera.tilt_min_rad - 1e-12 || tilt > in.config.camera.tilt_max_rad + 1e-12)
        throw InputError("--tilt", 0, "outside the camera's tilt range");
      if (!(zoom >= 1.0) || !std::isfinite(zoom)) throw InputError("--zoom", 0, "the zoom factor must be >= 1, got " + std::to_string(zoom));
      try {
        ptz.set_target_zoom(zoom);
      } catch (const InputError& e) {
        throw InputError("--zoom", 0, e.message());
      }
      ptz.snap_to_targets();
      const int w = width > 0 ? width : in.config.camera.width, h = height > 0 ? height : in.config.camera.height;
      if (width < 0 || height < 0) throw InputError("--width", 0, "image sizes must be positive");
      try {
        check_image_size(w, h);
      } catch (const InputError& e) {
        throw InputError("--width", 0, e.message());
      }
      Simulation sim(in.world, in.robot, in.config, p, ro.seed);
      const RobotModel& m = sim.robot().model();
      sim.robot().set_kinematic_position(m.joint_index(in.config.mounts.ptz_pan_joint), pan);
      sim.robot().set_kinematic_position(m.joint_index(in.config.mounts.ptz_tilt_joint), tilt);
      sim.sense_now();
      Renderer renderer;
      SimulationScene scene(in.world);
      Image img;
      if (overhead) {
        img = overhead_snapshot_of(sim, scene, renderer, "", overhead_px_per_m_to_fit(in.world, width, height));
      } else {
        img = renderer.render(scene.update(sim), CameraView::perspective(camera_pose(sim), ptz.hfov_rad(), w, h));
      }
      write_png(out, img);
      return 0;
    };
  });
}

}  // namespace fuselab::app
