#include "bench/summary.h"

#include <thread>

#include "bench/camera.h"
#include "bench/demo_run.h"
#include "bench/laser.h"
#include "bench/paper.h"
#include "bench/physics.h"
#include "bench/scaling.h"
#include "core/pose2_isometry.h"

namespace fuselab::bench {

nlohmann::json measure_bench(const BenchInputs& in, const BenchPlan& plan, const StageFn& stage) {
  auto say = [&stage](const char* s) {
    if (stage) stage(s);
  };
  nlohmann::json j;
  if (plan.paper) {
    say("timing fuselab paper --reps 20 --jobs 2");
    j["paper_reps20_jobs2"] = to_json(measure_paper(plan.fuselab_exe, 20, 2));
    say("benchmarking");
  }
  const RunSpec spec = run_spec(in, plan.start, plan.duration_s);

  // 1. the demonstration-like run, camera off (first: its peak memory is one run's)
  const RtfFigures off = measure_rtf(spec, plan.reps);
  j.update(to_json(off));
  // 2. laser against rayTest at the run's laser poses
  j.update(to_json(measure_laser(in, off.summary.runs.front(), plan.reps)));
  // 3. physics of the loaded robot against plain Bullet
  j.update(to_json(measure_physics(in, 2000, plan.reps)));
  // 4. camera: frames per second, then the runs with the camera at its rate
  Renderer renderer;
  j.update(to_json(measure_camera(in, spec, off, plan.camera_start, renderer, plan.reps)));
  if (plan.scaling) {
    const Eigen::Isometry3d X_RL = laser_mount(in);
    std::vector<Eigen::Isometry3d> X_WL;
    for (const Pose2& p : off.summary.runs.front().poses) X_WL.push_back(isometry(p) * X_RL);
    j["scaling"] = to_json(measure_scaling(in, spec, X_WL, plan.reps));
  }

  j["peak_memory_mb_process"] = peak_memory_mb();  // the whole bench, scaling runs included
  j["settings"] = {{"duration_s", plan.duration_s},
                   {"reps", plan.reps},
                   {"dt_s", in.config.physics.dt_s},
                   {"control_period_s", in.config.physics.control_period_s},
                   {"solver", in.config.physics.world.solver == WorldConfig::Solver::kDantzig ? "dantzig" : "sequential_impulse"},
                   {"laser_samples", in.config.sensors.laser.samples},
                   {"laser_rate_hz", in.config.sensors.laser.rate_hz},
                   {"sonar_rate_hz", in.config.sensors.sonar.rate_hz},
                   {"camera", {{"width", in.config.camera.width}, {"height", in.config.camera.height}, {"rate_hz", in.config.camera.frame_rate_hz}}},
                   {"behaviors", {{"avoid", 1.0}, {"wander", 12.0}}},
                   {"source", "controller"},
                   {"learner", true},
                   {"recording", true},
                   {"hardware_threads", std::thread::hardware_concurrency()},
                   {"renderer", renderer.gl_info()}};
  return j;
}

}  // namespace fuselab::bench
