// The whole step loop: one Simulation::step() (0.1 s: sense, identify, behave, command, learn, record, actuate,
// 3 physics steps of 1/30 s, bookkeeping) of the demonstration-like run in scenario 1 (avoid + wander controller,
// learner, recording: the run `fuselab bench` times, bench/demo_run.h), with 181 and 361 laser readings.
//   fuselab_bench --benchmark_filter=Sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "bench/demo_run.h"

namespace fuselab {
namespace {

void step(benchmark::State& state) {
  static const WorldDesc world = bench::load_data_world("scenario1.sdf");
  bench::DefaultRobot robot = bench::load_default_robot();
  robot.config.sensors.laser.samples = static_cast<int>(state.range(0));
  auto make = [&] { return bench::make_demo_simulation(world, robot.model, robot.config, Pose2{0.5, -3.0, 0.0}, 1); };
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
