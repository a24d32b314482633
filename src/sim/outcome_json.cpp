#include "sim/outcome_json.h"

#include "core/csv.h"

namespace fuselab {

nlohmann::json to_json(const Outcome& o, OutcomeEnd end) {
  nlohmann::json j = {{"reached_goal", o.reached_goal},
                      {"stalled", o.stalled},
                      {"final", {{"x_m", o.final_pose.x}, {"y_m", o.final_pose.y}, {"yaw_rad", o.final_pose.yaw}}},
                      {"distance_m", o.distance_m},
                      {"duration_s", o.duration_s},
                      {"collisions", o.collisions},
                      {"min_clearance_m", o.min_clearance_m}};
  if (end == OutcomeEnd::kWith) j["end"] = end_reason_name(o.end);
  return j;
}

std::string trajectory_csv(const std::vector<TrajectorySample>& t) {
  CsvWriter csv{"t_s", "x_m", "y_m", "yaw_rad", "v_mps", "omega_radps"};
  csv.reserve(t.size() * 80);
  for (const auto& r : t) {
    csv.cell(r.t_s).cell(r.X_WR.x).cell(r.X_WR.y).cell(r.X_WR.yaw).cell(r.v_mps).cell(r.omega_radps);
    csv.end_row();
  }
  return csv.str();
}

}  // namespace fuselab
