#pragma once
/// \file One scan for `fuselab scan`: docs/formats.md's `scan --json` object and a text table.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensors/perception.h"

namespace fuselab {

/// `{"laser": {"origin": {"x_m", "y_m", "yaw_rad"}, "bearing_rad": [...], "range_m": [...],
/// "intensity": [...]}, "fiducials": [{"id", "range_m", "bearing_rad"}], "sonar": [{"index", "range_m"}]}`
/// (docs/formats.md). Provenance is the caller's to add.
nlohmann::json scan_json(const LaserScan& laser, const std::vector<FiducialDetection>& fiducials, const SonarScan& sonar);

/// The same for people: the laser origin, one line per laser reading (index, bearing in degrees,
/// range, intensity, model), then the fiducials and the sonar ranges.
std::string scan_table(const LaserScan& laser, const std::vector<FiducialDetection>& fiducials, const SonarScan& sonar);

}  // namespace fuselab
