#include "experiment/experiment.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "behaviors/behavior_factory.h"
#include "core/angles.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "core/yaml.h"

namespace fs = std::filesystem;

namespace fuselab {

std::optional<ValidationOutcome> ValidationStart::expected(const std::string& demo) const {
  for (const auto& [d, o] : expect)
    if (d == demo) return o;
  return std::nullopt;
}

double Generalization::demonstrated(const std::string& demo) const {
  for (const auto& [d, w] : demonstrated_width_m)
    if (d == demo) return w;
  return std::nan("");
}

std::vector<ValidationOutcome> ValidationStart::outcomes() const {
  switch (judge) {
    case Judge::kCorridor:
      return {OutcomeKind::kTraversed, OutcomeKind::kRefused};
    case Judge::kGoal:
      return {OutcomeKind::kReachedGoal, OutcomeKind::kStopped};
    case Judge::kVia:
      break;
  }
  std::vector<ValidationOutcome> all;
  for (const auto& r : via) all.push_back(ValidationOutcome::via(r.name));
  all.push_back(OutcomeKind::kReachedGoal);
  all.push_back(OutcomeKind::kStopped);
  return all;
}

std::vector<std::string> method_names(const std::vector<Method>& methods) {
  std::vector<std::string> names;
  for (const Method m : methods) names.push_back(method_name(m));
  return names;
}

const Demonstration* Experiment::find_demo(const std::string& n) const {
  for (const auto& d : demonstrations)
    if (d.name == n) return &d;
  return nullptr;
}

namespace {

std::vector<double> numbers(YamlMap& m, const std::string& key, std::size_t n, bool required) {
  std::vector<double> v;
  if (!m.has(key)) {
    m.node(key);
    if (required) throw m.error(key, "is required");
    return v;
  }
  m.get(key, v);
  if (v.size() != n) throw m.error(key, "expected a list of " + std::to_string(n) + " numbers");
  return v;
}

Pose2 pose(YamlMap& m, const std::string& key) {
  const auto v = numbers(m, key, 3, true);
  return Pose2{v[0], v[1], wrap_angle(deg_to_rad(v[2]))};
}

// A file named in the experiment: relative to the experiment's folder, else to the data folder.
std::string resolve(const std::string& exp_file, const std::string& name, YamlMap& m, const std::string& key) {
  const fs::path p(name);
  std::error_code ec;
  if (p.is_absolute()) {
    if (!fs::exists(p, ec)) throw m.error(key, "file not found: " + name);
    return name;
  }
  const fs::path beside = fs::path(exp_file).parent_path() / p;
  if (fs::exists(beside, ec)) return beside.string();
  const fs::path data = data_dir() / p;
  if (fs::exists(data, ec)) return data.string();
  throw m.error(key, "file not found: " + name + " (looked beside the experiment and in " + data_dir().string() + ")");
}

// [x_min, x_max, y_min, y_max] with min < max (`what` is the error's text when not).
Region region(YamlMap& m, const std::string& key, const std::string& what) {
  const auto b = numbers(m, key, 4, true);
  if (!(b[0] < b[1] && b[2] < b[3])) throw m.error(key, what);
  return Region{b[0], b[1], b[2], b[3]};
}

// [x_m, y_m, r_m] with r > 0.
Goal goal_disc(YamlMap& m) {
  const auto g = numbers(m, "goal", 3, true);
  if (!(g[2] > 0)) throw m.error("goal", "the radius must be > 0");
  return Goal{{g[0], g[1]}, g[2]};
}

bool has_demo(const std::vector<Demonstration>& demos, const std::string& name) {
  return std::any_of(demos.begin(), demos.end(), [&](const Demonstration& d) { return d.name == name; });
}

std::string join(const std::vector<ValidationOutcome>& outcomes) {
  std::string list;
  for (const auto& n : outcome_names(outcomes)) list += (list.empty() ? "" : ", ") + n;
  return list;
}

}  // namespace

std::vector<ViaRegion> ViaRegion::list_from_yaml(YamlMap& s, const std::string& path, const std::string& where) {
  if (!s.has("via")) {
    s.node("via");
    throw s.error("via", "is required for a via start (a map of region name: [x_min, x_max, y_min, y_max])");
  }
  const YAML::Node n = s.node("via");
  if (!n.IsMap() || n.size() == 0)
    throw s.error("via", "expected a non-empty map of region name: [x_min, x_max, y_min, y_max]");
  std::vector<ViaRegion> regions;
  for (const auto& kv : n) {
    const std::string name = kv.first.Scalar();
    const int line = yaml_line(kv.first);
    const std::string field = where + ".via." + name;
    const bool ok_name = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!ok_name)
      throw InputError(path, line, where + ".via: region name '" + name + "' may hold only a-z, 0-9 and '_'");
    for (const auto& r : regions)
      if (r.name == name) throw InputError(path, line, where + ".via: region '" + name + "' is defined twice");
    std::vector<double> b;
    try {
      b = kv.second.as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw InputError(path, yaml_line(kv.second), field + ": expected [x_min, x_max, y_min, y_max]");
    }
    if (b.size() != 4) throw InputError(path, yaml_line(kv.second), field + ": expected a list of 4 numbers");
    for (double v : b)
      if (!std::isfinite(v)) throw InputError(path, yaml_line(kv.second), field + ": the numbers must be finite");
    if (!(b[0] < b[1] && b[2] < b[3]))
      throw InputError(path, yaml_line(kv.second), field + ": empty region: expected [x_min, x_max, y_min, y_max] with min < max");
    const ViaRegion v{name, Region{b[0], b[1], b[2], b[3]}};
    for (const auto& r : regions)
      if (r.box.overlaps(v.box))
        throw InputError(path, yaml_line(kv.second), field + ": overlaps region '" + r.name + "' (the first region entered would be ambiguous)");
    regions.push_back(v);
  }
  return regions;
}

Demonstration Demonstration::from_yaml(const YAML::Node& n, const std::string& path, std::size_t index, const YAML::Node& teacher_node,
                                       const TeacherConfig& base_teacher, const std::vector<Demonstration>& earlier) {
  const std::string where = "demonstrations[" + std::to_string(index) + "]";
  YamlMap d(n, path, where);
  Demonstration demo;
  demo.line = d.line();
  d.get("name", demo.name);
  if (demo.name.empty()) throw d.error("name", "is required");
  if (has_demo(earlier, demo.name)) throw d.error("name", "demonstration '" + demo.name + "' is defined twice");
  demo.start = pose(d, "start");
  demo.route = Route::from_yaml(d.node("route"), path, where + ".route");
  demo.route.validate();
  // the teacher: the experiment's, with this demonstration's keys on top
  YAML::Node merged = YAML::Clone(teacher_node && teacher_node.IsMap() ? teacher_node : YAML::Node(YAML::NodeType::Map));
  if (YAML::Node t = d.node("teacher")) {
    if (!t.IsMap()) throw d.error("teacher", "expected a map of teacher settings");
    for (const auto& kv : t) {
      if (kv.first.Scalar() == "style" && merged["style"] && kv.second.IsMap()) {
        for (const auto& st : kv.second) merged["style"][st.first.Scalar()] = st.second;
      } else {
        merged[kv.first.Scalar()] = kv.second;
      }
    }
    demo.teacher = TeacherConfig::from_yaml(merged, path, where + ".teacher");
  } else {
    demo.teacher = base_teacher;
  }
  demo.teacher.validate();
  d.get("max_duration_s", demo.max_duration_s, 1.0, 1e6);
  d.finish();
  return demo;
}

ValidationStart ValidationStart::from_yaml(const YAML::Node& n, const std::string& path, std::size_t index,
                                           const std::vector<Demonstration>& demos) {
  const std::string where = "validation.starts[" + std::to_string(index) + "]";
  YamlMap s(n, path, where);
  ValidationStart vs;
  vs.line = s.line();
  s.get("name", vs.name);
  if (vs.name.empty()) throw s.error("name", "is required");
  vs.start = pose(s, "start");
  std::string judge = "corridor";
  s.get("judge", judge);
  if (judge == "corridor") {
    vs.judge = Judge::kCorridor;
    vs.exit = region(s, "exit", "expected [x_min, x_max, y_min, y_max] with min < max");
    if (s.has("back_out")) {
      vs.back_out = region(s, "back_out", "expected [x_min, x_max, y_min, y_max] with min < max");
    } else {
      s.node("back_out");
    }
  } else if (judge == "goal") {
    vs.judge = Judge::kGoal;
    vs.goal = goal_disc(s);
  } else if (judge == "via") {
    vs.judge = Judge::kVia;
    vs.via = ViaRegion::list_from_yaml(s, path, where);
    if (!s.has("goal")) throw s.error("goal", "is required for a via start (the goal the ways lead to: [x_m, y_m, r_m])");
    vs.goal = goal_disc(s);
  } else {
    throw s.error("judge", "expected corridor, goal or via, got '" + judge + "'");
  }
  if (YAML::Node ex = s.node("expect")) {
    if (!ex.IsMap()) throw s.error("expect", "expected a map of demonstration name: outcome");
    const std::vector<ValidationOutcome> outcomes = vs.outcomes();
    for (const auto& kv : ex) {
      const std::string dn = kv.first.Scalar(), out = kv.second.Scalar();
      if (!has_demo(demos, dn)) throw InputError(path, yaml_line(kv.first), where + ".expect: no demonstration named '" + dn + "'");
      const std::optional<ValidationOutcome> o = ValidationOutcome::parse(out);
      if (!o || std::find(outcomes.begin(), outcomes.end(), *o) == outcomes.end()) {
        if (vs.judge != Judge::kVia)
          throw InputError(path, yaml_line(kv.second),
                           where + ".expect." + dn + ": '" + out + "' is not an outcome of a " + judge + " start (" + join(outcomes) + ")");
        const bool unknown_region = out.rfind("via_", 0) == 0;
        throw InputError(path, yaml_line(kv.second),
                         where + ".expect." + dn + ": '" + out + "' is not an outcome of this via start" +
                             (unknown_region ? " (no region named '" + out.substr(4) + "')" : "") + " (" + join(outcomes) + ")");
      }
      vs.expect.emplace_back(dn, *o);
    }
  }
  s.finish();
  return vs;
}

Generalization Generalization::from_yaml(const YAML::Node& n, const std::string& path, const std::vector<Demonstration>& demos) {
  YamlMap g(n, path, "generalization");
  Generalization gen;
  gen.enabled = true;
  gen.line = g.line();
  if (g.has("widths_m")) {
    g.get("widths_m", gen.widths_m);
    if (gen.widths_m.empty()) throw g.error("widths_m", "expected a non-empty list of clear widths (m)");
    for (double w : gen.widths_m)
      if (!(w > 0.0 && w <= 20.0)) throw g.error("widths_m", "every width must be in (0, 20] m, got " + format_double(w));
  } else {
    (void)g.node("widths_m");
    for (int i = 6; i <= 24; ++i) gen.widths_m.push_back(i / 10.0);
  }
  g.get("band_m", gen.band_m, 0.0, 10.0);
  g.get("clearance_m", gen.clearance_m, 0.0, 1.0);
  YAML::Node dw = g.node("demonstrated_width_m");
  if (!dw || !dw.IsMap()) throw g.error("demonstrated_width_m", "is required: a map of demonstration name: its corridor's clear width (m)");
  for (const auto& kv : dw) {
    const std::string dn = kv.first.Scalar();
    if (!has_demo(demos, dn)) throw InputError(path, yaml_line(kv.first), "generalization.demonstrated_width_m: unknown demonstration '" + dn + "'");
    double w = 0.0;
    if (!parse_double(kv.second.Scalar(), w) || !(w > 0.0))
      throw InputError(path, yaml_line(kv.second), "generalization.demonstrated_width_m." + dn + ": expected a width > 0 (m)");
    gen.demonstrated_width_m.emplace_back(dn, w);
  }
  for (const auto& d : demos)
    if (std::isnan(gen.demonstrated(d.name)))
      throw g.error("demonstrated_width_m", "demonstration '" + d.name + "' has no width");
  g.finish();
  return gen;
}

namespace {

// behaviors (the reference first, each known and listed once) and behavior_config (settings checked now).
void read_behaviors(YamlMap& m, const std::string& path, Experiment& e) {
  if (YAML::Node b = m.node("behaviors")) {
    e.behaviors_line = yaml_line(b);
    if (!b.IsSequence() || b.size() < 2) throw m.error("behaviors", "expected a list of at least two behavior names, the reference first");
    std::set<std::string> seen;
    for (const auto& n : b) {
      const std::string name = n.Scalar();
      if (!is_known_behavior(name)) {
        std::string known;
        for (const auto& k : known_behavior_names()) known += (known.empty() ? "" : ", ") + k;
        throw InputError(path, yaml_line(n), "behaviors: unknown behavior '" + name + "' (known: " + known + ")");
      }
      if (!seen.insert(name).second) throw InputError(path, yaml_line(n), "behaviors: '" + name + "' is listed twice");
      e.behaviors.push_back(name);
    }
  } else {
    throw m.error("behaviors", "is required (the reference behavior first)");
  }
  e.behavior_config = m.node("behavior_config");
  if (e.behavior_config && !e.behavior_config.IsNull()) {
    if (!e.behavior_config.IsMap()) throw m.error("behavior_config", "expected a map of behavior name: settings");
    for (const auto& kv : e.behavior_config) {
      const std::string n = kv.first.Scalar();
      if (std::find(e.behaviors.begin(), e.behaviors.end(), n) == e.behaviors.end())
        throw InputError(path, yaml_line(kv.first), "behavior_config: '" + n + "' is not one of the experiment's behaviors");
      make_behavior(n, kv.second, path);  // checks the settings now, with their lines
    }
  }
}

// methods (parsed here, once) and default_method (one of them); the pairwise methods need two behaviors.
void read_methods(YamlMap& m, const std::string& path, Experiment& e) {
  if (YAML::Node ms = m.node("methods")) {
    if (!ms.IsSequence() || ms.size() == 0) throw m.error("methods", "expected a list of paper, median, lsq, knee");
    e.methods.clear();
    for (const auto& n : ms) {
      try {
        e.methods.push_back(parse_method(n.Scalar(), "methods"));
      } catch (const InputError&) {
        throw InputError(path, yaml_line(n), "methods: unknown method '" + n.Scalar() + "' (paper, median, lsq, knee)");
      }
    }
  }
  std::string default_method = method_name(e.default_method);
  const bool named = m.node("default_method") ? true : false;
  m.get("default_method", default_method);
  // an experiment that names no default runs the default, after its own methods when they lack it
  // (appended, so that their validation seeds, which follow the method's index, stay as they were)
  if (!named && std::find(e.methods.begin(), e.methods.end(), kDefaultMethod) == e.methods.end())
    e.methods.push_back(kDefaultMethod);
  const auto d = std::find_if(e.methods.begin(), e.methods.end(), [&](Method x) { return default_method == method_name(x); });
  if (d == e.methods.end()) throw m.error("default_method", "'" + default_method + "' is not one of the experiment's methods");
  e.default_method = *d;
  if (e.behaviors.size() != 2)
    for (const Method meth : e.methods)
      if (meth != Method::kLsq && meth != Method::kKnee)
        throw m.error("methods", "the paper and median methods learn pairs; with " + std::to_string(e.behaviors.size()) +
                                     " behaviors use methods: [knee, lsq]");
}

// validation: the world (default: the demonstrations'), the duration, the starts.
void read_validation(YamlMap& m, const std::string& path, Experiment& e) {
  YamlMap v(m.node("validation"), path, "validation");
  std::string vw;
  v.get("world", vw);
  e.validation_world = vw.empty() ? e.world : resolve(path, vw, v, "world");
  v.get("max_duration_s", e.validation_duration_s, 1.0, 1e6);
  YAML::Node starts = v.node("starts");
  if (starts && !starts.IsSequence()) throw v.error("starts", "expected a list of validation starts");
  if (starts)
    for (std::size_t i = 0; i < starts.size(); ++i) e.validation.push_back(ValidationStart::from_yaml(starts[i], path, i, e.demonstrations));
  v.finish();
}

}  // namespace

Experiment load_experiment(const std::string& path) {
  Experiment e;
  e.file = path;
  const YAML::Node root = load_yaml_file(path);
  if (!root || root.IsNull()) throw InputError(path, 1, "empty experiment file");
  YamlMap m(root, path);
  m.get("name", e.name);
  m.get("description", e.description);
  std::string world;
  m.get("world", world);
  if (world.empty()) throw m.error("world", "is required (an SDF world)");
  e.world = resolve(path, world, m, "world");
  std::string rc;
  m.get("robot_config", rc);
  if (!rc.empty()) e.robot_config = resolve(path, rc, m, "robot_config");
  unsigned long long seed = e.seed;
  m.get("seed", seed);
  e.seed = seed;
  m.get("repetitions", e.repetitions, 1, 1000);
  read_behaviors(m, path, e);
  e.learning = LearnerConfig::from_yaml(m.node("learning"), path, "learning");
  e.learning.validate(path, yaml_line(root));
  read_methods(m, path, e);

  const YAML::Node teacher_node = m.node("teacher");
  const TeacherConfig base_teacher = TeacherConfig::from_yaml(teacher_node, path, "teacher");
  YAML::Node demos = m.node("demonstrations");
  if (!demos || !demos.IsSequence() || demos.size() == 0)
    throw m.error("demonstrations", "expected a list of demonstrations (name, start, route)");
  for (std::size_t i = 0; i < demos.size(); ++i)
    e.demonstrations.push_back(Demonstration::from_yaml(demos[i], path, i, teacher_node, base_teacher, e.demonstrations));

  read_validation(m, path, e);
  if (m.has("generalization")) {
    e.generalization = Generalization::from_yaml(m.node("generalization"), path, e.demonstrations);
  } else {
    (void)m.node("generalization");
  }
  m.finish();
  return e;
}

}  // namespace fuselab
