#include "experiment/sweep.h"


#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <new>
#include <optional>
#include <thread>

#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/hash.h"
#include "core/kill_point.h"
#include "core/process.h"
#include "core/provenance.h"
#include "experiment/generalization.h"
#include "experiment/paper_report.h"
#include "experiment/part_times.h"
#include "experiment/report.h"
#include "parallel/worker_pool.h"
#include "render/image.h"
#include "render/renderer.h"
#include "world/world_prefetch.h"

namespace fs = std::filesystem;

namespace fuselab {

void parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  long long i = 0, n = 0;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), i) || !parse_int(text.substr(slash + 1), n) || n < 1 ||
      i < 1 || i > n)
    throw InputError("--shard", 0, "expected I/N with 1 <= I <= N, got '" + text + "'");
  index = static_cast<int>(i - 1);
  count = static_cast<int>(n);
}

std::uint64_t paper_seed(std::uint64_t scenario_seed, std::uint64_t s) {
  Hasher h;
  h.add_u64(scenario_seed);
  h.add_u64(s);
  return h.value();
}

int default_jobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::vector<LoadedExperiment> load_experiments(const std::vector<std::string>& paths, const std::string& robot_config,
                                               const std::string& robot, int jobs, bool snapshots) {
  std::optional<WorldPrefetch> prefetch;
  if (jobs > 1) {
    std::vector<std::string> worlds;
    for (const auto& p : paths) {
      try {
        const Experiment e = load_experiment(p);
        worlds.push_back(e.world);
        worlds.push_back(e.validation_world);
      } catch (const std::exception&) {
        // load_experiment_inputs reports it below, in its turn
      }
    }
    prefetch.emplace(worlds);
    if (prefetch->helper_started() && snapshots) {
      try {
        load_osmesa();
      } catch (const std::exception&) {
        // reported where the snapshots need it, as without a prefetch
      }
    }
    prefetch->parse_here();
  }
  std::vector<LoadedExperiment> xs;
  for (const auto& p : paths) xs.push_back(load_experiment_inputs(p, robot_config, robot));
  return xs;
}

namespace {

// The descriptor of one experiment in a run, saved beside the units so that merge can finish the job.
nlohmann::json descriptor(const LoadedExperiment& x) {
  const Experiment& e = x.experiment;
  ExperimentDescriptor d;
  d.name = e.name;
  d.behaviors = e.behaviors;
  d.methods = e.methods;
  d.default_method = e.default_method;
  d.repetitions = e.repetitions;
  d.world = e.world;
  d.validation_world = e.validation_world;
  for (const auto& dm : e.demonstrations) d.demos.push_back(dm.name);
  for (const auto& s : e.validation) d.starts.push_back(s.name);
  d.layout = world_layout(e.world);
  if (e.generalization.enabled) {
    GeneralizationSettings g;
    g.method = e.default_method;
    g.widths_m = e.generalization.widths_m;
    g.band_m = e.generalization.band_m;
    for (const auto& [demo, w] : e.generalization.demonstrated_width_m) g.demonstrated_width_m[demo] = w;
    d.generalization = g;
  }
  return to_json(d);
}

std::string unit_stem(const LoadedExperiment& x, const std::string& demo, int rep) {
  return x.experiment.name + "_" + demo + "_rep" + std::to_string(rep + 1);
}

// A demonstration's files: its recording, joystick log and snapshot.
void write_demo_files(const std::string& dir, const LoadedExperiment& x, const DemoResult& d, bool snapshots) {
  const std::string stem = unit_stem(x, d.demo, d.rep);
  write_file_atomic(dir + "/recordings/" + stem + ".csv", d.recording_csv);
  kill_point("unit_files");
  write_json(dir + "/recordings/" + stem + ".json", {{"provenance", provenance(x.files, d.seed)}, {"behaviors", x.experiment.behaviors}});
  write_file_atomic(dir + "/recordings/" + stem + "_joystick.csv", d.joystick_csv);
  if (snapshots) write_png(dir + "/snapshots/" + stem + "_demo.png", d.snapshot);
}

void write_validation_snapshot(const std::string& dir, const LoadedExperiment& x, const ValidationResult& v) {
  if (v.snapshot.empty()) return;  // not run: its method gave no estimate
  write_png(dir + "/snapshots/" + unit_stem(x, v.demo, v.rep) + "_" + method_name(v.method) + "_from_" + v.start + ".png", v.snapshot);
}

// One unit's files: its recording, joystick log and snapshots, then its result, last: a unit in
// DIR/units/ has all its files (as with several jobs, whose parts are joined once every task is done).
void write_unit(const std::string& dir, const LoadedExperiment& x, const UnitResult& u, bool snapshots) {
  write_demo_files(dir, x, u.demo, snapshots);
  if (snapshots)
    for (const auto& v : u.validations) write_validation_snapshot(dir, x, v);
  write_json(dir + "/units/" + unit_stem(x, u.demo.demo, u.demo.rep) + ".json", unit_json(x.experiment.name, u));
}

// The tasks of a unit after its demonstration: its validations, then its generalisation runs.
std::size_t tasks_after_demo(const Experiment& e) { return validations_per_unit(e) + generalizations_per_unit(e); }

// The run record (run_record_path): the fingerprint, and the hash of every finished unit's file.
class RunRecord {
 public:
  RunRecord(std::string dir, nlohmann::json record) : dir_(std::move(dir)), record_(std::move(record)) {}
  // True when DIR/units/STEM.json is there with the bytes whose hash the record holds.
  bool finished(const std::string& stem) const {
    const auto& u = record_["units"];
    const std::string f = dir_ + "/units/" + stem + ".json";
    std::error_code ec;
    if (!u.contains(stem) || !fs::exists(f, ec)) return false;
    Hasher h;
    h.add(read_file(f));
    return h.hex() == u[stem].get<std::string>();
  }
  // Records the unit file DIR/units/STEM.json, just written, as finished.
  void finish(const std::string& stem) {
    Hasher h;
    h.add(read_file(dir_ + "/units/" + stem + ".json"));
    record_["units"][stem] = h.hex();
    save();
  }
  void save() const { write_json(run_record_path(dir_), record_); }

 private:
  std::string dir_;
  nlohmann::json record_;
};

// One unit of the whole run: which experiment, which demonstration, which repetition.
struct UnitRef {
  std::size_t experiment = 0, demo = 0;
  int rep = 0;
};

// One task of a run with worker processes: a unit's demonstration (with its learning), or one of its
// validations or generalisation runs, which need the demonstration's weights.
struct Task {
  std::size_t unit = 0;
  long validation = -1;  // -1: the demonstration
};

enum : int { kDemoPending = 0, kDemoDone = 1, kDemoFailed = 2 };
constexpr int kMaxForkedWorkers = 256;

// What the tasks share across processes (made before the fork): per unit the demonstration's state
// and learned weights (methods × behaviors), and each forked worker's time per part.
class SharedUnits {
 public:
  SharedUnits(const std::vector<LoadedExperiment>& xs, const std::vector<UnitRef>& units) {
    std::size_t n = 0;
    for (const auto& u : units) {
      weights_of_.push_back(n);
      n += xs[u.experiment].experiment.methods.size() * xs[u.experiment].experiment.behaviors.size();
    }
    states_at_ = round_up(sizeof(PartSeconds) * kMaxForkedWorkers, alignof(std::atomic<int>));
    weights_at_ = round_up(states_at_ + units.size() * sizeof(std::atomic<int>), alignof(double));
    mem_.emplace(weights_at_ + n * sizeof(double));
    for (std::size_t i = 0; i < units.size(); ++i) new (&state(i)) std::atomic<int>(kDemoPending);
  }
  std::atomic<int>& state(std::size_t unit) { return reinterpret_cast<std::atomic<int>*>(mem_->data() + states_at_)[unit]; }
  double* weights(std::size_t unit) { return reinterpret_cast<double*>(mem_->data() + weights_at_) + weights_of_[unit]; }
  PartSeconds& part_seconds(int worker) { return reinterpret_cast<PartSeconds*>(mem_->data())[worker]; }

 private:
  static std::size_t round_up(std::size_t n, std::size_t a) { return (n + a - 1) / a * a; }
  std::optional<SharedMemory> mem_;
  std::size_t states_at_ = 0, weights_at_ = 0;
  std::vector<std::size_t> weights_of_;
};

// Runs `units` on `jobs` processes (run_in_processes). The work is split finer than units, so that the
// workers end together: first every unit's demonstration, then every validation and generalisation
// run, each taken by the next free worker. A validation waits (if it must) for its demonstration's
// weights, which the demonstration's worker leaves in shared memory. Each task writes its own
// recordings and snapshots; its part of the unit's result goes into DIR/.parts/, and this process
// joins the parts into DIR/units/*.json once every task is done. A task's result depends only on its
// experiment, demonstration, repetition and validation index, so the files are the same bytes whichever
// worker runs it and in whatever order, and the same as with one job.
void run_with_workers(const std::string& dir, const std::vector<LoadedExperiment>& xs, const std::vector<UnitRef>& units,
                      int jobs, const SweepOptions& o, RunRecord& record) {
  const bool snapshots = o.snapshots;
  const std::string parts = dir + "/.parts";
  auto part_path = [&](const Task& t) {
    const UnitRef& u = units[t.unit];
    const LoadedExperiment& x = xs[u.experiment];
    return parts + "/" + unit_stem(x, x.experiment.demonstrations[u.demo].name, u.rep) +
           (t.validation < 0 ? std::string(".demo") : ".v" + std::to_string(t.validation)) + ".json";
  };
  // A part left by an interrupted run is whole (written atomically) and the same bytes this run would
  // write: with --resume its task is not run again.
  auto reused = [&](const Task& t) {
    std::error_code ec;
    return o.resume && fs::exists(part_path(t), ec);
  };
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < units.size(); ++i)
    if (!reused({i, -1})) tasks.push_back({i, -1});
  for (std::size_t i = 0; i < units.size(); ++i)
    for (std::size_t k = 0; k < tasks_after_demo(xs[units[i].experiment].experiment); ++k)
      if (!reused({i, static_cast<long>(k)})) tasks.push_back({i, static_cast<long>(k)});
  if (snapshots)
    for (const auto& x : xs) preload_snapshot_inputs(x);  // once here, inherited by every worker

  SharedUnits shared(xs, units);
  fs::create_directories(parts);
  // The weights of a demonstration whose part is reused, read back from it (JSON numbers round-trip
  // exactly; null is a method's "no estimate", NaN here as in the run that wrote it).
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (!reused({i, -1})) continue;
    const Experiment& e = xs[units[i].experiment].experiment;
    const nlohmann::json part = nlohmann::json::parse(read_file(part_path({i, -1})));
    double* w = shared.weights(i);
    for (std::size_t m = 0; m < e.methods.size(); ++m)
      for (std::size_t b = 0; b < e.behaviors.size(); ++b) {
        const nlohmann::json& v = part["learned"][m]["weights"][e.behaviors[b]];
        w[m * e.behaviors.size() + b] = v.is_number() ? v.get<double>() : std::nan("");
      }
    shared.state(i).store(kDemoDone, std::memory_order_release);
  }

  // `stop` is asked while a validation waits for its demonstration: true ends the wait (the run is failing).
  auto run_task = [&](std::size_t index, const StopQuery& stop) {
    const Task& t = tasks[index];
    const UnitRef& u = units[t.unit];
    const LoadedExperiment& x = xs[u.experiment];
    const Experiment& e = x.experiment;
    const std::size_t nb = e.behaviors.size();
    double* w = shared.weights(t.unit);
    set_stage(("running " + e.name).c_str());
    if (t.validation < 0) {
      try {
        UnitResult r;
        r.demo = run_demonstration(x, u.demo, u.rep, snapshots);
        r.demo.reproduction = reproduce(x, r.demo, r.demo.learned[default_method_index(e)].weights);
        r.demo.reproduction.method = e.default_method;
        write_demo_files(dir, x, r.demo, snapshots);
        write_json(part_path(t), unit_json(e.name, r));
        for (std::size_t m = 0; m < e.methods.size(); ++m)
          for (std::size_t b = 0; b < nb; ++b) w[m * nb + b] = r.demo.learned[m].weights.at(b);
      } catch (...) {
        shared.state(t.unit).store(kDemoFailed, std::memory_order_release);
        throw;
      }
      shared.state(t.unit).store(kDemoDone, std::memory_order_release);
      return true;
    }
    int state;
    while ((state = shared.state(t.unit).load(std::memory_order_acquire)) == kDemoPending) {
      if (stop()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (state == kDemoFailed) return false;  // its worker reports why
    const auto k = static_cast<std::size_t>(t.validation);
    const std::string& demo = e.demonstrations[u.demo].name;
    const std::uint64_t seed = unit_seed(e.seed, u.demo, u.rep);
    if (k >= validations_per_unit(e)) {  // a generalisation run, with the default method's weights
      const std::size_t m = default_method_index(e);
      write_json(part_path(t), generalization_json(run_unit_generalization(x, demo, u.rep, seed, k - validations_per_unit(e),
                                                                           std::vector<double>(w + m * nb, w + (m + 1) * nb))));
      return true;
    }
    const std::size_t m = validation_method(e, k);
    const ValidationResult v = run_unit_validation(x, demo, u.rep, seed, k, std::vector<double>(w + m * nb, w + (m + 1) * nb), snapshots);
    if (snapshots) write_validation_snapshot(dir, x, v);
    write_json(part_path(t), validation_json(v));
    return true;
  };

  PoolHooks hooks;
  hooks.worker_started = [](int) { process_part_seconds() = PartSeconds{}; };  // its own time, not the parent's so far
  hooks.worker_finished = [&](int k) { shared.part_seconds(k) = process_part_seconds(); };
  hooks.task_done = [&](std::size_t done, std::size_t total) {
    if (o.progress) o.progress(done, total, "runs");
  };
  PoolOutcome outcome;
  try {
    outcome = run_in_processes(tasks.size(), jobs, run_task, hooks);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(parts, ec);
    throw;
  }
  for (int k = 0; k < jobs - 1; ++k)
    for (std::size_t i = 0; i < kPartCount; ++i) process_part_seconds()[i] += shared.part_seconds(k)[i];
  for (int pid : outcome.killed) remove_temp_files_of(dir, pid);  // no half-written file stays behind
  std::error_code ec;
  if (!outcome.all_done) fs::remove_all(parts, ec);  // the units they were parts of are not written
  outcome.throw_if_failed();

  // join each unit's parts: the demonstration's result, then its validations in order
  for (std::size_t i = 0; i < units.size(); ++i) {
    const LoadedExperiment& x = xs[units[i].experiment];
    nlohmann::json j = nlohmann::json::parse(read_file(part_path({i, -1})));
    for (std::size_t k = 0; k < tasks_after_demo(x.experiment); ++k)
      j[k < validations_per_unit(x.experiment) ? "validations" : "generalization"].push_back(
          nlohmann::json::parse(read_file(part_path({i, static_cast<long>(k)}))));
    const std::string stem = unit_stem(x, j["demo"].get<std::string>(), units[i].rep);
    write_json(dir + "/units/" + stem + ".json", j);
    kill_point("join");
    record.finish(stem);
  }
  fs::remove_all(parts, ec);
}

}  // namespace

nlohmann::json run_fingerprint(const std::vector<LoadedExperiment>& xs, const SweepOptions& o) {
  nlohmann::json f{{"kind", o.kind}, {"shard", o.shard}, {"snapshots", o.snapshots},
                   {"fuselab_version", fuselab_version()}, {"commit", fuselab_commit()}, {"experiments", nlohmann::json::array()}};
  for (const auto& x : xs) {
    const Experiment& e = x.experiment;
    const RobotConfig& c = x.robot_config;
    const LearnerConfig& l = e.learning;
    Hasher settings;  // the settings in effect, defaults of this binary included
    for (double v : {c.physics.dt_s, c.physics.control_period_s, c.controller.v_fwd_mps, c.controller.v_rev_mps,
                     c.controller.omega_turn_radps, c.controller.k_omega, c.controller.epsilon, c.controller.omega_max_radps,
                     c.outcome.stall_window_s, c.outcome.stall_distance_m, c.outcome.tip_angle_rad, l.outlier_bound,
                     l.parallel_tolerance, l.lsq_bound, l.knee_grid_min, l.knee_fraction, l.knee_min_drop, l.knee_tolerance,
                     l.knee_margin, l.knee_kappa, l.knee_shallow_drop})
      settings.add_double(v);
    for (long long v : {static_cast<long long>(l.lsq_random_starts), static_cast<long long>(l.knee_grid_steps),
                        static_cast<long long>(l.knee_max_sweeps), static_cast<long long>(l.bootstrap_resamples),
                        static_cast<long long>(l.seed)})
      settings.add_u64(static_cast<std::uint64_t>(v));
    f["experiments"].push_back({{"name", e.name}, {"seed", e.seed}, {"repetitions", e.repetitions}, {"methods", method_names(e.methods)},
                                {"inputs_hash", provenance(x.files, e.seed)["inputs_hash"]}, {"settings_hash", settings.hex()}});
    if (o.snapshots) f["experiments"].back()["snapshot_width_px"] = x.snapshot_width_px;  // a resume draws them alike
  }
  return f;
}

std::string run_record_path(const std::string& dir) { return dir + "/.fuselab-run.json"; }

namespace {

// The first place where two fingerprints differ, as "scenario1 seed: was 1, now 7".
std::string first_difference(const nlohmann::json& was, const nlohmann::json& now, const std::string& where) {
  const std::string at = where.empty() ? "" : where + " ";
  if (was.type() == now.type() && was.is_object()) {
    for (const auto& [k, v] : was.items()) {
      if (!now.contains(k)) return at + k + ": was " + v.dump() + ", now none";
      if (v != now[k]) return first_difference(v, now[k], at + k);
    }
    for (const auto& [k, v] : now.items())
      if (!was.contains(k)) return at + k + ": was none, now " + v.dump();
  }
  if (was.type() == now.type() && was.is_array() && was.size() == now.size() && was != now) {
    for (std::size_t i = 0; i < was.size(); ++i)
      if (was[i] != now[i]) {
        const bool named = was[i].is_object() && was[i].contains("name") && was[i]["name"].is_string();
        return first_difference(was[i], now[i], named ? where + (where.empty() ? "" : " ") + was[i]["name"].get<std::string>()
                                                      : where + "[" + std::to_string(i) + "]");
      }
  }
  return (where.empty() ? std::string("the run") : where) + ": was " + was.dump() + ", now " + now.dump();
}

// True when some regular file below `dir` is not `except`.
bool holds_files_besides(const std::string& dir, const std::string& except) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && it->path() != fs::path(except)) return true;
  return false;
}

// The run record to continue: a fresh one, or with `resume` the folder's own when its fingerprint matches.
nlohmann::json open_record(const std::string& dir, const nlohmann::json& fingerprint, bool resume) {
  const std::string path = run_record_path(dir);
  std::error_code ec;
  nlohmann::json fresh{{"fingerprint", fingerprint}, {"units", nlohmann::json::object()}};
  if (!resume || !fs::exists(path, ec)) return fresh;
  nlohmann::json old;
  try {
    old = nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, std::string("not a FuseLab run record: ") + e.what());
  }
  if (!old.is_object() || !old.contains("fingerprint") || !old.contains("units") || !old["units"].is_object())
    throw InputError(path, 0, "not a FuseLab run record (no fingerprint or units)");
  if (old["fingerprint"] != fingerprint)
    throw InputError(path, 0, "cannot resume a different run: " + first_difference(old["fingerprint"], fingerprint, ""));
  fresh["units"] = old["units"];
  return fresh;
}

}  // namespace

void prepare_sweep_dir(const std::string& dir, bool force, bool resume) {
  if (!resume) return prepare_output_dir(dir, force);
  if (force) throw InputError("--resume", 0, "goes without --force (--force starts the run afresh)");
  std::error_code ec;
  if (!fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) return prepare_output_dir(dir, false);
  if (!fs::is_directory(dir, ec)) throw InputError("--out", 0, dir + " exists and is not a folder");
  if (!holds_files_besides(dir, run_record_path(dir)) && !fs::exists(run_record_path(dir), ec))
    return prepare_output_dir(dir, true);  // only empty folders: what a run that failed before writing leaves
  if (!fs::exists(run_record_path(dir), ec))
    throw InputError("--out", 0, dir + " holds no FuseLab run to resume (no " + fs::path(run_record_path(dir)).filename().string() + ")");
}

void run_sweep(const std::string& dir, const std::vector<LoadedExperiment>& xs, const SweepOptions& o) {
  int si = 0, sn = 1;
  parse_shard(o.shard, si, sn);
  RunRecord record(dir, open_record(dir, run_fingerprint(xs, o), o.resume));
  if (o.resume) remove_temp_files(dir);  // what an interrupted run left
  fs::create_directories(dir + "/units");
  fs::create_directories(dir + "/recordings");
  if (o.snapshots) fs::create_directories(dir + "/snapshots");
  record.save();
  nlohmann::json manifest{{"kind", o.kind}, {"shard", o.shard}, {"experiments", nlohmann::json::array()}};
  std::vector<std::string> files;
  std::uint64_t seed = 0;
  std::vector<UnitRef> units;  // those not finished yet
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const LoadedExperiment& x = xs[k];
    manifest["experiments"].push_back(descriptor(x));
    files.insert(files.end(), x.files.begin(), x.files.end());
    seed = seed * 31 + x.experiment.seed;
    for (const auto& [d, r] : shard_units(x.experiment, si, sn))
      if (!record.finished(unit_stem(x, x.experiment.demonstrations[d].name, r))) units.push_back({k, d, r});
  }
  // No more workers than units: a worker beyond them could only start once a demonstration is done,
  // and would then pay for its own renderer (~0.1 s) to share validations of ~30 ms (one unit of
  // scenario 2: 0.55 s in one process, 0.60-0.66 s with two).
  const int jobs = std::min<int>(std::max(1, o.jobs), static_cast<int>(std::max<std::size_t>(1, units.size())));
  try {
    if (jobs <= 1) {
      for (std::size_t i = 0; i < units.size(); ++i) {
        const LoadedExperiment& x = xs[units[i].experiment];
        set_stage(("running " + x.experiment.name).c_str());
        write_unit(dir, x, run_unit(x, units[i].demo, units[i].rep, o.snapshots), o.snapshots);
        record.finish(unit_stem(x, x.experiment.demonstrations[units[i].demo].name, units[i].rep));
        if (o.progress) o.progress(i + 1, units.size(), "units");
      }
    } else {
      run_with_workers(dir, xs, units, jobs, o, record);
    }
  } catch (...) {
    // A run that failed (rather than being killed) before it wrote any file but its record leaves no
    // file: the folder is as the failure found it, and --resume there is a fresh run. Once it has
    // written anything (a unit, a worker's part), the record stays: --resume continues from there.
    if (!holds_files_besides(dir, run_record_path(dir))) {
      std::error_code ec;
      fs::remove(run_record_path(dir), ec);
    }
    throw;
  }
  manifest["provenance"] = provenance(files, seed);
  write_json(dir + "/manifest.json", manifest);
}

std::vector<nlohmann::json> read_units(const std::string& dir) {
  std::vector<nlohmann::json> out;
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(dir + "/units"))
    if (e.path().extension() == ".json") paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());
  for (const auto& p : paths) {
    try {
      out.push_back(nlohmann::json::parse(read_file(p)));
      UnitRecord::from_json(out.back(), p.string());  // InputError naming the file when it is not a unit
    } catch (const nlohmann::json::exception& e) {
      throw InputError(p.string(), 0, std::string("not a FuseLab unit file: ") + e.what());
    }
  }
  return out;
}

nlohmann::json read_manifest(const std::string& dir) {
  const std::string p = dir + "/manifest.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p, 0, std::string("not a FuseLab manifest: ") + e.what());
  }
  RunManifest::from_json(j, p);  // InputError naming the file when it is not a manifest
  return j;
}

void merge_sweeps(const std::vector<std::string>& inputs, const std::string& out, bool force) {
  std::vector<nlohmann::json> manifests;
  std::vector<std::vector<nlohmann::json>> units;
  for (const auto& d : inputs) {
    if (!fs::is_directory(d)) throw InputError(d, 0, "not a folder of shard outputs");
    manifests.push_back(read_manifest(d));
    units.push_back(read_units(d));
  }
  for (const auto& mf : manifests)
    if (mf["kind"] != manifests[0]["kind"] || mf["experiments"].size() != manifests[0]["experiments"].size())
      throw InputError(inputs[0], 0, "the shards come from different commands or experiments");
  prepare_output_dir(out, force);
  for (const auto& d : inputs)
    for (const char* sub : {"recordings", "snapshots"}) {
      if (!fs::is_directory(d + "/" + sub)) continue;
      fs::create_directories(out + "/" + sub);
      for (const auto& e : fs::directory_iterator(d + "/" + sub))
        copy_file_atomic(e.path(), out + "/" + sub + "/" + e.path().filename().string());
    }
  fs::create_directories(out + "/units");
  for (const auto& d : inputs)
    for (const auto& e : fs::directory_iterator(d + "/units"))
      copy_file_atomic(e.path(), out + "/units/" + e.path().filename().string());
  nlohmann::json manifest = manifests[0];
  manifest["shard"] = "merged";
  write_json(out + "/manifest.json", manifest);
  finish_outputs(out, manifests, units);
}

}  // namespace fuselab
