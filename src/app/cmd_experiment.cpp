// fuselab paper [--out DIR] [--jobs N] [--reps N] [--shard I/N] [--force]
// fuselab run EXPERIMENT.yaml [--out DIR] [--jobs N] [--seed S] [--shard I/N] [--force]
// fuselab merge DIR... --out DIR
#include <malloc.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <exception>
#include <functional>
#include <new>
#include <optional>
#include <iostream>
#include <regex>
#include <thread>

#include "app/commands.h"
#include "app/common.h"
#include "app/paper_report.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/hash.h"
#include "experiment/generalization.h"
#include "experiment/part_times.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "render/image.h"
#include "render/renderer.h"
#include "world/world_prefetch.h"

namespace fs = std::filesystem;

namespace fuselab::app {

namespace {

struct Common {
  std::string out, shard = "1/1";
  int jobs = 0;
  bool force = false, no_snapshots = false;
  RobotOptions ro;
};

void parse_shard(const std::string& text, int& index, int& count) {
  const auto slash = text.find('/');
  long long i = 0, n = 0;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), i) || !parse_int(text.substr(slash + 1), n) || n < 1 ||
      i < 1 || i > n)
    throw InputError("--shard", 0, "expected I/N with 1 <= I <= N, got '" + text + "'");
  index = static_cast<int>(i - 1);
  count = static_cast<int>(n);
}

// A scenario's seed under `fuselab paper --seed S` (S ≠ 1).
std::uint64_t paper_seed(std::uint64_t scenario_seed, std::uint64_t s) {
  Hasher h;
  h.add_u64(scenario_seed);
  h.add_u64(s);
  return h.value();
}

int default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

// Loads the experiments at `paths` (load_experiment_inputs, in order, with its errors). With more than
// one job their worlds are parsed two at a time (WorldPrefetch): a helper process parses all but the
// last while this process loads libOSMesa (when snapshots are on: every worker renders, and each
// inherits it) and parses the last. Bytes of every output are the same as with one job.
std::vector<LoadedExperiment> load_experiments(const std::vector<std::string>& paths, const Common& c) {
  std::optional<WorldPrefetch> prefetch;
  if ((c.jobs > 0 ? c.jobs : default_jobs()) > 1) {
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
    if (prefetch->helper_started() && !c.no_snapshots) {
      try {
        load_osmesa();
      } catch (const std::exception&) {
        // reported where the snapshots need it, as without a prefetch
      }
    }
    prefetch->parse_here();
  }
  std::vector<LoadedExperiment> xs;
  for (const auto& p : paths) xs.push_back(load_experiment_inputs(p, c.ro.robot_config, c.ro.robot));
  return xs;
}

// The descriptor of one experiment in a run, saved beside the units so that merge can finish the job.
nlohmann::json descriptor(const LoadedExperiment& x) {
  const Experiment& e = x.experiment;
  nlohmann::json d{{"name", e.name}, {"behaviors", e.behaviors}, {"methods", method_names(e.methods)}, {"default_method", method_name(e.default_method)},
                   {"repetitions", e.repetitions}, {"world", e.world}, {"validation_world", e.validation_world}};
  d["demos"] = nlohmann::json::array();
  for (const auto& dm : e.demonstrations) d["demos"].push_back(dm.name);
  d["starts"] = nlohmann::json::array();
  for (const auto& s : e.validation) d["starts"].push_back(s.name);
  d["layout"] = world_layout(e.world);
  if (e.generalization.enabled) {
    nlohmann::json dw = nlohmann::json::object();
    for (const auto& [demo, w] : e.generalization.demonstrated_width_m) dw[demo] = w;
    d["generalization"] = {{"method", method_name(e.default_method)}, {"widths_m", e.generalization.widths_m},
                           {"band_m", e.generalization.band_m}, {"demonstrated_width_m", dw}};
  }
  return d;
}

std::string unit_stem(const LoadedExperiment& x, const std::string& demo, int rep) {
  return x.experiment.name + "_" + demo + "_rep" + std::to_string(rep + 1);
}

// A demonstration's files: its recording, joystick log and snapshot.
void write_demo_files(const std::string& dir, const LoadedExperiment& x, const DemoResult& d, bool snapshots) {
  const std::string stem = unit_stem(x, d.demo, d.rep);
  write_file_atomic(dir + "/recordings/" + stem + ".csv", d.recording_csv);
  write_json(dir + "/recordings/" + stem + ".json",
             {{"provenance", provenance(x.files, d.seed, command_line())}, {"behaviors", x.experiment.behaviors}});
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

// One unit of the whole run: which experiment, which demonstration, which repetition.
struct UnitRef {
  std::size_t experiment = 0, demo = 0;
  int rep = 0;
};

// One task of a run with worker processes: a unit's demonstration (with its learning), or one of its
// validations, which needs the demonstration's weights.
struct Task {
  std::size_t unit = 0;
  long validation = -1;  // -1: the demonstration
};

// What the worker processes share (an anonymous shared mapping made before fork): the next task to
// take, the number done, and per unit the demonstration's state and learned weights. Lock-free atomics
// work across processes on one machine.
struct SharedQueue {
  std::atomic<std::size_t> next{0}, done{0};
  // The run's first failure, whichever process had it: the one line the run reports, and its exit
  // code. Claimed once (claimed 0 -> 1); `line` is complete once `code` is non-zero.
  std::atomic<int> claimed{0}, code{0};
  char line[1024] = {};
  // Each forked worker's time per part, left here as it ends (slot k for the k-th fork).
  PartSeconds part_seconds[256] = {};
  // True for the first caller only: that caller's failure is the one reported.
  bool claim(int exit_code, const std::string& text) {
    int expected = 0;
    if (!claimed.compare_exchange_strong(expected, 1)) return false;
    std::snprintf(line, sizeof line, "%s", text.c_str());
    code.store(exit_code, std::memory_order_release);
    return true;
  }
};
enum : int { kDemoPending = 0, kDemoDone = 1, kDemoFailed = 2 };
static_assert(std::atomic<std::size_t>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the worker queue needs lock-free atomics");

// The layout of that mapping: the queue, a state per unit, then the weights (methods × behaviors per unit).
struct SharedLayout {
  std::size_t states_at = 0, weights_at = 0, bytes = 0;
  std::vector<std::size_t> weights_of;  // first weight of each unit, in doubles from weights_at
  SharedLayout(const std::vector<LoadedExperiment>& xs, const std::vector<UnitRef>& units) {
    states_at = (sizeof(SharedQueue) + alignof(std::atomic<int>) - 1) / alignof(std::atomic<int>) * alignof(std::atomic<int>);
    weights_at = (states_at + units.size() * sizeof(std::atomic<int>) + alignof(double) - 1) / alignof(double) * alignof(double);
    std::size_t n = 0;
    for (const auto& u : units) {
      weights_of.push_back(n);
      n += xs[u.experiment].experiment.methods.size() * xs[u.experiment].experiment.behaviors.size();
    }
    bytes = weights_at + n * sizeof(double);
  }
};

// Runs `units` in `jobs` worker processes, this one and jobs - 1 it forks (not threads: Bullet keeps solver state in globals, the
// Dantzig LCP's failure flag, which threads would have to share behind a lock). The work is split finer
// than units, so that the workers end together: first every unit's demonstration, then every
// validation, each taken from one shared queue by the next free worker. A validation waits (if it
// must) for its demonstration's weights, which the demonstration's worker leaves in shared memory.
// Each task writes its own recordings and snapshots; its part of the unit's result goes into
// DIR/.parts/, and this process joins the parts into DIR/units/*.json once every task is done. A task's
// result depends only on its experiment, demonstration, repetition and validation index, so the files
// are the same bytes whichever worker runs it and in whatever order, and the same as with one job.
void run_with_workers(const std::string& dir, const std::vector<LoadedExperiment>& xs, const std::vector<UnitRef>& units, int jobs,
                      bool snapshots, const std::function<void(std::size_t, std::size_t, const char*)>& report) {
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < units.size(); ++i) tasks.push_back({i, -1});
  for (std::size_t i = 0; i < units.size(); ++i)
    for (std::size_t k = 0; k < tasks_after_demo(xs[units[i].experiment].experiment); ++k)
      tasks.push_back({i, static_cast<long>(k)});
  const std::string parts = dir + "/.parts";
  auto part_path = [&](const Task& t) {
    const UnitRef& u = units[t.unit];
    const LoadedExperiment& x = xs[u.experiment];
    return parts + "/" + unit_stem(x, x.experiment.demonstrations[u.demo].name, u.rep) +
           (t.validation < 0 ? std::string(".demo") : ".v" + std::to_string(t.validation)) + ".json";
  };
  if (snapshots)
    for (const auto& x : xs) preload_snapshot_inputs(x);  // once here, inherited by every worker

  const SharedLayout layout(xs, units);
  void* mem = ::mmap(nullptr, layout.bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) throw RunError(std::string("cannot share the work queue between workers: ") + std::strerror(errno));
  auto* base = static_cast<unsigned char*>(mem);
  auto* queue = new (mem) SharedQueue;
  auto* states = reinterpret_cast<std::atomic<int>*>(base + layout.states_at);
  for (std::size_t i = 0; i < units.size(); ++i) new (&states[i]) std::atomic<int>(kDemoPending);
  auto* weights = reinterpret_cast<double*>(base + layout.weights_at);
  fs::create_directories(parts);

  // A task's failure, as the line main() would print for it with one job; returns the exit code.
  auto claim_failure = [&](std::exception_ptr failure) {
    int code = 1;
    std::string text;
    try {
      std::rethrow_exception(failure);
    } catch (const InputError& e) {
      code = 2;
      text = std::string("fuselab: ") + e.what();
    } catch (const std::exception& e) {
      text = std::string("fuselab: run failed: ") + e.what();
    } catch (...) {
      text = "fuselab: run failed: unknown error";
    }
    queue->claim(code, text);
    return code;
  };
  // `stop` is asked while a validation waits for its demonstration: true ends the wait (the run is failing).
  auto run_task = [&](const Task& t, const std::function<bool()>& stop) {
    const UnitRef& u = units[t.unit];
    const LoadedExperiment& x = xs[u.experiment];
    const Experiment& e = x.experiment;
    const std::size_t nb = e.behaviors.size();
    double* w = weights + layout.weights_of[t.unit];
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
        states[t.unit].store(kDemoFailed, std::memory_order_release);
        throw;
      }
      states[t.unit].store(kDemoDone, std::memory_order_release);
      return true;
    }
    int state;
    while ((state = states[t.unit].load(std::memory_order_acquire)) == kDemoPending) {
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

  std::fflush(nullptr);
  // Give back to the kernel the heap that is free (most of it: libsdformat's parse, ~40 MB at this
  // point). A worker reusing it then gets fresh zeroed pages instead of copies of the parent's
  // (copy-on-write). paper --jobs 2: page faults 18.5 k -> 12 k (docs/performance.md).
  malloc_trim(0);
  // This process is one of the `jobs` workers: it forks the other jobs - 1 and takes tasks from the
  // same queue (a worker of its own would cost a fork and a renderer, ~30 ms of paper --jobs 2).
  // Every process's loop: the next task from the queue until none is left, a task fails, or `stop`.
  auto take_tasks = [&](const std::function<bool()>& stop) {
    while (!stop()) {
      const std::size_t i = queue->next.fetch_add(1);
      if (i >= tasks.size()) return;
      if (!run_task(tasks[i], stop)) return;
      report(queue->done.fetch_add(1) + 1, tasks.size(), "runs");
    }
  };
  const pid_t parent = ::getpid();
  std::vector<pid_t> workers;
  for (int k = 0; k < jobs - 1; ++k) {
    const pid_t pid = ::fork();
    if (pid < 0) {
      for (pid_t w : workers) ::kill(w, SIGTERM);
      for (pid_t w : workers) ::waitpid(w, nullptr, 0);
      ::munmap(mem, layout.bytes);
      std::error_code ec;
      fs::remove_all(parts, ec);
      throw RunError(std::string("cannot start a worker process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      clear_workers();  // a worker has none of its own
      set_worker_process();
      process_part_seconds() = PartSeconds{};  // its own time, not the parent's so far
      // Gone with the parent (it may be running the demonstration a validation here waits for); its
      // SIGTERM handler removes its half-written files. The parent may have died before the prctl.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::raise(SIGTERM);
      int code = 0;
      try {
        take_tasks([] { return false; });  // stopped by the parent's SIGTERM
      } catch (...) {
        code = claim_failure(std::current_exception());
      }
      queue->part_seconds[k] = process_part_seconds();
      std::fflush(nullptr);
      ::_exit(code);
    }
    workers.push_back(pid);
    add_worker(pid);
  }
  // The first failure, in whichever process, stops the others (a validation could otherwise wait for
  // the weights of a demonstration that will never come) and is the one line the run reports, with
  // its exit code. A worker ended by a signal it was not sent fails the run too. This process looks
  // between its tasks and while it waits for a demonstration; when it has no task left, it waits for
  // the others.
  bool failed = false;
  std::vector<pid_t> running = workers, killed;
  auto stop_others = [&] {
    if (failed) return;
    failed = true;
    for (pid_t w : running) ::kill(w, SIGTERM);
  };
  auto reap = [&](bool block) {
    while (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, block ? 0 : WNOHANG);
      if (pid == 0) return;
      if (pid < 0) {
        if (errno == EINTR) continue;
        return;
      }
      const auto it = std::find(running.begin(), running.end(), pid);
      if (it == running.end()) continue;
      running.erase(it);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) continue;
      if (WIFSIGNALED(status)) {
        killed.push_back(pid);
        if (!failed)  // not one we stopped
          queue->claim(1, "fuselab: run failed: worker process " + std::to_string(pid) + " ended by signal " +
                              std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")");
      }
      stop_others();
    }
  };
  try {
    take_tasks([&] {
      reap(false);
      return failed || queue->claimed.load() != 0;
    });
  } catch (...) {
    claim_failure(std::current_exception());
  }
  if (queue->claimed.load() != 0) stop_others();
  reap(true);
  clear_workers();
  for (int k = 0; k < jobs - 1; ++k)
    for (std::size_t i = 0; i < kPartCount; ++i) process_part_seconds()[i] += queue->part_seconds[k][i];
  for (pid_t pid : killed) remove_temp_files_of(dir, pid);  // no half-written file stays behind
  const bool all_done = queue->done.load() == tasks.size();
  const int code = queue->code.load(std::memory_order_acquire);
  const std::string line = code != 0 ? queue->line : "";
  ::munmap(mem, layout.bytes);
  std::error_code ec;
  if (failed || !all_done) fs::remove_all(parts, ec);  // the units they were parts of are not written
  if (code != 0) {
    std::fprintf(stderr, "%s\n", line.c_str());
    throw WorkerFailed{code};
  }
  if (failed || !all_done) throw RunError("a worker stopped before the run was done");

  // join each unit's parts: the demonstration's result, then its validations in order
  for (std::size_t i = 0; i < units.size(); ++i) {
    const LoadedExperiment& x = xs[units[i].experiment];
    nlohmann::json j = nlohmann::json::parse(read_file(part_path({i, -1})));
    for (std::size_t k = 0; k < tasks_after_demo(x.experiment); ++k)
      j[k < validations_per_unit(x.experiment) ? "validations" : "generalization"].push_back(
          nlohmann::json::parse(read_file(part_path({i, static_cast<long>(k)}))));
    write_json(dir + "/units/" + unit_stem(x, j["demo"].get<std::string>(), units[i].rep) + ".json", j);
  }
  fs::remove_all(parts, ec);
}

// Runs the experiments (or one shard of them) and writes units, recordings and snapshots into dir:
// with one job unit after unit in this process, with several in worker processes (run_with_workers).
void run_into(const std::string& dir, std::vector<LoadedExperiment>& xs, const Common& c, const std::string& kind) {
  int si = 0, sn = 1;
  parse_shard(c.shard, si, sn);
  fs::create_directories(dir + "/units");
  fs::create_directories(dir + "/recordings");
  if (!c.no_snapshots) fs::create_directories(dir + "/snapshots");
  nlohmann::json manifest{{"kind", kind}, {"shard", c.shard}, {"experiments", nlohmann::json::array()}};
  std::vector<std::string> files;
  std::uint64_t seed = 0;
  std::vector<UnitRef> units;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const LoadedExperiment& x = xs[k];
    manifest["experiments"].push_back(descriptor(x));
    files.insert(files.end(), x.files.begin(), x.files.end());
    seed = seed * 31 + x.experiment.seed;
    for (const auto& [d, r] : shard_units(x.experiment, si, sn)) units.push_back({k, d, r});
  }
  const bool snapshots = !c.no_snapshots;
  const bool tty = ::isatty(2) != 0;
  const auto t0 = std::chrono::steady_clock::now();  // progress display only, never the simulation
  auto report = [&](std::size_t n, std::size_t total, const char* what) {
    if (!tty) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\r%s: %zu/%zu %s, %.1f s elapsed, ~%.1f s left   %s", kind.c_str(), n, total, what, el,
                 el / static_cast<double>(n) * static_cast<double>(total - n), n == total ? "\n" : "");
  };
  auto run_one = [&](const UnitRef& u) {
    const LoadedExperiment& x = xs[u.experiment];
    set_stage(("running " + x.experiment.name).c_str());
    write_unit(dir, x, run_unit(x, u.demo, u.rep, snapshots), snapshots);
  };
  // No more workers than units: a worker beyond them could only start once a demonstration is done,
  // and would then pay for its own renderer (~0.1 s) to share validations of ~30 ms (one unit of
  // scenario 2: 0.55 s in one process, 0.60-0.66 s with two).
  const int jobs = std::min<int>(c.jobs > 0 ? c.jobs : default_jobs(), static_cast<int>(std::max<std::size_t>(1, units.size())));
  if (jobs <= 1) {
    for (std::size_t i = 0; i < units.size(); ++i) {
      run_one(units[i]);
      report(i + 1, units.size(), "units");
    }
  } else {
    run_with_workers(dir, xs, units, jobs, snapshots, report);
  }
  manifest["provenance"] = provenance(files, seed, command_line());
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
    } catch (const nlohmann::json::exception& e) {
      throw InputError(p.string(), 0, std::string("not a FuseLab unit file: ") + e.what());
    }
  }
  return out;
}

nlohmann::json read_manifest(const std::string& dir) {
  const std::string p = dir + "/manifest.json";
  try {
    return nlohmann::json::parse(read_file(p));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p, 0, std::string("not a FuseLab manifest: ") + e.what());
  }
}

}  // namespace

void register_experiment(CLI::App& app, Action& action) {
  static Common pc, rc;
  static int reps = 0;
  static std::string timings;
  CLI::App* p = app.add_subcommand("paper", "reproduce the paper's two experiments: demonstrate, learn, validate, report");
  p->add_option("--out", pc.out, "output folder (default runs/paper)");
  p->add_option("--jobs", pc.jobs, "parallel simulations (default: the number of cores)");
  p->add_option("--reps", reps, "repetitions of every demonstration (default 3, the paper's)");
  p->add_option("--shard", pc.shard, "run the I-th of N slices (I/N), to merge later");
  p->add_flag("--force", pc.force, "replace the contents of a non-empty --out");
  p->add_flag("--no-snapshots", pc.no_snapshots, "skip the overhead snapshots");
  p->add_option("--timings", timings, "also write the run's wall time and its processes' time per part to this JSON file");
  pc.ro.add_to(*p);
  p->callback([&action] {
    action = [] {
      if (reps < 0 || reps > 1000) throw InputError("--reps", 0, "must be between 1 and 1000");
      if (pc.jobs < 0 || pc.jobs > 256) throw InputError("--jobs", 0, "must be between 1 and 256");
      int si, sn;
      parse_shard(pc.shard, si, sn);
      std::vector<std::string> paths;
      // the paper's two scenarios, and FuseLab's third (three behaviors) beside them
      for (const char* name : {"config/scenario1.yaml", "config/scenario2.yaml", "config/scenario3.yaml"})
        paths.push_back(resolve_data_path(name).string());
      std::vector<LoadedExperiment> xs = load_experiments(paths, pc);
      if (reps > 0)
        for (auto& x : xs) x.experiment.repetitions = reps;
      // --seed S (default 1: the scenarios' own seeds) gives every scenario a seed of its own made
      // from its seed and S, so held-out teacher seeds are one flag away (docs/experiments.md).
      if (pc.ro.seed != 1)
        for (auto& x : xs) x.experiment.seed = paper_seed(x.experiment.seed, pc.ro.seed);
      const std::string dir = pc.out.empty() ? default_out("paper") : pc.out;
      prepare_output_dir(dir, pc.force);
      const auto t0 = std::chrono::steady_clock::now();
      run_into(dir, xs, pc, "paper");
      if (sn == 1) {
        const PartTimer report(Part::kReport);
        finish_outputs(dir, {read_manifest(dir)}, {read_units(dir)});
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!timings.empty())
        write_json(timings, {{"wall_s", wall}, {"jobs", pc.jobs > 0 ? pc.jobs : default_jobs()},
                             {"process_s", part_seconds_json(process_part_seconds())}});
      std::cerr << "fuselab paper: wrote " << dir << " in " << format_double(std::round(wall * 10) / 10) << " s\n";
      return 0;
    };
  });

  static std::string experiment;
  static bool seed_given = false;
  CLI::App* r = app.add_subcommand("run", "run an experiment YAML: demonstrate, learn, validate, report");
  r->add_option("experiment", experiment, "experiment YAML (schema in docs/experiments.md)")->required();
  r->add_option("--out", rc.out, "output folder (default runs/run)");
  r->add_option("--jobs", rc.jobs, "parallel simulations (default: the number of cores)");
  r->add_option("--shard", rc.shard, "run the I-th of N slices (I/N), to merge later");
  r->add_flag("--force", rc.force, "replace the contents of a non-empty --out");
  r->add_flag("--no-snapshots", rc.no_snapshots, "skip the overhead snapshots");
  rc.ro.add_to(*r);
  r->callback([&action, r] {
    seed_given = r->count("--seed") > 0;
    action = [] {
      if (rc.jobs < 0 || rc.jobs > 256) throw InputError("--jobs", 0, "must be between 1 and 256");
      int si, sn;
      parse_shard(rc.shard, si, sn);
      std::vector<LoadedExperiment> xs = load_experiments({experiment}, rc);
      if (seed_given) xs.back().experiment.seed = rc.ro.seed;
      const std::string dir = rc.out.empty() ? default_out("run") : rc.out;
      prepare_output_dir(dir, rc.force);
      run_into(dir, xs, rc, "run");
      if (sn == 1) finish_outputs(dir, {read_manifest(dir)}, {read_units(dir)});
      return 0;
    };
  });

  static std::vector<std::string> inputs;
  static std::string merge_out;
  static bool merge_force = false;
  CLI::App* m = app.add_subcommand("merge", "join shard outputs of paper or run into one result");
  m->add_option("dirs", inputs, "shard output folders")->required();
  m->add_option("--out", merge_out, "output folder")->required();
  m->add_flag("--force", merge_force, "replace the contents of a non-empty --out");
  m->callback([&action] {
    action = [] {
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
      prepare_output_dir(merge_out, merge_force);
      for (const auto& d : inputs)
        for (const char* sub : {"recordings", "snapshots"}) {
          if (!fs::is_directory(d + "/" + sub)) continue;
          fs::create_directories(merge_out + "/" + sub);
          for (const auto& e : fs::directory_iterator(d + "/" + sub))
            fs::copy_file(e.path(), merge_out + "/" + sub + "/" + e.path().filename().string(), fs::copy_options::overwrite_existing);
        }
      fs::create_directories(merge_out + "/units");
      for (std::size_t i = 0; i < inputs.size(); ++i)
        for (const auto& e : fs::directory_iterator(inputs[i] + "/units"))
          fs::copy_file(e.path(), merge_out + "/units/" + e.path().filename().string(), fs::copy_options::overwrite_existing);
      nlohmann::json manifest = manifests[0];
      manifest["shard"] = "merged";
      write_json(merge_out + "/manifest.json", manifest);
      finish_outputs(merge_out, manifests, units);
      return 0;
    };
  });
}

}  // namespace fuselab::app
