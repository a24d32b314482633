#pragma once
/// \file The outcome a validation run is judged to have given (docs/experiments.md), and the one
/// spelling of each outcome in validation.csv, the unit files and the experiment YAML's `expect`.
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace fuselab {

enum class OutcomeKind {
  kTraversed,    ///< "traversed": corridor, the robot reached the exit region
  kRefused,      ///< "refused": corridor, it did not (stalled, out of time, or backed out)
  kReachedGoal,  ///< "reached_goal": goal, or via without being in any named region
  kStopped,      ///< "stopped": goal and via, the goal was not reached
  kVia,          ///< "via_<region>": via, the goal reached after being in <region> first
  kLeftWorld,    ///< "left_world": the run left the world's bounds (no start expects it)
  kNoEstimate,   ///< "no_estimate": the method gave no weights, nothing was run (never expected)
};

struct ValidationOutcome {
  OutcomeKind kind = OutcomeKind::kNoEstimate;
  std::string region;  ///< kVia: the name of the region; empty otherwise

  ValidationOutcome() = default;
  ValidationOutcome(OutcomeKind k) : kind(k) {}  // NOLINT(google-explicit-constructor): an outcome is its kind
  static ValidationOutcome via(std::string region_name);

  /// "traversed", "refused", "reached_goal", "stopped", "via_<region>", "left_world", "no_estimate".
  std::string name() const;
  /// The outcome of a name(); nullopt for any other text (also "via_" without a region).
  static std::optional<ValidationOutcome> parse(std::string_view name);

  bool operator==(const ValidationOutcome& o) const { return kind == o.kind && region == o.region; }
  bool operator!=(const ValidationOutcome& o) const { return !(*this == o); }
};

/// name() of an expectation, "" when there is none (validation.csv and the unit files' "expected").
std::string outcome_name(const std::optional<ValidationOutcome>& o);
/// name() of each.
std::vector<std::string> outcome_names(const std::vector<ValidationOutcome>& outcomes);

inline std::ostream& operator<<(std::ostream& os, const ValidationOutcome& o) { return os << o.name(); }

}  // namespace fuselab
