#include "experiment/paper_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>

#include "core/provenance.h"
#include "core/error.h"
#include "core/kill_point.h"
#include "core/files.h"
#include "core/format.h"
#include "experiment/figures.h"
#include "experiment/report.h"
#include "experiment/runner.h"
#include "learning/identifiability.h"

namespace fuselab {
namespace {

// The paper's Table 1 (Avoid fixed at 1).
const std::map<std::string, std::vector<double>> kPaper = {
    {"narrow", {7.8, 14.4, 8.4}}, {"medium", {3.8, 3.2, 3.3}}, {"wide", {0.4, 0.6, 0.4}},
    {"traverse", {195.5, 215.2, 195.6}}, {"avoid", {124.0, 131.9, 118.7}}};

}  // namespace

const std::map<std::string, std::vector<double>>& paper_table1() { return kPaper; }

namespace {

// "no estimate" for a weight that has none; " (at bound)" after a weight that reached the bound.
std::string weight_text(const std::optional<double>& x, bool at_bound = false) {
  return (x ? format_fixed(*x, 2) : "no estimate") + (at_bound ? " (at bound)" : "");
}

// Whether behavior `b` is in a unit's at_bound list.
bool listed(const nlohmann::json& at_bound, const std::string& b) {
  for (const auto& x : at_bound)
    if (x == b) return true;
  return false;
}
bool listed(const std::vector<std::string>& at_bound, const std::string& b) {
  return std::find(at_bound.begin(), at_bound.end(), b) != at_bound.end();
}

// One cell of report.md's identifiability table: every free weight's interval and drop, weak ones flagged.
std::string identifiability_cell(const nlohmann::json& id, const std::vector<std::string>& behaviors) {
  if (!id.is_object()) return "–";
  std::string cell;
  for (std::size_t b = 1; b < behaviors.size(); ++b) {
    const auto it = id.find(behaviors[b]);
    std::string t = behaviors[b] + " ";
    if (it == id.end() || !it->is_object()) {
      t += "–";
    } else {
      const auto& iv = it->at("interval");
      t += "[" + format_fixed(iv.at(0).get<double>(), 2) + ", " + format_fixed(iv.at(1).get<double>(), 2) + "], drop " +
           format_fixed(it->at("drop").get<double>(), 1) + (it->at("weak").get<bool>() ? " **weak**" : "");
    }
    cell += (cell.empty() ? "" : "; ") + t;
  }
  return cell;
}

// The mean of the numbers of a list (a repetition without an estimate is null); NaN when none.
double mean(const nlohmann::json& a) {
  double s = 0;
  int n = 0;
  for (const auto& v : a)
    if (v.is_number()) {
      s += v.get<double>();
      ++n;
    }
  return n ? s / n : std::nan("");
}

// `path` relative to `dir` when it lies inside it ("" when it does not), symbolic links resolved.
std::string inside(const std::filesystem::path& path, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "";
  std::error_code ec1, ec2;
  const fs::path p = fs::weakly_canonical(path, ec1), d = fs::weakly_canonical(dir, ec2);
  const fs::path rel = (ec1 ? path.lexically_normal() : p).lexically_relative(ec2 ? dir.lexically_normal() : d);
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..") return "";
  return rel.generic_string();
}

// The experiment file of each experiment of a manifest, from its provenance: every experiment lists
// its files in the same order (the experiment, its world, ...), so the one before its world's first
// entry after the previous experiment's is its experiment file ("" when that cannot be told).
std::vector<std::string> experiment_files(const RunManifest& man) {
  std::vector<std::string> out;
  const nlohmann::json& inputs = man.provenance.value("inputs", nlohmann::json::array());
  std::size_t at = 0;
  for (const auto& d : man.experiments) {
    std::string file;
    for (std::size_t i = at + 1; i < inputs.size(); ++i)
      if (inputs[i] == d.world && inputs[i - 1].is_string()) {
        file = inputs[i - 1].get<std::string>();
        at = i + 1;
        break;
      }
    out.push_back(file);
  }
  return out;
}

}  // namespace

std::string order_sentence(const std::vector<std::string>& names, const std::vector<double>& means) {
  // compared as printed, so that the signs agree with the numbers beside them
  std::vector<double> shown;
  for (double m : means) shown.push_back(std::round(m * 100.0) / 100.0);
  std::string list, equal_groups;
  bool decreasing = true, all_equal = names.size() > 1;
  std::size_t group = 0;  // the first demonstration of the current run of equal means
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) {
      const double a = shown[i - 1], b = shown[i];
      list += a > b ? " > " : a == b ? " = " : a < b ? " < " : " ? ";
      decreasing = decreasing && a > b;
      all_equal = all_equal && a == b;
      if (a != b) group = i;
    }
    list += names[i] + " " + format_fixed(means[i], 2);
    const bool group_ends = i + 1 == names.size() || !(shown[i] == shown[i + 1]);
    if (group_ends && i > group) {
      std::string members;
      for (std::size_t k = group; k <= i; ++k) members += (k == group ? "" : k == i ? " and " : ", ") + names[k];
      equal_groups += members + " equal, ";
    }
  }
  if (all_equal) return list + ": equal, the paper's order does NOT hold";
  return list + ": " + equal_groups + "the paper's order " + (decreasing ? "holds" : "does NOT hold");
}

std::string report_path(const std::string& path, const std::string& experiment_file) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.is_relative()) return p.lexically_normal().generic_string();
  if (const std::string r = inside(p, data_dir()); !r.empty()) return r;
  if (!experiment_file.empty()) {
    const fs::path dir = fs::path(experiment_file).parent_path();
    if (const std::string r = inside(p, dir); !r.empty()) return r;
  }
  return p.filename().string();
}

WorldLayout world_layout(const std::string& world_path) {
  WorldLayout l;
  std::string text;
  try {
    text = read_file(world_path);
  } catch (const InputError&) {
    return l;
  }
  const std::regex corridor(R"(corridor (\d+): y_m=(\S+) width_m=(\S+))"), gap(R"(gap: .*width_m=(\S+))");
  std::smatch m;
  std::string::const_iterator it = text.cbegin();
  while (std::regex_search(it, text.cend(), m, corridor)) {
    if (!l.corridor_width_m) l.corridor_width_m.emplace();
    l.corridor_width_m->push_back(std::stod(m[3]));
    it = m.suffix().first;
  }
  if (std::regex_search(text, m, gap)) l.gap_width_m = std::stod(m[1]);
  return l;
}

void finish_outputs(const std::string& dir, const std::vector<nlohmann::json>& manifests,
                    const std::vector<std::vector<nlohmann::json>>& units_per_dir, int jobs) {
  std::vector<RunManifest> mans;
  for (const auto& m : manifests) mans.push_back(RunManifest::from_json(m, "manifest.json"));
  std::vector<std::vector<UnitRecord>> units;
  for (const auto& us : units_per_dir) {
    units.emplace_back();
    for (const auto& u : us) units.back().push_back(UnitRecord::from_json(u, "unit file"));
  }
  finish_outputs(dir, mans, units, jobs);
}

void finish_outputs(const std::string& dir, const std::vector<RunManifest>& manifests,
                    const std::vector<std::vector<UnitRecord>>& units_per_dir, int jobs) {
  const RunManifest& man = manifests.front();
  const bool paper = man.paper();
  std::vector<ExperimentSummary> sums;
  for (const auto& d : man.experiments) {
    std::vector<UnitRecord> units;
    for (const auto& us : units_per_dir)
      for (const auto& u : us)
        if (u.experiment == d.name) units.push_back(u);
    sums.push_back(summarize(d, units));
  }
  std::vector<const ExperimentSummary*> ptrs;
  for (const auto& s : sums) ptrs.push_back(&s);
  write_file_atomic(dir + "/validation.csv", validation_csv(ptrs));
  kill_point("tables");  // tests of --resume: killed while the tables are written
  const std::string gen_csv = generalization_csv(ptrs);
  if (!gen_csv.empty()) write_file_atomic(dir + "/generalization.csv", gen_csv);
  // the descriptor's generalization settings of each experiment that has them
  std::map<std::string, GeneralizationSettings> gen;
  for (const auto& d : man.experiments)
    if (d.generalization) gen[d.name] = *d.generalization;

  // JSON: the paper's method on top, every method under by_method, success per method
  nlohmann::json j = nlohmann::json::object();
  nlohmann::json by_method = nlohmann::json::object();
  nlohmann::json success = nlohmann::json::object();
  nlohmann::json at_bound = nlohmann::json::object(), identifiability = nlohmann::json::object();
  const Method default_method = sums.front().experiment.default_method;
  for (const auto& s : sums) {
    const nlohmann::json w = s.weights(), ab = s.at_bound(), id = s.identifiability();
    const auto& methods = s.experiment.methods;
    const bool has_paper = std::find(methods.begin(), methods.end(), Method::kPaper) != methods.end();
    for (const auto& [name, per] : w.items()) {
      const Method method = parse_method(name);
      by_method[name][s.name()] = per;
      at_bound[name][s.name()] = ab[name];
      identifiability[name][s.name()] = id[name];
      if (method == Method::kPaper || (!has_paper && method == s.experiment.default_method)) j[s.name()] = per;
      nlohmann::json sj = s.success_count(method).to_json();
      nlohmann::json cells = nlohmann::json::object();
      for (const auto& d : s.experiment.demos)
        for (const auto& st : s.experiment.starts) {
          const SuccessCount c = s.cell_count(method, d, st);
          if (c.rows > 0) cells[d][st] = c.to_json();
        }
      sj["cells"] = cells;
      success[name][s.name()] = sj;
    }
  }
  nlohmann::json widths = nlohmann::json::object();
  for (const auto& d : man.experiments) {
    const WorldLayout& lay = d.layout;
    if (lay.corridor_width_m && d.demos.size() == lay.corridor_width_m->size())
      for (std::size_t i = 0; i < d.demos.size(); ++i) widths[d.demos[i]] = (*lay.corridor_width_m)[i];
    if (lay.gap_width_m) widths[d.name] = *lay.gap_width_m;
  }
  j["corridor_width_m"] = widths;
  j["default_method"] = method_name(default_method);
  j["by_method"] = by_method;
  j["at_bound"] = at_bound;
  j["identifiability"] = identifiability;
  j["validation_success"] = success;
  for (const auto& s : sums)
    if (gen.count(s.name())) j["generalization"][s.name()] = generalization_table_json(s, gen.at(s.name()));
  j["provenance"] = man.provenance;
  write_json(dir + (paper ? "/table1.json" : "/results.json"), j);

  // Markdown tables
  std::string md;
  md += paper ? "# Table 1: behavior weights learned through demonstration (avoid fixed at 1)\n\n"
              : "# Results: behavior weights learned through demonstration (reference fixed at 1)\n\n";
  for (const auto& s : sums) {
    const nlohmann::json w = s.weights(), ab = s.at_bound();
    const auto& behaviors = s.experiment.behaviors;
    for (const Method m : s.experiment.methods) {
      const std::string method = method_name(m);
      std::string free;
      for (std::size_t b = 1; b < behaviors.size(); ++b) free += (b > 1 ? (b + 1 == behaviors.size() ? " and " : ", ") : "") + behaviors[b];
      md += "## " + s.name() + ": " + free + (behaviors.size() == 2 ? " vs. " + behaviors[0] + " weight" : " vs. " + behaviors[0] + " weights") +
            ", method " + method + (m == s.experiment.default_method ? " (default)" : "") + "\n\n";
      md += "| demonstration | width (m) |";
      const int reps = static_cast<int>(w[method][s.experiment.demos[0]].size());
      for (int r = 0; r < reps; ++r) md += " Exp. " + std::to_string(r + 1) + " |";
      md += " mean |" + std::string(paper ? " paper Exp. 1 / 2 / 3 |" : "") + "\n|---|---|";
      for (int r = 0; r < reps + 1 + (paper ? 1 : 0); ++r) md += "---|";
      md += "\n";
      for (const auto& d : s.experiment.demos) {
        const std::string width = widths.contains(d) ? format_fixed(widths[d].get<double>(), 2)
                                  : widths.contains(s.name()) ? format_fixed(widths[s.name()].get<double>(), 2)
                                                              : "";
        md += "| " + d + " | " + width + " |";
        for (std::size_t rep = 0; rep < w[method][d].size(); ++rep) {
          const auto& v = w[method][d][rep];
          const nlohmann::json& bound = ab[method][d][rep];
          const std::string mark = behaviors.size() == 2 && listed(bound, behaviors[1]) ? " (at bound)" : "";
          if (v.is_number()) md += " " + format_fixed(v.get<double>(), 1) + mark + " |";
          else if (v.is_object()) {  // several free weights: each but the reference's
            std::string cell;
            for (std::size_t b = 1; b < behaviors.size(); ++b) {
              const auto& x = v[behaviors[b]];
              cell += (cell.empty() ? "" : ", ") + behaviors[b] + " " + (x.is_number() ? format_fixed(x.get<double>(), 2) : "no estimate") +
                      (listed(bound, behaviors[b]) ? " (at bound)" : "");
            }
            md += " " + cell + " |";
          } else {
            md += " no estimate" + mark + " |";
          }
        }
        md += behaviors.size() == 2 ? " " + format_fixed(mean(w[method][d]), 1) + " |" : " |";
        if (paper && kPaper.count(d)) {
          const auto& p = kPaper.at(d);
          md += " " + format_fixed(p[0], 1) + " / " + format_fixed(p[1], 1) + " / " + format_fixed(p[2], 1) + " |";
        } else if (paper) {
          md += " |";
        }
        md += "\n";
      }
      md += "\nValidation (" + method + "): " + format_fixed(100 * s.success_rate(m), 0) + " % of " +
            std::to_string(s.validation_rows(m)) + " runs as expected (" + s.success_count(m).text() +
            ", Wilson score interval).\n\n" + outcome_matrix_md(s, m) + "\n";
    }
    if (gen.count(s.name())) {
      const GeneralizationSettings& g = gen.at(s.name());
      md += "## " + s.name() + ": generalisation, method " + method_name(g.method) +
            " (traversed / runs per corridor width; ✓ as expected, ✗ not, ~ within " + format_fixed(g.band_m, 2) +
            " m below the demonstrated width: not judged)\n\n" + generalization_md(s, g) + "\nJudged runs as expected: " +
            generalization_count(s).text() + ".\n\n";
    }
  }
  write_file_atomic(dir + (paper ? "/table1.md" : "/results.md"), md);

  // report.md: what was run, the results, how they compare with the paper, what differs and why
  std::string r = paper ? "# FuseLab: the paper's experiments, reproduced\n\n" : "# FuseLab experiment report\n\n";
  r += "Learning by demonstration with forward models of schema-based behaviors: a scripted joystick teacher drives a "
       "simulated Pioneer 3-DX (Bullet physics, ray-cast SICK laser, sonar ring) while every behavior predicts its "
       "potential-field vector; learners infer the weights (reference behavior fixed at 1) that make the fused vector "
       "point where the teacher steered; the learned controller then drives alone from the validation starts.\n\n";
  r += std::string(paper ? "The paper reproduced here" : "The method comes from") +
       ": Adam Olenderski, Monica Nicolescu, Sushil Louis, \"Robot learning by demonstration using forward models of "
       "schema-based behaviors\", Proceedings of the 2nd International Conference on Informatics in Control, Automation "
       "and Robotics (ICINCO 2005), SciTePress, 2005.\n\n";
  r += "## What was run\n\n";
  const std::vector<std::string> exp_files = experiment_files(man);
  for (std::size_t k = 0; k < man.experiments.size(); ++k) {
    const ExperimentDescriptor& d = man.experiments[k];
    r += "- **" + d.name + "**: behaviors " + nlohmann::json(d.behaviors).dump() + ", demonstrations " +
         nlohmann::json(d.demos).dump() + " × " + std::to_string(d.repetitions) + " repetitions (different teacher seeds), "
         "methods " + nlohmann::json(method_names(d.methods)).dump() + ", validation starts " + nlohmann::json(d.starts).dump() + "; world `" +
         report_path(d.world, exp_files[k]) + "`.\n";
  }
  const nlohmann::json& prov = man.provenance;
  r += "\nProvenance: FuseLab " + prov.at("fuselab_version").get<std::string>() + ", commit " +
       prov.at("commit").get<std::string>() + ", inputs hash " + prov.at("inputs_hash").get<std::string>() +
       ".\n\n## Results\n\nThe tables and the outcome matrices are in `" + std::string(paper ? "table1.md" : "results.md") +
       "`; every validation run is a row of `validation.csv`; recordings are under `recordings/` and overhead snapshots "
       "(trajectory, laser scan, behavior vectors) under `snapshots/`.\n\n";
  r += "| experiment | method | validation success | successes, 95 % interval (Wilson) |\n|---|---|---|---|\n";
  for (const auto& s : sums)
    for (const Method m : s.experiment.methods)
      r += "| " + s.name() + " | " + method_name(m) + (m == s.experiment.default_method ? " (default)" : "") + " | " +
           format_fixed(100 * s.success_rate(m), 0) + " % of " + std::to_string(s.validation_rows(m)) + " | " + s.success_count(m).text() + " |\n";
  for (const auto& s : sums)
    if (gen.count(s.name()))
      r += "\nGeneralisation (" + s.name() + ", method " + method_name(gen.at(s.name()).method) +
           "): the learned controllers in generated corridors of every width, expected to traverse those at least as wide as "
           "the demonstrated one and refuse the narrower ones: " + generalization_count(s).text() +
           " of the judged runs as expected (the matrix is in `" + std::string(paper ? "table1.md" : "results.md") +
           "`, every run in `generalization.csv`).\n";
  // the figures, beside report.md (experiment/figures.h), each with what to look at
  const std::vector<ReportFigure> figures = report_figures(sums, paper ? kPaper : std::map<std::string, std::vector<double>>{});
  write_report_figures(dir, figures, jobs);
  if (!figures.empty()) {
    r += "\n## Figures\n\n";
    for (const auto& f : figures) r += "![" + f.title + "](" + f.file + ")\n\n" + f.look_at + "\n\n";
  }
  r += "\n## Closed-loop reproduction\n\nEach demonstration's default-method controller started every " +
       format_fixed(kReproductionEvery_s, 0) + " s of the recording from the teacher's pose and speed, for " + format_fixed(kReproductionHorizon_s, 0) +
       " s: a start succeeds when it gets at least " + format_fixed(100 * kReproductionShare, 0) +
       " % as far along the teacher's path as the teacher did, without a collision (docs/learning.md). Per repetition: the "
       "learned weights, and the starts that succeeded.\n\n";
  for (const auto& s : sums) {
    const auto& behaviors = s.experiment.behaviors;
    r += "| " + s.name() + ": demonstration (method) | per repetition: learned weights: starts reproduced |\n|---|---|\n";
    for (const auto& d : s.experiment.demos) {
      std::string cells;
      for (const auto& u : s.units) {
        if (u.demo != d || !u.reproduction) continue;
        const UnitRecord::Reproduction& rp = *u.reproduction;
        std::string w;
        for (std::size_t b = 1; b < behaviors.size(); ++b) {
          const auto& m = s.experiment.methods;
          const std::size_t k = static_cast<std::size_t>(std::find(m.begin(), m.end(), rp.method) - m.begin());
          const auto& weights = u.learned.at(k).weights;
          const auto x = weights.find(behaviors[b]);
          w += (w.empty() ? "" : ", ") + behaviors[b] + " " +
               weight_text(x == weights.end() ? std::nullopt : x->second, listed(u.learned.at(k).at_bound, behaviors[b]));
        }
        cells += (cells.empty() ? "" : "; ") + w + ": " + std::to_string(rp.successes) + "/" + std::to_string(rp.starts);
      }
      r += "| " + d + " (" + method_name(s.experiment.default_method) + ") | " + cells + " |\n";
    }
    r += "\n";
  }
  r += "\n## What each weight is known to\n\nPer repetition, every learned weight's interval: the range over which J (the "
       "angle objective of lsq and the knee) stays within the knee's fraction (`knee_fraction` of the "
       "experiment's learning settings, 10 % by default) of its drop along that weight's axis, every other weight held at its learned value, and J's drop along the axis (rad²); "
       "a drop under " + format_fixed(kWeakDrop_rad2, 0) + " rad² is **weak**: the demonstration barely constrains that weight "
       "(docs/learning.md). With two behaviors the axis is the same for every method.\n\n";
  for (const auto& s : sums) {
    const auto& behaviors = s.experiment.behaviors;
    const nlohmann::json id = s.identifiability();
    r += "| " + s.name() + ": demonstration | methods |";
    const int reps = s.experiment.demos.empty() ? 0 : static_cast<int>(id[method_name(s.experiment.methods[0])][s.experiment.demos[0]].size());
    for (int k = 0; k < reps; ++k) r += " Exp. " + std::to_string(k + 1) + " |";
    r += "\n|---|---|";
    for (int k = 0; k < reps; ++k) r += "---|";
    r += "\n";
    for (const auto& d : s.experiment.demos) {
      // consecutive methods with the same cells share a row
      std::vector<std::pair<std::string, std::string>> rows;
      for (const Method m : s.experiment.methods) {
        std::string cells;
        for (const auto& x : id[method_name(m)][d]) cells += " " + identifiability_cell(x, behaviors) + " |";
        if (!rows.empty() && rows.back().second == cells) rows.back().first += ", " + std::string(method_name(m));
        else rows.emplace_back(method_name(m), cells);
      }
      for (const auto& [ms, cells] : rows) r += "| " + d + " | " + ms + " |" + cells + "\n";
    }
    r += "\n";
  }
  r += "\n## Comparison with the paper\n\n";
  for (const auto& s : sums) {
    if (s.experiment.behaviors.size() != 2) continue;
    const nlohmann::json w = s.weights();
    for (const Method m : s.experiment.methods) {
      std::vector<double> means;
      for (const auto& d : s.experiment.demos) means.push_back(mean(w[method_name(m)][d]));
      r += "- " + s.name() + ", " + method_name(m) + ": mean " + s.experiment.behaviors[1] + " weight " +
           order_sentence(s.experiment.demos, means) + ".\n";
    }
  }
  r += "\nThe paper's exact values depend on its geometry, laser resolution and human teacher; what must carry over is "
       "the order of the weights and the validation outcomes. Magnitudes here differ because the corridors, the "
       "command mapping's constants and the teacher are FuseLab's (the paper gives none of them): with the paper's "
       "fields a centred robot in a corridor of clear width W needs a wander weight above "
       "w*(W) = 2(1/h − 1 + h/4)/h, h = W/2 (config/scenario1.yaml), and an attract weight above the corridor's avoid sum "
       "(≈129 for 1 m) to push through.\n\n";
  r += "## What differs and why\n\n";
  for (const auto& s : sums)
    for (const Method m : s.experiment.methods) {
      std::map<std::string, int> fails;
      for (const auto& u : s.units)
        for (const auto& v : u.validations)
          if (v.method == m && !v.success && v.expected)
            ++fails[u.demo + "-trained from " + v.start + ": expected " + v.expected->name() + ", observed " + v.observed.name()];
      if (fails.empty()) continue;
      r += "- " + s.name() + ", method " + method_name(m) + " failed:";
      for (const auto& [k, n] : fails) r += " " + k + " (×" + std::to_string(n) + ");";
      r += "\n";
    }
  r += "\nKnown causes, measured on these runs (docs/learning.md): the per-record ratio of the paper's rule is a ratio of "
       "two cross products and has a heavy tail, so its mean overshoots the median (records whose commanded direction "
       "is nearly parallel to the second behavior's vector give ratios up to the outlier bound); the angle objective of "
       "`lsq` has a knee at the weight below which the fused vector points backward, and beyond it falls slowly towards the "
       "bound when the teacher's steering is explained by the second behavior alone, so its global minimum can sit at the "
       "bound.\n\n## Pictures\n\n";
  for (const auto& s : sums)
    for (const auto& u : s.units) {
      const std::string stem = s.name() + "_" + u.demo + "_rep" + std::to_string(u.rep + 1);
      if (u.rep != 0) continue;
      r += "![" + stem + " demonstration](snapshots/" + stem + "_demo.png)\n\n";
    }
  write_file_atomic(dir + "/report.md", r);
}

}  // namespace fuselab
