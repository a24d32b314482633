#pragma once
/// \file The rules every request to a FuseLab web server passes (docs/teach.md, "Security model"),
/// as plain functions of the request's fields: the session token, the Host and Origin, and the
/// mapping of a URL path to a file of the page folder. No networking here (web/server.h uses them).
#include <filesystem>
#include <optional>
#include <string>

namespace fuselab::web {

/// 32 lowercase hex digits: 128 bits from the operating system (getrandom). Throws RunError when it
/// cannot get them.
std::string make_token();

/// The cookie that carries the token after the first page load: `fuselab_token_<port>`.
std::string token_cookie_name(int port);

/// The value of query parameter `name` in a request target ("/x?a=1&token=T" → "T"); nullopt when absent.
std::optional<std::string> query_value(const std::string& target, const std::string& name);
/// The value of cookie `name` in a Cookie header ("a=1; fuselab_token_8765=T"); nullopt when absent.
std::optional<std::string> cookie_value(const std::string& cookie_header, const std::string& name);
/// True when the target's `token` query parameter, or else the cookie, equals `token` (compared in
/// constant time).
bool token_ok(const std::string& target, const std::string& cookie_header, const std::string& token, int port);

/// True when `host` (a Host header) names this server: `BIND:PORT` (`[BIND]:PORT` for IPv6),
/// `localhost:PORT` or `127.0.0.1:PORT` (any case). An empty Host, or one naming any other host (a
/// DNS name pointed at this machine: DNS rebinding), is refused.
bool host_ok(const std::string& host, const std::string& bind_address, int port);
/// True when `origin` is absent (empty) or `http://H` with H passing host_ok.
bool origin_ok(const std::string& origin, const std::string& bind_address, int port);

/// The path part of a target (before `?`).
std::string target_path(const std::string& target);
/// The file of `page_dir` a URL path names ("/" → index.html), or nullopt (the server answers 404)
/// for: any `%` escape, a `..` or `.` segment, a backslash, an empty segment ("//"), a path that does
/// not start with "/", a file that is not a regular file, and a file whose real path (symlinks
/// resolved) is outside the page folder's real path.
std::optional<std::filesystem::path> static_file(const std::filesystem::path& page_dir, const std::string& path);
/// The same for `fuselab view`: "/" and a path ending in "/" name a folder (returned as such when it is
/// one inside the root, for a listing); anything else as static_file, with "/" mapped to the root.
std::optional<std::filesystem::path> static_entry(const std::filesystem::path& root, const std::string& path);
/// An HTML page listing `folder` (its entries sorted, folders with a trailing "/", names escaped, links
/// relative), titled with `url_path`.
std::string folder_listing(const std::filesystem::path& folder, const std::string& url_path);
/// Content-Type for a file name by its extension (text/html; charset=utf-8, text/css, text/javascript,
/// application/json, image/png, image/svg+xml, …; application/octet-stream otherwise).
std::string content_type(const std::filesystem::path& file);

}  // namespace fuselab::web
