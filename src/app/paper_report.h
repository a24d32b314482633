#pragma once
/// \file The final outputs of `paper`, `run` and `merge`: table1.json / results.json, table1.md /
/// results.md, validation.csv and report.md, built from the units' JSON.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fuselab::app {

/// The layout a generated world carries in its `fuselab-layout` comment (corridor widths, the gap).
nlohmann::json world_layout(const std::string& world_path);

/// Writes the final outputs into `dir` from the manifests and units of one or more shard folders.
void finish_outputs(const std::string& dir, const std::vector<nlohmann::json>& manifests,
                    const std::vector<std::vector<nlohmann::json>>& units);

}  // namespace fuselab::app
