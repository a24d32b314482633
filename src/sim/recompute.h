#pragma once
/// \file Re-learning a demonstration: the behavior vectors rebuilt from the raw perception a
/// demonstration kept (perception.csv + perception.json beside its recording), for behaviors,
/// horizons or normalisations that were not active while it was recorded.
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "learning/record.h"
#include "learning/recording.h"

namespace fuselab {

/// One Record per recording row, its vectors computed by `behaviors` (made with make_behavior, their
/// settings from `behavior_config`: a map name → settings, may be null) on the perception of the
/// same tick. The perception file must have one row per recording row with the same times.
/// Throws InputError naming file, line and column for a missing or mismatched file.
std::vector<Record> recompute_records(const Recording& recording, const std::string& perception_csv_path,
                                      const std::vector<std::string>& behaviors, const YAML::Node& behavior_config,
                                      const std::string& config_file);

}  // namespace fuselab
