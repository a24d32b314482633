// fuselab paper [--out DIR] [--jobs N] [--reps N] [--seed S] [--shard I/N] [--force | --resume] [--no-snapshots]
//               [--snapshot-width PX] [--timings FILE]
// fuselab run EXPERIMENT.yaml [--out DIR] [--jobs N] [--seed S] [--shard I/N] [--force | --resume] [--no-snapshots]
//             [--snapshot-width PX]
// fuselab merge DIR... --out DIR [--force]
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "experiment/paper_report.h"
#include "experiment/part_times.h"
#include "experiment/sweep.h"
#include "sim/scene_builder.h"

namespace fuselab::app {

namespace {

// The options `paper` and `run` share.
struct SweepCommand {
  std::string out, shard = "1/1";
  int jobs = 0;
  int snapshot_width = kDefaultSnapshotWidth_px;
  bool force = false, no_snapshots = false, resume = false;
  RobotOptions ro;

  void add_to(CLI::App& cmd) {
    cmd.add_option("--jobs", jobs, "parallel simulations (default: the number of cores)");
    cmd.add_option("--shard", shard, "run the I-th of N slices (I/N), to merge later");
    cmd.add_flag("--force", force, "replace the contents of a non-empty --out");
    cmd.add_flag("--resume", resume, "continue the run in --out that was interrupted: keep its finished units, run the rest");
    cmd.add_flag("--no-snapshots", no_snapshots, "skip the overhead snapshots");
    cmd.add_option("--snapshot-width", snapshot_width,
                   "width of the overhead snapshots in pixels, 100..4096 (default " + std::to_string(kDefaultSnapshotWidth_px) + ")");
    ro.add_to(cmd);
  }
  int resolved_jobs() const { return jobs > 0 ? jobs : default_jobs(); }
  void check() const {
    if (jobs < 0 || jobs > 256) throw InputError("--jobs", 0, "must be between 1 and 256");
    check_snapshot_width(snapshot_width);
    int si, sn;
    parse_shard(shard, si, sn);
  }
  bool sharded() const {
    int si, sn;
    parse_shard(shard, si, sn);
    return sn > 1;
  }
  std::vector<LoadedExperiment> load(const std::vector<std::string>& paths) const {
    std::vector<LoadedExperiment> xs = load_experiments(paths, ro.robot_config, ro.robot, resolved_jobs(), !no_snapshots);
    for (auto& x : xs) x.snapshot_width_px = snapshot_width;
    return xs;
  }
  // Runs the sweep into `dir`, with a progress line on a terminal.
  void run(const std::string& dir, const std::vector<LoadedExperiment>& xs, const std::string& kind) const {
    SweepOptions o;
    o.shard = shard;
    o.jobs = resolved_jobs();
    o.snapshots = !no_snapshots;
    o.kind = kind;
    o.resume = resume;
    if (::isatty(2) != 0) {
      const auto t0 = std::chrono::steady_clock::now();  // progress display only, never the simulation
      o.progress = [kind, t0](std::size_t n, std::size_t total, const char* what) {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "\r%s: %zu/%zu %s, %.1f s elapsed, ~%.1f s left   %s", kind.c_str(), n, total, what, el,
                     el / static_cast<double>(n) * static_cast<double>(total - n), n == total ? "\n" : "");
      };
    }
    run_sweep(dir, xs, o);
  }
};

struct PaperOptions {
  SweepCommand sweep;
  int reps = 0;
  std::string timings;
};

struct RunOptions {
  SweepCommand sweep;
  std::string experiment;
  int reps = 0;  ///< 0: the experiment's own `repetitions`
  bool seed_given = false;
};

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
  bool force = false;
};

int paper(const PaperOptions& o) {
  if (o.reps < 0 || o.reps > 1000) throw InputError("--reps", 0, "must be between 1 and 1000");
  o.sweep.check();
  std::vector<std::string> paths;
  // the paper's two scenarios, and FuseLab's third (three behaviors) beside them
  for (const char* name : {"config/scenario1.yaml", "config/scenario2.yaml", "config/scenario3.yaml"})
    paths.push_back(resolve_data_path(name).string());
  std::vector<LoadedExperiment> xs = o.sweep.load(paths);
  if (o.reps > 0)
    for (auto& x : xs) x.experiment.repetitions = o.reps;
  // --seed S (default 1: the scenarios' own seeds) gives every scenario a seed of its own made
  // from its seed and S, so held-out teacher seeds are one flag away (docs/experiments.md).
  if (o.sweep.ro.seed != 1)
    for (auto& x : xs) x.experiment.seed = paper_seed(x.experiment.seed, o.sweep.ro.seed);
  const std::string dir = o.sweep.out.empty() ? default_out("paper") : o.sweep.out;
  prepare_sweep_dir(dir, o.sweep.force, o.sweep.resume);
  const auto t0 = std::chrono::steady_clock::now();  // the run's wall time, for --timings and the last line
  o.sweep.run(dir, xs, "paper");
  if (!o.sweep.sharded()) {
    const PartTimer report(Part::kReport);
    finish_outputs(dir, {read_manifest(dir)}, {read_units(dir)}, o.sweep.resolved_jobs());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.timings.empty())
    write_json(o.timings, {{"wall_s", wall}, {"jobs", o.sweep.resolved_jobs()}, {"process_s", part_seconds_json(process_part_seconds())}});
  std::cerr << "fuselab paper: wrote " << dir << " in " << format_double(std::round(wall * 10) / 10) << " s\n";
  return 0;
}

int run(const RunOptions& o) {
  if (o.reps < 0 || o.reps > 1000) throw InputError("--reps", 0, "must be between 1 and 1000");
  o.sweep.check();
  std::vector<LoadedExperiment> xs = o.sweep.load({o.experiment});
  if (o.seed_given) xs.back().experiment.seed = o.sweep.ro.seed;
  if (o.reps > 0) xs.back().experiment.repetitions = o.reps;
  const std::string dir = o.sweep.out.empty() ? default_out("run") : o.sweep.out;
  prepare_sweep_dir(dir, o.sweep.force, o.sweep.resume);
  o.sweep.run(dir, xs, "run");
  if (!o.sweep.sharded()) finish_outputs(dir, {read_manifest(dir)}, {read_units(dir)}, o.sweep.resolved_jobs());
  return 0;
}

}  // namespace

void register_experiment(CLI::App& app, Action& action) {
  auto po = std::make_shared<PaperOptions>();
  CLI::App* p = app.add_subcommand("paper", "reproduce the paper's two experiments: demonstrate, learn, validate, report");
  p->add_option("--out", po->sweep.out, "output folder (default runs/paper)");
  p->add_option("--reps", po->reps, "repetitions of every demonstration (default 3, the paper's)");
  p->add_option("--timings", po->timings, "also write the run's wall time and its processes' time per part to this JSON file");
  po->sweep.add_to(*p);
  p->callback([&action, po] { action = [po] { return paper(*po); }; });

  auto ro = std::make_shared<RunOptions>();
  CLI::App* r = app.add_subcommand("run", "run an experiment YAML: demonstrate, learn, validate, report");
  r->add_option("experiment", ro->experiment, "experiment YAML (schema in docs/experiments.md)")->required();
  r->add_option("--out", ro->sweep.out, "output folder (default runs/run)");
  r->add_option("--reps", ro->reps, "repetitions of every demonstration (default: the experiment's `repetitions`)");
  ro->sweep.add_to(*r);
  r->callback([&action, ro, r] {
    ro->seed_given = r->count("--seed") > 0;
    action = [ro] { return run(*ro); };
  });

  auto mo = std::make_shared<MergeOptions>();
  CLI::App* m = app.add_subcommand("merge", "join shard outputs of paper or run into one result");
  m->add_option("dirs", mo->inputs, "shard output folders")->required();
  m->add_option("--out", mo->out, "output folder")->required();
  m->add_flag("--force", mo->force, "replace the contents of a non-empty --out");
  m->callback([&action, mo] {
    action = [mo] {
      merge_sweeps(mo->inputs, mo->out, mo->force);
      return 0;
    };
  });
}

}  // namespace fuselab::app
