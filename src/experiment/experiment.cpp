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

std::string ValidationStart::expected(const std::string& demo) const {
  for (const auto& [d, o] : expect)
    if (d == demo) return o;
  return "";
}

double Generalization::demonstrated(const std::string& demo) const {
  for (const auto& [d, w] : demonstrated_width_m)
    if (d == demo) return w;
  return std::nan("");
}

std::vector<std::string> ValidationStart::outcome_names() const {
  switch (judge) {
    case Judge::kCorridor:
      return {"traversed", "refused"};
    case Judge::kGoal:
      return {"reached_goal", "stopped"};
    case Judge::kVia:
      break;
  }
  std::vector<std::string> names;
  for (const auto& r : via) names.push_back("via_" + r.name);
  names.push_back("reached_goal");
  names.push_back("stopped");
  return names;
}

const Demonstration* Experiment::find_demo(const std::string& n) const {
  for (const auto& d : demonstrations)
    if (d.name == n) return &d;
  return nullptr;
}

bool is_outcome_name(const std::string& s, Judge judge) {
  return judge == Judge::kCorridor ? (s == "traversed" || s == "refused") : (s == "reached_goal" || s == "stopped");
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

// validation.starts[i].via: a map of region name → [x_min, x_max, y_min, y_max], no two overlapping.
std::vector<ViaRegion> via_regions(YamlMap& s, const std::string& path, const std::string& where) {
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
    ViaRegion v{name, {b[0], b[1], b[2], b[3]}};
    for (const auto& r : regions)
      if (std::max(r.box[0], v.box[0]) < std::min(r.box[1], v.box[1]) && std::max(r.box[2], v.box[2]) < std::min(r.box[3], v.box[3]))
        throw InputError(path, yaml_line(kv.second), field + ": overlaps region '" + r.name + "' (the first region entered would be ambiguous)");
    regions.push_back(v);
  }
  return regions;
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
  e.learning = LearnerConfig::from_yaml(m.node("learning"), path, "learning");
  e.learning.validate(path, yaml_line(root));
  if (YAML::Node ms = m.node("methods")) {
    if (!ms.IsSequence() || ms.size() == 0) throw m.error("methods", "expected a list of paper, median, lsq, knee");
    e.methods.clear();
    for (const auto& n : ms) {
      try {
        parse_method(n.Scalar(), "methods");
      } catch (const InputError&) {
        throw InputError(path, yaml_line(n), "methods: unknown method '" + n.Scalar() + "' (paper, median, lsq, knee)");
      }
      e.methods.push_back(n.Scalar());
    }
  }
  m.get("default_method", e.default_method);
  if (std::find(e.methods.begin(), e.methods.end(), e.default_method) == e.methods.end())
    throw m.error("default_method", "'" + e.default_method + "' is not one of the experiment's methods");
  if (e.behaviors.size() != 2)
    for (const auto& meth : e.methods)
      if (meth != "lsq" && meth != "knee")
        throw m.error("methods", "the paper and median methods learn pairs; with " + std::to_string(e.behaviors.size()) +
                                     " behaviors use methods: [knee, lsq]");

  const YAML::Node teacher_node = m.node("teacher");
  const TeacherConfig base_teacher = TeacherConfig::from_yaml(teacher_node, path, "teacher");

  YAML::Node demos = m.node("demonstrations");
  if (!demos || !demos.IsSequence() || demos.size() == 0)
    throw m.error("demonstrations", "expected a list of demonstrations (name, start, route)");
  for (std::size_t i = 0; i < demos.size(); ++i) {
    const std::string where = "demonstrations[" + std::to_string(i) + "]";
    YamlMap d(demos[i], path, where);
    Demonstration demo;
    demo.line = d.line();
    d.get("name", demo.name);
    if (demo.name.empty()) throw d.error("name", "is required");
    if (e.find_demo(demo.name)) throw d.error("name", "demonstration '" + demo.name + "' is defined twice");
    demo.start = pose(d, "start");
    demo.route = Route::from_yaml(d.node("route"), path, where + ".route");
    demo.route.validate();
    // the teacher: the experiment's, with this demonstration's keys on top
    YAML::Node merged = YAML::Clone(teacher_node && teacher_node.IsMap() ? teacher_node : YAML::Node(YAML::NodeType::Map));
    if (YAML::Node t = d.node("teacher")) {
      if (!t.IsMap()) throw d.error("teacher", "expected a map of teacher settings");
      for (const auto& kv : t) {
        if (kv.first.Scalar() == "style" && merged["style"] && kv.second.IsMap()) {
          for (const auto& s : kv.second) merged["style"][s.first.Scalar()] = s.second;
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
    e.demonstrations.push_back(demo);
  }

  {
    YamlMap v(m.node("validation"), path, "validation");
    std::string vw;
    v.get("world", vw);
    e.validation_world = vw.empty() ? e.world : resolve(path, vw, v, "world");
    v.get("max_duration_s", e.validation_duration_s, 1.0, 1e6);
    YAML::Node starts = v.node("starts");
    if (starts && !starts.IsSequence()) throw v.error("starts", "expected a list of validation starts");
    if (starts)
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const std::string where = "validation.starts[" + std::to_string(i) + "]";
        YamlMap s(starts[i], path, where);
        ValidationStart vs;
        vs.line = s.line();
        s.get("name", vs.name);
        if (vs.name.empty()) throw s.error("name", "is required");
        vs.start = pose(s, "start");
        std::string judge = "corridor";
        s.get("judge", judge);
        if (judge == "corridor") {
          vs.judge = Judge::kCorridor;
          const auto x = numbers(s, "exit", 4, true);
          if (!(x[0] < x[1] && x[2] < x[3])) throw s.error("exit", "expected [x_min, x_max, y_min, y_max] with min < max");
          vs.exit = {x[0], x[1], x[2], x[3]};
          if (s.has("back_out")) {
            const auto b = numbers(s, "back_out", 4, true);
            if (!(b[0] < b[1] && b[2] < b[3])) throw s.error("back_out", "expected [x_min, x_max, y_min, y_max] with min < max");
            vs.back_out = {b[0], b[1], b[2], b[3]};
          } else {
            s.node("back_out");
          }
        } else if (judge == "goal") {
          vs.judge = Judge::kGoal;
          const auto g = numbers(s, "goal", 3, true);
          if (!(g[2] > 0)) throw s.error("goal", "the radius must be > 0");
          vs.goal = {g[0], g[1], g[2]};
        } else if (judge == "via") {
          vs.judge = Judge::kVia;
          vs.via = via_regions(s, path, where);
          if (!s.has("goal")) throw s.error("goal", "is required for a via start (the goal the ways lead to: [x_m, y_m, r_m])");
          const auto g = numbers(s, "goal", 3, true);
          if (!(g[2] > 0)) throw s.error("goal", "the radius must be > 0");
          vs.goal = {g[0], g[1], g[2]};
        } else {
          throw s.error("judge", "expected corridor, goal or via, got '" + judge + "'");
        }
        if (YAML::Node ex = s.node("expect")) {
          if (!ex.IsMap()) throw s.error("expect", "expected a map of demonstration name: outcome");
          for (const auto& kv : ex) {
            const std::string dn = kv.first.Scalar(), out = kv.second.Scalar();
            if (!e.find_demo(dn))
              throw InputError(path, yaml_line(kv.first), where + ".expect: no demonstration named '" + dn + "'");
            if (vs.judge != Judge::kVia && !is_outcome_name(out, vs.judge))
              throw InputError(path, yaml_line(kv.second), where + ".expect." + dn + ": '" + out + "' is not an outcome of a " +
                                                               judge + " start (" +
                                                               (vs.judge == Judge::kCorridor ? "traversed, refused" : "reached_goal, stopped") + ")");
            if (vs.judge == Judge::kVia) {
              const auto names = vs.outcome_names();
              if (std::find(names.begin(), names.end(), out) == names.end()) {
                std::string list;
                for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
                const bool unknown_region = out.rfind("via_", 0) == 0;
                throw InputError(path, yaml_line(kv.second),
                                 where + ".expect." + dn + ": '" + out + "' is not an outcome of this via start" +
                                     (unknown_region ? " (no region named '" + out.substr(4) + "')" : "") + " (" + list + ")");
              }
            }
            vs.expect.emplace_back(dn, out);
          }
        }
        s.finish();
        e.validation.push_back(vs);
      }
    v.finish();
  }
  if (m.has("generalization")) {
    YamlMap g(m.node("generalization"), path, "generalization");
    Generalization& gen = e.generalization;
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
      if (!e.find_demo(dn)) throw InputError(path, yaml_line(kv.first), "generalization.demonstrated_width_m: unknown demonstration '" + dn + "'");
      double w = 0.0;
      if (!parse_double(kv.second.Scalar(), w) || !(w > 0.0))
        throw InputError(path, yaml_line(kv.second), "generalization.demonstrated_width_m." + dn + ": expected a width > 0 (m)");
      gen.demonstrated_width_m.emplace_back(dn, w);
    }
    for (const auto& d : e.demonstrations)
      if (std::isnan(gen.demonstrated(d.name)))
        throw g.error("demonstrated_width_m", "demonstration '" + d.name + "' has no width");
    g.finish();
  } else {
    (void)m.node("generalization");
  }
  m.finish();
  return e;
}

}  // namespace fuselab
