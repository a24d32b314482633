#include "web/messages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "experiment/figures.h"
#include "render/snapshot.h"
#include "world/mesh.h"

namespace fuselab::web {

std::string hex_color(const Rgba& c) {
  char buf[8];
  const auto byte = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(c[0]), byte(c[1]), byte(c[2]));
  return buf;
}

nlohmann::json behavior_colors(const std::vector<std::string>& behaviors) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < behaviors.size(); ++i) j[behaviors[i]] = hex_color(overlay_color(static_cast<int>(i)));
  j["fused"] = hex_color(Rgba{0, 0, 0, 1});
  return j;
}

/// The colour a visual is drawn in: its own colour, times its mesh's diffuse colour when the mesh
/// file gives one (as the renderer multiplies them; the mean over the mesh's vertices, which is the
/// material's Kd for a mesh of one material, as every mesh in models/ is).
Rgba drawn_color(const VisualDesc& v) {
  Rgba c = v.color;
  if (v.geometry.type != GeometryType::kMesh || v.geometry.mesh_path.empty()) return c;
  const auto mesh = load_mesh(v.geometry.mesh_path);
  if (!mesh->has_material_color || mesh->colors.empty()) return c;
  double sum[3] = {0, 0, 0};
  for (const Rgba& k : mesh->colors)
    for (int i = 0; i < 3; ++i) sum[i] += k[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i)
    c[static_cast<std::size_t>(i)] *= static_cast<float>(sum[i] / static_cast<double>(mesh->colors.size()));
  return c;
}

nlohmann::json geometry_message(const WorldDesc& world, const RobotModel& robot, const RobotConfig& config, const Pose2& start,
                                const std::optional<Goal>& goal) {
  nlohmann::json j;
  j["type"] = "geometry";
  const Aabb b = world.bounds(0.0);
  j["bounds"] = {b.min.x(), b.min.y(), b.max.x(), b.max.y()};
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& p : world_outline(world)) {
    nlohmann::json poly = nlohmann::json::array();
    for (std::size_t i = 0; i < p.x.size(); ++i) poly.push_back({p.x[i], p.y[i]});
    walls.push_back(poly);
  }
  j["walls"] = walls;
  j["goal"] = goal ? nlohmann::json{{"x", goal->xy_W.x}, {"y", goal->xy_W.y}, {"radius_m", goal->radius_m}} : nlohmann::json();
  j["start"] = {{"x", start.x}, {"y", start.y}, {"yaw_rad", start.yaw}};
  const Eigen::AlignedBox2d f = robot.footprint();
  j["footprint"] = {{f.min().x(), f.min().y()}, {f.max().x(), f.min().y()}, {f.max().x(), f.max().y()}, {f.min().x(), f.max().y()}};
  // the robot's colours: each link's first visual as drawn (the URDF's material times its mesh's
  // diffuse colour), the root link's as "body"
  nlohmann::json colors = nlohmann::json::object();
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    const auto& l = robot.links[i];
    if (l.visuals.empty()) continue;
    colors[l.name] = hex_color(drawn_color(l.visuals.front()));
    if (static_cast<int>(i) == robot.root) colors["body"] = colors[l.name];
  }
  if (!colors.contains("body")) colors["body"] = hex_color(Rgba{0.1f, 0.1f, 0.1f, 1});
  j["robot_colors"] = colors;
  const LaserConfig& lc = config.sensors.laser;
  nlohmann::json angles = nlohmann::json::array();
  for (int i = 0; i < lc.samples; ++i)
    angles.push_back(lc.samples == 1 ? 0.0 : -0.5 * lc.fov_rad + lc.fov_rad * i / (lc.samples - 1));
  j["laser"] = {{"angles_rad", angles}, {"max_range_m", lc.max_range_m}};
  return j;
}

double current_clearance_m(const Simulation& sim, const Eigen::AlignedBox2d& footprint_R) {
  const LaserScan& s = sim.perception().laser;
  const Pose2 X_WR = sim.pose();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.range_m[i] >= s.max_range_m) continue;
    const double a = s.origin_W.yaw + s.bearing_rad[i];
    const Vec2 hit_W{s.origin_W.x + s.range_m[i] * std::cos(a), s.origin_W.y + s.range_m[i] * std::sin(a)};
    const Vec2 p = X_WR.inverse_transform_point(hit_W);
    const double dx = std::max({footprint_R.min().x() - p.x, 0.0, p.x - footprint_R.max().x()});
    const double dy = std::max({footprint_R.min().y() - p.y, 0.0, p.y - footprint_R.max().y()});
    best = std::min(best, std::hypot(dx, dy));
  }
  return std::isfinite(best) ? best : s.max_range_m;
}

std::string run_state_name(EndReason end) { return end == EndReason::kRunning ? "running" : end_reason_name(end); }

nlohmann::json state_message(const Simulation& sim, long tick, const StickAxes& stick, int collisions_before,
                             const Eigen::AlignedBox2d& footprint_R) {
  nlohmann::json j;
  j["type"] = "state";
  j["tick"] = tick;
  j["t_s"] = sim.time_s();
  const Pose2 p = sim.pose();
  j["pose"] = {p.x, p.y, p.yaw};
  j["v_mps"] = sim.forward_speed_mps();
  j["omega_radps"] = sim.turn_rate_radps();
  j["cmd"] = {sim.last_command().v_mps, sim.last_command().omega_radps};
  j["stick"] = {stick.axis_lin, stick.axis_ang};
  const Perception& per = sim.perception();
  j["ranges"] = per.laser.range_m;
  j["intensities"] = per.laser.intensity;
  nlohmann::json fid = nlohmann::json::array();
  for (const auto& f : per.fiducials) fid.push_back({{"id", f.id}, {"range_m", f.range_m}, {"bearing_rad", f.bearing_rad}});
  j["fiducials"] = fid;
  // each behavior's weighted vector (a demonstration's weights are 1) and their sum, in R
  nlohmann::json vectors = nlohmann::json::object();
  Vec2 fused;
  const auto& names = sim.behavior_names();
  for (std::size_t i = 0; i < names.size() && i < sim.behavior_vectors().size(); ++i) {
    const Vec2 v = sim.behavior_vectors()[i] * sim.weights()[i];
    vectors[names[i]] = {v.x, v.y};
    fused += v;
  }
  j["vectors"] = vectors;
  j["fused"] = {fused.x, fused.y};
  const Outcome o = sim.outcome();
  j["clearance_m"] = current_clearance_m(sim, footprint_R);
  j["distance_m"] = o.distance_m;
  std::string outcome = "running";
  switch (sim.end_reason()) {
    case EndReason::kRunning: outcome = o.collisions > collisions_before ? "collision" : "running"; break;
    default: outcome = run_state_name(sim.end_reason()); break;
  }
  j["outcome"] = outcome;
  return j;
}

std::string base64(const std::string& bytes) {
  static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += a[v >> 18];
    out += a[(v >> 12) & 63];
    out += a[(v >> 6) & 63];
    out += a[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += a[v >> 18];
    out += a[(v >> 12) & 63];
    out += two ? a[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nlohmann::json weights_json(const std::vector<std::string>& behaviors, const std::vector<double>& weights) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < behaviors.size(); ++i)
    j[behaviors[i]] = i < weights.size() && std::isfinite(weights[i]) ? nlohmann::json(weights[i]) : nlohmann::json();
  return j;
}

}  // namespace fuselab::web
