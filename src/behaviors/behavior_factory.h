#pragma once
/// \file Making behaviors by name, from their YAML settings.
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "behaviors/behavior.h"

namespace fuselab {

/// The names make_behavior knows, in a fixed order: avoid, wander, attract, sonar_avoid, random.
const std::vector<std::string>& known_behavior_names();
/// True when `name` is one of known_behavior_names().
bool is_known_behavior(const std::string& name);

/// Makes the behavior `name` with settings `cfg` (a map, or null for the defaults) read from `file`.
/// Unknown names throw InputError(file, line of cfg, "unknown behavior 'x' (known: avoid, ...)");
/// bad settings throw InputError naming the field.
std::unique_ptr<Behavior> make_behavior(const std::string& name, const YAML::Node& cfg, const std::string& file);

}  // namespace fuselab
