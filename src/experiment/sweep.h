#pragma once
/// \file A run of experiments into an output folder, as `paper`, `run` and `merge` make it: every unit
/// (one demonstration's repetition, its learning, validations and generalisation runs) in one process
/// or in worker processes (parallel/worker_pool.h), its files under DIR/units, DIR/recordings and
/// DIR/snapshots, DIR/manifest.json; shards of it and their merge (docs/experiments.md, "Sharding").
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/runner.h"

namespace fuselab {

/// How a sweep runs. The outputs are the same bytes whatever `jobs` is.
struct SweepOptions {
  std::string shard = "1/1";             ///< run the units of shard I of N ("I/N", parse_shard)
  int jobs = 1;                          ///< processes (≥ 1)
  bool snapshots = true;                 ///< overhead snapshots of every demonstration and validation
  std::string kind = "run";              ///< manifest.json's "kind": "paper" or "run"
  /// Keep the finished work in `dir` (whole units, and with several jobs the finished parts of the
  /// others) and run only the rest; the folder's run record must match this run's fingerprint.
  bool resume = false;
  /// Progress, in this process, after each finished unit or run: (done, total, "units" or "runs").
  std::function<void(std::size_t, std::size_t, const char*)> progress;
};

/// "I/N" with 1 ≤ I ≤ N → (I − 1, N); InputError("--shard", 0, …) otherwise.
void parse_shard(const std::string& text, int& index, int& count);
/// A scenario's seed under `fuselab paper --seed S` (S ≠ 1): a hash of both.
std::uint64_t paper_seed(std::uint64_t scenario_seed, std::uint64_t s);
/// The number of cores (at least 1): the default of --jobs.
int default_jobs();

/// Loads the experiments at `paths` (load_experiment_inputs, in order, with its errors). With more
/// than one job their worlds are parsed two at a time (WorldPrefetch): a helper process parses all
/// but the last while this process loads libOSMesa (when snapshots are on: every worker renders, and
/// each inherits it) and parses the last. Bytes of every output are the same as with one job.
std::vector<LoadedExperiment> load_experiments(const std::vector<std::string>& paths, const std::string& robot_config,
                                               const std::string& robot, int jobs, bool snapshots);

/// What decides whether a folder may be resumed: the command (paper or run), the shard, snapshots on
/// or off, per experiment its name, its snapshots' width (when on), seed, repetitions, methods and the hash of its input files' names
/// and bytes, and the binary's model (FuseLab's version and commit, and a hash of the physics, command
/// mapping, outcome and learner settings in effect). --jobs is not in it: it changes no byte.
nlohmann::json run_fingerprint(const std::vector<LoadedExperiment>& xs, const SweepOptions& options);

/// The run record in every sweep folder (DIR/.fuselab-run.json): {"fingerprint", "units": {stem: hash
/// of the unit file's bytes}}, rewritten after each finished unit.
std::string run_record_path(const std::string& dir);

/// Makes `dir` ready for a sweep: without `resume` as prepare_output_dir (core/files.h) does; with it,
/// a missing or empty folder is a fresh run, a folder with a run record is continued, anything else is
/// InputError, and so is `force` with `resume`.
void prepare_sweep_dir(const std::string& dir, bool force, bool resume);

/// Runs the experiments' units (those of the options' shard) into `dir` and writes its manifest.json.
/// A unit's result DIR/units/<exp>_<demo>_rep<N>.json is written last, after its recordings and
/// snapshots, and then its hash goes into the run record: a unit is finished when its file is there
/// and its bytes have the recorded hash. With `resume`, an existing run record whose fingerprint differs
/// from this run's is refused (InputError naming the first field that differs); stale temporary files
/// (*.tmp.PID) are removed; finished units are kept and only the rest run.
void run_sweep(const std::string& dir, const std::vector<LoadedExperiment>& xs, const SweepOptions& options);

/// DIR/manifest.json; InputError when it is not one.
nlohmann::json read_manifest(const std::string& dir);
/// Every DIR/units/*.json, in file-name order; InputError for one that is not a unit file.
std::vector<nlohmann::json> read_units(const std::string& dir);

/// `fuselab merge`: joins the shard folders `inputs` into `out` (their recordings, snapshots and
/// units) and writes the final outputs (finish_outputs). InputError for a folder that is not a
/// shard's, or shards of different commands or experiments.
void merge_sweeps(const std::vector<std::string>& inputs, const std::string& out, bool force);

}  // namespace fuselab
