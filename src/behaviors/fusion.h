#pragma once
/// \file Weighted fusion of behavior vectors (paper §5.1): f = Σ wᵢ·vᵢ over the active behaviors, in
/// the robot frame R; and the `--weights avoid=1,wander=3.3` syntax.
#include <optional>
#include <string>
#include <vector>

#include "core/vec2.h"

namespace fuselab {

/// Behavior weights by name, in the order given (the first is the reference when learning).
struct WeightedBehaviors {
  std::vector<std::string> names;  ///< behavior names, no duplicates
  std::vector<double> weights;     ///< one per name, finite and ≥ 0 (unit: dimensionless)

  std::size_t size() const { return names.size(); }
  /// The weight of `name`, or nullopt when it is not listed.
  std::optional<double> weight(const std::string& name) const;
  /// Adds a behavior; throws InputError(flag, 0, ...) for a duplicate, negative or non-finite weight.
  void add(const std::string& name, double weight, const std::string& flag = "--weights");
};

/// Parses `name=value,name=value` (spaces around items allowed). Throws InputError(flag, 0, message)
/// for an empty list, an item without '=', a name not in `known` (listing them), a value that is not a
/// number, NaN or Inf, a negative value, or a name given twice. An empty `known` accepts any name.
WeightedBehaviors parse_weights(const std::string& text, const std::vector<std::string>& known,
                                const std::string& flag = "--weights");

/// f_R = Σ weights[i]·vectors_R[i], summed in index order. Sizes must agree (an invariant).
Vec2 fuse(const std::vector<Vec2>& vectors_R, const std::vector<double>& weights);

}  // namespace fuselab
