#pragma once
/// \file The raw perception of every control tick, kept for `fuselab learn --recompute`
/// (sim/recompute.h): perception.csv, one row per tick, and perception.json, the scan geometry the
/// rows need. Simulation::step()'s record phase appends each tick's Perception.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/csv.h"
#include "sensors/perception.h"

namespace fuselab {

class PerceptionLog {
 public:
  /// Appends the row of `p`: t_s (p.time_s), the laser's ranges, its intensities, the sonar's ranges,
  /// and the fiducials. The first row also writes the header, its column counts those of `p`.
  void append(const Perception& p);
  /// perception.csv: t_s, r0..r{N-1} (m), i0..i{N-1}, s0..s{M-1} (m), fiducials ("id:range_m:bearing_rad;…",
  /// empty without any); numbers as format_double writes them. Empty before the first append().
  const std::string& csv() const;
  /// perception.json: the laser's bearings and max range, the sonar's mounts in R ([x, y, yaw]) and
  /// max range — {"laser": {"bearing_rad", "max_range_m"}, "sonar": {"mount_R", "max_range_m"}}.
  static nlohmann::json geometry(const Perception& p);

 private:
  std::optional<CsvWriter> csv_;  // made at the first append, when the column counts are known
};

}  // namespace fuselab
