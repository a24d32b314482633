#include "experiment/outcome_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/format.h"

namespace fuselab {

std::vector<double> MapAxis::values() const {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    if (i == 0) {
      v.push_back(lo);
    } else if (i == n - 1) {
      v.push_back(hi);
    } else if (log) {
      const double a = std::log10(lo), b = std::log10(hi);
      v.push_back(std::pow(10.0, a + (b - a) * i / (n - 1)));
    } else {
      v.push_back(lo + (hi - lo) * i / (n - 1));
    }
  }
  return v;
}

std::vector<MapAxis> parse_weights_grid(const std::string& text, bool log, const std::vector<std::string>& behaviors,
                                        const std::string& flag) {
  std::vector<MapAxis> axes;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError(flag, 0, "expected name=LO:HI:N, got '" + item + "'");
    MapAxis a;
    a.behavior = item.substr(0, eq);
    a.log = log;
    if (std::find(behaviors.begin(), behaviors.end(), a.behavior) == behaviors.end()) {
      std::string known;
      for (const auto& b : behaviors) known += (known.empty() ? "" : ", ") + b;
      throw InputError(flag, 0, "'" + a.behavior + "' is not a behavior of the experiment (" + known + ")");
    }
    for (const auto& b : axes)
      if (b.behavior == a.behavior) throw InputError(flag, 0, "'" + a.behavior + "' is given twice");
    std::vector<std::string> parts;
    std::stringstream ps(item.substr(eq + 1));
    std::string p;
    while (std::getline(ps, p, ':')) parts.push_back(p);
    if (parts.size() != 3) throw InputError(flag, 0, "expected " + a.behavior + "=LO:HI:N, got '" + item + "'");
    double n = 0;
    if (!parse_double(parts[0], a.lo) || !parse_double(parts[1], a.hi) || !parse_double(parts[2], n))
      throw InputError(flag, 0, "'" + item + "': LO, HI and N must be finite numbers");
    if (n != std::floor(n) || n < 1 || n > 1000) throw InputError(flag, 0, "'" + item + "': N must be a whole number in 1..1000");
    a.n = static_cast<int>(n);
    if (a.lo < 0) throw InputError(flag, 0, "'" + item + "': weights must be >= 0");
    if (a.lo > a.hi) throw InputError(flag, 0, "'" + item + "': LO must not exceed HI");
    if (a.lo == a.hi && a.n > 1) throw InputError(flag, 0, "'" + item + "': LO = HI gives one value; use N = 1");
    if (log && !(a.lo > 0)) throw InputError(flag, 0, "'" + item + "': a log-spaced grid needs LO > 0");
    axes.push_back(a);
  }
  if (axes.empty() || axes.size() > 2) throw InputError(flag, 0, "expected one or two axes name=LO:HI:N, comma-separated");
  return axes;
}

OutcomeMap outcome_map(const LoadedExperiment& x, const ValidationStart& start, const std::vector<MapAxis>& axes,
                       const std::vector<double>& fixed, std::uint64_t seed) {
  const auto& bs = x.experiment.behaviors;
  if (fixed.size() != bs.size()) throw InputError("--weights", 0, "expected one weight per behavior of the experiment");
  OutcomeMap map;
  map.start = start.name;
  map.outcomes = start.outcomes();
  map.behaviors = bs;
  map.axes = axes;
  map.seed = seed;
  std::vector<std::size_t> index;
  std::vector<std::vector<double>> values;
  for (const auto& a : axes) {
    index.push_back(static_cast<std::size_t>(std::find(bs.begin(), bs.end(), a.behavior) - bs.begin()));
    values.push_back(a.values());
  }
  const std::size_t n0 = values.at(0).size(), n1 = values.size() > 1 ? values[1].size() : 1;
  for (std::size_t j = 0; j < n1; ++j)
    for (std::size_t i = 0; i < n0; ++i) {
      OutcomeMapCell c;
      c.weights = fixed;
      c.weights[index[0]] = values[0][i];
      if (values.size() > 1) c.weights[index[1]] = values[1][j];
      const ValidationResult v = run_validation(x, start, c.weights, seed, false);
      c.observed = v.observed;
      c.outcome = v.outcome;
      map.cells.push_back(c);
    }
  return map;
}

std::string outcome_map_csv(const OutcomeMap& m) {
  std::vector<std::string> header = {"start", "seed"};
  header.insert(header.end(), m.behaviors.begin(), m.behaviors.end());
  for (const char* c : {"observed", "reached_goal", "stalled", "duration_s", "distance_m", "collisions", "final_x_m", "final_y_m"})
    header.push_back(c);
  CsvWriter csv(header);
  for (const auto& c : m.cells) {
    csv.text(m.start).cell(m.seed);
    for (double w : c.weights) csv.cell(w);
    const Outcome& o = c.outcome;
    csv.text(c.observed.name()).cell(o.reached_goal).cell(o.stalled).cell(o.duration_s).cell(o.distance_m).cell(o.collisions);
    csv.cell(o.final_pose.x).cell(o.final_pose.y);
    csv.end_row();
  }
  return csv.str();
}

std::vector<char> outcome_chars(const std::vector<ValidationOutcome>& outcomes) {
  std::vector<char> chars(outcomes.size(), '?');
  std::string used;
  auto fixed = [](const ValidationOutcome& o) -> char {
    switch (o.kind) {
      case OutcomeKind::kTraversed: return 'T';
      case OutcomeKind::kRefused: return 'R';
      case OutcomeKind::kReachedGoal: return '*';
      case OutcomeKind::kStopped: return '.';
      case OutcomeKind::kVia:
      case OutcomeKind::kLeftWorld:
      case OutcomeKind::kNoEstimate:
        break;
    }
    return 0;
  };
  for (std::size_t k = 0; k < outcomes.size(); ++k)
    if (const char c = fixed(outcomes[k])) {
      chars[k] = c;
      used += c;
    }
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    if (fixed(outcomes[k])) continue;
    const std::string name = outcomes[k].kind == OutcomeKind::kVia ? outcomes[k].region : outcomes[k].name();
    char pick = 0;
    for (char ch : name) {
      const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      if (std::isalpha(static_cast<unsigned char>(u)) && used.find(u) == std::string::npos) {
        pick = u;
        break;
      }
    }
    for (char d = '0'; !pick && d <= '9'; ++d)
      if (used.find(d) == std::string::npos) pick = d;
    chars[k] = pick ? pick : '?';
    used += chars[k];
  }
  return chars;
}

namespace {
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
}  // namespace

std::string outcome_map_text(const OutcomeMap& m) {
  const std::vector<char> chars = outcome_chars(m.outcomes);
  const ValidationOutcome left_world(OutcomeKind::kLeftWorld);
  auto char_of = [&](const ValidationOutcome& o) {
    for (std::size_t k = 0; k < m.outcomes.size(); ++k)
      if (m.outcomes[k] == o) return chars[k];
    return o == left_world ? 'x' : '?';  // no start's outcome, so no letter of its own
  };
  const bool left = std::any_of(m.cells.begin(), m.cells.end(), [&](const OutcomeMapCell& c) { return c.observed == left_world; });
  const std::vector<double> v0 = m.axes.at(0).values();
  const std::vector<double> v1 = m.axes.size() > 1 ? m.axes[1].values() : std::vector<double>{};
  const std::size_t n0 = v0.size(), n1 = std::max<std::size_t>(v1.size(), 1);
  std::vector<std::string> labels;
  std::size_t width = 0;
  for (std::size_t j = 0; j < n1; ++j) {
    labels.push_back(v1.empty() ? "" : short_number(v1[j]));
    width = std::max(width, labels.back().size());
  }
  std::string s = "start " + m.start + ", seed " + std::to_string(m.seed) + ": ";
  s += v1.empty() ? "one row" : "rows " + m.axes[1].behavior + " (highest first)";
  s += ", columns " + m.axes[0].behavior + " (lowest first)" + (m.axes[0].log ? ", log-spaced" : "") + "\n";
  for (std::size_t jj = 0; jj < n1; ++jj) {
    const std::size_t j = n1 - 1 - jj;
    std::string row = std::string(width - labels[j].size(), ' ') + labels[j] + " |";
    for (std::size_t i = 0; i < n0; ++i) row += char_of(m.cells.at(j * n0 + i).observed);
    s += row + "\n";
  }
  s += m.axes[0].behavior + ":";
  for (double w : v0) s += " " + short_number(w);
  s += "\nlegend:";
  for (std::size_t k = 0; k < m.outcomes.size(); ++k) s += std::string(" ") + chars[k] + " " + m.outcomes[k].name();
  if (left) s += " x " + left_world.name();
  s += "\n";
  return s;
}

}  // namespace fuselab
