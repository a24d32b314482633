// fuselab map EXPERIMENT.yaml --start NAME --weights-grid a=LO:HI:N[,b=LO:HI:N] [--log] [--weights c=W,...]
//             [--seed S] --out FILE.csv: the validation outcome from one start over a weight grid.
#include <cstdio>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "behaviors/fusion.h"
#include "core/error.h"
#include "core/files.h"
#include "experiment/outcome_map.h"

namespace fuselab::app {

namespace {

struct MapOptions {
  std::string experiment, start, grid, weights, out;
  bool log = false;
  RobotOptions ro;
  bool seed_given = false;
};

int run_map(const MapOptions& o) {
  LoadedExperiment x = load_experiment_inputs(o.experiment, o.ro.robot_config, o.ro.robot);
  const Experiment& e = x.experiment;
  const ValidationStart* vs = nullptr;
  std::string names;
  for (const auto& s : e.validation) {
    if (s.name == o.start) vs = &s;
    names += (names.empty() ? "" : ", ") + s.name;
  }
  if (!vs)
    throw InputError("--start", 0,
                     "no validation start '" + o.start + "' in " + o.experiment + " (it has " + (names.empty() ? "none" : names) + ")");
  const std::vector<MapAxis> axes = parse_weights_grid(o.grid, o.log, e.behaviors);
  WeightedBehaviors given;
  if (!o.weights.empty()) given = parse_weights(o.weights, e.behaviors, "--weights");
  std::vector<double> fixed;
  for (std::size_t i = 0; i < e.behaviors.size(); ++i) {
    const std::string& b = e.behaviors[i];
    bool on_grid = false;
    for (const auto& a : axes) on_grid = on_grid || a.behavior == b;
    if (on_grid && given.weight(b)) throw InputError("--weights", 0, "'" + b + "' is on the grid; do not give its weight too");
    if (const auto w = given.weight(b)) {
      fixed.push_back(*w);
    } else if (on_grid || i == 0) {
      fixed.push_back(1.0);  // the reference, or overwritten by the grid
    } else {
      throw InputError("--weights", 0, "give the weight of '" + b + "' (neither on the grid nor the reference)");
    }
  }
  const std::uint64_t seed = o.seed_given ? o.ro.seed : e.seed;
  set_stage("driving the grid");
  const OutcomeMap m = outcome_map(x, *vs, axes, fixed, seed);
  set_stage("writing the outputs");
  write_file_atomic(o.out, outcome_map_csv(m));
  std::fputs(outcome_map_text(m).c_str(), stdout);
  return 0;
}

}  // namespace

void register_map(CLI::App& app, Action& action) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* c = app.add_subcommand("map",
                                   "validation outcomes from one start over a grid of weights (CSV, and a text grid on "
                                   "stdout); every cell runs with the experiment's seed unless --seed");
  c->add_option("experiment", o->experiment, "experiment YAML")->required();
  c->add_option("--start", o->start, "validation start name")->required();
  c->add_option("--weights-grid", o->grid, "one or two axes name=LO:HI:N, e.g. wander=0.1:100:13,attract=1:1000:13")->required();
  c->add_flag("--log", o->log, "space the grid's values evenly in log(weight) (LO > 0)");
  c->add_option("--weights", o->weights, "weights of the behaviors not on the grid (default: the reference 1; the others must be given)");
  c->add_option("--out", o->out, "output CSV file")->required();
  o->ro.add_to(*c);
  c->callback([&action, c, o] {
    o->seed_given = c->count("--seed") > 0;
    action = [o] { return run_map(*o); };
  });
}

}  // namespace fuselab::app
