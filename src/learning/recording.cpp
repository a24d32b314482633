#include "learning/recording.h"

#include <algorithm>
#include <cassert>

#include "core/csv.h"
#include "core/error.h"
#include "core/files.h"
#include "core/format.h"

namespace fuselab {

const std::string& recording_fixed_header() {
  static const std::string h =
      "t_s,x_m,y_m,yaw_rad,cmd_v_mps,cmd_omega_radps,cmd_angle_rad,meas_v_mps,meas_omega_radps";
  return h;
}

namespace {

std::vector<std::string> recording_header(const std::vector<std::string>& behaviors, const std::vector<std::string>& extras) {
  std::vector<std::string> h;
  const std::string& fixed = recording_fixed_header();
  for (std::size_t at = 0; at <= fixed.size();) {
    const std::size_t comma = std::min(fixed.find(',', at), fixed.size());
    h.push_back(fixed.substr(at, comma - at));
    at = comma + 1;
  }
  for (const std::string& b : behaviors) {
    h.push_back(b + "_x");
    h.push_back(b + "_y");
  }
  h.insert(h.end(), extras.begin(), extras.end());
  return h;
}

}  // namespace

RecordingWriter::RecordingWriter(std::vector<std::string> behaviors, std::vector<std::string> extra_columns)
    : behaviors_(std::move(behaviors)), extras_(extra_columns.size()), csv_(recording_header(behaviors_, extra_columns)) {}

void RecordingWriter::reserve(std::size_t rows) {
  // ~20 characters a number
  csv_.reserve(rows * 20 * (9 + 2 * behaviors_.size() + extras_));
}

void RecordingWriter::append(const RecordingRow& row, const std::vector<Vec2>& vectors_R, const std::vector<double>& extras) {
  assert(vectors_R.size() == behaviors_.size());
  assert(extras.size() == extras_);
  csv_.cell(row.t_s).cell(row.X_WR.x).cell(row.X_WR.y).cell(row.X_WR.yaw).cell(row.cmd_v_mps).cell(row.cmd_omega_radps);
  if (row.cmd_angle_rad) csv_.cell(*row.cmd_angle_rad);
  else csv_.empty();
  csv_.cell(row.meas_v_mps).cell(row.meas_omega_radps);
  for (const Vec2& v : vectors_R) csv_.cell(v.x).cell(v.y);
  for (double e : extras) csv_.cell(e);
  csv_.end_row();
}

void RecordingWriter::write(const std::string& path) const { csv_.write(path); }

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Recording parse_recording(const std::string& text, const std::string& file, const std::vector<std::string>& behaviors) {
  const CsvTable t = parse_csv(text, file);
  Recording rec;
  rec.file = file;
  // behaviors in the file: every B_x followed somewhere by B_y
  for (const std::string& h : t.header) {
    if (!ends_with(h, "_x")) continue;
    const std::string b = h.substr(0, h.size() - 2);
    if (t.column(b + "_y") >= 0) rec.behaviors_in_file.push_back(b);
  }
  rec.behaviors = behaviors.empty() ? rec.behaviors_in_file : behaviors;
  for (std::size_t i = 0; i < rec.behaviors.size(); ++i) {
    const std::string& b = rec.behaviors[i];
    if (std::find(rec.behaviors.begin(), rec.behaviors.begin() + static_cast<long>(i), b) != rec.behaviors.begin() + static_cast<long>(i))
      throw InputError(file, 1, "behavior '" + b + "' asked for twice");
    if (std::find(rec.behaviors_in_file.begin(), rec.behaviors_in_file.end(), b) == rec.behaviors_in_file.end())
      throw InputError(file, 1, "behavior '" + b + "' is not in the recording (it has: " +
                                    (rec.behaviors_in_file.empty() ? std::string("none") : join(rec.behaviors_in_file)) + ")");
  }
  const int c_t = t.require_column("t_s"), c_x = t.require_column("x_m"), c_y = t.require_column("y_m"),
            c_yaw = t.require_column("yaw_rad"), c_v = t.require_column("cmd_v_mps"),
            c_w = t.require_column("cmd_omega_radps"), c_a = t.require_column("cmd_angle_rad"),
            c_mv = t.require_column("meas_v_mps"), c_mw = t.require_column("meas_omega_radps");
  std::vector<std::pair<int, int>> cols;
  for (const std::string& b : rec.behaviors) cols.emplace_back(t.column(b + "_x"), t.column(b + "_y"));
  if (t.rows.empty()) throw InputError(file, 0, "recording has a header but no rows");
  rec.records.reserve(t.rows.size());
  rec.rows.reserve(t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    RecordingRow row;
    row.t_s = t.number(i, c_t);
    row.X_WR = Pose2{t.number(i, c_x), t.number(i, c_y), t.number(i, c_yaw)};
    row.cmd_v_mps = t.number(i, c_v);
    row.cmd_omega_radps = t.number(i, c_w);
    if (!t.rows[i][static_cast<std::size_t>(c_a)].empty()) row.cmd_angle_rad = t.number(i, c_a);
    row.meas_v_mps = t.number(i, c_mv);
    row.meas_omega_radps = t.number(i, c_mw);
    Record r;
    r.t_s = row.t_s;
    r.cmd_v_mps = row.cmd_v_mps;
    r.cmd_omega_radps = row.cmd_omega_radps;
    r.cmd_angle_rad = row.cmd_angle_rad;
    r.vectors_R.reserve(cols.size());
    for (const auto& [cx, cy] : cols) r.vectors_R.emplace_back(t.number(i, cx), t.number(i, cy));
    rec.records.push_back(std::move(r));
    rec.rows.push_back(row);
  }
  return rec;
}

Recording read_recording(const std::string& path, const std::vector<std::string>& behaviors) {
  return parse_recording(read_file(path), path, behaviors);
}

}  // namespace fuselab
