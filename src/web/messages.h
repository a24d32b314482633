#pragma once
/// \file The JSON messages `fuselab teach` sends to its page (docs/teach.md, "Messages"), built from
/// the simulation's state; pure functions, no networking.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "demo/joystick_source.h"
#include "experiment/runner.h"
#include "sim/simulation.h"

namespace fuselab::web {

/// "#rrggbb" of a colour (components in [0, 1], alpha ignored).
std::string hex_color(const Rgba& c);

/// The colours of the behaviors' arrows as the overhead snapshots draw them (render/snapshot.h
/// overlay_color: behavior i in the experiment's order; the fused vector black).
nlohmann::json behavior_colors(const std::vector<std::string>& behaviors);

/// {"type": "geometry", "bounds", "walls", "goal", "start", "footprint", "robot_colors", "laser"} of
/// `world` (bounds: the models' box; walls: every box and cylinder collision's outline, as the paths
/// figure draws them), the robot at `start`, `goal` (or null).
nlohmann::json geometry_message(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config, const Pose2& start,
                                const std::optional<Goal>& goal);

/// {"type": "state", "tick", "t_s", "pose", …} of `sim` right after its tick number `tick` (1-based),
/// which used `stick` (the person's; {0, 0} for the controller's runs). `collisions_before`: the run's
/// collisions before this tick ("outcome" is "collision" when the tick began one);
/// `footprint_R`: RobotModel::footprint(), for "clearance_m" (current_clearance_m).
nlohmann::json state_message(const Simulation& sim, long tick, const StickAxes& stick, int collisions_before,
                             const Eigen::AlignedBox2d& footprint_R);

/// The smallest gap between the robot's footprint box and a hit of the latest laser scan, with the
/// robot where it is now (unit: m); the laser's max range when the scan hit nothing, 0 inside.
double current_clearance_m(const Simulation& sim, const Eigen::AlignedBox2d& footprint_R);

/// "running", or outcome.json's `end` of a finished run: goal, stalled, left_world, duration,
/// tipped_over, source_finished.
std::string run_state_name(EndReason end);

/// Standard base64 (RFC 4648, with padding) of `bytes`.
std::string base64(const std::string& bytes);

/// {"<behavior>": weight or null, …} (non-finite weights null).
nlohmann::json weights_json(const std::vector<std::string>& behaviors, const std::vector<double>& weights);

}  // namespace fuselab::web
