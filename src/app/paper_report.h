#pragma once
/// \file The final outputs of `paper`, `run` and `merge`: table1.json / results.json, table1.md /
/// results.md, validation.csv and report.md, built from the units' JSON.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fuselab::app {

/// `path` as report.md names it, never as an absolute path of the machine that ran: relative to the
/// data folder (the source tree, or share/fuselab when installed; core/files.h data_dir()) when it is
/// inside it, else relative to the folder of `experiment_file` (when given) when inside that, else
/// its file name alone. A relative path is kept (normalised).
std::string report_path(const std::string& path, const std::string& experiment_file);

/// The layout a generated world carries in its `fuselab-layout` comment (corridor widths, the gap).
nlohmann::json world_layout(const std::string& world_path);

/// Writes the final outputs into `dir` from the manifests and units of one or more shard folders.
void finish_outputs(const std::string& dir, const std::vector<nlohmann::json>& manifests,
                    const std::vector<std::vector<nlohmann::json>>& units);

}  // namespace fuselab::app
