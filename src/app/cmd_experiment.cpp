// fuselab paper [--out DIR] [--jobs N] [--reps N] [--shard I/N] [--force]
// fuselab run EXPERIMENT.yaml [--out DIR] [--jobs N] [--seed S] [--shard I/N] [--force]
// fuselab merge DIR... --out DIR
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <iostream>
#include <regex>
#include <thread>

#include "app/commands.h"
#include "app/common.h"
#include "app/paper_report.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "render/image.h"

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

int default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

// The descriptor of one experiment in a run, saved beside the units so that merge can finish the job.
nlohmann::json descriptor(const LoadedExperiment& x) {
  const Experiment& e = x.experiment;
  nlohmann::json d{{"name", e.name}, {"behaviors", e.behaviors}, {"methods", e.methods}, {"default_method", e.default_method},
                   {"repetitions", e.repetitions}, {"world", e.world}, {"validation_world", e.validation_world}};
  d["demos"] = nlohmann::json::array();
  for (const auto& dm : e.demonstrations) d["demos"].push_back(dm.name);
  d["starts"] = nlohmann::json::array();
  for (const auto& s : e.validation) d["starts"].push_back(s.name);
  d["layout"] = world_layout(e.world);
  return d;
}

// One unit's files: its result, recording, joystick log and snapshots.
void write_unit(const std::string& dir, const LoadedExperiment& x, const UnitResult& u, bool snapshots) {
  const std::string stem = x.experiment.name + "_" + u.demo.demo + "_rep" + std::to_string(u.demo.rep + 1);
  write_json(dir + "/units/" + stem + ".json", unit_json(x.experiment.name, u));
  write_file_atomic(dir + "/recordings/" + stem + ".csv", u.demo.recording_csv);
  write_json(dir + "/recordings/" + stem + ".json",
             {{"provenance", provenance(x.files, u.demo.seed, command_line())}, {"behaviors", x.experiment.behaviors}});
  write_file_atomic(dir + "/recordings/" + stem + "_joystick.csv", u.demo.joystick_csv);
  if (snapshots) {
    write_png(dir + "/snapshots/" + stem + "_demo.png", u.demo.snapshot);
    for (const auto& v : u.validations)
      write_png(dir + "/snapshots/" + stem + "_" + v.method + "_from_" + v.start + ".png", v.snapshot);
  }
}

// One unit of the whole run: which experiment, which demonstration, which repetition.
struct UnitRef {
  std::size_t experiment = 0, demo = 0;
  int rep = 0;
};

// Counters shared by the worker processes (an anonymous shared mapping made before fork): the next unit
// to take and the number done. Lock-free atomics work across processes on one machine.
struct SharedQueue {
  std::atomic<std::size_t> next{0}, done{0};
};
static_assert(std::atomic<std::size_t>::is_always_lock_free, "the worker queue needs lock-free atomics");

// Runs the experiments (or one shard of them) and writes units, recordings and snapshots into dir.
// Every unit of every experiment goes into one queue; with several jobs, worker processes (not threads:
// Bullet keeps solver state in globals, the Dantzig LCP's failure flag, which threads would have to share
// behind a lock) take the next unit from it as soon as they are free, and each writes its units' files
// itself. A unit's results depend only on its experiment, demonstration and repetition (its seed), so
// the files are the same bytes whichever worker runs it and in whatever order.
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
  auto report = [&](std::size_t n) {
    if (!tty) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\r%s: %zu/%zu runs, %.1f s elapsed, ~%.1f s left   %s", kind.c_str(), n, units.size(), el,
                 el / static_cast<double>(n) * static_cast<double>(units.size() - n), n == units.size() ? "\n" : "");
  };
  auto run_one = [&](const UnitRef& u) {
    const LoadedExperiment& x = xs[u.experiment];
    set_stage(("running " + x.experiment.name).c_str());
    write_unit(dir, x, run_unit(x, u.demo, u.rep, snapshots), snapshots);
  };
  const int jobs = std::min<int>(c.jobs > 0 ? c.jobs : default_jobs(), static_cast<int>(std::max<std::size_t>(1, units.size())));
  if (snapshots && jobs > 1)
    for (const auto& x : xs) preload_snapshot_inputs(x);  // once here, inherited by every worker
  if (jobs <= 1) {
    for (std::size_t i = 0; i < units.size(); ++i) {
      run_one(units[i]);
      report(i + 1);
    }
  } else {
    void* mem = ::mmap(nullptr, sizeof(SharedQueue), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) throw RunError(std::string("cannot share the work queue between workers: ") + std::strerror(errno));
    auto* queue = new (mem) SharedQueue;
    std::fflush(nullptr);
    std::vector<pid_t> workers;
    for (int k = 0; k < jobs; ++k) {
      const pid_t pid = ::fork();
      if (pid < 0) {
        for (pid_t w : workers) ::kill(w, SIGTERM);
        throw RunError(std::string("cannot start a worker process: ") + std::strerror(errno));
      }
      if (pid == 0) {
        clear_workers();  // a worker has none of its own
        set_worker_process();
        int code = 0;
        try {
          for (;;) {
            const std::size_t i = queue->next.fetch_add(1);
            if (i >= units.size()) break;
            run_one(units[i]);
            report(queue->done.fetch_add(1) + 1);
          }
        } catch (const InputError& e) {
          std::fprintf(stderr, "fuselab: %s\n", e.what());
          code = 2;
        } catch (const std::exception& e) {
          std::fprintf(stderr, "fuselab: run failed: %s\n", e.what());
          code = 1;
        }
        std::fflush(nullptr);
        ::_exit(code);
      }
      workers.push_back(pid);
      add_worker(pid);
    }
    int failed = 0;
    for (pid_t pid : workers) {
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
      if (code != 0 && failed == 0) failed = code;
    }
    clear_workers();
    queue->~SharedQueue();
    ::munmap(mem, sizeof(SharedQueue));
    if (failed != 0) throw WorkerFailed{failed};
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
  CLI::App* p = app.add_subcommand("paper", "reproduce the paper's two experiments: demonstrate, learn, validate, report");
  p->add_option("--out", pc.out, "output folder (default runs/paper)");
  p->add_option("--jobs", pc.jobs, "parallel simulations (default: the number of cores)");
  p->add_option("--reps", reps, "repetitions of every demonstration (default 3, the paper's)");
  p->add_option("--shard", pc.shard, "run the I-th of N slices (I/N), to merge later");
  p->add_flag("--force", pc.force, "replace the contents of a non-empty --out");
  p->add_flag("--no-snapshots", pc.no_snapshots, "skip the overhead snapshots");
  pc.ro.add_to(*p);
  p->callback([&action] {
    action = [] {
      if (reps < 0 || reps > 1000) throw InputError("--reps", 0, "must be between 1 and 1000");
      if (pc.jobs < 0 || pc.jobs > 256) throw InputError("--jobs", 0, "must be between 1 and 256");
      int si, sn;
      parse_shard(pc.shard, si, sn);
      std::vector<LoadedExperiment> xs;
      for (const char* name : {"config/scenario1.yaml", "config/scenario2.yaml"}) {
        xs.push_back(load_experiment_inputs(resolve_data_path(name).string(), pc.ro.robot_config, pc.ro.robot));
        if (reps > 0) xs.back().experiment.repetitions = reps;
      }
      const std::string dir = pc.out.empty() ? default_out("paper") : pc.out;
      prepare_output_dir(dir, pc.force);
      const auto t0 = std::chrono::steady_clock::now();
      run_into(dir, xs, pc, "paper");
      if (sn == 1) finish_outputs(dir, {read_manifest(dir)}, {read_units(dir)});
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
      std::vector<LoadedExperiment> xs;
      xs.push_back(load_experiment_inputs(experiment, rc.ro.robot_config, rc.ro.robot));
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
