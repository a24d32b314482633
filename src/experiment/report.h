#pragma once
/// \file Experiment results as files: one JSON per unit (so shards can be merged), and the final
/// outputs built from all units: validation.csv, results/table1 JSON and Markdown, report.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/runner.h"

namespace fuselab {

/// A unit's results as JSON (everything the final outputs need; recordings and snapshots are files).
nlohmann::json unit_json(const std::string& experiment, const UnitResult& u);
/// One entry of unit_json's "validations".
nlohmann::json validation_json(const ValidationResult& v);
/// One entry of unit_json's "generalization": {"width_m", "method", "expected", "observed", "success",
/// "judged", "weights", "outcome"}.
nlohmann::json generalization_json(const GeneralizationResult& g);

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
  std::string name;
  std::vector<std::string> behaviors;
  std::vector<std::string> methods;
  std::string default_method;
  std::vector<std::string> demos;                 ///< in the experiment's order
  std::vector<std::string> starts;                ///< validation starts in order
  std::vector<nlohmann::json> units;              ///< unit_json of every unit, sorted by (demo, rep)
  /// weights[method][demo] = per repetition, the weight of behaviors[1] (pairs) in rep order
  nlohmann::json weights() const;
  /// success rate of a method over its validation rows with an expectation (unit: fraction)
  double success_rate(const std::string& method) const;
  int validation_rows(const std::string& method) const;
  /// the rows of a method with an expectation, in all or in one cell (demonstration, start)
  SuccessCount success_count(const std::string& method) const;
  SuccessCount cell_count(const std::string& method, const std::string& demo, const std::string& start) const;
};

/// Builds a summary from unit JSONs (any order; duplicates of one (demo, rep) are an error).
ExperimentSummary summarize(const std::string& name, const std::vector<std::string>& behaviors,
                            const std::vector<std::string>& methods, const std::string& default_method,
                            const std::vector<std::string>& demos, const std::vector<std::string>& starts,
                            std::vector<nlohmann::json> units);

/// validation.csv rows (header included) for the summaries, in order.
std::string validation_csv(const std::vector<const ExperimentSummary*>& s);

/// Generalisation (units' "generalization" rows): the judged rows and their successes.
SuccessCount generalization_count(const ExperimentSummary& s);
/// generalization.csv rows (header included): scenario,demo,rep,method,width_m,expected,observed,
/// success,judged; "" when no summary has generalisation rows.
std::string generalization_csv(const std::vector<const ExperimentSummary*>& s);
/// table1.json's "generalization" entry of one experiment: {"method", "band_m", "widths_m",
/// "demonstrated_width_m", "success" (judged rows, SuccessCount::to_json), "cells": {demo: {width:
/// {"traversed", "runs", "expected"}}}}; `descriptor` is the manifest's "generalization".
nlohmann::json generalization_table_json(const ExperimentSummary& s, const nlohmann::json& descriptor);
/// The Markdown matrix: demonstrations × widths, each cell the traversed count of the runs, marked
/// ✓ (judged, all as expected), ✗ (judged, not all) or ~ (inside the band, not judged).
std::string generalization_md(const ExperimentSummary& s, const nlohmann::json& descriptor);

/// The Markdown outcome matrix of one method: rows are demonstrations, columns the validation starts,
/// cells the observed outcomes over repetitions (✓ where expected).
std::string outcome_matrix_md(const ExperimentSummary& s, const std::string& method);

}  // namespace fuselab
