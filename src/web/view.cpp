#include "web/view.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "web/http_guard.h"
#include "web/server.h"

namespace fuselab::web {

namespace {

// No WebSocket is served: nothing ever opens.
class FilesOnly : public ServerHandler {
 public:
  void on_open(int) override {}
  void on_text(int, const std::string&) override {}
  void on_binary(int) override {}
  void on_close(int) override {}
};

}  // namespace

int run_view(const ViewOptions& o) {
  std::error_code ec;
  if (!std::filesystem::is_directory(o.dir, ec)) throw InputError("view", 0, o.dir + " is not a folder");
  if (o.port < 0 || o.port > 65535) throw InputError("--port", 0, "expected 0..65535 (0: any free port), got " + std::to_string(o.port));
  FilesOnly handler;
  ServerOptions so;
  so.bind_address = o.bind;
  so.port = o.port;
  so.token = make_token();
  so.page_dir = o.dir;
  so.websocket = false;
  so.list_folders = true;
  Server server(so, handler);
  if (o.bind != "127.0.0.1")
    log_line("warning: listening on " + o.bind + ", not 127.0.0.1: anyone who can reach it and has the token can read " + o.dir);
  int signal = 0;
  server.watch_signals([&](int sig) {
    signal = sig;
    server.interrupt();
  });
  const std::string host = o.bind == "0.0.0.0" || o.bind == "::" ? "127.0.0.1" : o.bind;
  const std::string shown = host.find(':') != std::string::npos ? "[" + host + "]" : host;
  std::cout << "open http://" << shown << ":" << server.port() << "/?token=" << so.token << std::endl;
  while (!signal) server.run_until(std::chrono::steady_clock::now() + std::chrono::seconds(1));
  return 128 + signal;
}

}  // namespace fuselab::web
