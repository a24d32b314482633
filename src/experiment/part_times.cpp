#include "experiment/part_times.h"

namespace fuselab {

const char* part_name(Part p) {
  switch (p) {
    case Part::kDemonstration: return "demonstrations";
    case Part::kLearning: return "learning";
    case Part::kValidation: return "validation";
    case Part::kGeneralization: return "generalization";
    case Part::kDiagnostics: return "diagnostics";
    case Part::kReport: return "report";
    case Part::kCount: break;
  }
  return "?";
}

PartSeconds& process_part_seconds() {
  static PartSeconds s{};
  return s;
}

nlohmann::json part_seconds_json(const PartSeconds& s) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < kPartCount; ++i) j[part_name(static_cast<Part>(i))] = s[i];
  return j;
}

}  // namespace fuselab
