#pragma once
/// \file `fuselab teach` (docs/teach.md): a person drives a demonstration of an experiment from a web
/// page, the try is written exactly as `fuselab demo` writes a demonstration, every method learns from
/// it, and the default method's weights run the experiment's validation starts, drawn live.
///
/// One thread. The loop in run_teach() owns the simulation; the server's handlers (web/server.h) run
/// only inside its calls to Server::run_until, between ticks, and only record what arrived: the last
/// stick, and control messages queued in order. Each tick uses the last stick received before it, and
/// the joystick log records exactly what each tick used, so `fuselab drive --joystick` replays a try.
#include <string>

namespace fuselab::web {

struct TeachOptions {
  std::string experiment;
  std::string demo;
  std::string teacher = "anonymous";  ///< [A-Za-z0-9_-]{1,64}
  std::string out = "runs/teach";     ///< tries go into OUT/<teacher>/<demo>-<n>/
  int port = 8765;                    ///< 0: any free port
  std::string bind = "127.0.0.1";
  double speed = 1.0;                 ///< simulated seconds per wall second while driving
  double duration_s = 0.0;            ///< with duration_given; else the demonstration's max_duration_s
  bool duration_given = false;
  bool camera = false;
  std::string robot_config, robot;    ///< overrides, as every experiment command takes
  std::string page_dir;               ///< "" : data_dir()/src/web/page or share/fuselab/web
};

/// Checks the options (InputError, exit 2, for bad ones), loads the experiment, binds, prints
/// `open http://HOST:PORT/?token=TOKEN` on stdout and serves until the page's quit (returns 0), SIGINT
/// (130) or SIGTERM (143). A try being driven when it is told to stop is written as `interrupted` first.
int run_teach(const TeachOptions& options);

/// True for a valid teacher id: 1 to 64 of A-Z a-z 0-9 _ -.
bool valid_teacher(const std::string& id);

/// The page folder: $FUSELAB_DATA_DIR/web or PREFIX/share/fuselab/web when that holds index.html,
/// else the source tree's src/web/page.
std::string default_page_dir();

}  // namespace fuselab::web
