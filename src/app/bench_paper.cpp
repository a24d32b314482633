#include "app/bench_paper.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/files.h"

extern char** environ;

namespace fuselab::app {

nlohmann::json paper_timing(int reps, int jobs) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "fuselab-bench-paper-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw RunError(std::string("bench: cannot make a temporary folder: ") + std::strerror(errno));
  const std::string dir = tmpl, out = dir + "/paper", timings = dir + "/timings.json";
  std::vector<std::string> args = {"/proc/self/exe", "paper", "--reps", std::to_string(reps), "--jobs", std::to_string(jobs),
                                   "--out", out, "--timings", timings};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (rc == 0)
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  nlohmann::json j;
  const bool ok = rc == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (ok) j = nlohmann::json::parse(read_file(timings));
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (!ok) throw RunError("bench: fuselab paper --reps " + std::to_string(reps) + " --jobs " + std::to_string(jobs) + " failed");
  double total = 0.0;
  for (const auto& [k, v] : j["process_s"].items()) total += v.get<double>();
  j["process_total_s"] = total;
  j["reps"] = reps;
  return j;
}

}  // namespace fuselab::app
