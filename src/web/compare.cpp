#include "web/compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "experiment/runner.h"
#include "plot/plot.h"
#include "web/teach.h"

namespace fuselab::web {

namespace fs = std::filesystem;

namespace {

struct Try {
  std::string teacher, demo;
  int number = 0;
  fs::path outcome;
};

// "<demo>-<n>" → (demo, n); n a positive number without leading zeros.
bool parse_try_name(const std::string& name, std::string& demo, int& n) {
  const auto dash = name.rfind('-');
  if (dash == std::string::npos || dash == 0 || dash + 1 >= name.size() || name.size() - dash > 10) return false;
  const std::string digits = name.substr(dash + 1);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits[0] == '0') return false;
  demo = name.substr(0, dash);
  n = std::stoi(digits);
  return true;
}

const plot::Rgb kMethodColors[] = {{210, 40, 40}, {40, 110, 220}, {40, 160, 60}, {235, 150, 30}, {140, 60, 170}, {60, 60, 60}};

}  // namespace

std::vector<TeacherRow> compare_tries(const std::string& dir) {
  std::vector<Try> tries;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("--compare", 0, dir + " is not a folder");
  for (const auto& t : fs::directory_iterator(dir, ec)) {
    if (!t.is_directory() || !valid_teacher(t.path().filename().string())) continue;
    for (const auto& d : fs::directory_iterator(t.path(), ec)) {
      Try x;
      if (!d.is_directory() || !parse_try_name(d.path().filename().string(), x.demo, x.number)) continue;
      if (!fs::exists(d.path() / "outcome.json", ec)) continue;
      x.teacher = t.path().filename().string();
      x.outcome = d.path() / "outcome.json";
      tries.push_back(x);
    }
  }
  if (tries.empty()) throw InputError("--compare", 0, "no try (TEACHER/DEMO-N/outcome.json) in " + dir);
  std::sort(tries.begin(), tries.end(), [](const Try& a, const Try& b) {
    return std::tie(a.teacher, a.demo, a.number) < std::tie(b.teacher, b.demo, b.number);
  });
  std::map<std::string, LoadedExperiment> experiments;
  std::vector<TeacherRow> rows;
  for (const Try& t : tries) {
    const std::string file = t.outcome.string();
    const nlohmann::json o = nlohmann::json::parse(read_file(t.outcome), nullptr, false);
    if (!o.is_object() || !o.contains("learned") || !o.contains("provenance") || !o["provenance"].contains("inputs") ||
        !o["provenance"]["inputs"].is_array() || o["provenance"]["inputs"].empty() || !o["provenance"]["inputs"][0].is_string() ||
        !o["provenance"].contains("seed") || !o["provenance"]["seed"].is_number_unsigned())
      throw InputError(file, 0, "not the outcome.json of a teach try (learned, provenance.inputs and provenance.seed)");
    const std::string experiment = resolve_data_path(o["provenance"]["inputs"][0].get<std::string>()).string();
    if (!experiments.count(experiment)) experiments.emplace(experiment, load_experiment_inputs(experiment));
    const LoadedExperiment& x = experiments.at(experiment);
    const Experiment& e = x.experiment;
    demonstration_index(e, t.demo, experiment);  // the demonstration must be the experiment's
    const std::uint64_t seed = o["provenance"]["seed"].get<std::uint64_t>();
    for (std::size_t m = 0; m < e.methods.size(); ++m) {
      const std::string method = method_name(e.methods[m]);
      std::vector<double> weights(e.behaviors.size(), std::numeric_limits<double>::quiet_NaN());
      if (o["learned"].contains(method) && o["learned"][method].contains("weights"))
        for (std::size_t b = 0; b < e.behaviors.size(); ++b) {
          const nlohmann::json& w = o["learned"][method]["weights"];
          if (w.contains(e.behaviors[b]) && w[e.behaviors[b]].is_number()) weights[b] = w[e.behaviors[b]].get<double>();
        }
      int successes = 0, runs = 0;
      for (std::size_t s = 0; s < e.validation.size(); ++s) {
        const ValidationResult v = run_unit_validation(x, t.demo, 0, seed, m * e.validation.size() + s, weights, false);
        if (!v.expected) continue;  // no expectation: not judged
        ++runs;
        successes += v.success;
      }
      std::set<std::string> at_bound;
      if (o["learned"].contains(method) && o["learned"][method].contains("at_bound") && o["learned"][method]["at_bound"].is_array())
        for (const auto& name : o["learned"][method]["at_bound"])
          if (name.is_string()) at_bound.insert(name.get<std::string>());
      for (std::size_t b = 0; b < e.behaviors.size(); ++b)
        rows.push_back({t.teacher, t.demo, t.number, method, e.behaviors[b], weights[b], successes, runs, at_bound.count(e.behaviors[b]) > 0});
    }
  }
  return rows;
}

std::string teachers_csv(const std::vector<TeacherRow>& rows) {
  std::string out = "teacher,demo,try,method,behavior,weight,validation_successes,validation_runs,at_bound\n";
  for (const auto& r : rows)
    out += r.teacher + "," + r.demo + "," + std::to_string(r.try_number) + "," + r.method + "," + r.behavior + "," +
           (std::isfinite(r.weight) ? format_double(r.weight) : "") + "," + std::to_string(r.validation_successes) + "," +
           std::to_string(r.validation_runs) + "," + (r.at_bound ? "1" : "0") + "\n";
  return out;
}

int run_compare(const std::string& dir) {
  const std::vector<TeacherRow> rows = compare_tries(dir);
  write_file_atomic(fs::path(dir) / "teachers.csv", teachers_csv(rows));
  // one panel per demonstration: x the tries (teacher and number), y the second behavior's weight
  std::vector<std::string> demos, methods;
  for (const auto& r : rows) {
    if (std::find(demos.begin(), demos.end(), r.demo) == demos.end()) demos.push_back(r.demo);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  plot::Figure fig;
  fig.columns = demos.size() <= 2 ? 1 : 2;
  for (const auto& demo : demos) {
    plot::Chart c;
    std::string second;
    std::vector<std::string> tries;
    std::map<std::string, plot::Points> points;
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (const auto& r : rows) {
      if (r.demo != demo) continue;
      const std::string name = r.teacher + " " + std::to_string(r.try_number);
      if (std::find(tries.begin(), tries.end(), name) == tries.end()) tries.push_back(name);
      // the first behavior is the reference (weight 1): the second is the one learned
      if (second.empty() && r.weight != 1.0) second = r.behavior;
      if (r.behavior != second || !std::isfinite(r.weight) || r.weight <= 0.0) continue;
      const auto mi = static_cast<std::size_t>(std::find(methods.begin(), methods.end(), r.method) - methods.begin());
      plot::Points& p = points[r.method];
      p.label = r.method;
      p.color = kMethodColors[mi % (sizeof kMethodColors / sizeof kMethodColors[0])];
      // methods side by side around the try's position
      p.x.push_back(static_cast<double>(tries.size() - 1) + 0.12 * (static_cast<double>(mi) - 0.5 * (methods.size() - 1.0)));
      p.y.push_back(r.weight);
      lo = std::min(lo, r.weight);
      hi = std::max(hi, r.weight);
    }
    if (points.empty()) continue;
    c.title = demo;
    c.x_label = "try (teacher and number)";
    c.y_label = second + " weight (" + rows.front().behavior + " = 1)";
    c.x_categories = tries;
    c.x_min = -0.5;
    c.x_max = static_cast<double>(tries.size()) - 0.5;
    c.log_y = true;
    c.y_min = std::pow(10.0, std::floor(std::log10(lo)));
    c.y_max = std::pow(10.0, std::ceil(std::log10(hi)));
    if (c.y_max <= c.y_min) c.y_max = c.y_min * 10.0;
    for (const auto& m : methods)
      if (points.count(m)) c.points.push_back(points[m]);
    fig.panels.push_back(c);
  }
  if (!fig.panels.empty()) plot::write_png(fs::path(dir) / "teachers.png", fig);
  std::cout << "fuselab: teach: " << rows.size() << " rows in " << (fs::path(dir) / "teachers.csv").string()
            << (fig.panels.empty() ? "" : " and teachers.png") << std::endl;
  return 0;
}

}  // namespace fuselab::web
