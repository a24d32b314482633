#include "world/world_prefetch.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>

#include "core/files.h"
#include "world/sdf_loader.h"
#include "world/world_cache.h"
#include "world/world_codec.h"

namespace fuselab {
namespace {

WorldPrefetch* g_active = nullptr;

bool write_all(int fd, const std::string& s) {
  std::size_t at = 0;
  while (at < s.size()) {
    const ssize_t n = ::write(fd, s.data() + at, s.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += static_cast<std::size_t>(n);
  }
  return true;
}

/// One record: path, text, encoded world. False when `in` has no complete record at `at`.
bool read_record(const std::string& in, std::size_t& at, std::string& path, std::string& text, std::string& world) {
  return read_framed(in, at, path) && read_framed(in, at, text) && read_framed(in, at, world);
}

}  // namespace

WorldPrefetch* WorldPrefetch::active() { return g_active; }

WorldPrefetch::WorldPrefetch(const std::vector<std::string>& paths) {
  std::vector<std::string> unique;
  for (const auto& p : paths)
    if (std::find(unique.begin(), unique.end(), p) == unique.end()) unique.push_back(p);
  if (g_active == nullptr) g_active = this;
  // The worlds the cache holds are taken from it here, and only the others are parsed.
  WorldCache& cache = world_cache();
  std::vector<std::string> to_parse;
  for (const auto& path : unique) {
    std::optional<WorldDesc> w;
    std::string text;
    try {
      text = read_file(path);
      w = cache.lookup(path, text);
    } catch (...) {
      // left to load_sdf_world
    }
    if (w)
      held_.push_back({path, std::move(text), std::move(*w)});
    else
      to_parse.push_back(path);
  }
  unique = std::move(to_parse);
  if (unique.size() < 2) return;
  own_paths_ = {unique.back()};
  helper_paths_.assign(unique.begin(), unique.end() - 1);
  int fds[2];
  if (::pipe(fds) != 0) {  // no helper: every world is parsed by load_sdf_world
    helper_paths_.clear();
    return;
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    helper_paths_.clear();
    return;
  }
  if (pid == 0) {
    // The helper: quiet (its parent reports everything), gone with its parent, and it never returns.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::close(fds[0]);
    std::string out;
    for (const auto& path : helper_paths_) {
      try {
        std::string text = read_file(path);
        SdfInputs inputs;
        const WorldDesc parsed = parse_sdf_world(text, path, &inputs);
        cache.store(path, text, parsed, inputs);  // the helper keeps what it parsed, as load_sdf_world would
        std::string world = encode_world(parsed);
        append_framed(out, path);
        append_framed(out, text);
        append_framed(out, world);
      } catch (...) {
        // left to the parent's load_sdf_world, which reports it
      }
    }
    ::_exit(write_all(fds[1], out) ? 0 : 1);
  }
  ::close(fds[1]);
  helper_ = pid;
  started_ = true;
  fd_ = fds[0];
}

WorldPrefetch::~WorldPrefetch() {
  if (fd_ >= 0) ::close(fd_);
  if (helper_ > 0) {
    if (!collected_) ::kill(helper_, SIGKILL);
    int status;
    while (::waitpid(helper_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (g_active == this) g_active = nullptr;
}

void WorldPrefetch::parse_here() {
  for (const auto& path : own_paths_) {
    try {
      std::string text = read_file(path);
      SdfInputs inputs;
      WorldDesc world = parse_sdf_world(text, path, &inputs);
      world_cache().store(path, text, world, inputs);
      held_.push_back({path, std::move(text), std::move(world)});
    } catch (...) {
      // left to load_sdf_world
    }
  }
  own_paths_.clear();
}

void WorldPrefetch::collect_helper() {
  if (collected_ || helper_ <= 0) return;
  collected_ = true;
  std::string in;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    in.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(helper_, &status, 0) < 0 && errno == EINTR) {
  }
  helper_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return;  // nothing it sent is trusted
  std::size_t at = 0;
  std::string path, text, world;
  while (at < in.size() && read_record(in, at, path, text, world)) {
    try {
      held_.push_back({path, text, decode_world(world)});
    } catch (const std::exception&) {
      return;
    }
  }
}

std::optional<WorldDesc> WorldPrefetch::take(const std::string& path, const std::string& text) {
  if (std::find(helper_paths_.begin(), helper_paths_.end(), path) != helper_paths_.end()) collect_helper();
  for (const auto& h : held_)
    if (h.path == path && h.text == text) return h.world;
  return std::nullopt;
}

}  // namespace fuselab
