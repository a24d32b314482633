#pragma once
/// \file Where a run's time goes, by part (demonstrations, learning, validation, generalisation,
/// diagnostics, report): steady-clock seconds summed per process, for `fuselab paper --timings` and
/// `fuselab bench --paper`. Measurement only: nothing a run computes or writes depends on it.
#include <array>
#include <chrono>
#include <cstddef>

#include <nlohmann/json.hpp>

namespace fuselab {

enum class Part { kDemonstration, kLearning, kValidation, kGeneralization, kDiagnostics, kReport, kCount };
inline constexpr std::size_t kPartCount = static_cast<std::size_t>(Part::kCount);
/// "demonstrations", "learning", "validation", "generalization", "diagnostics", "report".
const char* part_name(Part p);

using PartSeconds = std::array<double, kPartCount>;
/// This process's sums (unit: s).
PartSeconds& process_part_seconds();
/// {part name: seconds}.
nlohmann::json part_seconds_json(const PartSeconds& s);

/// Adds the time from its construction to its destruction to `part`.
class PartTimer {
 public:
  explicit PartTimer(Part part) : part_(part), t0_(std::chrono::steady_clock::now()) {}
  ~PartTimer() {
    process_part_seconds()[static_cast<std::size_t>(part_)] +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  PartTimer(const PartTimer&) = delete;
  PartTimer& operator=(const PartTimer&) = delete;

 private:
  Part part_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace fuselab
