#pragma once
/// \file Generalisation runs (experiment.h Generalization): a unit's default-method controller in a
/// generated single corridor of each width, judged against the width it was demonstrated in.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/runner.h"

namespace fuselab {

/// Generalisation runs of each unit of `e`: one per width, 0 without the section.
std::size_t generalizations_per_unit(const Experiment& e);
/// The index in e.methods of the default method, whose weights the generalisation runs use.
std::size_t default_method_index(const Experiment& e);
/// traversed when width ≥ the demonstrated one, refused below demonstrated − band, nullopt between.
std::optional<ValidationOutcome> generalization_expected(const Generalization& g, const std::string& demo, double width_m);
/// Throws InputError(experiment file, section line, …) for a width the robot cannot fit: not wider
/// than its footprint's width plus twice the clearance.
void check_generalization_widths(const LoadedExperiment& x);
/// Run `i` (width i) of a unit whose demonstration `demo` (repetition `rep`, seed `demo_seed`) gave
/// the default method's `weights`. Not run (observed no_estimate) when the weights are not finite.
/// `controller`, when given, drives instead of the fused controller (run_validation).
GeneralizationResult run_unit_generalization(const LoadedExperiment& x, const std::string& demo, int rep,
                                             std::uint64_t demo_seed, std::size_t i, const std::vector<double>& weights,
                                             const Simulation::Controller& controller = {});

}  // namespace fuselab
