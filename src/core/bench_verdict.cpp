#include "core/bench_verdict.h"

namespace fuselab {

std::vector<BrokenFigure> broken_figures(const nlohmann::json& summary) {
  struct Rule {
    const char* figure;
    const char* meaning;  // what false means
  };
  static const Rule rules[] = {
      {"run_repeats_identical", "two runs of the same inputs gave different states"},
      {"camera_run_same_state_as_camera_off", "the run with the camera on ended in another state than with it off"},
  };
  std::vector<BrokenFigure> out;
  for (const Rule& r : rules) {
    const auto it = summary.is_object() ? summary.find(r.figure) : summary.end();
    if (!summary.is_object() || it == summary.end()) out.push_back({r.figure, "is missing from the summary"});
    else if (!it->is_boolean()) out.push_back({r.figure, "is not true or false but " + it->dump()});
    else if (!it->get<bool>()) out.push_back({r.figure, std::string("is false: ") + r.meaning});
  }
  return out;
}

std::string bench_verdict_line(const std::vector<BrokenFigure>& broken) {
  std::string line = "bench: ";
  for (std::size_t i = 0; i < broken.size(); ++i) line += (i ? "; " : "") + broken[i].figure + " " + broken[i].why;
  return line;
}

}  // namespace fuselab
