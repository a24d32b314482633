#pragma once
/// \file One HTTP + WebSocket server on one port (Boost.Beast), single-threaded: its handlers run only
/// inside run_until(), called by the owner's loop (web/teach.h), so nothing it does races the
/// simulation. Every request passes web/http_guard.h: Host and Origin name this server, the session
/// token (query or cookie), static files from the page folder only; the WebSocket is `/ws`.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <utility>

namespace fuselab::web {

/// What the server tells its owner about WebSocket clients. Called inside run_until().
class ServerHandler {
 public:
  virtual ~ServerHandler();
  /// A WebSocket client connected (its upgrade passed every check); `client` ids count up from 1.
  virtual void on_open(int client) = 0;
  /// A whole text message of at most kMaxMessageBytes from `client`.
  virtual void on_text(int client, const std::string& text) = 0;
  /// A binary message (not part of the protocol).
  virtual void on_binary(int client) = 0;
  /// The client is gone (closed, failed, or closed by the server for a message over the limit).
  virtual void on_close(int client) = 0;
};

/// The largest WebSocket message the server reads; a larger one closes that connection with code
/// 1009 (message too big) (unit: bytes).
inline constexpr std::size_t kMaxMessageBytes = 64 * 1024;

struct ServerOptions {
  std::string bind_address = "127.0.0.1";
  int port = 8765;  ///< 0: any free port (port() tells which)
  std::string token;
  std::filesystem::path page_dir;
  bool websocket = true;      ///< false: an upgrade is 404 (`fuselab view`)
  bool list_folders = false;  ///< `fuselab view`: "/" and "…/" list a folder of page_dir (http_guard.h static_entry)
  /// The file "/" serves (static_file's index.html otherwise).
  std::string index_file = "index.html";
  /// When not empty (`fuselab view`): paths under `files_prefix` + "/" name entries of this folder
  /// (static_entry, with listings), the rest the page's files.
  std::filesystem::path files_dir;
  std::string files_prefix = "/files";
  /// Bodies served at fixed paths, built before the server starts: path → {body, content type}.
  std::map<std::string, std::pair<std::string, std::string>> generated;
};

class Server {
 public:
  /// Binds and listens. Throws InputError("--bind", …) for an address that is not one or cannot be
  /// bound, InputError("--port", …) for a port in use.
  Server(const ServerOptions& options, ServerHandler& handler);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The port listened on.
  int port() const;
  /// Queues a text message to one client (dropped when it is gone).
  void send(int client, const std::string& text);
  /// Queues a text message to every open client.
  void broadcast(const std::string& text);
  /// Open WebSocket clients.
  std::size_t clients() const;
  /// Runs the server's handlers until `deadline` or interrupt(), whichever is first.
  void run_until(std::chrono::steady_clock::time_point deadline);
  /// Makes the running (or next) run_until return at once (from inside a handler).
  void interrupt();
  /// Runs until every queued message is written or `deadline`.
  void flush(std::chrono::steady_clock::time_point deadline);
  /// Calls `on_signal(SIGINT or SIGTERM)` (inside run_until) when the process gets one, instead of the
  /// process's own handler.
  void watch_signals(std::function<void(int)> on_signal);

  struct Impl;  ///< the Beast side (server.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

/// One line on stderr, `fuselab: teach: MESSAGE`, flushed.
void log_line(const std::string& message);

}  // namespace fuselab::web
