#include "experiment/generalization.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <memory>

#include "core/error.h"
#include "core/format.h"
#include "experiment/calibration.h"
#include "experiment/part_times.h"

namespace fuselab {

std::size_t generalizations_per_unit(const Experiment& e) {
  return e.generalization.enabled ? e.generalization.widths_m.size() : 0;
}

std::size_t default_method_index(const Experiment& e) {
  return static_cast<std::size_t>(std::find(e.methods.begin(), e.methods.end(), e.default_method) - e.methods.begin());
}

std::optional<ValidationOutcome> generalization_expected(const Generalization& g, const std::string& demo, double width_m) {
  const double d = g.demonstrated(demo);
  constexpr double kEps = 1e-9;  // widths are written to 0.1 m: 1.2 − 0.1 is 1.0999…
  if (width_m >= d - kEps) return ValidationOutcome(OutcomeKind::kTraversed);
  if (width_m < d - g.band_m - kEps) return ValidationOutcome(OutcomeKind::kRefused);
  return std::nullopt;
}

void check_generalization_widths(const LoadedExperiment& x) {
  const Generalization& g = x.experiment.generalization;
  if (!g.enabled) return;
  const Eigen::AlignedBox2d fp = x.robot.footprint();
  const double robot_w = fp.isEmpty() ? 0.0 : fp.max().y() - fp.min().y();
  for (double w : g.widths_m)
    if (!(w > robot_w + 2.0 * g.clearance_m))
      throw InputError(x.experiment.file, g.line,
                       "generalization.widths_m: the robot (" + format_double(robot_w) + " m across) does not fit a " +
                           format_double(w) + " m corridor with " + format_double(g.clearance_m) +
                           " m clearance on each side (widths must exceed " + format_double(robot_w + 2.0 * g.clearance_m) + " m)");
}

namespace {

// The generated corridor of each width, built once per process and parsed once per code and width
// (libsdformat's parse is ~45 ms; the world cache keeps it between processes); the lock lets threads
// of one process (the Python module's) share it.
const LoadedExperiment& corridor_of(const LoadedExperiment& x, double width_m) {
  static std::map<std::pair<std::string, double>, std::unique_ptr<LoadedExperiment>> cache;
  static std::mutex lock;
  const std::lock_guard<std::mutex> held(lock);
  auto& slot = cache[{x.experiment.file, width_m}];
  if (!slot) slot = std::make_unique<LoadedExperiment>(passage_experiment(x, {Passage::Kind::kCorridor, width_m}));
  return *slot;
}

}  // namespace

GeneralizationResult run_unit_generalization(const LoadedExperiment& x, const std::string& demo, int rep,
                                             std::uint64_t demo_seed, std::size_t i, const std::vector<double>& weights,
                                             const Simulation::Controller& controller) {
  const PartTimer timer(Part::kGeneralization);
  const Experiment& e = x.experiment;
  GeneralizationResult r;
  r.demo = demo;
  r.rep = rep;
  r.method = e.default_method;
  r.width_m = e.generalization.widths_m.at(i);
  r.expected = generalization_expected(e.generalization, demo, r.width_m);
  r.weights = weights;
  if (!std::all_of(weights.begin(), weights.end(), [](double w) { return std::isfinite(w); })) {
    r.observed = OutcomeKind::kNoEstimate;
    return r;
  }
  const LoadedExperiment& c = corridor_of(x, r.width_m);
  const ValidationResult v =
      run_validation(c, c.experiment.validation.front(), weights, demo_seed + 5000 + i, false, false, {}, controller);
  r.observed = v.observed;
  r.outcome = v.outcome;
  r.success = r.expected && *r.expected == r.observed;
  return r;
}

}  // namespace fuselab
