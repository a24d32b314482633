#include "core/kill_point.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

namespace fuselab {
namespace {

struct Target {
  std::string name;
  long at = 0;  // 0: no kill point is armed
};

const Target& target() {
  static const Target t = [] {
    Target r;
    const char* env = std::getenv("FUSELAB_KILL_AT");
    if (!env || !*env) return r;
    const std::string s = env;
    const auto colon = s.find(':');
    r.name = s.substr(0, colon);
    r.at = colon == std::string::npos ? 1 : std::atol(s.c_str() + colon + 1);
    return r;
  }();
  return t;
}

std::atomic<long> g_passes{0};

}  // namespace

void kill_point(const char* name) {
  const Target& t = target();
  if (t.at <= 0 || t.name != name) return;
  if (g_passes.fetch_add(1) + 1 == t.at) ::kill(::getpid(), SIGKILL);
}

}  // namespace fuselab
