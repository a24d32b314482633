#pragma once
/// \file Experiment results as files: one JSON per unit (so shards can be merged), and the final
/// outputs built from all units: validation.csv, results/table1 JSON and Markdown, report.md.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiment/runner.h"
#include "experiment/validation_outcome.h"
#include "learning/learner_config.h"

namespace fuselab {

/// A unit's results as JSON (everything the final outputs need; recordings and snapshots are files).
nlohmann::json unit_json(const std::string& experiment, const UnitResult& u);
/// One entry of unit_json's "validations".
nlohmann::json validation_json(const ValidationResult& v);
/// One entry of unit_json's "generalization": {"width_m", "method", "expected", "observed", "success",
/// "judged", "weights", "outcome"}.
nlohmann::json generalization_json(const GeneralizationResult& g);

/// A world's layout as its `fuselab-layout` comment gives it (paper_report.h world_layout): the
/// corridors' widths, the gap's; absent when the world has none.
struct WorldLayout {
  std::optional<std::vector<double>> corridor_width_m;
  std::optional<double> gap_width_m;
};

/// An experiment's generalisation settings as the manifest holds them.
struct GeneralizationSettings {
  Method method = Method::kKnee;
  std::vector<double> widths_m;
  double band_m = 0;
  std::map<std::string, double> demonstrated_width_m;
};

/// One experiment of a run, as manifest.json's "experiments" holds it (written by the sweep, read by
/// the report and by merge).
struct ExperimentDescriptor {
  std::string name;
  std::vector<std::string> behaviors;  ///< the reference first
  std::vector<Method> methods;
  Method default_method = Method::kKnee;
  int repetitions = 0;
  std::string world, validation_world;
  std::vector<std::string> demos;   ///< in the experiment's order
  std::vector<std::string> starts;  ///< validation starts in order
  WorldLayout layout;
  std::optional<GeneralizationSettings> generalization;

  /// InputError naming `file` when `j` is not one.
  static ExperimentDescriptor from_json(const nlohmann::json& j, const std::string& file);
};
nlohmann::json to_json(const GeneralizationSettings& g);
nlohmann::json to_json(const ExperimentDescriptor& d);

/// manifest.json: the command, the shard, the experiments, the provenance (core/provenance.h).
struct RunManifest {
  std::string kind;   ///< "paper" or "run"
  std::string shard;  ///< "I/N", or "merged"
  std::vector<ExperimentDescriptor> experiments;
  nlohmann::json provenance;

  bool paper() const { return kind == "paper"; }
  /// InputError naming `file` when `j` is not one.
  static RunManifest from_json(const nlohmann::json& j, const std::string& file);
};
nlohmann::json to_json(const RunManifest& m);

/// The parts of a unit file (unit_json) that the report reads.
struct UnitRecord {
  struct Learned {
    Method method = Method::kKnee;
    std::map<std::string, std::optional<double>> weights;  ///< per behavior; nullopt: no estimate
    std::vector<std::string> at_bound;  ///< behaviors whose weight reached the bound (learn_json's "at_bound")
    /// learn_json's "identifiability" ({behavior: {"interval", "drop", "weak"} or null}); null when absent
    nlohmann::json identifiability;
  };
  struct Validation {
    Method method = Method::kKnee;
    std::string start;
    std::optional<ValidationOutcome> expected;
    ValidationOutcome observed;
    bool success = false;
    std::optional<std::vector<Vec2>> path_m;  ///< the default method's runs: the path (ValidationResult::path_m)
  };
  struct Generalization {
    double width_m = 0;
    Method method = Method::kKnee;
    std::optional<ValidationOutcome> expected;
    ValidationOutcome observed;
    bool success = false;
    bool judged = false;
  };
  struct Reproduction {
    Method method = Method::kKnee;
    int successes = 0;
    int starts = 0;  ///< how many starts there were
  };
  std::string experiment;
  std::string demo;
  int rep = 0;  ///< 0-based
  std::vector<Learned> learned;  ///< in the experiment's method order
  std::vector<Validation> validations;
  std::vector<Generalization> generalization;
  std::optional<Reproduction> reproduction;

  /// InputError naming `file` when `j` is not a unit file.
  static UnitRecord from_json(const nlohmann::json& j, const std::string& file);
};

/// Validation runs with an expectation, and how many of them gave it.
struct SuccessCount {
  int successes = 0;
  int rows = 0;
  double rate() const { return rows ? static_cast<double>(successes) / rows : 0.0; }
  /// {successes, rows, rate, wilson95: [lo, hi]} (the Wilson score interval, core/stats.h).
  nlohmann::json to_json() const;
  /// "12/12, 95 % CI 76–100 %".
  std::string text() const;
};

/// The summary of one experiment's units: per method, per demonstration, the weights of every
/// behavior but the reference, one value per repetition; and the validation rows.
struct ExperimentSummary {
  ExperimentDescriptor experiment;
  std::vector<UnitRecord> units;  ///< sorted by (demo, rep)
  const std::string& name() const { return experiment.name; }
  /// weights[method][demo] = per repetition, the weight of behaviors[1] (pairs) in rep order
  nlohmann::json weights() const;
  /// at_bound[method][demo] = per repetition, the list of behaviors whose weight reached the bound
  nlohmann::json at_bound() const;
  /// identifiability[method][demo] = per repetition, {behavior: {"interval", "drop", "weak"} or null}
  /// (null for a unit file without it)
  nlohmann::json identifiability() const;
  /// success rate of a method over its validation rows with an expectation (unit: fraction)
  double success_rate(Method method) const;
  int validation_rows(Method method) const;
  /// the rows of a method with an expectation, in all or in one cell (demonstration, start)
  SuccessCount success_count(Method method) const;
  SuccessCount cell_count(Method method, const std::string& demo, const std::string& start) const;
};

/// Builds a summary from unit records (any order; duplicates of one (demo, rep) are an error).
ExperimentSummary summarize(const ExperimentDescriptor& experiment, std::vector<UnitRecord> units);

/// validation.csv rows (header included) for the summaries, in order.
std::string validation_csv(const std::vector<const ExperimentSummary*>& s);

/// Generalisation (units' "generalization" rows): the judged rows and their successes.
SuccessCount generalization_count(const ExperimentSummary& s);
/// generalization.csv rows (header included): scenario,demo,rep,method,width_m,expected,observed,
/// success,judged; "" when no summary has generalisation rows.
std::string generalization_csv(const std::vector<const ExperimentSummary*>& s);
/// table1.json's "generalization" entry of one experiment: {"method", "band_m", "widths_m",
/// "demonstrated_width_m", "success" (judged rows, SuccessCount::to_json), "cells": {demo: {width:
/// {"traversed", "runs", "expected"}}}}; `g` is the experiment's generalisation settings.
nlohmann::json generalization_table_json(const ExperimentSummary& s, const GeneralizationSettings& g);
/// The Markdown matrix: demonstrations × widths, each cell the traversed count of the runs, marked
/// ✓ (judged, all as expected), ✗ (judged, not all) or ~ (inside the band, not judged).
std::string generalization_md(const ExperimentSummary& s, const GeneralizationSettings& g);

/// The Markdown outcome matrix of one method: rows are demonstrations, columns the validation starts,
/// cells the observed outcomes over repetitions (✓ where expected).
std::string outcome_matrix_md(const ExperimentSummary& s, Method method);

}  // namespace fuselab
