#include "experiment/report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/csv.h"
#include "core/error.h"
#include "core/format.h"
#include "core/stats.h"
#include "sim/outcome_json.h"

namespace fuselab {

nlohmann::json unit_json(const std::string& experiment, const UnitResult& u) {
  nlohmann::json j;
  j["experiment"] = experiment;
  j["demo"] = u.demo.demo;
  j["rep"] = u.demo.rep;
  j["seed"] = u.demo.seed;
  j["arrived"] = u.demo.arrived;
  j["outcome"] = to_json(u.demo.outcome, OutcomeEnd::kWithout);
  if (u.demo.reproduction.method) {
    nlohmann::json starts = nlohmann::json::array();
    for (const auto& s : u.demo.reproduction.starts)
      starts.push_back({{"t_s", s.t_s}, {"teacher_progress_m", s.teacher_progress_m}, {"progress_m", s.progress_m},
                        {"collisions", s.collisions}, {"success", s.success}});
    j["reproduction"] = {{"method", method_name(*u.demo.reproduction.method)}, {"starts", starts},
                         {"successes", u.demo.reproduction.successes()}, {"every_s", kReproductionEvery_s},
                         {"horizon_s", kReproductionHorizon_s}, {"share", kReproductionShare}};
  }
  j["learned"] = nlohmann::json::array();
  for (const auto& l : u.demo.learned) j["learned"].push_back(learn_json(l));
  j["validations"] = nlohmann::json::array();
  for (const auto& v : u.validations) j["validations"].push_back(validation_json(v));
  if (!u.generalization.empty()) {
    j["generalization"] = nlohmann::json::array();
    for (const auto& g : u.generalization) j["generalization"].push_back(generalization_json(g));
  }
  return j;
}

nlohmann::json generalization_json(const GeneralizationResult& g) {
  return {{"width_m", g.width_m},
          {"method", method_name(g.method)},
          {"expected", outcome_name(g.expected)},
          {"observed", g.observed.name()},
          {"success", g.success},
          {"judged", g.expected.has_value()},
          {"weights", g.weights},
          {"outcome", to_json(g.outcome, OutcomeEnd::kWithout)}};
}

nlohmann::json validation_json(const ValidationResult& v) {
  nlohmann::json j = {{"method", method_name(v.method)}, {"start", v.start}, {"expected", outcome_name(v.expected)},
                      {"observed", v.observed.name()},   {"success", v.success}, {"weights", v.weights}, {"outcome", to_json(v.outcome, OutcomeEnd::kWithout)}};
  if (v.path_m) {
    j["path_m"] = nlohmann::json::array();
    for (const Vec2& p : *v.path_m) j["path_m"].push_back({p.x, p.y});
  }
  return j;
}

namespace {

// The parsers' errors: a missing or mistyped field is nlohmann's exception, an unknown method or
// outcome InputError; either becomes InputError naming the file.
template <typename F>
auto parsing(const std::string& file, const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, 0, std::string("not a FuseLab ") + what + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError(file, 0, std::string("not a FuseLab ") + what + ": " + e.message());
  }
}

Method method_of(const nlohmann::json& j) { return parse_method(j.get<std::string>(), "method"); }

ValidationOutcome outcome_of(const nlohmann::json& j) {
  const std::string name = j.get<std::string>();
  const auto o = ValidationOutcome::parse(name);
  if (!o) throw InputError("outcome", 0, "unknown outcome '" + name + "'");
  return *o;
}

// "" is no expectation (outcome_name).
std::optional<ValidationOutcome> expectation_of(const nlohmann::json& j) {
  if (j.get<std::string>().empty()) return std::nullopt;
  return outcome_of(j);
}

std::optional<double> number_or_none(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

nlohmann::json to_json(const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); }

}  // namespace

ExperimentDescriptor ExperimentDescriptor::from_json(const nlohmann::json& j, const std::string& file) {
  return parsing(file, "experiment descriptor", [&] {
    ExperimentDescriptor d;
    d.name = j.at("name").get<std::string>();
    d.behaviors = j.at("behaviors").get<std::vector<std::string>>();
    for (const auto& m : j.at("methods")) d.methods.push_back(method_of(m));
    d.default_method = method_of(j.at("default_method"));
    d.repetitions = j.at("repetitions").get<int>();
    d.world = j.at("world").get<std::string>();
    d.validation_world = j.at("validation_world").get<std::string>();
    d.demos = j.at("demos").get<std::vector<std::string>>();
    d.starts = j.at("starts").get<std::vector<std::string>>();
    const nlohmann::json& l = j.at("layout");
    if (!l.is_object()) throw InputError(file, 0, "not a FuseLab experiment descriptor: \"layout\" is not an object");
    if (l.contains("corridor_width_m")) d.layout.corridor_width_m = l.at("corridor_width_m").get<std::vector<double>>();
    if (l.contains("gap_width_m")) d.layout.gap_width_m = l.at("gap_width_m").get<double>();
    if (j.contains("generalization")) {
      const nlohmann::json& g = j.at("generalization");
      GeneralizationSettings s;
      s.method = method_of(g.at("method"));
      s.widths_m = g.at("widths_m").get<std::vector<double>>();
      s.band_m = g.at("band_m").get<double>();
      s.demonstrated_width_m = g.at("demonstrated_width_m").get<std::map<std::string, double>>();
      d.generalization = s;
    }
    return d;
  });
}

nlohmann::json to_json(const GeneralizationSettings& g) {
  nlohmann::json dw = nlohmann::json::object();
  for (const auto& [demo, w] : g.demonstrated_width_m) dw[demo] = w;
  return {{"method", method_name(g.method)}, {"widths_m", g.widths_m}, {"band_m", g.band_m}, {"demonstrated_width_m", dw}};
}

nlohmann::json to_json(const ExperimentDescriptor& e) {
  nlohmann::json d{{"name", e.name}, {"behaviors", e.behaviors}, {"methods", method_names(e.methods)}, {"default_method", method_name(e.default_method)},
                   {"repetitions", e.repetitions}, {"world", e.world}, {"validation_world", e.validation_world}};
  d["demos"] = e.demos;
  d["starts"] = e.starts;
  nlohmann::json l = nlohmann::json::object();
  if (e.layout.corridor_width_m) l["corridor_width_m"] = *e.layout.corridor_width_m;
  if (e.layout.gap_width_m) l["gap_width_m"] = *e.layout.gap_width_m;
  d["layout"] = l;
  if (e.generalization) d["generalization"] = to_json(*e.generalization);
  return d;
}

RunManifest RunManifest::from_json(const nlohmann::json& j, const std::string& file) {
  return parsing(file, "manifest", [&] {
    RunManifest m;
    m.kind = j.at("kind").get<std::string>();
    m.shard = j.at("shard").get<std::string>();
    for (const auto& d : j.at("experiments")) m.experiments.push_back(ExperimentDescriptor::from_json(d, file));
    m.provenance = j.at("provenance");
    if (!m.provenance.is_object()) throw InputError(file, 0, "not a FuseLab manifest: \"provenance\" is not an object");
    return m;
  });
}

nlohmann::json to_json(const RunManifest& m) {
  nlohmann::json j{{"kind", m.kind}, {"shard", m.shard}, {"experiments", nlohmann::json::array()}, {"provenance", m.provenance}};
  for (const auto& d : m.experiments) j["experiments"].push_back(to_json(d));
  return j;
}

UnitRecord UnitRecord::from_json(const nlohmann::json& j, const std::string& file) {
  return parsing(file, "unit file", [&] {
    UnitRecord u;
    u.experiment = j.at("experiment").get<std::string>();
    u.demo = j.at("demo").get<std::string>();
    u.rep = j.at("rep").get<int>();
    for (const auto& l : j.at("learned")) {
      Learned x;
      x.method = method_of(l.at("method"));
      for (const auto& [b, w] : l.at("weights").items()) x.weights[b] = number_or_none(w);
      if (l.contains("at_bound")) x.at_bound = l.at("at_bound").get<std::vector<std::string>>();
      if (l.contains("identifiability")) x.identifiability = l.at("identifiability");
      u.learned.push_back(std::move(x));
    }
    for (const auto& v : j.at("validations")) {
      Validation x;
      x.method = method_of(v.at("method"));
      x.start = v.at("start").get<std::string>();
      x.expected = expectation_of(v.at("expected"));
      x.observed = outcome_of(v.at("observed"));
      x.success = v.at("success").get<bool>();
      if (v.contains("path_m")) {
        x.path_m.emplace();
        for (const auto& p : v.at("path_m")) x.path_m->push_back(Vec2{p.at(0).get<double>(), p.at(1).get<double>()});
      }
      u.validations.push_back(std::move(x));
    }
    if (j.contains("generalization"))
      for (const auto& g : j.at("generalization")) {
        Generalization x;
        x.width_m = g.at("width_m").get<double>();
        x.method = method_of(g.at("method"));
        x.expected = expectation_of(g.at("expected"));
        x.observed = outcome_of(g.at("observed"));
        x.success = g.at("success").get<bool>();
        x.judged = g.at("judged").get<bool>();
        u.generalization.push_back(std::move(x));
      }
    if (j.contains("reproduction")) {
      const nlohmann::json& r = j.at("reproduction");
      u.reproduction = Reproduction{method_of(r.at("method")), r.at("successes").get<int>(), static_cast<int>(r.at("starts").size())};
    }
    return u;
  });
}

ExperimentSummary summarize(const ExperimentDescriptor& experiment, std::vector<UnitRecord> units) {
  ExperimentSummary s{experiment, {}};
  const auto& demos = experiment.demos;
  auto demo_index = [&](const std::string& d) {
    return static_cast<int>(std::find(demos.begin(), demos.end(), d) - demos.begin());
  };
  std::sort(units.begin(), units.end(), [&](const UnitRecord& a, const UnitRecord& b) {
    const int da = demo_index(a.demo), db = demo_index(b.demo);
    return da != db ? da < db : a.rep < b.rep;
  });
  std::set<std::pair<std::string, int>> seen;
  for (const auto& u : units)
    if (!seen.insert({u.demo, u.rep}).second)
      throw InputError(experiment.name, 0, "two results for demonstration " + u.demo + " rep " +
                                               std::to_string(u.rep + 1) + " (merging overlapping shards?)");
  s.units = std::move(units);
  return s;
}

namespace {
// method → demonstration → one value per unit (in unit order): value(unit, method index).
template <class Value>
nlohmann::json per_method_and_demo(const ExperimentSummary& s, Value value) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t m = 0; m < s.experiment.methods.size(); ++m) {
    nlohmann::json per = nlohmann::json::object();
    for (const auto& d : s.experiment.demos) per[d] = nlohmann::json::array();
    for (const auto& u : s.units) per[u.demo].push_back(value(u, m));
    j[method_name(s.experiment.methods[m])] = per;
  }
  return j;
}
}  // namespace

nlohmann::json ExperimentSummary::weights() const {
  const auto& behaviors = experiment.behaviors;
  return per_method_and_demo(*this, [&](const UnitRecord& u, std::size_t m) {
    const auto& l = u.learned.at(m).weights;
    if (behaviors.size() == 2) {
      const auto it = l.find(behaviors[1]);
      return it == l.end() ? nlohmann::json(nullptr) : to_json(it->second);
    }
    nlohmann::json all = nlohmann::json::object();
    for (const auto& [b, x] : l) all[b] = to_json(x);
    return all;
  });
}

nlohmann::json ExperimentSummary::at_bound() const {
  return per_method_and_demo(*this, [](const UnitRecord& u, std::size_t m) { return nlohmann::json(u.learned.at(m).at_bound); });
}

nlohmann::json ExperimentSummary::identifiability() const {
  return per_method_and_demo(*this, [](const UnitRecord& u, std::size_t m) { return nlohmann::json(u.learned.at(m).identifiability); });
}

nlohmann::json SuccessCount::to_json() const {
  const auto [lo, hi] = wilson_interval(successes, rows);
  return {{"successes", successes}, {"rows", rows}, {"rate", rate()}, {"wilson95", {lo, hi}}};
}

std::string SuccessCount::text() const {
  const auto [lo, hi] = wilson_interval(successes, rows);
  // whole percents rounded outwards, so that the printed interval contains the interval
  const int l = static_cast<int>(std::floor(100.0 * lo + 1e-9)), h = static_cast<int>(std::ceil(100.0 * hi - 1e-9));
  return std::to_string(successes) + "/" + std::to_string(rows) + ", 95 % CI " + std::to_string(l) + "–" + std::to_string(h) + " %";
}

SuccessCount ExperimentSummary::success_count(Method method) const {
  SuccessCount c;
  for (const auto& u : units)
    for (const auto& v : u.validations)
      if (v.method == method && v.expected) {
        ++c.rows;
        c.successes += v.success ? 1 : 0;
      }
  return c;
}

SuccessCount ExperimentSummary::cell_count(Method method, const std::string& demo, const std::string& start) const {
  SuccessCount c;
  for (const auto& u : units)
    if (u.demo == demo)
      for (const auto& v : u.validations)
        if (v.method == method && v.start == start && v.expected) {
          ++c.rows;
          c.successes += v.success ? 1 : 0;
        }
  return c;
}

int ExperimentSummary::validation_rows(Method method) const { return success_count(method).rows; }

double ExperimentSummary::success_rate(Method method) const { return success_count(method).rate(); }

std::string validation_csv(const std::vector<const ExperimentSummary*>& ss) {
  CsvWriter csv{"scenario", "demo", "rep", "method", "start", "expected", "observed", "success"};
  for (const auto* s : ss)
    for (const auto& u : s->units)
      for (const auto& v : u.validations) {
        csv.text(s->name()).text(u.demo).cell(u.rep + 1);
        csv.text(method_name(v.method)).text(v.start);
        csv.text(outcome_name(v.expected)).text(v.observed.name()).cell(v.success);
        csv.end_row();
      }
  return csv.str();
}

SuccessCount generalization_count(const ExperimentSummary& s) {
  SuccessCount c;
  for (const auto& u : s.units)
    for (const auto& g : u.generalization)
      if (g.judged) {
        ++c.rows;
        c.successes += g.success ? 1 : 0;
      }
  return c;
}

std::string generalization_csv(const std::vector<const ExperimentSummary*>& ss) {
  CsvWriter csv{"scenario", "demo", "rep", "method", "width_m", "expected", "observed", "success", "judged"};
  for (const auto* s : ss)
    for (const auto& u : s->units)
      for (const auto& g : u.generalization) {
        csv.text(s->name()).text(u.demo).cell(u.rep + 1);
        csv.text(method_name(g.method)).cell(g.width_m);
        csv.text(outcome_name(g.expected)).text(g.observed.name());
        csv.cell(g.success).cell(g.judged);
        csv.end_row();
      }
  return csv.rows() == 0 ? std::string() : csv.str();
}

namespace {
// Per demonstration and width: how many runs traversed, how many there were, what was expected.
struct GenCell {
  int traversed = 0, runs = 0;
  std::string expected;
  bool all_ok = true;
};
std::map<std::string, std::map<double, GenCell>> generalization_cells(const ExperimentSummary& s) {
  std::map<std::string, std::map<double, GenCell>> cells;
  for (const auto& u : s.units)
    for (const auto& g : u.generalization) {
      GenCell& c = cells[u.demo][g.width_m];
      ++c.runs;
      c.traversed += g.observed == OutcomeKind::kTraversed ? 1 : 0;
      c.expected = outcome_name(g.expected);
      c.all_ok = c.all_ok && (!g.judged || g.success);
    }
  return cells;
}
}  // namespace

nlohmann::json generalization_table_json(const ExperimentSummary& s, const GeneralizationSettings& g) {
  nlohmann::json j = to_json(g);
  j["success"] = generalization_count(s).to_json();
  nlohmann::json cells = nlohmann::json::object();
  for (const auto& [demo, per] : generalization_cells(s))
    for (const auto& [w, c] : per)
      cells[demo][format_double(w)] = {{"traversed", c.traversed}, {"runs", c.runs}, {"expected", c.expected}};
  j["cells"] = cells;
  return j;
}

std::string generalization_md(const ExperimentSummary& s, const GeneralizationSettings& g) {
  const auto cells = generalization_cells(s);
  std::string md = "| trained on (width) \\ corridor width (m) |";
  const auto& widths = g.widths_m;
  for (const double w : widths) md += " " + format_double(w) + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < widths.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& d : s.experiment.demos) {
    const auto it = cells.find(d);
    if (it == cells.end()) continue;
    md += "| " + d + " (" + format_double(g.demonstrated_width_m.at(d)) + ") |";
    for (const double w : widths) {
      const auto c = it->second.find(w);
      if (c == it->second.end()) {
        md += " |";
        continue;
      }
      const char* mark = c->second.expected.empty() ? "~" : c->second.all_ok ? "✓" : "✗";
      md += std::string(" ") + mark + std::to_string(c->second.traversed) + "/" + std::to_string(c->second.runs) + " |";
    }
    md += "\n";
  }
  return md;
}

std::string outcome_matrix_md(const ExperimentSummary& s, Method method) {
  const auto& starts = s.experiment.starts;
  std::string md = "| trained on \\ started in |";
  for (const auto& st : starts) md += " " + st + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < starts.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& d : s.experiment.demos) {
    md += "| " + d + " |";
    for (const auto& st : starts) {
      std::map<std::string, int> counts;
      std::string expected;
      for (const auto& u : s.units) {
        if (u.demo != d) continue;
        for (const auto& v : u.validations)
          if (v.method == method && v.start == st) {
            ++counts[v.observed.name()];
            expected = outcome_name(v.expected);
          }
      }
      std::string cell;
      for (const auto& [o, c] : counts) cell += (cell.empty() ? "" : ", ") + o + " ×" + std::to_string(c);
      if (!expected.empty()) cell += " (expected " + expected + ": " + s.cell_count(method, d, st).text() + ")";
      md += " " + cell + " |";
    }
    md += "\n";
  }
  return md;
}

}  // namespace fuselab
