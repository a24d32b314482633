#pragma once
/// \file `fuselab view DIR` (docs/teach.md, "Viewing a run folder"): a finished run folder played
/// back in a browser, read-only, under the same rules as `fuselab teach` (token, Host/Origin, nothing
/// outside the folder): the page (view.html) at `/`, the folder with listings under `/files/`, what it
/// holds and its worlds' geometry at `/folder.json`; no WebSocket.
#include <string>

namespace fuselab::web {

struct ViewOptions {
  std::string dir;
  int port = 8765;  ///< 0: any free port
  std::string bind = "127.0.0.1";
};

/// Checks the options (InputError: exit 2), binds, prints `open http://HOST:PORT/?token=TOKEN` on
/// stdout and serves until SIGINT (returns 130) or SIGTERM (143).
int run_view(const ViewOptions& options);

}  // namespace fuselab::web
