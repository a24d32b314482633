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
  return {{"method", method_name(v.method)}, {"start", v.start}, {"expected", outcome_name(v.expected)},
          {"observed", v.observed.name()},   {"success", v.success}, {"weights", v.weights}, {"outcome", to_json(v.outcome, OutcomeEnd::kWithout)}};
}

ExperimentSummary summarize(const std::string& name, const std::vector<std::string>& behaviors,
                            const std::vector<std::string>& methods, const std::string& default_method,
                            const std::vector<std::string>& demos, const std::vector<std::string>& starts,
                            std::vector<nlohmann::json> units) {
  ExperimentSummary s{name, behaviors, methods, default_method, demos, starts, {}};
  auto demo_index = [&](const std::string& d) {
    return static_cast<int>(std::find(demos.begin(), demos.end(), d) - demos.begin());
  };
  std::sort(units.begin(), units.end(), [&](const nlohmann::json& a, const nlohmann::json& b) {
    const int da = demo_index(a["demo"]), db = demo_index(b["demo"]);
    return da != db ? da < db : a["rep"].get<int>() < b["rep"].get<int>();
  });
  std::set<std::pair<std::string, int>> seen;
  for (const auto& u : units)
    if (!seen.insert({u["demo"].get<std::string>(), u["rep"].get<int>()}).second)
      throw InputError(name, 0, "two results for demonstration " + u["demo"].get<std::string>() + " rep " +
                                    std::to_string(u["rep"].get<int>() + 1) + " (merging overlapping shards?)");
  s.units = std::move(units);
  return s;
}

nlohmann::json ExperimentSummary::weights() const {
  nlohmann::json w = nlohmann::json::object();
  for (std::size_t m = 0; m < methods.size(); ++m) {
    nlohmann::json per = nlohmann::json::object();
    for (const auto& d : demos) per[d] = nlohmann::json::array();
    for (const auto& u : units) {
      const auto& l = u["learned"][m];
      if (behaviors.size() == 2) per[u["demo"].get<std::string>()].push_back(l["weights"][behaviors[1]]);
      else per[u["demo"].get<std::string>()].push_back(l["weights"]);
    }
    w[methods[m]] = per;
  }
  return w;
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

SuccessCount ExperimentSummary::success_count(const std::string& method) const {
  SuccessCount c;
  for (const auto& u : units)
    for (const auto& v : u["validations"])
      if (v["method"] == method && !v["expected"].get<std::string>().empty()) {
        ++c.rows;
        c.successes += v["success"].get<bool>() ? 1 : 0;
      }
  return c;
}

SuccessCount ExperimentSummary::cell_count(const std::string& method, const std::string& demo, const std::string& start) const {
  SuccessCount c;
  for (const auto& u : units)
    if (u["demo"] == demo)
      for (const auto& v : u["validations"])
        if (v["method"] == method && v["start"] == start && !v["expected"].get<std::string>().empty()) {
          ++c.rows;
          c.successes += v["success"].get<bool>() ? 1 : 0;
        }
  return c;
}

int ExperimentSummary::validation_rows(const std::string& method) const { return success_count(method).rows; }

double ExperimentSummary::success_rate(const std::string& method) const { return success_count(method).rate(); }

std::string validation_csv(const std::vector<const ExperimentSummary*>& ss) {
  CsvWriter csv{"scenario", "demo", "rep", "method", "start", "expected", "observed", "success"};
  for (const auto* s : ss)
    for (const auto& u : s->units)
      for (const auto& v : u["validations"]) {
        csv.text(s->name).text(u["demo"].get<std::string>()).cell(u["rep"].get<int>() + 1);
        csv.text(v["method"].get<std::string>()).text(v["start"].get<std::string>());
        csv.text(v["expected"].get<std::string>()).text(v["observed"].get<std::string>()).cell(v["success"].get<bool>());
        csv.end_row();
      }
  return csv.str();
}

SuccessCount generalization_count(const ExperimentSummary& s) {
  SuccessCount c;
  for (const auto& u : s.units)
    if (u.contains("generalization"))
      for (const auto& g : u["generalization"])
        if (g["judged"].get<bool>()) {
          ++c.rows;
          c.successes += g["success"].get<bool>() ? 1 : 0;
        }
  return c;
}

std::string generalization_csv(const std::vector<const ExperimentSummary*>& ss) {
  CsvWriter csv{"scenario", "demo", "rep", "method", "width_m", "expected", "observed", "success", "judged"};
  for (const auto* s : ss)
    for (const auto& u : s->units)
      if (u.contains("generalization"))
        for (const auto& g : u["generalization"]) {
          csv.text(s->name).text(u["demo"].get<std::string>()).cell(u["rep"].get<int>() + 1);
          csv.text(g["method"].get<std::string>()).cell(g["width_m"].get<double>());
          csv.text(g["expected"].get<std::string>()).text(g["observed"].get<std::string>());
          csv.cell(g["success"].get<bool>()).cell(g["judged"].get<bool>());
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
    if (u.contains("generalization"))
      for (const auto& g : u["generalization"]) {
        GenCell& c = cells[u["demo"].get<std::string>()][g["width_m"].get<double>()];
        ++c.runs;
        c.traversed += g["observed"] == "traversed" ? 1 : 0;
        c.expected = g["expected"].get<std::string>();
        c.all_ok = c.all_ok && (!g["judged"].get<bool>() || g["success"].get<bool>());
      }
  return cells;
}
}  // namespace

nlohmann::json generalization_table_json(const ExperimentSummary& s, const nlohmann::json& descriptor) {
  nlohmann::json j = descriptor;
  j["success"] = generalization_count(s).to_json();
  nlohmann::json cells = nlohmann::json::object();
  for (const auto& [demo, per] : generalization_cells(s))
    for (const auto& [w, c] : per)
      cells[demo][format_double(w)] = {{"traversed", c.traversed}, {"runs", c.runs}, {"expected", c.expected}};
  j["cells"] = cells;
  return j;
}

std::string generalization_md(const ExperimentSummary& s, const nlohmann::json& descriptor) {
  const auto cells = generalization_cells(s);
  std::string md = "| trained on (width) \\ corridor width (m) |";
  const auto& widths = descriptor["widths_m"];
  for (const auto& w : widths) md += " " + format_double(w.get<double>()) + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < widths.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& d : s.demos) {
    const auto it = cells.find(d);
    if (it == cells.end()) continue;
    md += "| " + d + " (" + format_double(descriptor["demonstrated_width_m"][d].get<double>()) + ") |";
    for (const auto& w : widths) {
      const auto c = it->second.find(w.get<double>());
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

std::string outcome_matrix_md(const ExperimentSummary& s, const std::string& method) {
  std::string md = "| trained on \\ started in |";
  for (const auto& st : s.starts) md += " " + st + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < s.starts.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& d : s.demos) {
    md += "| " + d + " |";
    for (const auto& st : s.starts) {
      std::map<std::string, int> counts;
      std::string expected;
      for (const auto& u : s.units) {
        if (u["demo"] != d) continue;
        for (const auto& v : u["validations"])
          if (v["method"] == method && v["start"] == st) {
            ++counts[v["observed"].get<std::string>()];
            expected = v["expected"].get<std::string>();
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
