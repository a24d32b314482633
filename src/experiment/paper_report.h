#pragma once
/// \file The final outputs of `paper`, `run` and `merge`: table1.json / results.json, table1.md /
/// results.md, validation.csv and report.md, built from the units' JSON.
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment/report.h"

namespace fuselab {

/// `path` as report.md names it, never as an absolute path of the machine that ran: relative to the
/// data folder (the source tree, or share/fuselab when installed; core/files.h data_dir()) when it is
/// inside it, else relative to the folder of `experiment_file` (when given) when inside that, else
/// its file name alone. A relative path is kept (normalised).
std::string report_path(const std::string& path, const std::string& experiment_file);

/// report.md's sentence on the paper's order of the mean weights (demonstrations in the experiment's
/// order, which the paper's weights decrease along), means compared as printed (2 decimals):
///   "narrow 31.44 > medium 13.74 > wide 3.16: the paper's order holds"
///   "narrow 5.00 > medium 3.00 = wide 3.00: medium and wide equal, the paper's order does NOT hold"
///   "narrow 1000.00 = medium 1000.00 = wide 1000.00: equal, the paper's order does NOT hold"
/// ("<" where a mean rises, "?" beside a mean that is not a number).
std::string order_sentence(const std::vector<std::string>& names, const std::vector<double>& means);

/// The paper's Table 1: demonstration name (narrow, medium, wide, traverse, avoid) → the second
/// behavior's weight in each of its three trials (the first, avoid, fixed at 1).
const std::map<std::string, std::vector<double>>& paper_table1();

/// The layout a generated world carries in its `fuselab-layout` comment (corridor widths, the gap).
WorldLayout world_layout(const std::string& world_path);

/// Writes the final outputs into `dir` from the manifests and units of one or more shard folders;
/// the report's figures on `jobs` processes (write_report_figures).
void finish_outputs(const std::string& dir, const std::vector<RunManifest>& manifests,
                    const std::vector<std::vector<UnitRecord>>& units, int jobs = 1);
/// The same from the files' JSON (read_manifest, read_units in experiment/sweep.h, which check that
/// they are FuseLab's and name the file when not).
void finish_outputs(const std::string& dir, const std::vector<nlohmann::json>& manifests,
                    const std::vector<std::vector<nlohmann::json>>& units, int jobs = 1);

}  // namespace fuselab
