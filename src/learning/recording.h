#pragma once
/// \file Recordings: one CSV row per control tick, docs/formats.md's exact header
/// `t_s,x_m,y_m,yaw_rad,cmd_v_mps,cmd_omega_radps,cmd_angle_rad,meas_v_mps,meas_omega_radps,` then
/// `B_x,B_y` for every behavior B in order, then any extra columns. Numbers in shortest round-trip
/// form (core/format.h), `cmd_angle_rad` empty where the inverse cannot tell. The writer appends to one
/// buffer and writes the file atomically at the end; the reader names file, line and column in errors.
#include <optional>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/pose2.h"
#include "learning/record.h"

namespace fuselab {

/// The fixed columns of one row.
struct RecordingRow {
  double t_s = 0.0;                     ///< (unit: s)
  Pose2 X_WR;                           ///< ground-truth pose of R in W (x_m, y_m, yaw_rad)
  double cmd_v_mps = 0.0;               ///< commanded forward speed (unit: m/s)
  double cmd_omega_radps = 0.0;         ///< commanded turn rate (unit: rad/s)
  std::optional<double> cmd_angle_rad;  ///< inverse of the command, nullopt where it cannot tell (unit: rad)
  double meas_v_mps = 0.0;              ///< ground-truth forward speed (unit: m/s)
  double meas_omega_radps = 0.0;        ///< ground-truth turn rate (unit: rad/s)
};

/// The fixed header, without behavior columns: "t_s,x_m,...,meas_omega_radps".
const std::string& recording_fixed_header();

/// Writes a recording: buffered appends (core/csv.h CsvWriter), one atomic write.
class RecordingWriter {
 public:
  /// \param behaviors names in the experiment's order; \param extra_columns names after the behaviors
  explicit RecordingWriter(std::vector<std::string> behaviors, std::vector<std::string> extra_columns = {});
  /// Appends one row; vectors_R has one vector per behavior and extras one value per extra column
  /// (invariants). No allocation beyond the buffer's amortised growth.
  void append(const RecordingRow& row, const std::vector<Vec2>& vectors_R, const std::vector<double>& extras = {});
  /// Reserves room for about `rows` rows.
  void reserve(std::size_t rows);
  std::size_t rows() const { return csv_.rows(); }
  /// The whole file so far (header and rows).
  const std::string& text() const { return csv_.str(); }
  /// Writes text() to `path` atomically (core/files.h); throws RunError on I/O failure.
  void write(const std::string& path) const;
  const std::vector<std::string>& behaviors() const { return behaviors_; }

 private:
  std::vector<std::string> behaviors_;
  std::size_t extras_ = 0;
  CsvWriter csv_;
};

/// A recording read back.
struct Recording {
  std::string file;
  std::vector<std::string> behaviors_in_file;  ///< every B with both B_x and B_y columns, in file order
  std::vector<std::string> behaviors;          ///< the behaviors read into the records, in the order asked
  std::vector<Record> records;                 ///< one per row
  std::vector<RecordingRow> rows;              ///< the fixed columns of each row
};

/// Parses a recording's text. `behaviors` picks the behavior columns (all in the file when empty).
/// Throws InputError(file, line, message) for an empty file or one without rows, a missing column, a
/// ragged row, a cell that is not a finite number (naming the column), a requested behavior the file
/// lacks (listing those it has), or a behavior asked twice.
Recording parse_recording(const std::string& text, const std::string& file, const std::vector<std::string>& behaviors = {});
/// Reads a recording file (a missing file is InputError(path, 0, "cannot read file")).
Recording read_recording(const std::string& path, const std::vector<std::string>& behaviors = {});

}  // namespace fuselab
