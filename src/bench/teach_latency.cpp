#include "bench/teach_latency.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "core/files.h"

extern char** environ;

namespace fuselab::bench {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kChromedriver = "/usr/bin/chromedriver";
const char* const kChromium[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser"};

bool executable(const fs::path& p) { return ::access(p.c_str(), X_OK) == 0; }

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t at = 0;
  while (at <= dirs.size()) {
    const std::size_t end = dirs.find(':', at);
    const std::string d = dirs.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (!d.empty() && executable(fs::path(d) / name)) return true;
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return false;
}

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of("\n\r ");
  if (end == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

double number(const nlohmann::json& j, const char* a, const char* b = nullptr) {
  const nlohmann::json& v = b ? j.at(a).at(b) : j.at(a);
  return v.get<double>();
}

}  // namespace

std::string teach_latency_script() {
  const std::string needs = " (Debian packages chromium, chromium-driver, python3-selenium, python3-yaml; tools/setup installs them)";
  if (!executable(kPython)) throw RunError(std::string("bench --teach needs ") + kPython + " to run, not there" + needs);
  bool chromium = false;
  for (const char* c : kChromium) chromium = chromium || executable(c);
  if (!chromium) throw RunError("bench --teach needs headless Chromium: neither /usr/bin/chromium nor /usr/bin/chromium-browser is there to run" + needs);
  if (!executable(kChromedriver)) throw RunError(std::string("bench --teach needs ") + kChromedriver + " to run, not there" + needs);
  if (!on_path("unshare")) throw RunError("bench --teach needs unshare (util-linux) for its network namespace, not found on PATH");
  const fs::path d = data_dir();
  std::error_code ec;
  for (const fs::path& p : {d / "bench" / "latency.py", d / "tests" / "web" / "browser" / "latency.py"})
    if (fs::exists(p, ec) && fs::exists(p.parent_path() / "browser.py", ec)) return p.string();
  throw RunError("bench --teach: latency.py (with browser.py) is neither in " + (d / "bench").string() + " nor in " +
                 (d / "tests" / "web" / "browser").string());
}

TeachFigures teach_figures_from_report(const nlohmann::json& r) {
  TeachFigures f;
  f.events = r.at("events").get<int>();
  f.period_ms = number(r, "control_period_ms");
  f.median_ms = number(r, "latency_ms", "median");
  f.p95_ms = number(r, "latency_ms", "p95");
  f.max_ms = number(r, "latency_ms", "max");
  f.fps_median = number(r, "fps", "median");
  f.fps_p5 = number(r, "fps", "p5");
  f.latency_ok = f.p95_ms <= f.period_ms + kTeachLatencySlack_ms;
  f.fps_ok = f.fps_median >= kTeachMinFps;
  return f;
}

TeachFigures measure_teach(const std::string& fuselab_exe, int presses) {
  const std::string script = teach_latency_script();
  std::string tmpl = (fs::temp_directory_path() / "fuselab-bench-teach-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw RunError(std::string("bench: cannot make a temporary folder: ") + std::strerror(errno));
  const std::string dir = tmpl, out = dir + "/report.json", err = dir + "/stderr.txt";
  std::vector<std::string> args = {kPython, script, fuselab_exe, data_dir().string(), "--presses", std::to_string(presses), "--json"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  ::posix_spawn_file_actions_init(&fa);
  ::posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ::posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, kPython, &fa, nullptr, argv.data(), environ);
  ::posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  if (rc == 0)
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  const bool ok = rc == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::string report, why;
  std::error_code ec;
  if (ok) report = read_file(out);
  else why = rc != 0 ? std::strerror(rc) : (fs::exists(err, ec) ? last_line(read_file(err)) : "");
  fs::remove_all(dir, ec);
  if (!ok) throw RunError("bench --teach: " + script + " failed" + (why.empty() ? "" : ": " + why));
  try {
    return teach_figures_from_report(nlohmann::json::parse(report));
  } catch (const nlohmann::json::exception& e) {
    throw RunError(std::string("bench --teach: ") + script + " gave no report: " + e.what());
  }
}

nlohmann::json to_json(const TeachFigures& f) {
  return {{"events", f.events},
          {"control_period_ms", f.period_ms},
          {"latency_ms", {{"median", f.median_ms}, {"p95", f.p95_ms}, {"max", f.max_ms}}},
          {"fps", {{"median", f.fps_median}, {"p5", f.fps_p5}}},
          {"targets", {{"latency_p95_max_ms", f.period_ms + kTeachLatencySlack_ms}, {"fps_median_min", kTeachMinFps}}},
          {"latency_ok", f.latency_ok},
          {"fps_ok", f.fps_ok},
          {"meets_targets", f.latency_ok && f.fps_ok}};
}

}  // namespace fuselab::bench
