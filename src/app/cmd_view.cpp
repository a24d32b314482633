// fuselab view DIR [--port N] [--bind ADDR]: a finished run folder, read-only, in a browser.
#include <memory>

#include "app/commands.h"
#include "web/view.h"

namespace fuselab::app {

void register_view(CLI::App& app, Action& action) {
  CLI::App* c = app.add_subcommand("view", "serve a finished run folder read-only over HTTP (token, this machine only)");
  auto o = std::make_shared<web::ViewOptions>();
  c->add_option("dir", o->dir, "the folder (a paper, run, demo or teach output)")->required();
  c->add_option("--port", o->port, "TCP port, 0 for any free one (default 8765)");
  c->add_option("--bind", o->bind, "address to listen on (default 127.0.0.1; any other gets a warning)");
  c->callback([&action, o] { action = [o] { return web::run_view(*o); }; });
}

}  // namespace fuselab::app
