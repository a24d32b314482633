#include "sim/recompute.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "behaviors/behavior_factory.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "sensors/perception.h"

namespace fuselab {

std::vector<Record> recompute_records(const Recording& recording, const std::string& path,
                                      const std::vector<std::string>& behaviors, const YAML::Node& behavior_config,
                                      const std::string& config_file) {
  const std::string json_path = path.substr(0, path.size() - (path.size() > 4 && path.substr(path.size() - 4) == ".csv" ? 4 : 0)) + ".json";
  nlohmann::json geom;
  try {
    geom = nlohmann::json::parse(read_file(json_path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(json_path, 0, std::string("not a FuseLab perception description: ") + e.what());
  }
  Perception p;
  try {
    p.laser.bearing_rad = geom.at("laser").at("bearing_rad").get<std::vector<double>>();
    p.laser.max_range_m = geom.at("laser").at("max_range_m").get<double>();
    for (const auto& m : geom.at("sonar").at("mount_R")) p.sonar.mount_R.push_back(Pose2{m.at(0), m.at(1), m.at(2)});
    p.sonar.max_range_m = geom.at("sonar").at("max_range_m").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(json_path, 0, std::string("missing or wrong field: ") + e.what());
  }
  const std::size_t n = p.laser.bearing_rad.size(), ns = p.sonar.mount_R.size();
  const CsvTable t = read_csv(path);
  if (t.header.size() != 1 + 2 * n + ns + 1)
    throw InputError(path, 1, "expected " + std::to_string(2 + 2 * n + ns) + " columns for " + std::to_string(n) +
                                  " laser readings and " + std::to_string(ns) + " sonars, got " + std::to_string(t.header.size()));
  if (t.rows.size() != recording.records.size())
    throw InputError(path, 0, "has " + std::to_string(t.rows.size()) + " rows, the recording " + recording.file + " has " +
                                  std::to_string(recording.records.size()));
  std::vector<std::unique_ptr<Behavior>> bs;
  for (const auto& b : behaviors) {
    YAML::Node cfg;
    if (behavior_config && behavior_config.IsMap() && behavior_config[b]) cfg = behavior_config[b];
    bs.push_back(make_behavior(b, cfg, config_file));
  }
  p.laser.range_m.resize(n);
  p.laser.intensity.resize(n);
  p.laser.hit_model.assign(n, -1);
  p.sonar.range_m.resize(ns);
  std::vector<Record> out;
  out.reserve(t.rows.size());
  for (std::size_t row = 0; row < t.rows.size(); ++row) {
    p.time_s = t.number(row, 0);
    if (p.time_s != recording.records[row].t_s)
      throw InputError(path, t.row_lines[row], "t_s " + t.rows[row][0] + " does not match the recording's " +
                                                   format_double(recording.records[row].t_s));
    p.laser.time_s = p.time_s;
    for (std::size_t i = 0; i < n; ++i) p.laser.range_m[i] = t.number(row, static_cast<int>(1 + i));
    for (std::size_t i = 0; i < n; ++i) p.laser.intensity[i] = t.number(row, static_cast<int>(1 + n + i));
    for (std::size_t i = 0; i < ns; ++i) p.sonar.range_m[i] = t.number(row, static_cast<int>(1 + 2 * n + i));
    p.fiducials.clear();
    std::stringstream ss(t.rows[row].back());
    std::string item;
    while (std::getline(ss, item, ';')) {
      if (item.empty()) continue;
      FiducialDetection f;
      const auto a = item.find(':'), b = item.rfind(':');
      long long id;
      if (a == std::string::npos || a == b || !parse_int(item.substr(0, a), id) || !parse_double(item.substr(a + 1, b - a - 1), f.range_m) ||
          !parse_double(item.substr(b + 1), f.bearing_rad))
        throw InputError(path, t.row_lines[row], "column fiducials: expected id:range_m:bearing_rad, got '" + item + "'");
      f.id = static_cast<int>(id);
      p.fiducials.push_back(f);
    }
    Record r = recording.records[row];
    r.vectors_R.clear();
    for (auto& b : bs) r.vectors_R.push_back(b->compute(p));
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace fuselab
