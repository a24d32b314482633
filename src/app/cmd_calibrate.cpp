// fuselab calibrate [--corridors W,...] [--gaps W,...] [--seeds N] [--headroom H] [--seed S] [--json]
#include <cmath>
#include <iostream>
#include <sstream>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"
#include "experiment/calibration.h"

namespace fuselab::app {
namespace {

struct CalibrateOptions {
  std::string corridors = "0.85,0.95,1.05,1.45,1.65,2.25", gaps = "0.95,1.15,1.35";
  int seeds = 5;
  double headroom = 1.1;
  bool json = false;
  RobotOptions ro;
};

std::vector<double> widths_of(const std::string& text, const std::string& flag) {
  std::vector<double> out = parse_number_list(text, flag);
  for (double v : out)
    if (!(v > 0.0)) throw InputError(flag, 0, format_double(v) + " is not a width > 0 (m)");
  return out;
}

int calibrate_command(const CalibrateOptions& o) {
  if (o.seeds < 1 || o.seeds > 100) throw InputError("--seeds", 0, "must be between 1 and 100");
  if (!(o.headroom >= 1.0) || !std::isfinite(o.headroom)) throw InputError("--headroom", 0, "must be ≥ 1");
  CalibrationOptions c;
  c.seeds = o.seeds;
  c.seed = o.ro.seed;
  c.headroom = o.headroom;
  for (double w : widths_of(o.corridors, "--corridors")) c.passages.push_back({Passage::Kind::kCorridor, w});
  for (double w : widths_of(o.gaps, "--gaps")) c.passages.push_back({Passage::Kind::kGap, w});
  if (c.passages.empty()) throw InputError("--corridors", 0, "give at least one corridor or gap width");
  const LoadedExperiment s1 = load_experiment_inputs(resolve_data_path("config/scenario1.yaml").string(), o.ro.robot_config, o.ro.robot);
  const LoadedExperiment s2 = load_experiment_inputs(resolve_data_path("config/scenario2.yaml").string(), o.ro.robot_config, o.ro.robot);
  const Calibration cal = calibrate(s1, s2, c);
  if (o.json) std::cout << calibration_json(cal).dump(2) << "\n";
  else std::cout << calibration_text(cal);
  return 0;
}

}  // namespace

void register_calibrate(CLI::App& app, Action& action) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* c = app.add_subcommand("calibrate", "measure the knee learner's margin on passages no experiment judges");
  c->add_option("--corridors", o->corridors, "clear widths of the corridors (m), scenario 1's teacher and fields");
  c->add_option("--gaps", o->gaps, "clear widths of the gaps (m), scenario 2's teacher and fields");
  c->add_option("--seeds", o->seeds, "teacher seeds per passage (default 5)");
  c->add_option("--headroom", o->headroom, "margin = largest ratio × this (default 1.1)");
  c->add_flag("--json", o->json, "print JSON");
  o->ro.add_to(*c);
  c->callback([&action, o] { action = [o] { return calibrate_command(*o); }; });
}

}  // namespace fuselab::app
