#include "world/generators.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/rng.h"

namespace fuselab {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) { return format_double(v); }

// ---------------------------------------------------------------------------------------------
// Option checks: InputError with the CLI flag as the "file".

void require(bool ok, const char* flag, const std::string& msg) {
  if (!ok) throw InputError(flag, 0, msg);
}
void require_positive(double v, const char* flag) {
  require(std::isfinite(v) && v > 0.0, flag, "must be a positive finite number, got " + num(v));
}
void require_at_least(double v, double lo, const char* flag) {
  require(std::isfinite(v) && v >= lo, flag, "must be at least " + num(lo) + ", got " + num(v));
}
void check_walls(const WallStyle& w) {
  require_positive(w.thickness_m, "--wall-thickness");
  require_positive(w.height_m, "--wall-height");
}
void check_name(const std::string& name) {
  require(!name.empty(), "--name", "must not be empty");
  for (char c : name)
    require(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.', "--name",
            "may hold only letters, digits, '_', '-' and '.', got '" + name + "'");
}
void check_fiducial_id(int id) {
  require(id >= 0 && id <= 63, "--goal-id", "must be in 0..63, got " + std::to_string(id));
}
void check_goal_offset(double offset, double depth) {
  require(std::isfinite(offset) && offset > kFiducialRadius_m && offset < depth - kFiducialRadius_m,
          "--goal-offset",
          "must put the goal fiducial inside the goal area (between " + num(kFiducialRadius_m) + " and " +
              num(depth - kFiducialRadius_m) + " m), got " + num(offset));
}

// ---------------------------------------------------------------------------------------------
// SDF text.

struct Color {
  double r, g, b;
};
constexpr Color kWallColor{0.6, 0.6, 0.6};
constexpr Color kBlockColor{0.45, 0.45, 0.5};
constexpr Color kObstacleColor{0.8, 0.5, 0.2};
constexpr Color kFiducialColor{0.95, 0.95, 0.95};

class SdfWriter {
 public:
  SdfWriter(const std::string& world_name, const std::string& layout_comment, double ground_size_m) {
    out_ += "<?xml version=\"1.0\"?>\n";
    out_ += "<!-- fuselab-layout\n" + layout_comment + "-->\n";
    out_ += "<sdf version=\"1.7\" xmlns:fuselab=\"urn:fuselab\">\n";
    out_ += "  <world name=\"" + world_name + "\">\n";
    out_ +=
        "    <light type=\"directional\" name=\"sun\">\n"
        "      <cast_shadows>true</cast_shadows>\n"
        "      <pose>0 0 10 0 0 0</pose>\n"
        "      <diffuse>0.8 0.8 0.8 1</diffuse>\n"
        "      <specular>0.2 0.2 0.2 1</specular>\n"
        "      <direction>-0.5 0.1 -0.9</direction>\n"
        "    </light>\n";
    const std::string s = num(ground_size_m);
    out_ += "    <model name=\"ground_plane\">\n      <static>true</static>\n      <link name=\"link\">\n";
    out_ += "        <collision name=\"collision\">\n          <geometry><plane><normal>0 0 1</normal><size>" + s + " " +
            s + "</size></plane></geometry>\n";
    out_ += "          <surface><friction><ode><mu>0.9</mu></ode></friction></surface>\n        </collision>\n";
    out_ += "        <visual name=\"visual\">\n          <geometry><plane><normal>0 0 1</normal><size>" + s + " " + s +
            "</size></plane></geometry>\n";
    out_ += material({0.85, 0.85, 0.8});
    out_ += "        </visual>\n      </link>\n    </model>\n";
  }

  /// A static box standing on the floor, centred at (x, y), rotated by yaw.
  void box(const std::string& name, double x, double y, double yaw, double sx, double sy, double sz, Color c) {
    const std::string geom = "<box><size>" + num(sx) + " " + num(sy) + " " + num(sz) + "</size></box>";
    model(name, x, y, sz / 2, yaw, geom, c, 0.0, -1);
  }
  /// A static upright cylinder standing on the floor.
  void cylinder(const std::string& name, double x, double y, double radius, double height, Color c,
                double laser_retro = 0.0, int fiducial_id = -1) {
    const std::string geom = "<cylinder><radius>" + num(radius) + "</radius><length>" + num(height) + "</length></cylinder>";
    model(name, x, y, height / 2, 0.0, geom, c, laser_retro, fiducial_id);
  }
  void fiducial(const std::string& name, Vec2 xy, int id) {
    cylinder(name, xy.x, xy.y, kFiducialRadius_m, kFiducialHeight_m, kFiducialColor, 1.0, id);
  }
  /// One static model with one link holding many parts (collision + visual each): libsdformat
  /// spends ~2.5 MB and ~9 ms per model, so an arena's obstacles share one.
  struct Part {
    std::string name;
    double x, y, z, yaw;
    std::string geom;
  };
  void compound(const std::string& name, const std::vector<Part>& parts, Color c) {
    out_ += "    <model name=\"" + name + "\">\n      <static>true</static>\n      <link name=\"link\">\n";
    for (const Part& p : parts) {
      const std::string pose = "<pose>" + num(p.x) + " " + num(p.y) + " " + num(p.z) + " 0 0 " + num(p.yaw) + "</pose>";
      out_ += "        <collision name=\"" + p.name + "\">\n          " + pose + "\n          <geometry>" + p.geom +
              "</geometry>\n        </collision>\n";
      out_ += "        <visual name=\"" + p.name + "\">\n          " + pose + "\n          <geometry>" + p.geom +
              "</geometry>\n" + material(c) + "        </visual>\n";
    }
    out_ += "      </link>\n    </model>\n";
  }
  std::string finish() {
    out_ += "  </world>\n</sdf>\n";
    return std::move(out_);
  }

 private:
  static std::string material(Color c) {
    const std::string rgb = num(c.r) + " " + num(c.g) + " " + num(c.b) + " 1";
    return "          <material><ambient>" + rgb + "</ambient><diffuse>" + rgb + "</diffuse></material>\n";
  }
  void model(const std::string& name, double x, double y, double z, double yaw, const std::string& geom, Color c,
             double laser_retro, int fiducial_id) {
    out_ += "    <model name=\"" + name + "\">\n      <static>true</static>\n";
    if (fiducial_id >= 0) out_ += "      <fuselab:fiducial id=\"" + std::to_string(fiducial_id) + "\"/>\n";
    out_ += "      <pose>" + num(x) + " " + num(y) + " " + num(z) + " 0 0 " + num(yaw) + "</pose>\n";
    out_ += "      <link name=\"link\">\n        <collision name=\"collision\">\n";
    if (laser_retro != 0.0) out_ += "          <laser_retro>" + num(laser_retro) + "</laser_retro>\n";
    out_ += "          <geometry>" + geom + "</geometry>\n        </collision>\n";
    out_ += "        <visual name=\"visual\">\n          <geometry>" + geom + "</geometry>\n" + material(c);
    out_ += "        </visual>\n      </link>\n    </model>\n";
  }
  std::string out_;
};

std::string rect_text(const Rect2& r) {
  return "x_min_m=" + num(r.x_min_m) + " x_max_m=" + num(r.x_max_m) + " y_min_m=" + num(r.y_min_m) +
         " y_max_m=" + num(r.y_max_m);
}

/// Four boundary walls whose inner faces are the rectangle `in`.
void boundary(SdfWriter& w, const Rect2& in, const WallStyle& s) {
  const double t = s.thickness_m;
  const double cx = (in.x_min_m + in.x_max_m) / 2, cy = (in.y_min_m + in.y_max_m) / 2;
  const double lx = in.x_max_m - in.x_min_m, ly = in.y_max_m - in.y_min_m;
  w.box("wall_west", in.x_min_m - t / 2, cy, 0, t, ly + 2 * t, s.height_m, kWallColor);
  w.box("wall_east", in.x_max_m + t / 2, cy, 0, t, ly + 2 * t, s.height_m, kWallColor);
  w.box("wall_south", cx, in.y_min_m - t / 2, 0, lx, t, s.height_m, kWallColor);
  w.box("wall_north", cx, in.y_max_m + t / 2, 0, lx, t, s.height_m, kWallColor);
}

/// A ground plane comfortably larger than the walled area.
double ground_size(const Rect2& in) {
  return std::ceil(2 * std::max({std::abs(in.x_min_m), std::abs(in.x_max_m), std::abs(in.y_min_m), std::abs(in.y_max_m)}) + 10);
}

/// A solid block filling x in [x0, x1], y in [y0, y1].
void block(SdfWriter& w, const std::string& name, double x0, double x1, double y0, double y1, double h) {
  w.box(name, (x0 + x1) / 2, (y0 + y1) / 2, 0, x1 - x0, y1 - y0, h, kBlockColor);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Corridors.

CorridorsLayout corridors_layout(const CorridorsOptions& o) {
  require(!o.widths_m.empty(), "--widths", "needs at least one corridor width");
  for (double w : o.widths_m) require_positive(w, "--widths");
  require_positive(o.length_m, "--length");
  require_at_least(o.spacing_m, 2.5, "--spacing");
  require_at_least(o.start_depth_m, 4.0, "--start-depth");
  require_at_least(o.goal_depth_m, 4.0, "--goal-depth");
  check_goal_offset(o.goal_offset_m, o.goal_depth_m);
  check_fiducial_id(o.goal_fiducial_id);
  check_walls(o.walls);
  check_name(o.world_name);
  const std::size_t n = o.widths_m.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double solid = o.spacing_m - (o.widths_m[i] + o.widths_m[i + 1]) / 2;
    require(solid >= o.walls.thickness_m, "--spacing",
            "corridors " + std::to_string(i) + " and " + std::to_string(i + 1) + " (widths " + num(o.widths_m[i]) +
                ", " + num(o.widths_m[i + 1]) + ") leave " + num(solid) + " m of wall between them at spacing " +
                num(o.spacing_m) + " m; need at least the wall thickness " + num(o.walls.thickness_m) + " m");
  }

  CorridorsLayout L;
  double half = 0.0;  // half-height of the interior: the outermost corridor face plus one wall
  for (std::size_t i = 0; i < n; ++i) {
    CorridorInfo c;
    c.y_m = (static_cast<double>(i) - static_cast<double>(n - 1) / 2) * o.spacing_m;
    c.width_m = o.widths_m[i];
    c.x_begin_m = 0.0;
    c.x_end_m = o.length_m;
    half = std::max(half, std::abs(c.y_m) + c.width_m / 2);
    L.corridors.push_back(c);
  }
  half += o.walls.thickness_m;
  L.interior = {-o.start_depth_m, o.length_m + o.goal_depth_m, -half, half};
  L.start_area = {-o.start_depth_m, 0.0, -half, half};
  L.goal_area = {o.length_m, o.length_m + o.goal_depth_m, -half, half};
  L.middle_index = static_cast<int>(n / 2);
  L.goal_xy = {o.length_m + o.goal_offset_m, L.corridors[n / 2].y_m};
  L.goal_fiducial_id = o.goal_fiducial_id;
  return L;
}

std::string generate_corridors(const CorridorsOptions& o, CorridorsLayout* layout_out) {
  const CorridorsLayout L = corridors_layout(o);
  std::string c = "generator: corridors\n";
  for (std::size_t i = 0; i < L.corridors.size(); ++i) {
    const auto& k = L.corridors[i];
    c += "corridor " + std::to_string(i) + ": y_m=" + num(k.y_m) + " width_m=" + num(k.width_m) +
         " x_begin_m=" + num(k.x_begin_m) + " x_end_m=" + num(k.x_end_m) + "\n";
  }
  c += "interior: " + rect_text(L.interior) + "\n";
  c += "start_area: " + rect_text(L.start_area) + "\n";
  c += "goal_area: " + rect_text(L.goal_area) + "\n";
  c += "goal: x_m=" + num(L.goal_xy.x) + " y_m=" + num(L.goal_xy.y) + " fiducial_id=" + std::to_string(L.goal_fiducial_id) +
       " middle_corridor=" + std::to_string(L.middle_index) + "\n";

  SdfWriter w(o.world_name, c, ground_size(L.interior));
  boundary(w, L.interior, o.walls);
  // Solid blocks between the corridors (and between the outermost ones and the boundary walls).
  double y = L.interior.y_min_m;
  for (std::size_t i = 0; i <= L.corridors.size(); ++i) {
    const double top = i < L.corridors.size() ? L.corridors[i].y_m - L.corridors[i].width_m / 2 : L.interior.y_max_m;
    block(w, "block_" + std::to_string(i), 0.0, o.length_m, y, top, o.walls.height_m);
    if (i < L.corridors.size()) y = L.corridors[i].y_m + L.corridors[i].width_m / 2;
  }
  w.fiducial("goal_fiducial", L.goal_xy, L.goal_fiducial_id);
  if (layout_out) *layout_out = L;
  return w.finish();
}

// ---------------------------------------------------------------------------------------------
// Gap.

GapLayout gap_layout(const GapOptions& o) {
  require_positive(o.gap_width_m, "--gap-width");
  require_positive(o.gap_length_m, "--gap-length");
  require_positive(o.block_width_m, "--block-width");
  require_at_least(o.bypass_width_m, 2.5, "--bypass-width");
  require_at_least(o.start_depth_m, 4.0, "--start-depth");
  require_at_least(o.goal_depth_m, 4.0, "--goal-depth");
  check_goal_offset(o.goal_offset_m, o.goal_depth_m);
  check_fiducial_id(o.goal_fiducial_id);
  check_walls(o.walls);
  check_name(o.world_name);

  GapLayout L;
  const double hw = o.gap_width_m / 2;
  const double north = hw + o.block_width_m;  // block's north face
  L.mouth_xy = {0.0, 0.0};
  L.exit_xy = {o.gap_length_m, 0.0};
  L.gap_width_m = o.gap_width_m;
  L.block = {0.0, o.gap_length_m, -north, north};
  L.bypass = {0.0, o.gap_length_m, north, north + o.bypass_width_m};
  L.interior = {-o.start_depth_m, o.gap_length_m + o.goal_depth_m, -north, north + o.bypass_width_m};
  L.start_area = {-o.start_depth_m, 0.0, L.interior.y_min_m, L.interior.y_max_m};
  L.goal_area = {o.gap_length_m, L.interior.x_max_m, L.interior.y_min_m, L.interior.y_max_m};
  const double y_bypass = north + o.bypass_width_m / 2;
  L.bypass_waypoints = {{-1.0, y_bypass}, {o.gap_length_m + 1.0, y_bypass}};
  L.start_xy = {-o.start_depth_m / 2, 0.0};
  L.goal_xy = {o.gap_length_m + o.goal_offset_m, 0.0};
  L.goal_fiducial_id = o.goal_fiducial_id;
  return L;
}

std::string generate_gap(const GapOptions& o, GapLayout* layout_out) {
  const GapLayout L = gap_layout(o);
  std::string c = "generator: gap\n";
  c += "gap: mouth_x_m=" + num(L.mouth_xy.x) + " mouth_y_m=" + num(L.mouth_xy.y) + " exit_x_m=" + num(L.exit_xy.x) +
       " width_m=" + num(L.gap_width_m) + "\n";
  c += "block: " + rect_text(L.block) + "\n";
  c += "bypass: " + rect_text(L.bypass) + "\n";
  c += "bypass_waypoints:";
  for (const auto& p : L.bypass_waypoints) c += " (" + num(p.x) + ", " + num(p.y) + ")";
  c += "\n";
  c += "interior: " + rect_text(L.interior) + "\n";
  c += "start_area: " + rect_text(L.start_area) + "\n";
  c += "goal_area: " + rect_text(L.goal_area) + "\n";
  c += "start: x_m=" + num(L.start_xy.x) + " y_m=" + num(L.start_xy.y) + "\n";
  c += "goal: x_m=" + num(L.goal_xy.x) + " y_m=" + num(L.goal_xy.y) + " fiducial_id=" + std::to_string(L.goal_fiducial_id) + "\n";

  SdfWriter w(o.world_name, c, ground_size(L.interior));
  boundary(w, L.interior, o.walls);
  const double hw = L.gap_width_m / 2;
  block(w, "block_south", L.block.x_min_m, L.block.x_max_m, L.block.y_min_m, -hw, o.walls.height_m);
  block(w, "block_north", L.block.x_min_m, L.block.x_max_m, hw, L.block.y_max_m, o.walls.height_m);
  w.fiducial("goal_fiducial", L.goal_xy, L.goal_fiducial_id);
  if (layout_out) *layout_out = L;
  return w.finish();
}

// ---------------------------------------------------------------------------------------------
// Fork.

ForkLayout fork_layout(const ForkOptions& o) {
  require_positive(o.narrow_width_m, "--narrow-width");
  require_positive(o.narrow_length_m, "--narrow-length");
  require_positive(o.approach_width_m, "--approach-width");
  require(o.approach_width_m > o.narrow_width_m, "--approach-width",
          "must be wider than the direct corridor (" + num(o.narrow_width_m) + " m), got " + num(o.approach_width_m));
  require_at_least(o.detour_width_m, 1.5, "--detour-width");
  require_positive(o.block_width_m, "--block-width");
  require(o.narrow_width_m / 2 + o.block_width_m > o.approach_width_m / 2, "--block-width",
          "must reach north of the approach corridor's north wall (more than " +
              num(o.approach_width_m / 2 - o.narrow_width_m / 2) + " m), got " + num(o.block_width_m));
  require(std::isfinite(o.approach_length_m) && o.approach_length_m >= o.detour_width_m + 2.0, "--approach-length",
          "must be at least the detour's width + 2 m (" + num(o.detour_width_m + 2.0) + " m), got " + num(o.approach_length_m));
  require_at_least(o.goal_depth_m, 3.0, "--goal-depth");
  check_goal_offset(o.goal_offset_m, o.goal_depth_m);
  check_fiducial_id(o.goal_fiducial_id);
  check_walls(o.walls);
  check_name(o.world_name);

  ForkLayout L;
  const double hn = o.narrow_width_m / 2, ha = o.approach_width_m / 2, dw = o.detour_width_m;
  const double ln = o.narrow_length_m, x_west = -o.approach_length_m, x_east = ln + o.goal_depth_m;
  const double y_top = hn + o.block_width_m + dw;
  L.approach = {x_west, 0.0, -ha, ha};
  L.narrow = {0.0, ln, -hn, hn};
  L.detour_north = {-dw, 0.0, ha, y_top};
  L.detour_east = {-dw, ln, y_top - dw, y_top};
  L.block_middle = {0.0, ln, hn, y_top - dw};
  L.block_south = {0.0, ln, -ha, -hn};
  L.block_west = {x_west, -dw, ha, y_top};
  L.goal_area = {ln, x_east, -ha, y_top};
  L.interior = {x_west, x_east, -ha, y_top};
  L.start_xy = {x_west + 1.0, 0.0};
  L.fork_xy = {-dw / 2, 0.0};
  L.goal_xy = {ln + o.goal_offset_m, 0.0};
  L.goal_fiducial_id = o.goal_fiducial_id;
  // The teachers stop 0.6 m before the fiducial (an obstacle too): from the west on the axis, or
  // from the north above it.
  const double y_east = y_top - dw / 2;
  L.direct_waypoints = {L.fork_xy, {L.goal_xy.x - 0.6, 0.0}};
  L.detour_waypoints = {L.fork_xy, {-dw / 2, y_east}, {L.goal_xy.x, y_east}, {L.goal_xy.x, 0.6}};
  return L;
}

std::string generate_fork(const ForkOptions& o, ForkLayout* layout_out) {
  const ForkLayout L = fork_layout(o);
  auto points = [](const std::vector<Vec2>& ps) {
    std::string t;
    for (const auto& p : ps) t += " (" + num(p.x) + ", " + num(p.y) + ")";
    return t;
  };
  std::string c = "generator: fork\n";
  c += "approach: " + rect_text(L.approach) + "\n";
  c += "narrow: " + rect_text(L.narrow) + "\n";
  c += "detour_north: " + rect_text(L.detour_north) + "\n";
  c += "detour_east: " + rect_text(L.detour_east) + "\n";
  c += "block_middle: " + rect_text(L.block_middle) + "\n";
  c += "block_south: " + rect_text(L.block_south) + "\n";
  c += "block_west: " + rect_text(L.block_west) + "\n";
  c += "goal_area: " + rect_text(L.goal_area) + "\n";
  c += "interior: " + rect_text(L.interior) + "\n";
  c += "start: x_m=" + num(L.start_xy.x) + " y_m=" + num(L.start_xy.y) + "\n";
  c += "fork: x_m=" + num(L.fork_xy.x) + " y_m=" + num(L.fork_xy.y) + "\n";
  c += "direct_waypoints:" + points(L.direct_waypoints) + "\n";
  c += "detour_waypoints:" + points(L.detour_waypoints) + "\n";
  c += "goal: x_m=" + num(L.goal_xy.x) + " y_m=" + num(L.goal_xy.y) + " fiducial_id=" + std::to_string(L.goal_fiducial_id) + "\n";

  SdfWriter w(o.world_name, c, ground_size(L.interior));
  boundary(w, L.interior, o.walls);
  for (const auto& [name, r] : {std::pair<const char*, const Rect2&>{"block_middle", L.block_middle},
                                {"block_south", L.block_south},
                                {"block_west", L.block_west}})
    block(w, name, r.x_min_m, r.x_max_m, r.y_min_m, r.y_max_m, o.walls.height_m);
  w.fiducial("goal_fiducial", L.goal_xy, L.goal_fiducial_id);
  if (layout_out) *layout_out = L;
  return w.finish();
}

// ---------------------------------------------------------------------------------------------
// Arena.

double ArenaObstacle::bounding_radius_m() const {
  return is_box ? std::hypot(size_x_m, size_y_m) / 2 : radius_m;
}

ArenaLayout arena_layout(const ArenaOptions& o) {
  require_positive(o.size_m, "--size");
  require(o.obstacles >= 0 && o.obstacles <= 100000, "--obstacles", "must be in 0..100000, got " + std::to_string(o.obstacles));
  require_positive(o.box_min_m, "--box-min");
  require(std::isfinite(o.box_max_m) && o.box_max_m >= o.box_min_m, "--box-max", "must be >= --box-min, got " + num(o.box_max_m));
  require_positive(o.cylinder_min_m, "--cylinder-min");
  require(std::isfinite(o.cylinder_max_m) && o.cylinder_max_m >= o.cylinder_min_m, "--cylinder-max",
          "must be >= --cylinder-min, got " + num(o.cylinder_max_m));
  require(std::isfinite(o.clearance_m) && o.clearance_m >= 0, "--clearance", "must be a finite number >= 0, got " + num(o.clearance_m));
  require(std::isfinite(o.keep_clear_radius_m) && o.keep_clear_radius_m >= 0, "--keep-clear",
          "must be a finite number >= 0, got " + num(o.keep_clear_radius_m));
  check_walls(o.walls);
  check_name(o.world_name);

  ArenaLayout L;
  const double h = o.size_m / 2;
  L.interior = {-h, h, -h, h};
  Rng rng(o.seed);
  constexpr int kAttempts = 2000;  // position draws per obstacle before giving up
  for (int i = 0; i < o.obstacles; ++i) {
    ArenaObstacle ob;
    ob.is_box = rng.below(2) == 0;
    if (ob.is_box) {
      ob.size_x_m = rng.uniform(o.box_min_m, o.box_max_m);
      ob.size_y_m = rng.uniform(o.box_min_m, o.box_max_m);
      ob.yaw_rad = rng.uniform(-kPi, kPi);
    } else {
      ob.radius_m = rng.uniform(o.cylinder_min_m, o.cylinder_max_m);
    }
    const double r = ob.bounding_radius_m();
    const double lim = h - r - o.clearance_m;
    require(lim > 0, "--size", "arena of " + num(o.size_m) + " m is too small for its obstacles");
    bool placed = false;
    for (int a = 0; a < kAttempts && !placed; ++a) {
      const Vec2 p{rng.uniform(-lim, lim), rng.uniform(-lim, lim)};
      if (p.norm() < o.keep_clear_radius_m + r) continue;
      placed = std::none_of(L.obstacles.begin(), L.obstacles.end(), [&](const ArenaObstacle& q) {
        const double d = r + q.bounding_radius_m() + o.clearance_m;
        return (p - q.xy).squared_norm() < d * d;
      });
      if (placed) ob.xy = p;
    }
    require(placed, "--obstacles",
            "placed only " + std::to_string(i) + " of " + std::to_string(o.obstacles) + " obstacles in a " + num(o.size_m) +
                " m arena without overlaps; lower --obstacles, smaller sizes or a larger --size");
    L.obstacles.push_back(ob);
  }
  return L;
}

std::string generate_arena(const ArenaOptions& o, ArenaLayout* layout_out) {
  const ArenaLayout L = arena_layout(o);
  std::string c = "generator: arena\n";
  c += "interior: " + rect_text(L.interior) + "\n";
  c += "obstacles: " + std::to_string(L.obstacles.size()) + " seed=" + std::to_string(o.seed) + "\n";
  SdfWriter w(o.world_name, c, ground_size(L.interior));
  boundary(w, L.interior, o.walls);
  std::vector<SdfWriter::Part> parts;
  const double h = o.walls.height_m;
  for (std::size_t i = 0; i < L.obstacles.size(); ++i) {
    const auto& ob = L.obstacles[i];
    const std::string geom =
        ob.is_box ? "<box><size>" + num(ob.size_x_m) + " " + num(ob.size_y_m) + " " + num(h) + "</size></box>"
                  : "<cylinder><radius>" + num(ob.radius_m) + "</radius><length>" + num(h) + "</length></cylinder>";
    parts.push_back({"obstacle_" + std::to_string(i), ob.xy.x, ob.xy.y, h / 2, ob.is_box ? ob.yaw_rad : 0.0, geom});
  }
  if (!parts.empty()) w.compound("obstacles", parts, kObstacleColor);
  if (layout_out) *layout_out = L;
  return w.finish();
}

}  // namespace fuselab
