#include "bench/paper.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <vector>

#include "core/error.h"
#include "core/files.h"
#include "experiment/sweep.h"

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
  PaperFigures f;
  const bool ok = rc == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::exception_ptr unreadable;  // the folder goes whatever happens while reading it
  if (ok) {
    try {
      j = nlohmann::json::parse(read_file(timings));
      if (std::filesystem::is_directory(out + "/units")) read_simulated(out, f);
    } catch (...) {
      unreadable = std::current_exception();
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (unreadable) std::rethrow_exception(unreadable);
  if (!ok) throw RunError("bench: fuselab paper --reps " + std::to_string(reps) + " --jobs " + std::to_string(jobs) + " failed");
  f.reps = reps;
  f.jobs = j.at("jobs").get<int>();
  f.wall_s = j.at("wall_s").get<double>();
  for (const auto& [k, v] : j.at("process_s").items()) {
    f.process_s[k] = v.get<double>();
    f.process_total_s += v.get<double>();
  }
  return f;
}

void read_simulated(const std::string& paper_dir, PaperFigures& f) {
  std::vector<nlohmann::json> units;
  try {
    units = read_units(paper_dir);
  } catch (const InputError& e) {
    throw RunError(std::string("bench: ") + e.what());
  }
  for (const nlohmann::json& u : units) {
    try {
      const auto add = [&](const std::string& part, const std::string& outcome, const nlohmann::json& o) {
        SimulatedRuns& s = f.simulated[part][outcome];
        ++s.runs;
        s.sim_s += o.at("duration_s").get<double>();
        if (o.at("stalled").get<bool>()) ++s.stalled;
      };
      add("demonstrations", u.at("arrived").get<bool>() ? "arrived" : "not_arrived", u.at("outcome"));
      for (const auto& v : u.at("validations")) add("validation", v.at("observed").get<std::string>(), v.at("outcome"));
      if (u.contains("generalization"))
        for (const auto& g : u.at("generalization")) add("generalization", g.at("observed").get<std::string>(), g.at("outcome"));
      if (u.contains("reproduction") && u.at("reproduction").contains("starts")) {
        // each rollout drives the whole horizon (docs/learning.md, the reproduction diagnostic)
        const nlohmann::json& r = u.at("reproduction");
        for (std::size_t k = 0; k < r.at("starts").size(); ++k) {
          SimulatedRuns& s = f.simulated["diagnostics"]["rollout"];
          ++s.runs;
          s.sim_s += r.at("horizon_s").get<double>();
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw RunError(std::string("bench: a unit file of ") + paper_dir + " lacks a run's time: " + e.what());
    }
  }
}

nlohmann::json to_json(const PaperFigures& f) {
  nlohmann::json process = nlohmann::json::object();
  for (const auto& [k, v] : f.process_s) process[k] = v;
  nlohmann::json simulated = nlohmann::json::object();
  for (const auto& [part, by] : f.simulated) {
    SimulatedRuns all;
    nlohmann::json by_outcome = nlohmann::json::object();
    for (const auto& [outcome, s] : by) {
      by_outcome[outcome] = {{"runs", s.runs}, {"sim_s", s.sim_s}, {"stalled", s.stalled}};
      all.runs += s.runs;
      all.stalled += s.stalled;
      all.sim_s += s.sim_s;
    }
    nlohmann::json p = {{"runs", all.runs}, {"sim_s", all.sim_s}, {"stalled", all.stalled}, {"by_outcome", by_outcome}};
    const auto it = f.process_s.find(part);
    p["process_ms_per_sim_s"] = it != f.process_s.end() && all.sim_s > 0.0 ? nlohmann::json(1000.0 * it->second / all.sim_s)
                                                                            : nlohmann::json(nullptr);
    simulated[part] = p;
  }
  return {{"reps", f.reps},         {"jobs", f.jobs},
          {"wall_s", f.wall_s},     {"process_s", process},
          {"process_total_s", f.process_total_s}, {"simulated", simulated}};
}

}  // namespace fuselab::bench
