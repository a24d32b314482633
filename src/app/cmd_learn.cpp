// fuselab learn RECORDING.csv --behaviors avoid,wander [--method paper|median|lsq] [--json] [--per-record]
#include <cmath>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "app/common.h"
#include "core/error.h"
#include "core/format.h"
#include "learning/learn_result.h"
#include "learning/recording.h"
#include "sim/recompute.h"
#include "core/yaml.h"
#include <filesystem>

namespace fuselab::app {

void register_learn(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("learn", "learn behavior weights from a recording (reference = first behavior)");
  static std::string recording, behaviors, method = "paper";
  static bool json = false, per_record = false, recompute = false;
  static std::string perception, behavior_config;
  static LearnerConfig cfg;
  c->add_option("recording", recording, "recording CSV of a demonstration")->required();
  c->add_option("--behaviors", behaviors, "behaviors, the reference first, e.g. avoid,wander")->required();
  c->add_option("--method", method, "paper (mean of per-record ratios), median, lsq or knee (N behaviors)");
  c->add_option("--knee-fraction", cfg.knee_fraction, "knee: J's share of its drop left at the knee, in (0, 1) (default 0.1)");
  c->add_option("--knee-margin", cfg.knee_margin, "knee: weight = margin × knee, ≥ 1 (default: the calibrated one, docs/learning.md)");
  c->add_option("--outlier-bound", cfg.outlier_bound, "paper/median: per-record weights above this are dropped");
  c->add_option("--bootstrap", cfg.bootstrap_resamples, "bootstrap resamples for the spread (0: none)");
  c->add_flag("--json", json, "print JSON");
  c->add_flag("--recompute", recompute, "rebuild the behavior vectors from the raw perception kept beside the recording");
  c->add_option("--perception", perception, "with --recompute: the perception CSV (default: perception.csv beside the recording)");
  c->add_option("--behavior-config", behavior_config, "with --recompute: YAML map of behavior name: settings (horizon_m, normalize ...)");
  c->add_flag("--per-record", per_record, "with --json: each record's weight and drop reason");
  c->callback([&action] {
    action = [] {
      const Method m = parse_method(method, "--method");
      std::vector<std::string> names;
      std::stringstream ss(behaviors);
      std::string item;
      while (std::getline(ss, item, ','))
        if (!item.empty()) names.push_back(item);
      if (names.size() < 2) throw InputError("--behaviors", 0, "name at least two behaviors, the reference first");
      if (cfg.bootstrap_resamples < 0)
        throw InputError("--bootstrap", 0, "must be ≥ 0, got " + std::to_string(cfg.bootstrap_resamples));
      if (!(cfg.knee_fraction > 0.0 && cfg.knee_fraction < 1.0))
        throw InputError("--knee-fraction", 0, "must be in (0, 1), got " + format_double(cfg.knee_fraction));
      if (!(cfg.knee_margin >= 1.0) || !std::isfinite(cfg.knee_margin))
        throw InputError("--knee-margin", 0, "must be ≥ 1, got " + format_double(cfg.knee_margin));
      cfg.validate("--outlier-bound");
      LearnResult r;
      if (recompute) {
        const Recording rec = read_recording(recording, {});
        const std::string pc =
            !perception.empty() ? perception : (std::filesystem::path(recording).parent_path() / "perception.csv").string();
        YAML::Node bc;
        if (!behavior_config.empty()) bc = load_yaml_file(behavior_config);
        r = learn(m, names, recompute_records(rec, pc, names, bc, behavior_config.empty() ? "--behaviors" : behavior_config), cfg);
      } else {
        if (!perception.empty() || !behavior_config.empty())
          throw InputError(perception.empty() ? "--behavior-config" : "--perception", 0, "goes with --recompute");
        const Recording rec = read_recording(recording, names);
        r = learn(m, names, rec.records, cfg);
      }
      if (!r.estimated) throw InputError(recording, 0, std::string("no estimate (") + method_name(r.method) + "): " + r.no_estimate);
      if (json) {
        std::cout << learn_json(r, per_record).dump(2) << "\n";
      } else {
        std::cout << "method " << method_name(r.method) << ", reference " << names[0] << " = 1\n";
        for (std::size_t i = 1; i < names.size(); ++i)
          std::cout << names[i] << " = " << format_double(r.weights[i]) << " (spread " << format_double(r.spread[i]) << ")\n";
        std::cout << "records used " << r.used_records << ", dropped " << r.dropped_records << "\n";
        if (r.objective) std::cout << "objective J = " << format_double(*r.objective) << " rad²\n";
      }
      return 0;
    };
  });
}

}  // namespace fuselab::app
