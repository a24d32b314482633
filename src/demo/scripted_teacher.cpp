#include "demo/scripted_teacher.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/yaml.h"

namespace fuselab {
namespace {

double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

void require(bool ok, const std::string& field, const std::string& what, double got) {
  if (!ok) throw InputError(field + ": " + what + ", got " + format_double(got));
}

// Speed factor for a heading error: 1 when aligned, falling as (1 − |e|/e_max)², 0 beyond e_max.
double heading_factor(double err_rad, double turn_in_place_rad) {
  const double f = 1.0 - std::fabs(err_rad) / turn_in_place_rad;
  return f <= 0.0 ? 0.0 : f * f;
}

}  // namespace

TeacherStyle TeacherStyle::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  TeacherStyle s;
  YamlMap m(node, file, where);
  m.get("cruise_speed_mps", s.cruise_speed_mps, 1e-3, 10.0);
  m.get("lookahead_m", s.lookahead_m, 1e-2, 100.0);
  m.get("turn_gain_per_s", s.turn_gain_per_s, 1e-3, 100.0);
  m.get_deg("max_turn_rate_deg_s", s.max_turn_rate_radps, 1e-3, 3600.0);
  m.get_deg("turn_in_place_deg", s.turn_in_place_rad, 1.0, 180.0);
  m.get("accel_mps2", s.accel_mps2, 1e-3, 100.0);
  m.get("brake_mps2", s.brake_mps2, 1e-3, 100.0);
  m.get("creep_speed_mps", s.creep_speed_mps, 1e-3, 10.0);
  m.get("brake_margin_m", s.brake_margin_m, 0.0, 10.0);
  m.finish();
  s.validate();
  return s;
}

void TeacherStyle::validate() const {
  require(cruise_speed_mps > 0.0, "teacher.style.cruise_speed_mps", "must be > 0", cruise_speed_mps);
  require(lookahead_m > 0.0, "teacher.style.lookahead_m", "must be > 0", lookahead_m);
  require(turn_gain_per_s > 0.0, "teacher.style.turn_gain_per_s", "must be > 0", turn_gain_per_s);
  require(max_turn_rate_radps > 0.0, "teacher.style.max_turn_rate_deg_s", "must be > 0", rad_to_deg(max_turn_rate_radps));
  require(turn_in_place_rad > 0.0 && turn_in_place_rad <= kPi, "teacher.style.turn_in_place_deg",
          "must be in (0, 180]", rad_to_deg(turn_in_place_rad));
  require(accel_mps2 > 0.0, "teacher.style.accel_mps2", "must be > 0", accel_mps2);
  require(brake_mps2 > 0.0, "teacher.style.brake_mps2", "must be > 0", brake_mps2);
  require(brake_margin_m >= 0.0, "teacher.style.brake_margin_m", "must be ≥ 0", brake_margin_m);
  require(creep_speed_mps > 0.0 && creep_speed_mps <= cruise_speed_mps, "teacher.style.creep_speed_mps",
          "must be in (0, cruise_speed_mps]", creep_speed_mps);
}

TeacherConfig TeacherConfig::from_yaml(const YAML::Node& node, const std::string& file, const std::string& where) {
  TeacherConfig c;
  YamlMap m(node, file, where);
  m.get("delay_s", c.delay_s, 0.0, 5.0);
  m.get("noise_lin_sigma", c.noise_lin_sigma, 0.0, 1.0);
  m.get("noise_ang_sigma", c.noise_ang_sigma, 0.0, 1.0);
  m.get("noise_tau_s", c.noise_tau_s, 1e-3, 100.0);
  m.get("style_jitter", c.style_jitter, 0.0, 0.5);
  m.get("stop_speed_mps", c.stop_speed_mps, 1e-4, 1.0);
  m.get_deg("stop_omega_deg_s", c.stop_omega_radps, 1e-3, 90.0);
  if (m.has("style")) c.style = TeacherStyle::from_yaml(m.node("style"), file, m.field("style"));
  m.finish();
  c.validate();
  return c;
}

void TeacherConfig::validate() const {
  require(delay_s >= 0.0 && delay_s <= 5.0, "teacher.delay_s", "must be in [0, 5]", delay_s);
  require(noise_lin_sigma >= 0.0 && noise_lin_sigma <= 1.0, "teacher.noise_lin_sigma", "must be in [0, 1]", noise_lin_sigma);
  require(noise_ang_sigma >= 0.0 && noise_ang_sigma <= 1.0, "teacher.noise_ang_sigma", "must be in [0, 1]", noise_ang_sigma);
  require(noise_tau_s > 0.0, "teacher.noise_tau_s", "must be > 0", noise_tau_s);
  require(style_jitter >= 0.0 && style_jitter <= 0.5, "teacher.style_jitter", "must be in [0, 0.5]", style_jitter);
  require(stop_speed_mps > 0.0, "teacher.stop_speed_mps", "must be > 0", stop_speed_mps);
  require(stop_omega_radps > 0.0, "teacher.stop_omega_deg_s", "must be > 0", rad_to_deg(stop_omega_radps));
  style.validate();
}

ScriptedTeacher::ScriptedTeacher(Route route, TeacherConfig cfg, TeleopConfig teleop, double control_period_s,
                                 std::uint64_t seed)
    : route_(std::move(route)), cfg_(cfg), style_(cfg.style), teleop_(teleop), period_s_(control_period_s) {
  route_.validate();
  cfg_.validate();
  teleop_.validate();
  if (!(period_s_ > 0.0) || !std::isfinite(period_s_))
    throw InputError("control period: must be > 0, got " + format_double(period_s_));
  // independent streams per use, so that switching one noise off leaves the others unchanged
  Rng root(seed);
  Rng style_rng = root.fork(1);
  noise_lin_rng_ = root.fork(2);
  noise_ang_rng_ = root.fork(3);
  style_.cruise_speed_mps *= 1.0 + cfg_.style_jitter * style_rng.uniform(-1.0, 1.0);
  style_.creep_speed_mps = std::min(style_.creep_speed_mps, style_.cruise_speed_mps);
  if (style_.cruise_speed_mps > teleop_.v_max_mps)
    throw InputError("teacher.style.cruise_speed_mps: " + format_double(style_.cruise_speed_mps) +
                     " m/s is more than the stick gives (teleop.v_max_mps " + format_double(teleop_.v_max_mps) + ")");
  if (style_.max_turn_rate_radps > teleop_.omega_max_radps)
    throw InputError("teacher.style.max_turn_rate_deg_s: " + format_double(rad_to_deg(style_.max_turn_rate_radps)) +
                     " °/s is more than the stick gives (teleop.omega_max_deg_s " +
                     format_double(rad_to_deg(teleop_.omega_max_radps)) + ")");
  delay_ticks_ = static_cast<int>(std::lround(cfg_.delay_s / period_s_));
  buffer_.resize(static_cast<std::size_t>(delay_ticks_) + 1);
}

void ScriptedTeacher::start(const DriveState& seen) {
  started_ = true;
  const Vec2 p = seen.X_WR.position();
  const auto& wps = route_.waypoints_W;
  // A robot that starts near the first waypoint is on the route: follow the lines from there. One that
  // starts elsewhere drives the line from where it stands to the first waypoint.
  if ((p - wps.front()).norm() > route_.arrival_radius_m) points_.push_back(p);
  points_.insert(points_.end(), wps.begin(), wps.end());
  segment_ = 0;
}

StickAxes ScriptedTeacher::intent(const DriveState& seen) {
  if (!started_) start(seen);
  const Vec2 p = seen.X_WR.position();
  const Vec2 goal = points_.back();
  if (arrived_ || points_.size() < 2 || (p - goal).norm() <= route_.arrival_radius_m) {
    arrived_ = true;
    v_intent_mps_ = 0.0;
    return {};
  }

  // track: leave a segment once its end is passed (projection beyond the end)
  const std::size_t n_seg = points_.size() - 1;
  auto seg_len = [&](std::size_t i) { return (points_[i + 1] - points_[i]).norm(); };
  auto seg_dir = [&](std::size_t i) { return (points_[i + 1] - points_[i]) / seg_len(i); };
  while (segment_ + 1 < n_seg && dot(p - points_[segment_], seg_dir(segment_)) >= seg_len(segment_)) ++segment_;
  const Vec2 a = points_[segment_];
  const Vec2 u = seg_dir(segment_);
  const double len = seg_len(segment_);
  const double s = dot(p - a, u);
  const bool last = segment_ + 1 == n_seg;
  // the carrot stays on the segment's line; past the end of the last segment (outside the arrival
  // radius: far off the line) it is the goal itself
  const Vec2 carrot = (last && s >= len) ? goal : a + u * (s + style_.lookahead_m);
  const double err = wrap_angle((carrot - p).angle() - seen.X_WR.yaw);

  // speed: cruise, capped by braking towards the segment's end
  const double remaining = std::max(0.0, len - s);
  double v_end;  // speed wanted at the segment's end
  double d_brake;
  if (last) {
    v_end = 0.0;
    d_brake = std::max(0.0, std::min(remaining, (goal - p).norm()) - 0.5 * route_.arrival_radius_m);
  } else {
    const double turn = std::fabs(wrap_angle(seg_dir(segment_ + 1).angle() - u.angle()));
    v_end = style_.cruise_speed_mps * heading_factor(turn, style_.turn_in_place_rad);
    d_brake = std::max(0.0, remaining - style_.brake_margin_m);
  }
  double v = std::sqrt(v_end * v_end + 2.0 * style_.brake_mps2 * d_brake);
  v = clampd(v, style_.creep_speed_mps, style_.cruise_speed_mps);
  v *= heading_factor(err, style_.turn_in_place_rad);
  v = std::min(v, v_intent_mps_ + style_.accel_mps2 * period_s_);
  v_intent_mps_ = v;

  const double omega = clampd(style_.turn_gain_per_s * err, -style_.max_turn_rate_radps, style_.max_turn_rate_radps);
  return stick_for_command(v, omega, teleop_);
}

StickAxes ScriptedTeacher::next(const DriveState& state) {
  // 1. perceive
  buffer_[head_] = state;
  head_ = (head_ + 1) % buffer_.size();
  ++ticks_;
  // the noise runs whether or not the stick is held, so that its stream does not depend on the route
  const double a = std::exp(-period_s_ / cfg_.noise_tau_s);
  const double b = std::sqrt(1.0 - a * a);
  noise_lin_ = a * noise_lin_ + b * cfg_.noise_lin_sigma * noise_lin_rng_.normal();
  noise_ang_ = a * noise_ang_ + b * cfg_.noise_ang_sigma * noise_ang_rng_.normal();
  if (ticks_ <= delay_ticks_) return {};  // has not reacted yet: stick centred
  // after the push, head_ is the oldest entry: the state of delay_ticks_ ago
  const DriveState& seen = buffer_[head_];

  StickAxes stick = intent(seen);
  if (arrived_) {
    stopped_ = std::fabs(seen.v_mps) < cfg_.stop_speed_mps && std::fabs(seen.omega_radps) < cfg_.stop_omega_radps;
    return {};  // let go of the stick: exactly centred
  }
  stick.axis_lin = clamp_axis(stick.axis_lin + noise_lin_);
  stick.axis_ang = clamp_axis(stick.axis_ang + noise_ang_);
  return stick;
}

bool ScriptedTeacher::finished() const { return arrived_ && stopped_; }

}  // namespace fuselab
