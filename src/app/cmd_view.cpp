// fuselab view DIR [--port N] [--bind ADDR]: a finished run folder played back, read-only, in a browser.
#include <memory>

#include "app/commands.h"
#include "app/common.h"
#include "web/view.h"

namespace fuselab::app {

void register_view(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("view", "play a finished run folder back in a browser: its demonstrations and validation runs (read-only; token, this machine only)");
  auto o = std::make_shared<web::ViewOptions>();
  c->add_option("dir", o->dir, "the folder (a paper, run, demo, drive or teach output)")->required();
  c->add_option("--port", o->port, "TCP port, 0 for any free one (default 8765)");
  c->add_option("--bind", o->bind, "address to listen on (default 127.0.0.1; any other gets a warning)");
  add_no_cache_flag(*c);
  c->callback([&action, o] { action = [o] { return web::run_view(*o); }; });
}

}  // namespace fuselab::app
