#include "experiment/validation_outcome.h"

namespace fuselab {

ValidationOutcome ValidationOutcome::via(std::string region_name) {
  ValidationOutcome o(OutcomeKind::kVia);
  o.region = std::move(region_name);
  return o;
}

std::string ValidationOutcome::name() const {
  switch (kind) {
    case OutcomeKind::kTraversed: return "traversed";
    case OutcomeKind::kRefused: return "refused";
    case OutcomeKind::kReachedGoal: return "reached_goal";
    case OutcomeKind::kStopped: return "stopped";
    case OutcomeKind::kVia: return "via_" + region;
    case OutcomeKind::kLeftWorld: return "left_world";
    case OutcomeKind::kNoEstimate: return "no_estimate";
  }
  return "?";
}

std::optional<ValidationOutcome> ValidationOutcome::parse(std::string_view name) {
  for (OutcomeKind k : {OutcomeKind::kTraversed, OutcomeKind::kRefused, OutcomeKind::kReachedGoal, OutcomeKind::kStopped,
                        OutcomeKind::kLeftWorld, OutcomeKind::kNoEstimate})
    if (name == ValidationOutcome(k).name()) return ValidationOutcome(k);
  if (name.size() > 4 && name.substr(0, 4) == "via_") return via(std::string(name.substr(4)));
  return std::nullopt;
}

std::string outcome_name(const std::optional<ValidationOutcome>& o) { return o ? o->name() : std::string(); }

std::vector<std::string> outcome_names(const std::vector<ValidationOutcome>& outcomes) {
  std::vector<std::string> names;
  for (const auto& o : outcomes) names.push_back(o.name());
  return names;
}

}  // namespace fuselab
