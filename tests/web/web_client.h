#pragma once
/// \file What the web tests share: a private network namespace for the test process (the server it
/// starts listens on that namespace's loopback only), `fuselab teach` as a child process stopped by
/// its recorded pid, and Boost.Beast HTTP and WebSocket clients with timeouts.
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/fuselab_process.h"

namespace fuselab::test {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

/// Moves this test process into a new network namespace with only its loopback, up (`unshare --net`,
/// then `ip link set lo up`, done with the system calls). Falls back to a new user namespace with it
/// when not privileged. Returns "" or what failed.
inline std::string enter_private_network() {
  if (::unshare(CLONE_NEWNET) != 0 && ::unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0)
    return std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return "socket";
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  std::string err;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) err = "SIOCGIFFLAGS lo";
  ifr.ifr_flags |= IFF_UP;
  if (err.empty() && ::ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) err = "SIOCSIFFLAGS lo";
  ::close(fd);
  return err;
}

/// A running `fuselab teach` (or `view`) in the test's namespace: its port and token from the one stdout line.
class TeachServer {
 public:
  TeachServer(const std::vector<std::string>& args, const fs::path& capture, rlim_t file_size_limit = 0,
              const std::string& command = "teach")
      : capture_(capture) {
    std::vector<std::string> a = {command};
    a.insert(a.end(), args.begin(), args.end());
    fs::remove(capture / "stdout");  // not an earlier server's line
    process_.emplace(a, FUSELAB_SOURCE_DIR, capture, file_size_limit);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < until) {
      const std::string out = slurp(capture / "stdout");
      if (out.find('\n') != std::string::npos) {
        line_ = out.substr(0, out.find('\n'));
        break;
      }
      if (!process_->running()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const std::string head = "open http://127.0.0.1:";
    if (line_.compare(0, head.size(), head) == 0) {
      const std::size_t slash = line_.find('/', head.size());
      port_ = std::stoi(line_.substr(head.size(), slash - head.size()));
      token_ = line_.substr(line_.find("?token=") + 7);
    }
  }
  bool ok() const { return port_ > 0 && token_.size() == 32; }
  int port() const { return port_; }
  const std::string& token() const { return token_; }
  const std::string& line() const { return line_; }
  Process& process() { return *process_; }
  std::string err() const { return slurp(capture_ / "stderr"); }

 private:
  fs::path capture_;
  std::optional<Process> process_;
  std::string line_, token_;
  int port_ = 0;
};

/// Sets a receive timeout on a socket (the clients' reads fail instead of hanging).
inline void set_timeout(tcp::socket& s, int seconds) {
  timeval tv{seconds, 0};
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  ::setsockopt(s.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
}

/// One HTTP GET to 127.0.0.1:port; the response (status 0 when the exchange failed).
inline http::response<http::string_body> http_get(int port, const std::string& target,
                                                  const std::vector<std::pair<std::string, std::string>>& headers = {},
                                                  const std::string& host = "") {
  asio::io_context ioc;
  tcp::socket s(ioc);
  http::response<http::string_body> res;
  beast::error_code ec;
  s.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
  if (ec) return res;
  set_timeout(s, 10);
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, host.empty() ? "127.0.0.1:" + std::to_string(port) : host);
  for (const auto& [k, v] : headers) req.set(k, v);
  http::write(s, req, ec);
  if (ec) return res;
  beast::flat_buffer b;
  http::read(s, b, res, ec);
  if (ec) res.result(0);
  return res;
}

/// The HTTP status the server answers a WebSocket upgrade request with (101: switching protocols; 0
/// when the exchange failed), the request made and the response read by Beast's HTTP layer.
inline unsigned upgrade_status(int port, const std::string& target, const std::string& origin = "", const std::string& host = "") {
  std::vector<std::pair<std::string, std::string>> h = {
      {"Connection", "Upgrade"}, {"Upgrade", "websocket"}, {"Sec-WebSocket-Version", "13"}, {"Sec-WebSocket-Key", "dGhlIHNhbXBsZSBub25jZQ=="}};
  if (!origin.empty()) h.emplace_back("Origin", origin);
  asio::io_context ioc;
  tcp::socket s(ioc);
  beast::error_code ec;
  s.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
  if (ec) return 0;
  set_timeout(s, 10);
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, host.empty() ? "127.0.0.1:" + std::to_string(port) : host);
  for (const auto& [k, v] : h) req.set(k, v);
  http::write(s, req, ec);
  if (ec) return 0;
  beast::flat_buffer b;
  http::response_parser<http::empty_body> p;
  p.skip(true);  // the header is all there is to read (a 101 has no body)
  http::read_header(s, b, p, ec);
  return ec ? 0 : p.get().result_int();
}

/// A WebSocket client of `/ws`.
class WsClient {
 public:
  /// Connects and upgrades; `error()` says why not (a refused upgrade: the HTTP status in `status()`).
  WsClient(int port, const std::string& target, const std::string& origin = "", const std::string& host = "")
      : ws_(ioc_) {
    beast::error_code ec;
    ws_.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
    if (ec) {
      error_ = ec.message();
      return;
    }
    set_timeout(ws_.next_layer(), 20);
    ws_.read_message_max(64 * 1024 * 1024);
    ws_.set_option(websocket::stream_base::decorator([origin](websocket::request_type& req) {
      if (!origin.empty()) req.set(http::field::origin, origin);
    }));
    websocket::response_type res;
    ws_.handshake(res, host.empty() ? "127.0.0.1:" + std::to_string(port) : host, target, ec);
    status_ = res.result_int();
    if (ec) error_ = ec.message();
    else open_ = true;
  }
  ~WsClient() {
    if (open_) {
      beast::error_code ec;
      ws_.next_layer().close(ec);
    }
  }
  bool open() const { return open_; }
  const std::string& error() const { return error_; }
  unsigned status() const { return status_; }

  void send(const std::string& text) {
    ws_.text(true);
    beast::error_code ec;
    ws_.write(asio::buffer(text), ec);
    if (ec) error_ = ec.message();
  }
  void send(const nlohmann::json& j) { send(j.dump()); }

  /// The next message (null when the read failed: `error()`, `close_code()`).
  nlohmann::json next() {
    beast::flat_buffer b;
    beast::error_code ec;
    ws_.read(b, ec);
    if (ec) {
      error_ = ec.message();
      open_ = false;
      return nullptr;
    }
    return nlohmann::json::parse(beast::buffers_to_string(b.data()), nullptr, false);
  }
  /// The next message of `type`, others skipped (an empty object when a read failed).
  nlohmann::json next(const std::string& type) {
    for (int i = 0; i < 100000; ++i) {
      nlohmann::json j = next();
      if (!j.is_object()) return nlohmann::json::object();  // the read failed
      if (j.value("type", "") == type) return j;
    }
    return nlohmann::json::object();
  }
  /// The close code the server sent (after next() failed with "closed").
  int close_code() const { return ws_.reason().code; }
  /// Closes the connection abruptly (as a closed browser tab's TCP).
  void drop() {
    beast::error_code ec;
    ws_.next_layer().close(ec);
    open_ = false;
  }

 private:
  asio::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  std::string error_;
  unsigned status_ = 0;
  bool open_ = false;
};

/// The rows of a CSV file (header first), each split at commas.
inline std::vector<std::vector<std::string>> csv_rows(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::size_t i = 0;
    while (true) {
      const std::size_t j = line.find(',', i);
      cells.push_back(line.substr(i, j == std::string::npos ? std::string::npos : j - i));
      if (j == std::string::npos) break;
      i = j + 1;
    }
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace fuselab::test
