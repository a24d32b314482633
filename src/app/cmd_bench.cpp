// fuselab bench [--json] [--reps N] [--duration S] [--scaling] [--paper] | --teach [--presses N]: the performance figures of
// docs/performance.md, each beside its baseline measured in the same process. The measurements are the
// bench module's (src/bench/summary.h); this file parses the options, checks them, prints the figures
// and gives the verdict. Timings are wall-clock medians over repetitions; nothing here feeds back into
// a simulation.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/common.h"
#include "bench/summary.h"
#include "bench/teach_latency.h"
#include "core/bench_verdict.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"

namespace fuselab::app {
namespace {

struct BenchOptions {
  bool json = false, scaling = false, paper = false, teach = false;
  int reps = 5, presses = 30;
  double duration = 40.0;
  std::string world, start = "0.5,-3,0", camera_start = "0.6,0,0";
  RobotOptions ro;
};

void print_table(const nlohmann::json& j) {
  std::cout << "FuseLab bench (medians of " << j["settings"]["reps"] << " repetitions)\n";
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.value().is_object() || it.value().is_array()) continue;
    std::cout << "  " << it.key() << ": " << it.value() << "\n";
  }
  std::cout << "  phase cost per simulated second (ms): ";
  for (auto it = j["phase_ms_per_sim_s"].begin(); it != j["phase_ms_per_sim_s"].end(); ++it)
    std::cout << it.key() << " " << format_double(std::round(it.value().get<double>() * 1000) / 1000) << "  ";
  std::cout << "\n";
  if (j.contains("scaling")) std::cout << "  scaling: " << j["scaling"].dump() << "\n";
  if (j.contains("paper_reps20_jobs2")) {
    const auto& p = j["paper_reps20_jobs2"];
    std::cout << "  fuselab paper --reps 20 --jobs 2: " << format_double(std::round(p["wall_s"].get<double>() * 10) / 10)
              << " s wall; process time by part (s): ";
    for (const auto& [k, v] : p["process_s"].items()) std::cout << k << " " << format_double(std::round(v.get<double>() * 10) / 10) << "  ";
    std::cout << "\n";
    // the parts that simulate: runs, simulated seconds, process time per simulated second, and by outcome
    for (const auto& [part, s] : p["simulated"].items()) {
      std::cout << "    " << part << ": " << s["runs"].get<int>() << " runs, " << format_fixed(s["sim_s"].get<double>(), 0)
                << " simulated s";
      if (!s["process_ms_per_sim_s"].is_null())
        std::cout << ", " << format_fixed(s["process_ms_per_sim_s"].get<double>(), 2) << " process-ms per simulated s";
      std::cout << "; by outcome:";
      for (const auto& [outcome, o] : s["by_outcome"].items())
        std::cout << " " << outcome << " " << o["runs"].get<int>() << " runs " << format_fixed(o["sim_s"].get<double>(), 0)
                  << " s (" << o["stalled"].get<int>() << " stalled)";
      std::cout << "\n";
    }
  }
}

std::string ms(double v) { return format_double(std::round(v * 10) / 10); }

// fuselab bench --teach: key event → the tick applying it, and the page's frame rate (bench/teach_latency.h)
int run_bench_teach(const BenchOptions& o) {
  if (o.presses < 1 || o.presses > 1000) throw InputError("--presses", 0, "must be 1..1000");
  set_stage("checking for headless Chromium");
  bench::teach_latency_script();  // what is missing, before anything starts
  set_stage("measuring the teach page's latency in headless Chromium");
  const bench::TeachFigures f = bench::measure_teach(std::filesystem::read_symlink("/proc/self/exe").string(), o.presses);
  nlohmann::json j = {{"teach", bench::to_json(f)}, {"settings", {{"presses", o.presses}}}};
  j["provenance"] = provenance({}, o.ro.seed);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "FuseLab bench --teach (fuselab teach config/scenario1.yaml --demo medium in headless Chromium, " << f.events
            << " key events)\n"
            << "  key event -> first state applying it: median " << ms(f.median_ms) << " ms, p95 " << ms(f.p95_ms) << " ms, max "
            << ms(f.max_ms) << " ms (control period " << ms(f.period_ms) << " ms; target p95 <= " << ms(f.period_ms + bench::kTeachLatencySlack_ms)
            << " ms: " << (f.latency_ok ? "met" : "missed") << ")\n"
            << "  page frames/s: median " << ms(f.fps_median) << ", p5 " << ms(f.fps_p5) << " (target median >= "
            << ms(bench::kTeachMinFps) << ": " << (f.fps_ok ? "met" : "missed") << ")\n"
            << "  verdict: " << (f.latency_ok && f.fps_ok ? "meets the targets" : "misses a target") << "\n";
  return 0;
}

int run_bench(const BenchOptions& o) {
  if (o.teach) return run_bench_teach(o);
  if (o.reps < 1 || o.reps > 1000) throw InputError("--reps", 0, "must be 1..1000");
  if (!(o.duration > 0) || o.duration > 1e5) throw InputError("--duration", 0, "must be > 0 s");
  bench::BenchPlan plan;
  plan.start = parse_pose(o.start, "--start");
  plan.camera_start = parse_pose(o.camera_start, "--camera-start");
  plan.duration_s = o.duration;
  plan.reps = o.reps;
  plan.scaling = o.scaling;
  plan.paper = o.paper;
  const std::string world_path = o.world.empty() ? (data_dir() / "worlds" / "scenario1.sdf").string() : o.world;
  set_stage("loading the inputs");
  const Loaded in = load_inputs(world_path, o.ro);
  const Aabb bounds = in.world.bounds();
  if (!bounds.contains_xy(plan.start.x, plan.start.y)) throw InputError("--start", 0, "the start is outside the world's bounds");
  if (!bounds.contains_xy(plan.camera_start.x, plan.camera_start.y))
    throw InputError("--camera-start", 0, "the start is outside the world's bounds");
  set_stage("benchmarking");

  nlohmann::json j = bench::measure_bench(bench::BenchInputs{in.world, in.robot, in.config, o.ro.seed}, plan, set_stage);
  j["settings"]["world"] = world_path;
  j["settings"]["start"] = o.start;
  j["settings"]["camera_start"] = o.camera_start;
  j["provenance"] = provenance(in.files, o.ro.seed);
  if (o.json) std::cout << j.dump(2) << "\n";
  else print_table(j);
  // The figures first, then the verdict: timings of runs that disagree measured a broken build.
  if (const std::vector<BrokenFigure> broken = broken_figures(j); !broken.empty()) {
    std::cout.flush();
    std::cerr << "fuselab: " << bench_verdict_line(broken) << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void register_bench(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("bench", "performance figures beside their plain-Bullet baselines (docs/performance.md); exits 1 after printing them "
                                     "when the run's repetitions, or the camera-on and camera-off runs, ended in different states");
  const auto o = std::make_shared<BenchOptions>();
  c->add_flag("--json", o->json, "print JSON");
  c->add_option("--reps", o->reps, "repetitions of each measurement (default 5); medians are reported");
  c->add_option("--duration", o->duration, "simulated seconds of the demonstration-like run (default 40)");
  c->add_option("--world", o->world, "world of the run (default worlds/scenario1.sdf)");
  c->add_option("--start", o->start, "start pose X,Y,YAW_DEG (default 0.5,-3,0: the narrow corridor's mouth)");
  c->add_option("--camera-start", o->camera_start,
                "start pose of the camera-identification run (default 0.6,0,0: the medium corridor's mouth, facing the goal beacon)");
  c->add_flag("--scaling", o->scaling, "also measure how the figures grow: laser samples, obstacles, run length, jobs");
  c->add_flag("--paper", o->paper, "also time fuselab paper --reps 20 --jobs 2 (about a minute), split by part");
  auto* teach = c->add_flag("--teach", o->teach,
                            "instead: the teach page's key-event-to-tick latency (median, p95) and frame rate in headless Chromium "
                            "(needs chromium, chromium-driver, python3-selenium; about 1 s a press)");
  auto* presses = c->add_option("--presses", o->presses, "--teach: presses of a turn key, each also released (default 30)");
  presses->needs(teach);
  for (const char* other : {"--reps", "--duration", "--world", "--start", "--camera-start", "--scaling", "--paper"})
    teach->excludes(c->get_option(other));
  o->ro.add_to(*c);
  c->callback([&action, o] { action = [o] { return run_bench(*o); }; });
}

}  // namespace fuselab::app
