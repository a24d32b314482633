#include "web/http_guard.h"

#include <sys/random.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace fuselab::web {

namespace fs = std::filesystem;

std::string make_token() {
  unsigned char bytes[16];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw RunError(std::string("cannot get random bytes for the session token: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static const char hex[] = "0123456789abcdef";
  std::string t;
  for (const unsigned char b : bytes) {
    t += hex[b >> 4];
    t += hex[b & 15];
  }
  return t;
}

std::string token_cookie_name(int port) { return "fuselab_token_" + std::to_string(port); }

std::optional<std::string> query_value(const std::string& target, const std::string& name) {
  const auto q = target.find('?');
  if (q == std::string::npos) return std::nullopt;
  std::size_t i = q + 1;
  while (i <= target.size()) {
    std::size_t j = target.find('&', i);
    if (j == std::string::npos) j = target.size();
    const std::string part = target.substr(i, j - i);
    const auto eq = part.find('=');
    if (part.substr(0, eq) == name) return eq == std::string::npos ? std::string() : part.substr(eq + 1);
    i = j + 1;
  }
  return std::nullopt;
}

std::optional<std::string> cookie_value(const std::string& cookie_header, const std::string& name) {
  std::size_t i = 0;
  while (i < cookie_header.size()) {
    std::size_t j = cookie_header.find(';', i);
    if (j == std::string::npos) j = cookie_header.size();
    std::string part = cookie_header.substr(i, j - i);
    const auto b = part.find_first_not_of(' ');
    part = b == std::string::npos ? "" : part.substr(b);
    const auto eq = part.find('=');
    if (eq != std::string::npos && part.substr(0, eq) == name) return part.substr(eq + 1);
    i = j + 1;
  }
  return std::nullopt;
}

namespace {

bool equal_constant_time(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

bool token_ok(const std::string& target, const std::string& cookie_header, const std::string& token, int port) {
  if (token.empty()) return false;
  if (const auto q = query_value(target, "token")) return equal_constant_time(*q, token);
  if (const auto c = cookie_value(cookie_header, token_cookie_name(port))) return equal_constant_time(*c, token);
  return false;
}

bool host_ok(const std::string& host, const std::string& bind_address, int port) {
  const std::string h = lower(host), p = ":" + std::to_string(port);
  if (h.empty()) return false;
  if (h == "localhost" + p || h == "127.0.0.1" + p) return true;
  const std::string b = lower(bind_address);
  return h == b + p || h == "[" + b + "]" + p;
}

bool origin_ok(const std::string& origin, const std::string& bind_address, int port) {
  if (origin.empty()) return true;
  const std::string o = lower(origin), scheme = "http://";
  return o.compare(0, scheme.size(), scheme) == 0 && host_ok(o.substr(scheme.size()), bind_address, port);
}

std::string target_path(const std::string& target) { return target.substr(0, target.find('?')); }

namespace {

// The checked file or folder `rel` (no leading "/") names inside `root`; `folder`: a folder is wanted.
std::optional<fs::path> inside(const fs::path& root_dir, const std::string& rel, bool folder) {
  fs::path out;
  std::size_t i = 0;
  while (!rel.empty() && i <= rel.size()) {
    std::size_t j = rel.find('/', i);
    if (j == std::string::npos) j = rel.size();
    const std::string seg = rel.substr(i, j - i);
    if (seg.empty() || seg == "." || seg == "..") return std::nullopt;
    out /= seg;
    i = j + 1;
  }
  std::error_code ec;
  const fs::path root = fs::canonical(root_dir, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(root / out, ec);
  if (ec || (folder ? !fs::is_directory(file, ec) : !fs::is_regular_file(file, ec))) return std::nullopt;
  // the real path (symlinks resolved) must lie inside the root's
  const auto mismatch = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (mismatch.first != root.end()) return std::nullopt;
  return file;
}

bool plain_path(const std::string& path) {
  return !path.empty() && path[0] == '/' && path.find('%') == std::string::npos && path.find('\\') == std::string::npos &&
         path.find('\0') == std::string::npos;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

std::optional<fs::path> static_entry(const fs::path& root, const std::string& path) {
  if (!plain_path(path)) return std::nullopt;
  if (path == "/") return inside(root, "", true);
  if (path.back() == '/') {
    const std::string rel = path.substr(1, path.size() - 2);
    if (rel.empty()) return std::nullopt;  // "//"
    return inside(root, rel, true);
  }
  return inside(root, path.substr(1), false);
}

std::string folder_listing(const fs::path& folder, const std::string& url_path) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.') continue;  // temporaries and hidden files
    names.push_back(n + (e.is_directory(ec) ? "/" : ""));
  }
  std::sort(names.begin(), names.end());
  std::string h = "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(url_path) +
                  "</title></head>\n<body><h1>" + html_escape(url_path) + "</h1>\n<ul>\n";
  if (url_path != "/") h += "<li><a href=\"../\">../</a></li>\n";
  for (const auto& n : names) h += "<li><a href=\"" + html_escape(n) + "\">" + html_escape(n) + "</a></li>\n";
  return h + "</ul></body></html>\n";
}

std::optional<fs::path> static_file(const fs::path& page_dir, const std::string& path) {
  if (!plain_path(path)) return std::nullopt;
  const std::string rel = path == "/" ? "index.html" : path.substr(1);
  if (rel.empty()) return std::nullopt;
  return inside(page_dir, rel, false);
}

std::string content_type(const fs::path& file) {
  const std::string e = lower(file.extension().string());
  if (e == ".html" || e == ".htm") return "text/html; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".ico") return "image/x-icon";
  if (e == ".txt" || e == ".md" || e == ".csv") return "text/plain; charset=utf-8";
  if (e == ".woff2") return "font/woff2";
  return "application/octet-stream";
}

}  // namespace fuselab::web
