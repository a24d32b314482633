#pragma once
/// \file The knee learner's margin, measured (docs/learning.md "The margin"). The knee of a
/// demonstration through a passage is a static balance point; the learned controller needs a little
/// more to get through, because it drives (it is not centred, it turns, it approaches the mouth from
/// the open). The margin is the ratio of the two, a property of the robot, its physics and the command
/// mapping. It is measured on passages that no experiment judges: for each generated corridor or gap,
/// scripted demonstrations through it (one per teacher seed) give raw knees (margin 1), and a
/// bisection on the weight with real drives from a stated start pose gives the passage's closed-loop
/// threshold; ratio = threshold / knee. The shipped knee_margin is the largest ratio × a headroom.
#include <string>
#include <vector>

#include "experiment/runner.h"

namespace fuselab {

/// A passage: a corridor (avoid + wander, config/scenario1.yaml's teacher and fields) or a gap
/// (avoid + attract, config/scenario2.yaml's), of a clear width.
struct Passage {
  enum class Kind { kCorridor, kGap } kind = Kind::kCorridor;
  double width_m = 1.0;
  std::string name() const;  ///< "corridor 0.8 m", "gap 1.1 m"
};

struct CalibrationOptions {
  std::vector<Passage> passages;
  int seeds = 5;               ///< teacher seeds per passage (repetitions 0 … seeds − 1)
  std::uint64_t seed = 1;      ///< the calibration's own seed, from which the teacher seeds are made
  double headroom = 1.1;       ///< margin = max ratio × headroom
  double rel_tolerance = 0.01; ///< the threshold's bisection stops at hi / lo ≤ 1 + this
};

/// The smallest weight (of behavior 1, the reference at 1) with which the controller from `start`
/// gets the outcome `success` (traversed / reached_goal), by bisection in log w between a weight that
/// does not and one that does; `lo` and `hi` are widened (×/÷ 2, at most 20 times) until they bracket.
/// Returns the bracket {largest failing, smallest succeeding}.
struct Threshold {
  double lo = 0.0, hi = 0.0;
  int drives = 0;
};
Threshold closed_loop_threshold(const LoadedExperiment& x, const ValidationStart& start, double lo, double hi,
                                double rel_tolerance, std::uint64_t seed);

struct PassageCalibration {
  Passage passage;
  std::string start;               ///< the stated start pose, "x,y,yaw_deg"
  std::vector<double> knees;       ///< raw knee per teacher seed
  Threshold threshold;             ///< of this passage, from the start
  std::vector<double> ratios;      ///< threshold.hi / knee per seed
  double max_ratio = 0.0;
};

struct Calibration {
  std::vector<PassageCalibration> passages;
  double max_ratio = 0.0;
  double headroom = 1.0;
  double margin = 1.0;  ///< max_ratio × headroom
};

/// The passage's experiment: `base` (scenario 1 for corridors, 2 for gaps, loaded) with its world
/// replaced by a generated one holding only this passage (generators' defaults otherwise), one
/// demonstration through it and one validation start inside its entrance (corridor: 0.6 m inside on
/// its axis; gap: 1.2 m before its mouth), methods [knee] with margin 1.
LoadedExperiment passage_experiment(const LoadedExperiment& base, const Passage& p);

/// The seed of the passage experiment of passage `index` of `o`: its demonstrations take repetitions
/// 0 … seeds − 1 of it, the threshold's drives this seed + 1.
std::uint64_t passage_seed(const CalibrationOptions& o, std::size_t index);

/// Calibrates one passage (its demonstrations, knees, threshold, ratios).
PassageCalibration calibrate_passage(const LoadedExperiment& base, const Passage& p, const CalibrationOptions& o,
                                     std::size_t index);
/// Every passage of `o`; `corridor_base` and `gap_base` are the loaded scenario 1 and 2.
Calibration calibrate(const LoadedExperiment& corridor_base, const LoadedExperiment& gap_base, const CalibrationOptions& o);

/// The closed-loop thresholds the shipped knee_margin comes from: `fuselab calibrate`'s brackets
/// (docs/learning.md "The margin", 1 % bisections from each passage's stated start), corridors (wander
/// weight, scenario 1's fields) and gaps (attract weight, scenario 2's), in calibrate's order (its
/// default passages: the index of each is its seed's, passage_seed). tests/experiment/calibration_test.cpp
/// drives every bracket's two ends again.
struct MeasuredThreshold {
  Passage passage;
  double lo = 0, hi = 0;  ///< the largest weight that failed, the smallest that got through
};
const std::vector<MeasuredThreshold>& calibrated_thresholds();

/// The calibration as text (a table, one line per passage and seed) and as JSON.
std::string calibration_text(const Calibration& c);
nlohmann::json calibration_json(const Calibration& c);

}  // namespace fuselab
