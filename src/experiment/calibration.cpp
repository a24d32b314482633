#include "experiment/calibration.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/format.h"
#include "core/hash.h"
#include "world/generators.h"
#include "world/sdf_loader.h"

namespace fuselab {

std::string Passage::name() const { return (kind == Kind::kCorridor ? "corridor " : "gap ") + format_double(width_m) + " m"; }

LoadedExperiment passage_experiment(const LoadedExperiment& base, const Passage& p) {
  LoadedExperiment x = base;
  Experiment& e = x.experiment;
  if (e.demonstrations.empty()) throw InputError(e.file, 0, "calibration needs an experiment with a demonstration (its teacher)");
  Demonstration d = e.demonstrations.front();
  d.name = "through";
  ValidationStart v;
  v.name = "inside";
  if (p.kind == Passage::Kind::kCorridor) {
    CorridorsOptions co;
    co.widths_m = {p.width_m};
    CorridorsLayout l;
    x.world = load_sdf_text(generate_corridors(co, &l), "generated " + p.name());
    const CorridorInfo& c = l.corridors.front();
    d.start = Pose2{c.x_begin_m - 3.0, c.y_m, 0.0};
    d.route.waypoints_W = {{c.x_begin_m - 1.5, c.y_m}, {c.x_end_m + 1.2, c.y_m}};
    d.route.arrival_radius_m = 0.35;
    v.judge = Judge::kCorridor;
    v.start = Pose2{c.x_begin_m + 0.6, c.y_m, 0.0};
    v.exit = Region{c.x_end_m + 0.3, l.interior.x_max_m, l.interior.y_min_m, l.interior.y_max_m};
    v.back_out = Region{l.interior.x_min_m, c.x_begin_m - 0.2, l.interior.y_min_m, l.interior.y_max_m};
  } else {
    GapOptions go;
    go.gap_width_m = p.width_m;
    GapLayout l;
    x.world = load_sdf_text(generate_gap(go, &l), "generated " + p.name());
    d.start = Pose2{l.mouth_xy.x - 3.0, l.mouth_xy.y, 0.0};
    d.route.waypoints_W = {{l.mouth_xy.x - 1.0, l.mouth_xy.y}, {l.goal_xy.x - 0.55, l.goal_xy.y}};
    d.route.arrival_radius_m = 0.3;
    v.judge = Judge::kGoal;
    v.start = Pose2{l.mouth_xy.x - 1.2, l.mouth_xy.y, 0.0};
    v.goal = Goal{{l.goal_xy.x, l.goal_xy.y}, 1.0};
  }
  x.validation_world = x.world;
  e.demonstrations = {d};
  e.validation = {v};
  e.methods = {Method::kKnee};
  e.default_method = Method::kKnee;
  e.learning.knee_margin = 1.0;
  return x;
}

Threshold closed_loop_threshold(const LoadedExperiment& x, const ValidationStart& start, double lo, double hi,
                                double rel_tolerance, std::uint64_t seed) {
  Threshold t;
  const ValidationOutcome success = start.judge == Judge::kCorridor ? OutcomeKind::kTraversed : OutcomeKind::kReachedGoal;
  auto passes = [&](double w) {
    ++t.drives;
    return run_validation(x, start, {1.0, w}, seed, false).observed == success;
  };
  for (int i = 0; i < 20 && passes(lo); ++i) {
    hi = lo;
    lo /= 2.0;
  }
  for (int i = 0; i < 20 && !passes(hi); ++i) {
    lo = hi;
    hi *= 2.0;
  }
  while (hi / lo > 1.0 + rel_tolerance) {
    const double mid = std::sqrt(lo * hi);
    if (passes(mid)) hi = mid;
    else lo = mid;
  }
  t.lo = lo;
  t.hi = hi;
  return t;
}

std::uint64_t passage_seed(const CalibrationOptions& o, std::size_t index) {
  Hasher h;
  h.add_u64(o.seed);
  h.add_u64(0x63616c6962726174ull);  // "calibrat": the calibration's own seeds
  h.add_u64(index);
  return h.value();
}

PassageCalibration calibrate_passage(const LoadedExperiment& base, const Passage& p, const CalibrationOptions& o,
                                     std::size_t index) {
  LoadedExperiment x = passage_experiment(base, p);
  x.experiment.seed = passage_seed(o, index);
  PassageCalibration c;
  c.passage = p;
  const Pose2& s = x.experiment.validation.front().start;
  c.start = format_double(s.x) + "," + format_double(s.y) + "," + format_double(s.yaw * 180.0 / 3.14159265358979323846);
  for (int r = 0; r < o.seeds; ++r) {
    const DemoResult d = run_demonstration(x, 0, r, false);
    if (!d.arrived) throw RunError("calibration: the teacher did not get through " + p.name() + " (seed " + std::to_string(r + 1) + ")");
    const LearnResult& l = d.learned.front();
    if (!l.estimated) throw RunError("calibration: no knee for " + p.name() + " (seed " + std::to_string(r + 1) + "): " + l.no_estimate);
    c.knees.push_back(l.weights[1]);
  }
  const double k = *std::max_element(c.knees.begin(), c.knees.end());
  c.threshold = closed_loop_threshold(x, x.experiment.validation.front(), k / 2.0, 2.0 * k, o.rel_tolerance, x.experiment.seed + 1);
  for (double knee : c.knees) c.ratios.push_back(c.threshold.hi / knee);
  c.max_ratio = *std::max_element(c.ratios.begin(), c.ratios.end());
  return c;
}

Calibration calibrate(const LoadedExperiment& corridor_base, const LoadedExperiment& gap_base, const CalibrationOptions& o) {
  Calibration c;
  c.headroom = o.headroom;
  for (std::size_t i = 0; i < o.passages.size(); ++i) {
    const Passage& p = o.passages[i];
    c.passages.push_back(calibrate_passage(p.kind == Passage::Kind::kCorridor ? corridor_base : gap_base, p, o, i));
    c.max_ratio = std::max(c.max_ratio, c.passages.back().max_ratio);
  }
  c.margin = c.max_ratio * c.headroom;
  return c;
}

std::string calibration_text(const Calibration& c) {
  std::string t = "passage | start (x,y,yaw_deg) | threshold bracket | drives | raw knee per seed | ratio threshold/knee per seed\n";
  for (const auto& p : c.passages) {
    std::string knees, ratios;
    for (std::size_t i = 0; i < p.knees.size(); ++i) {
      knees += (i ? " " : "") + format_fixed(p.knees[i], 3);
      ratios += (i ? " " : "") + format_fixed(p.ratios[i], 3);
    }
    t += p.passage.name() + " | " + p.start + " | " + format_fixed(p.threshold.lo, 3) + "–" + format_fixed(p.threshold.hi, 3) + " | " +
         std::to_string(p.threshold.drives) + " | " + knees + " | " + ratios + " (max " + format_fixed(p.max_ratio, 3) + ")\n";
  }
  t += "largest ratio " + format_fixed(c.max_ratio, 3) + " × headroom " + format_fixed(c.headroom, 2) + " = margin " + format_fixed(c.margin, 3) + "\n";
  return t;
}

nlohmann::json calibration_json(const Calibration& c) {
  nlohmann::json j{{"max_ratio", c.max_ratio}, {"headroom", c.headroom}, {"margin", c.margin}};
  j["passages"] = nlohmann::json::array();
  for (const auto& p : c.passages)
    j["passages"].push_back({{"passage", p.passage.kind == Passage::Kind::kCorridor ? "corridor" : "gap"},
                             {"width_m", p.passage.width_m},
                             {"start", p.start},
                             {"threshold", {{"lo", p.threshold.lo}, {"hi", p.threshold.hi}, {"drives", p.threshold.drives}}},
                             {"knees", p.knees},
                             {"ratios", p.ratios},
                             {"max_ratio", p.max_ratio}});
  return j;
}

const std::vector<MeasuredThreshold>& calibrated_thresholds() {
  using K = Passage::Kind;
  // `fuselab calibrate --json`'s threshold lo and hi, in shortest round-trip form
  static const std::vector<MeasuredThreshold> t = {
      {{K::kCorridor, 0.85}, 7.462889717689572, 7.50341247087238},
      {{K::kCorridor, 0.95}, 5.624753129568104, 5.655294982845587},
      {{K::kCorridor, 1.05}, 4.284715215955441, 4.307980795874601},
      {{K::kCorridor, 1.45}, 1.7539950929033217, 1.763519112810128},
      {{K::kCorridor, 1.65}, 1.1243070917290916, 1.1304119680576035},
      {{K::kCorridor, 2.25}, 0.35093633089744175, 0.3528418804711047},
      {{K::kGap, 0.95}, 157.78948765269078, 158.64626896728473},
      {{K::kGap, 1.15}, 112.42362256514681, 113.03407171841863},
      {{K::kGap, 1.35}, 83.03565157092238, 83.48652694778964},
  };
  return t;
}

}  // namespace fuselab
