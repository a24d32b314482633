#pragma once
/// \file An experiment (config/*.yaml, schema in docs/experiments.md): a world, the behaviors in
/// order (the first is the reference, weight 1), demonstrations (a scripted teacher on a route) repeated
/// with different teacher seeds, the learners, and validation starts with the outcome each
/// demonstration's weights are expected to give there.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/pose2.h"
#include "core/yaml.h"
#include "demo/route.h"
#include "demo/scripted_teacher.h"
#include "experiment/region.h"
#include "experiment/validation_outcome.h"
#include "learning/learner_config.h"
#include "sim/simulation.h"

namespace fuselab {

/// How a validation start is judged (docs/experiments.md): corridor starts give traversed / refused, goal
/// starts reached_goal / stopped; via starts via_<region> (the first named region the robot was in,
/// then the goal), reached_goal (the goal without any named region), stopped (no goal).
enum class Judge { kCorridor, kGoal, kVia };

/// A named region of a via start: the robot went "via" it when it was inside (closed box).
struct ViaRegion {
  std::string name;  ///< [a-z0-9_]+, unique within the start
  Region box;        ///< min < max
  /// validation.starts[i].via (`s`'s key; `where` names the start): a map of region name →
  /// [x_min, x_max, y_min, y_max], no two overlapping.
  static std::vector<ViaRegion> list_from_yaml(YamlMap& s, const std::string& path, const std::string& where);
};

struct Demonstration {
  std::string name;
  Pose2 start;                    ///< (YAML start: [x_m, y_m, yaw_deg])
  Route route;
  TeacherConfig teacher;          ///< the experiment's teacher with this demonstration's overrides
  double max_duration_s = 180.0;  ///< the demonstration fails when the teacher has not arrived by then
  int line = 0;
  /// demonstrations[index]: `teacher_node` is the experiment's `teacher` (this demonstration's keys go
  /// on top of it), `base_teacher` what it gives; a name among `earlier` is an error.
  static Demonstration from_yaml(const YAML::Node& n, const std::string& path, std::size_t index, const YAML::Node& teacher_node,
                                 const TeacherConfig& base_teacher, const std::vector<Demonstration>& earlier);
};

struct ValidationStart {
  std::string name;
  Pose2 start;
  Judge judge = Judge::kCorridor;
  Region exit;                    ///< corridor: traversed once the robot is in it
  /// corridor: refused as soon as the robot is back in this region (it backed or turned out of the
  /// corridor's entrance); optional
  std::optional<Region> back_out;
  Goal goal{{0.0, 0.0}, 0.0};     ///< goal and via: reached once within the radius
  /// via: the named regions in the file's order; no two overlap (boxes that only touch may: a pose on
  /// the shared edge counts for the earlier one)
  std::vector<ViaRegion> via;
  std::vector<std::pair<std::string, ValidationOutcome>> expect;  ///< demonstration name → expected outcome
  int line = 0;
  /// The expected outcome for demonstration `demo` (nullopt when none is given).
  std::optional<ValidationOutcome> expected(const std::string& demo) const;
  /// Every outcome this start can give, in a fixed order: traversed, refused (corridor);
  /// reached_goal, stopped (goal); via_<region> for each region in order, reached_goal, stopped (via).
  std::vector<ValidationOutcome> outcomes() const;
  /// validation.starts[index]; expectations must name one of `demos`.
  static ValidationStart from_yaml(const YAML::Node& n, const std::string& path, std::size_t index,
                                   const std::vector<Demonstration>& demos);
};

/// Generalisation (beyond the paper): the default method's learned controllers driven in generated
/// single corridors of many widths (the corridors generator, started 0.6 m inside on the axis, the
/// corridor judge). Expected: traversed iff the width is at least the demonstrated one; widths in
/// [demonstrated − band_m, demonstrated) are run and reported but not judged (docs/learning.md).
struct Generalization {
  bool enabled = false;
  std::vector<double> widths_m;  ///< clear widths (default 0.6, 0.7, … 2.4 m)
  std::vector<std::pair<std::string, double>> demonstrated_width_m;  ///< demonstration → its corridor's width
  double band_m = 0.1;       ///< the ambiguity band below each demonstrated width (unit: m)
  double clearance_m = 0.05; ///< a width must exceed the robot's width + 2 × this (unit: m)
  int line = 0;
  /// The width the demonstration `demo` drove through (NaN when it is not listed).
  double demonstrated(const std::string& demo) const;
  /// The `generalization` section (enabled); every one of `demos` needs a width.
  static Generalization from_yaml(const YAML::Node& n, const std::string& path, const std::vector<Demonstration>& demos);
};

struct Experiment {
  std::string file;
  std::string name;
  std::string description;
  std::string world;          ///< resolved path of the demonstration world
  std::string validation_world;  ///< resolved path (the same world unless validation.world is given)
  std::string robot_config;   ///< resolved path ("" = the default)
  std::uint64_t seed = 1;
  int repetitions = 3;
  std::vector<std::string> behaviors;
  int behaviors_line = 0;  ///< the line of `behaviors` in the file
  YAML::Node behavior_config;  ///< map name → settings (may be null)
  LearnerConfig learning;
  std::vector<Method> methods{Method::kPaper, Method::kMedian, Method::kLsq, kDefaultMethod};
  Method default_method = kDefaultMethod;
  std::vector<Demonstration> demonstrations;
  double validation_duration_s = 60.0;
  std::vector<ValidationStart> validation;
  Generalization generalization;

  const Demonstration* find_demo(const std::string& name) const;
};

/// method_name of each.
std::vector<std::string> method_names(const std::vector<Method>& methods);

/// Reads and checks an experiment (strict schema: unknown keys, wrong types, out-of-range values,
/// missing files, unknown behaviors or methods, zero repetitions, expectations naming unknown
/// demonstrations or outcomes are errors with file, line and field).
Experiment load_experiment(const std::string& path);

}  // namespace fuselab
