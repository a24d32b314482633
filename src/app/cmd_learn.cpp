// fuselab learn RECORDING.csv --behaviors avoid,wander [--method paper|median|lsq|knee] [--json] [--per-record]
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/format.h"
#include "learning/identifiability.h"
#include "learning/learn_result.h"
#include "learning/recording.h"
#include "sim/recompute.h"
#include "core/yaml.h"
#include <filesystem>

namespace fuselab::app {

namespace {

struct LearnOptions {
  std::string recording, behaviors, method = method_name(kDefaultMethod);
  bool json = false, per_record = false, recompute = false;
  std::string perception, behavior_config;
  LearnerConfig cfg;
};

int run_learn(const LearnOptions& o) {
  const Method m = parse_method(o.method, "--method");
  std::vector<std::string> names;
  std::stringstream ss(o.behaviors);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) names.push_back(item);
  if (names.size() < 2) throw InputError("--behaviors", 0, "name at least two behaviors, the reference first");
  if (o.cfg.bootstrap_resamples < 0)
    throw InputError("--bootstrap", 0, "must be ≥ 0, got " + std::to_string(o.cfg.bootstrap_resamples));
  if (!(o.cfg.knee_fraction > 0.0 && o.cfg.knee_fraction < 1.0))
    throw InputError("--knee-fraction", 0, "must be in (0, 1), got " + format_double(o.cfg.knee_fraction));
  if (!(o.cfg.knee_margin >= 1.0) || !std::isfinite(o.cfg.knee_margin))
    throw InputError("--knee-margin", 0, "must be ≥ 1, got " + format_double(o.cfg.knee_margin));
  o.cfg.validate("--outlier-bound");
  LearnResult r;
  std::vector<Record> records;
  try {
    if (o.recompute) {
      const Recording rec = read_recording(o.recording, {});
      const std::string pc =
          !o.perception.empty() ? o.perception : (std::filesystem::path(o.recording).parent_path() / "perception.csv").string();
      YAML::Node bc;
      if (!o.behavior_config.empty()) bc = load_yaml_file(o.behavior_config);
      records = recompute_records(rec, pc, names, bc, o.behavior_config.empty() ? "--behaviors" : o.behavior_config);
    } else {
      if (!o.perception.empty() || !o.behavior_config.empty())
        throw InputError(o.perception.empty() ? "--behavior-config" : "--perception", 0, "goes with --recompute");
      records = read_recording(o.recording, names).records;
    }
    r = learn(m, names, records, o.cfg);
  } catch (const NoUsableRecord& e) {  // the recording gives this method nothing to learn from
    throw InputError(o.recording, 0, "no estimate (" + e.method() + "): " + e.detail());
  }
  if (!r.estimated) throw InputError(o.recording, 0, std::string("no estimate (") + method_name(r.method) + "): " + r.no_estimate);
  identify(r, records, o.cfg);
  if (o.json) {
    std::cout << learn_json(r, o.per_record).dump(2) << "\n";
  } else {
    std::cout << "method " << method_name(r.method) << ", reference " << names[0] << " = 1\n";
    for (std::size_t i = 1; i < names.size(); ++i) {
      const bool at_bound = std::find(r.at_bound.begin(), r.at_bound.end(), names[i]) != r.at_bound.end();
      std::cout << names[i] << " = " << format_double(r.weights[i]) << " (spread " << format_double(r.spread[i]) << ")"
                << (at_bound ? " at bound" : "") << "\n";
    }
    std::cout << "records used " << r.used_records << ", dropped " << r.dropped_records << "\n";
    if (r.objective) std::cout << "objective J = " << format_double(*r.objective) << " rad²\n";
    for (std::size_t i = 1; i < names.size(); ++i)
      if (const auto& x = r.identifiability[i])
        std::cout << names[i] << " known to [" << format_double(x->lo) << ", " << format_double(x->hi) << "], J's drop "
                  << format_double(x->drop) << " rad²" << (x->weak ? ", weak" : "") << "\n";
  }
  return 0;
}

}  // namespace

void register_learn(CLI::App& app, Action& action) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* c = app.add_subcommand("learn", "learn behavior weights from a recording (reference = first behavior)");
  c->add_option("recording", o->recording, "recording CSV of a demonstration")->required();
  c->add_option("--behaviors", o->behaviors, "behaviors, the reference first, e.g. avoid,wander")->required();
  c->add_option("--method", o->method, "paper (mean of per-record ratios), median, lsq or knee (N behaviors; the default)");
  c->add_option("--knee-fraction", o->cfg.knee_fraction, "knee: J's share of its drop left at the knee, in (0, 1) (default 0.1)");
  c->add_option("--knee-margin", o->cfg.knee_margin, "knee: weight = margin × knee, ≥ 1 (default: the calibrated one, docs/learning.md)");
  c->add_option("--outlier-bound", o->cfg.outlier_bound, "paper/median: per-record weights above this are dropped");
  c->add_option("--bootstrap", o->cfg.bootstrap_resamples, "bootstrap resamples for the spread (0: none)");
  c->add_flag("--json", o->json, "print JSON");
  c->add_flag("--recompute", o->recompute, "rebuild the behavior vectors from the raw perception kept beside the recording");
  c->add_option("--perception", o->perception, "with --recompute: the perception CSV (default: perception.csv beside the recording)");
  c->add_option("--behavior-config", o->behavior_config, "with --recompute: YAML map of behavior name: settings (horizon_m, normalize ...)");
  c->add_flag("--per-record", o->per_record, "with --json: each record's weight and drop reason");
  c->callback([&action, o] {
    action = [o] { return run_learn(*o); };
  });
}

}  // namespace fuselab::app
