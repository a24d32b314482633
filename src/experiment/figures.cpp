#include "experiment/figures.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/format.h"
#include "experiment/calibration.h"
#include "learning/learner_config.h"
#include "parallel/worker_pool.h"
#include "world/sdf_loader.h"

namespace fuselab {
namespace {

using plot::Chart;
using plot::Grid;
using plot::Rgb;

const Rgb kBlack{0, 0, 0}, kGreen{40, 160, 60}, kRed{210, 40, 40}, kAmber{235, 170, 40}, kGrey{170, 170, 170},
    kWall{120, 120, 120}, kLight{215, 215, 215};

Rgb method_color(Method m) {
  switch (m) {
    case Method::kPaper: return {230, 120, 20};
    case Method::kMedian: return {140, 70, 180};
    case Method::kLsq: return {110, 110, 110};
    case Method::kKnee: return {20, 100, 210};
  }
  return kBlack;
}

plot::Figure figure_of(std::vector<plot::Panel> panels, int columns) {
  plot::Figure f;
  f.width_px = kFigureWidth_px;
  f.height_px = kFigureHeight_px;
  f.char_height_px = kFigureCharHeight_px;
  f.columns = columns;
  f.panels = std::move(panels);
  return f;
}

// A log axis's range around the values: a factor 1.6 beyond the extremes, powers of ten kept in view.
void log_range(const std::vector<double>& ys, Chart& c) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double y : ys)
    if (y > 0 && std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!(hi > 0)) lo = 0.1, hi = 10;
  c.log_y = true;
  c.y_min = lo / 1.6;
  c.y_max = hi * 1.6;
}

// The free behavior (the second), when the experiment has exactly two.
bool is_pair(const ExperimentSummary& s) { return s.experiment.behaviors.size() == 2; }

// The learned weights of behaviors[1] of `method` per demonstration, one per repetition (no estimate
// and non-positive weights left out: they have no place on a log axis).
std::vector<std::vector<double>> weights_of(const ExperimentSummary& s, Method m) {
  std::vector<std::vector<double>> out;
  const auto& methods = s.experiment.methods;
  const std::size_t k = static_cast<std::size_t>(std::find(methods.begin(), methods.end(), m) - methods.begin());
  for (const auto& d : s.experiment.demos) {
    out.emplace_back();
    for (const auto& u : s.units) {
      if (u.demo != d || k >= u.learned.size()) continue;
      const auto it = u.learned[k].weights.find(s.experiment.behaviors[1]);
      if (it != u.learned[k].weights.end() && it->second && *it->second > 0) out.back().push_back(*it->second);
    }
  }
  return out;
}

// The method's offset along x inside a demonstration's slot, so that the methods stand side by side.
double slot_offset(std::size_t i, std::size_t n, double spread) {
  return n <= 1 ? 0.0 : spread * (static_cast<double>(i) / static_cast<double>(n - 1) - 0.5);
}

// The width of a demonstration's or start's passage, when the layout gives it (corridor per name, else
// the experiment's gap).
std::optional<double> width_of(const ExperimentDescriptor& d, const std::string& name) {
  if (d.layout.corridor_width_m && d.layout.corridor_width_m->size() == d.demos.size())
    for (std::size_t i = 0; i < d.demos.size(); ++i)
      if (d.demos[i] == name) return (*d.layout.corridor_width_m)[i];
  if (d.layout.gap_width_m) return *d.layout.gap_width_m;
  return std::nullopt;
}

// One method's learned weights as points: every repetition of the i-th demonstration at x_of(i); each
// weight also goes into `all` (the axis range).
template <class XOf>
plot::Points method_points(const ExperimentSummary& s, Method m, const XOf& x_of, std::vector<double>& all) {
  const ExperimentDescriptor& d = s.experiment;
  plot::Points p;
  p.label = std::string(method_name(m)) + (m == d.default_method ? " (default)" : "");
  p.color = method_color(m);
  const auto w = weights_of(s, m);
  for (std::size_t i = 0; i < w.size(); ++i)
    for (double y : w[i]) {
      p.x.push_back(x_of(i));
      p.y.push_back(y);
      all.push_back(y);
    }
  return p;
}

Chart weights_chart(const ExperimentSummary& s, const std::map<std::string, std::vector<double>>& paper) {
  Chart c;
  const auto& d = s.experiment;
  c.title = s.name() + ": learned " + d.behaviors[1] + " weight per demonstration";
  c.x_label = "demonstration (passage clear width)";
  c.y_label = d.behaviors[1] + " weight (" + d.behaviors[0] + " = 1)";
  c.x_min = -0.5;
  c.x_max = static_cast<double>(d.demos.size()) - 0.5;
  for (const auto& n : d.demos) {
    const auto w = width_of(d, n);
    c.x_categories.push_back(w ? n + " (" + format_fixed(*w, 2) + " m)" : n);
  }
  std::vector<double> all;
  const bool with_paper = std::any_of(d.demos.begin(), d.demos.end(), [&](const std::string& n) { return paper.count(n) > 0; });
  const std::size_t slots = d.methods.size() + (with_paper ? 1 : 0);
  for (std::size_t m = 0; m < d.methods.size(); ++m)
    c.points.push_back(method_points(
        s, d.methods[m], [&](std::size_t i) { return static_cast<double>(i) + slot_offset(m, slots, 0.7); }, all));
  if (with_paper) {
    plot::Points p;
    p.label = "the paper's Table 1";
    p.color = kBlack;
    for (std::size_t i = 0; i < d.demos.size(); ++i)
      if (paper.count(d.demos[i]))
        for (double y : paper.at(d.demos[i])) {
          p.x.push_back(static_cast<double>(i) + slot_offset(slots - 1, slots, 0.7));
          p.y.push_back(y);
          all.push_back(y);
        }
    c.points.push_back(std::move(p));
  }
  log_range(all, c);
  c.legend = plot::LegendAt::kOutsideRight;
  return c;
}

// w*(W) = 2(1/h − 1 + h/4)/h, h = W/2: the wander weight a centred robot needs in a corridor of clear
// width W with the paper's fields (config/scenario1.yaml).
double static_balance(double width_m) {
  const double h = width_m / 2;
  return 2 * (1 / h - 1 + h / 4) / h;
}

// The calibration's thresholds of one kind of passage, as (width, smallest weight that got through).
plot::Line threshold_line(Passage::Kind kind) {
  plot::Line l;
  l.label = "threshold (calibrated)";
  l.color = kBlack;
  l.width_px = 2.5;
  for (const auto& t : calibrated_thresholds())
    if (t.passage.kind == kind) {
      l.x.push_back(t.passage.width_m);
      l.y.push_back(t.hi);
    }
  return l;
}

// The corridor experiment's weights against the width of the corridor they were demonstrated in, the
// calibration's thresholds and the static balance, and the widths the validations start in.
Chart corridor_threshold_chart(const ExperimentSummary& s) {
  Chart c;
  const auto& d = s.experiment;
  c.title = s.name() + ": learned " + d.behaviors[1] + " weight against corridor width";
  c.x_label = "corridor clear width (m)";
  c.y_label = d.behaviors[1] + " weight (" + d.behaviors[0] + " = 1)";
  std::vector<double> all, widths;
  for (const auto& n : d.demos) widths.push_back(*width_of(d, n));
  c.x_min = std::max(0.3, *std::min_element(widths.begin(), widths.end()) - 0.25);
  c.x_max = *std::max_element(widths.begin(), widths.end()) + 0.35;
  plot::Line balance;
  balance.label = "static balance w*(W)";
  balance.color = kGrey;
  balance.dashed = true;
  for (int i = 0; i <= 60; ++i) {
    const double w = c.x_min + (c.x_max - c.x_min) * i / 60.0;
    if (static_balance(w) <= 0) continue;
    balance.x.push_back(w);
    balance.y.push_back(static_balance(w));
  }
  plot::Line threshold = threshold_line(Passage::Kind::kCorridor);
  plot::Points measured{"", threshold.x, threshold.y, kBlack, 5.0};
  for (std::size_t m = 0; m < d.methods.size(); ++m)
    c.points.push_back(method_points(
        s, d.methods[m], [&](std::size_t i) { return widths[i] + slot_offset(m, d.methods.size(), 0.12); }, all));
  for (double y : threshold.y) all.push_back(y);
  for (double w : widths) all.push_back(static_balance(w));
  log_range(all, c);
  // the validations' corridors: a weight above the threshold at a start's width gets through it
  for (const auto& st : d.starts)
    if (const auto w = width_of(d, st)) c.lines.push_back({"validation widths", {*w, *w}, {c.y_min, c.y_max}, kLight, 6.0, false});
  c.lines.push_back(balance);
  c.lines.push_back(threshold);
  c.points.push_back(measured);
  c.legend = plot::LegendAt::kOutsideRight;
  return c;
}

// The gap experiment's weights per demonstration against the calibration's threshold at its gap's
// width (log-linear between the calibrated gaps around it).
std::optional<Chart> gap_threshold_chart(const ExperimentSummary& s) {
  const auto& d = s.experiment;
  const double gap = *d.layout.gap_width_m;
  const plot::Line t = threshold_line(Passage::Kind::kGap);
  std::optional<double> at;
  for (std::size_t i = 0; i + 1 < t.x.size(); ++i)
    if (t.x[i] <= gap && gap <= t.x[i + 1]) {
      const double a = (gap - t.x[i]) / (t.x[i + 1] - t.x[i]);
      at = std::exp((1 - a) * std::log(t.y[i]) + a * std::log(t.y[i + 1]));
    }
  if (!at) return std::nullopt;
  Chart c = weights_chart(s, {});
  c.title = s.name() + ": learned " + d.behaviors[1] + " weight against the " + format_fixed(gap, 2) + " m gap's threshold";
  std::vector<double> all{*at};
  for (const auto& p : c.points) all.insert(all.end(), p.y.begin(), p.y.end());
  log_range(all, c);
  c.lines.push_back({"threshold at " + format_fixed(gap, 2) + " m", {c.x_min, c.x_max}, {*at, *at}, kBlack, 2.5, false});
  return c;
}

Grid validation_grid(const ExperimentSummary& s, Method m) {
  Grid g;
  const auto& d = s.experiment;
  g.title = std::string(method_name(m)) + (m == d.default_method ? " (default)" : "") + ": runs as expected / runs, and the expected outcome";
  g.x_label = "validation start";
  g.y_label = "demonstration";
  g.columns = d.starts;
  g.rows = d.demos;
  for (const auto& demo : d.demos) {
    g.cells.emplace_back();
    for (const auto& st : d.starts) {
      const SuccessCount n = s.cell_count(m, demo, st);
      std::string expected;
      for (const auto& u : s.units)
        if (u.demo == demo)
          for (const auto& v : u.validations)
            if (v.method == m && v.start == st && v.expected) expected = v.expected->name();
      plot::Cell cell;
      if (n.rows == 0) {
        cell = {"not judged", kLight, ""};
      } else {
        cell.text = std::to_string(n.successes) + "/" + std::to_string(n.rows);
        cell.note = expected;
        cell.fill = n.successes == n.rows ? kGreen : n.successes == 0 ? kRed : kAmber;
      }
      g.cells.back().push_back(cell);
    }
  }
  return g;
}

// The default method's validation paths of one demonstration over the world's outline.
Chart paths_chart(const ExperimentSummary& s, const std::string& demo, const std::vector<plot::Polygon>& outline, bool legend) {
  Chart c;
  const auto& d = s.experiment;
  c.title = "trained on " + demo + " (" + method_name(d.default_method) + ")";
  c.x_label = "x (m)";
  c.y_label = "y (m)";
  c.equal_scale = true;
  c.polygons = outline;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto grow = [&](double x, double y) { x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y); };
  for (const auto& p : outline)
    for (std::size_t i = 0; i < p.x.size(); ++i) grow(p.x[i], p.y[i]);
  plot::Points starts{"validation start", {}, {}, kBlack, 5.0};
  for (const auto& u : s.units) {
    if (u.demo != demo) continue;
    for (const auto& v : u.validations) {
      if (v.method != d.default_method || !v.path_m || v.path_m->empty()) continue;
      plot::Line l;
      l.label = !v.expected ? "no expectation" : v.success ? "as expected" : "not as expected";
      l.color = !v.expected ? kGrey : v.success ? kGreen : kRed;
      l.width_px = 2.5;
      for (const Vec2& q : *v.path_m) {
        l.x.push_back(q.x);
        l.y.push_back(q.y);
        grow(q.x, q.y);
      }
      starts.x.push_back(l.x.front());
      starts.y.push_back(l.y.front());
      c.lines.push_back(std::move(l));
    }
  }
  if (c.lines.empty()) return c;
  c.x_min = x0 - 0.5, c.x_max = x1 + 0.5, c.y_min = y0 - 0.5, c.y_max = y1 + 0.5;
  c.points.push_back(starts);
  c.legend = legend ? plot::LegendAt::kTopLeft : plot::LegendAt::kNone;
  return c;
}

}  // namespace

std::vector<plot::Polygon> world_outline(const std::string& world_path) {
  WorldDesc w;
  try {
    w = load_sdf_world(world_path);
  } catch (const InputError&) {
    return {};
  }
  return world_outline(w);
}

std::vector<plot::Polygon> world_outline(const WorldDesc& w) {
  std::vector<plot::Polygon> out;
  for (const auto& m : w.models) {
    if (m.is_ground()) continue;
    for (const auto& l : m.links)
      for (const auto& c : l.collisions) {
        const Eigen::Isometry3d X = m.X_WM * l.X_ML * c.X_LC;
        std::vector<Eigen::Vector3d> corners;
        if (c.geometry.type == GeometryType::kBox) {
          const Eigen::Vector3d h = 0.5 * c.geometry.box_size;
          corners = {{-h.x(), -h.y(), 0}, {h.x(), -h.y(), 0}, {h.x(), h.y(), 0}, {-h.x(), h.y(), 0}};
        } else if (c.geometry.type == GeometryType::kCylinder) {
          for (int k = 0; k < 24; ++k)
            corners.emplace_back(c.geometry.radius * std::cos(2 * kPi * k / 24), c.geometry.radius * std::sin(2 * kPi * k / 24), 0.0);
        } else {
          continue;
        }
        plot::Polygon p;
        p.fill = m.fiducial_id ? kGrey : kWall;
        for (const auto& q : corners) {
          const Eigen::Vector3d W = X * q;
          p.x.push_back(W.x());
          p.y.push_back(W.y());
        }
        out.push_back(std::move(p));
      }
  }
  return out;
}

std::vector<ReportFigure> report_figures(const std::vector<ExperimentSummary>& sums,
                                         const std::map<std::string, std::vector<double>>& paper) {
  std::vector<ReportFigure> out;
  std::vector<plot::Panel> weights, thresholds;
  for (const auto& s : sums) {
    if (!is_pair(s)) continue;
    weights.push_back(weights_chart(s, paper));
    const auto& lay = s.experiment.layout;
    if (lay.corridor_width_m && lay.corridor_width_m->size() == s.experiment.demos.size())
      thresholds.push_back(corridor_threshold_chart(s));
    else if (lay.gap_width_m)
      if (auto c = gap_threshold_chart(s)) thresholds.push_back(*c);
  }
  if (!weights.empty())
    out.push_back({"weights.png", "learned weights per demonstration, every method and repetition",
                   std::string("Each disc is one repetition's learned weight (log scale)") +
                       (paper.empty() ? "" : "; the black discs are the paper's Table 1 values") +
                       ": look at the order across demonstrations (narrower passage, larger weight) rather than the magnitudes.",
                   figure_of(std::move(weights), 1)});
  if (!thresholds.empty())
    out.push_back({"thresholds.png", "learned weights against the controller's closed-loop thresholds",
                   "A weight above the black line (the controller's closed-loop threshold, measured by `fuselab calibrate`; below, the gap's "
                   "interpolated to its width) at a validation corridor's width (light bars) gets the controller through that "
                   "corridor, one below refuses it: each demonstration's weights should sit above the line at its own width and "
                   "every wider one, below it at the narrower ones.",
                   figure_of(std::move(thresholds), 1)});
  for (const auto& s : sums) {
    if (s.experiment.starts.empty() || s.experiment.demos.empty()) continue;  // no validation: no matrix
    std::vector<plot::Panel> grids;
    for (const Method m : s.experiment.methods) grids.push_back(validation_grid(s, m));
    out.push_back({"validation_" + s.name() + ".png", s.name() + ": validation matrix of every method",
                   "Green: every run of the cell gave the expected outcome, red: none did, amber: some did; the cell names the "
                   "expected outcome and counts the runs as expected / runs (all repetitions).",
                   figure_of(std::move(grids), 2)});
  }
  for (const auto& s : sums) {
    const std::vector<plot::Polygon> outline = world_outline(s.experiment.validation_world);
    std::vector<plot::Panel> panels;
    for (const auto& demo : s.experiment.demos) {
      Chart c = paths_chart(s, demo, outline, panels.empty());
      if (!c.lines.empty()) panels.push_back(std::move(c));
    }
    if (panels.empty()) continue;
    // counted before the call: its arguments' order of evaluation is the compiler's (GCC and Clang differ)
    const int columns = panels.size() <= 2 ? 1 : 2;
    out.push_back({"paths_" + s.name() + ".png", s.name() + ": the default method's validation paths",
                   std::string("Every validation run of the default method (") + method_name(s.experiment.default_method) +
                       ", all repetitions) from its start (black disc) over the world's walls: green as expected, red not; "
                       "look where the red paths stop or turn back.",
                   figure_of(std::move(panels), columns)});
  }
  return out;
}

void write_report_figures(const std::string& dir, const std::vector<ReportFigure>& figures, int jobs) {
  // PLplot draws in one thread of a process: several figures at once need several processes
  const int processes = std::clamp(jobs, 1, std::max(1, static_cast<int>(figures.size())));
  run_in_processes(figures.size(), processes, [&](std::size_t i, const StopQuery&) {
    plot::write_png(dir + "/" + figures[i].file, figures[i].figure);
    return true;
  }).throw_if_failed();
}

}  // namespace fuselab
