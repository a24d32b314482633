#include "bench/paper.h"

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

PaperFigures measure_paper(const std::string& fuselab_exe, int reps, int jobs) {
  std::string tmpl = (std::filesystem::temp_directory_path() / "fuselab-bench-paper-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw RunError(std::string("bench: cannot make a temporary folder: ") + std::strerror(errno));
  const std::string dir = tmpl, out = dir + "/paper", timings = dir + "/timings.json";
  std::vector<std::string> args = {fuselab_exe, "paper", "--reps", std::to_string(reps), "--jobs", std::to_string(jobs),
                                   "--out", out, "--timings", timings};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, fuselab_exe.c_str(), nullptr, nullptr, argv.data(), environ);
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
  PaperFigures f;
  f.reps = reps;
  f.jobs = j.at("jobs").get<int>();
  f.wall_s = j.at("wall_s").get<double>();
  for (const auto& [k, v] : j.at("process_s").items()) {
    f.process_s[k] = v.get<double>();
    f.process_total_s += v.get<double>();
  }
  return f;
}

nlohmann::json to_json(const PaperFigures& f) {
  nlohmann::json process = nlohmann::json::object();
  for (const auto& [k, v] : f.process_s) process[k] = v;
  return {{"reps", f.reps}, {"jobs", f.jobs}, {"wall_s", f.wall_s}, {"process_s", process}, {"process_total_s", f.process_total_s}};
}

}  // namespace fuselab::bench
