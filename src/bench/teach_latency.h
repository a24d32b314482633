#pragma once
/// \file `fuselab bench --teach`: the teach page's input latency and frame rate in headless Chromium.
/// The measurement is tests/web/browser/latency.py (installed as share/fuselab/bench/latency.py beside
/// browser.py), the one the browser tests share their Chromium and server handling with: it re-executes
/// itself in a network namespace of its own (`unshare --net`), starts `fuselab teach config/scenario1.yaml
/// --demo medium --port 0` there, stops it by its recorded pid, and reports as JSON.
#include <string>

#include <nlohmann/json.hpp>

namespace fuselab::bench {

/// The targets of docs/performance.md on the 2-core machine: p95 key→tick latency at most one control
/// period plus this, and the page's median frame rate at least kTeachMinFps.
inline constexpr double kTeachLatencySlack_ms = 30.0;
inline constexpr double kTeachMinFps = 30.0;

struct TeachFigures {
  int events = 0;                                  ///< key events measured (a press and a release each)
  double period_ms = 0.0;                          ///< the control period (wall time at the session's speed)
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;  ///< key handler → receipt of the first state applying it
  double fps_median = 0.0, fps_p5 = 0.0;           ///< the page's drawn frames a second, sampled while driving
  bool latency_ok = false, fps_ok = false;         ///< against the targets
};

/// Where latency.py is: data_dir()/bench/latency.py when installed, else the source tree's
/// tests/web/browser/latency.py. Throws RunError naming what is missing: /usr/bin/python3, chromium
/// (/usr/bin/chromium or /usr/bin/chromium-browser), /usr/bin/chromedriver, unshare, the script.
std::string teach_latency_script();

/// Runs the script with `fuselab_exe` (the fuselab binary) and the data folder, `presses` presses of a
/// turn key (each also released). Throws RunError with the script's last line when it fails.
TeachFigures measure_teach(const std::string& fuselab_exe, int presses);

/// Parses the script's --json report (tests/web/browser/latency.py) and judges it against the targets.
TeachFigures teach_figures_from_report(const nlohmann::json& report);

/// {"events", "control_period_ms", "latency_ms": {"median", "p95", "max"}, "fps": {"median", "p5"},
///  "targets": {"latency_p95_max_ms", "fps_median_min"}, "latency_ok", "fps_ok", "meets_targets"}.
nlohmann::json to_json(const TeachFigures& f);

}  // namespace fuselab::bench
