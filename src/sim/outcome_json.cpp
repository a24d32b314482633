#include "sim/outcome_json.h"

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

}  // namespace fuselab
