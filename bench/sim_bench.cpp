// The whole step loop: one Simulation::step() (0.1 s: sense, behave, command, learn, record, actuate,
// 10 physics steps, bookkeeping) of the demonstration-like run in scenario 1 (avoid + wander controller,
// learner, recording), with 181 and 361 laser readings.
//   fuselab_bench --benchmark_filter=Sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "behaviors/behavior_factory.h"
#include "core/files.h"
#include "learning/learner_config.h"
#include "sim/simulation.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

void step(benchmark::State& state) {
  static const WorldDesc world = load_sdf_world((data_dir() / "worlds" / "scenario1.sdf").string());
  RobotConfig config = load_robot_config(default_robot_config_path());
  config.sensors.laser.samples = static_cast<int>(state.range(0));
  const RobotModel model = load_urdf(resolve_data_path(config.urdf).string());
  auto make = [&] {
    auto sim = std::make_unique<Simulation>(world, model, config, Pose2{0.5, -3.0, 0.0}, 1);
    sim->add_behavior(make_behavior("avoid", YAML::Node(), "bench"), 1.0);
    sim->add_behavior(make_behavior("wander", YAML::Node(), "bench"), 12.0);
    sim->command_controller();
    sim->enable_recording();
    sim->enable_learning(LearnerConfig{});
    return sim;
  };
  auto sim = make();
  for (auto _ : state) {
    if (sim->time_s() >= 40.0 - 1e-9) {  // restart the 40 s run outside the timing
      state.PauseTiming();
      sim = make();
      state.ResumeTiming();
    }
    sim->step();
  }
  // one step is 0.1 simulated seconds
  state.counters["rtf"] = benchmark::Counter(0.1 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(step)->Name("Sim/step")->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fuselab
