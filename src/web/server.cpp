#include "web/server.h"

#include <csignal>
#include <deque>
#include <iostream>
#include <map>
#include <optional>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "core/error.h"
#include "core/files.h"
#include "web/http_guard.h"

namespace fuselab::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
namespace fs = std::filesystem;

ServerHandler::~ServerHandler() = default;

void log_line(const std::string& message) { std::cerr << "fuselab: teach: " << message << std::endl; }

namespace {

// A client whose queue grows past this many messages does not read: it is closed.
constexpr std::size_t kMaxQueuedMessages = 20000;
constexpr std::size_t kMaxRequestBytes = 64 * 1024;

}  // namespace

class WsSession;

struct Server::Impl {
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  ServerOptions options;
  ServerHandler* handler = nullptr;
  int port = 0;
  int next_id = 1;
  std::map<int, std::weak_ptr<WsSession>> sessions;
  std::optional<asio::signal_set> signals;
  std::function<void(int)> on_signal;

  void accept();
  void wait_signal();
};

namespace {

std::string field(const http::request<http::string_body>& req, http::field f) {
  const auto it = req.find(f);
  return it == req.end() ? std::string() : std::string(it->value());
}

}  // namespace

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, Server::Impl& server) : ws_(std::move(socket)), server_(server) {}

  void accept(http::request<http::string_body> req) {
    ws_.read_message_max(kMaxMessageBytes);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "fuselab"); }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void send(std::shared_ptr<const std::string> text) {
    if (!open_) return;
    if (queue_.size() >= kMaxQueuedMessages) {
      log_line("client " + std::to_string(id_) + " does not read its messages: closed");
      beast::error_code ec;
      beast::get_lowest_layer(ws_).close(ec);
      return;
    }
    queue_.push_back(std::move(text));
    if (queue_.size() == 1) write();
  }

  bool idle() const { return queue_.empty(); }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    open_ = true;
    id_ = server_.next_id++;
    server_.sessions[id_] = weak_from_this();
    server_.handler->on_open(id_);
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      if (ec == websocket::error::message_too_big)
        log_line("client " + std::to_string(id_) + " sent a message over " + std::to_string(kMaxMessageBytes) +
                 " bytes: closed (1009)");
      closed();
      return;
    }
    const bool text = ws_.got_text();
    const std::string message = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (text) server_.handler->on_text(id_, message);
    else server_.handler->on_binary(id_);
    read();
  }

  void write() {
    ws_.text(true);
    ws_.async_write(asio::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->queue_.clear();
        return;  // the read side reports the failure
      }
      self->queue_.pop_front();
      if (!self->queue_.empty()) self->write();
    });
  }

  void closed() {
    if (!open_) return;
    open_ = false;
    queue_.clear();
    server_.sessions.erase(id_);
    server_.handler->on_close(id_);
  }

  websocket::stream<tcp::socket> ws_;
  Server::Impl& server_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  int id_ = 0;
  bool open_ = false;
};

namespace {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Server::Impl& server) : socket_(std::move(socket)), server_(server) {}

  void read() {
    parser_.emplace();
    parser_->body_limit(kMaxRequestBytes);
    parser_->header_limit(16 * 1024);
    http::async_read(socket_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) {
      beast::error_code ignored;
      socket_.shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    http::request<http::string_body> req = parser_->release();
    const std::string target(req.target());
    const ServerOptions& o = server_.options;
    if (!host_ok(field(req, http::field::host), o.bind_address, server_.port) ||
        !origin_ok(field(req, http::field::origin), o.bind_address, server_.port)) {
      log_line("refused " + target_path(target) + ": Host or Origin names another host");
      return reply(req, http::status::forbidden, "forbidden: another host\n", "text/plain; charset=utf-8");
    }
    if (!token_ok(target, field(req, http::field::cookie), o.token, server_.port)) {
      log_line("refused " + target_path(target) + ": no valid token");
      return reply(req, http::status::forbidden, "forbidden: no valid token\n", "text/plain; charset=utf-8");
    }
    const std::string path = target_path(target);
    if (websocket::is_upgrade(req)) {
      if (path != "/ws" || !o.websocket) return reply(req, http::status::not_found, "not found\n", "text/plain; charset=utf-8");
      std::make_shared<WsSession>(std::move(socket_), server_)->accept(std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return reply(req, http::status::method_not_allowed, "method not allowed\n", "text/plain; charset=utf-8");
    const auto file = o.list_folders ? static_entry(o.page_dir, path) : static_file(o.page_dir, path);
    if (!file) return reply(req, http::status::not_found, "not found\n", "text/plain; charset=utf-8");
    std::error_code dir_ec;
    if (fs::is_directory(*file, dir_ec))
      return reply(req, http::status::ok, folder_listing(*file, path), "text/html; charset=utf-8",
                   query_value(target, "token").has_value());
    std::string body;
    try {
      body = read_file(*file);
    } catch (const std::exception&) {
      return reply(req, http::status::not_found, "not found\n", "text/plain; charset=utf-8");
    }
    reply(req, http::status::ok, std::move(body), content_type(*file), query_value(target, "token").has_value());
  }

  void reply(const http::request<http::string_body>& req, http::status status, std::string body, const std::string& type,
             bool set_cookie = false) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req.version());
    res->set(http::field::server, "fuselab");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->set("X-Frame-Options", "DENY");
    res->set("Referrer-Policy", "no-referrer");
    res->set("Content-Security-Policy",
             "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; connect-src 'self'; "
             "frame-ancestors 'none'");
    if (set_cookie)
      res->set(http::field::set_cookie, token_cookie_name(server_.port) + "=" + server_.options.token +
                                            "; Path=/; HttpOnly; SameSite=Strict");
    const bool head = req.method() == http::verb::head;
    res->content_length(body.size());
    if (!head) res->body() = std::move(body);
    res->keep_alive(req.keep_alive() && status == http::status::ok);
    const bool keep = res->keep_alive();
    http::async_write(socket_, *res, [self = shared_from_this(), res, keep](beast::error_code ec, std::size_t) {
      if (!ec && keep) return self->read();
      beast::error_code ignored;
      self->socket_.shutdown(tcp::socket::shutdown_both, ignored);
    });
  }

  tcp::socket socket_;
  Server::Impl& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void Server::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->read();
    if (acceptor.is_open()) accept();
  });
}

void Server::Impl::wait_signal() {
  signals->async_wait([this](beast::error_code ec, int sig) {
    if (ec) return;
    if (on_signal) on_signal(sig);
    wait_signal();
  });
}

Server::Server(const ServerOptions& options, ServerHandler& handler) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->handler = &handler;
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(options.bind_address, ec);
  if (ec) throw InputError("--bind", 0, "'" + options.bind_address + "' is not an IP address");
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options.port));
  const std::string where = options.bind_address + ":" + std::to_string(options.port);
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (ec == asio::error::address_in_use) throw InputError("--port", 0, where + " is in use");
  if (ec) throw InputError("--bind", 0, "cannot listen on " + where + ": " + ec.message());
  impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw InputError("--bind", 0, "cannot listen on " + where + ": " + ec.message());
  impl_->port = impl_->acceptor.local_endpoint().port();
  impl_->accept();
}

Server::~Server() {
  beast::error_code ec;
  impl_->acceptor.close(ec);
  if (impl_->signals) impl_->signals->cancel(ec);
}

int Server::port() const { return impl_->port; }

void Server::send(int client, const std::string& text) {
  const auto it = impl_->sessions.find(client);
  if (it == impl_->sessions.end()) return;
  if (const auto s = it->second.lock()) s->send(std::make_shared<const std::string>(text));
}

void Server::broadcast(const std::string& text) {
  const auto shared = std::make_shared<const std::string>(text);
  std::vector<std::shared_ptr<WsSession>> open;
  for (const auto& [id, weak] : impl_->sessions)
    if (auto s = weak.lock()) open.push_back(std::move(s));
  for (const auto& s : open) s->send(shared);
}

std::size_t Server::clients() const { return impl_->sessions.size(); }

void Server::run_until(std::chrono::steady_clock::time_point deadline) {
  if (impl_->ioc.stopped()) impl_->ioc.restart();
  impl_->ioc.run_until(deadline);
}

void Server::interrupt() { impl_->ioc.stop(); }

void Server::flush(std::chrono::steady_clock::time_point deadline) {
  const auto idle = [this] {
    for (const auto& [id, weak] : impl_->sessions)
      if (const auto s = weak.lock(); s && !s->idle()) return false;
    return true;
  };
  while (!idle() && std::chrono::steady_clock::now() < deadline) {
    if (impl_->ioc.stopped()) impl_->ioc.restart();
    impl_->ioc.run_one_until(deadline);
  }
}

void Server::watch_signals(std::function<void(int)> on_signal) {
  impl_->on_signal = std::move(on_signal);
  impl_->signals.emplace(impl_->ioc, SIGINT, SIGTERM);
  impl_->wait_signal();
}

}  // namespace fuselab::web
