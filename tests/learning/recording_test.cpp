#include "learning/recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <unistd.h>

#include "core/error.h"
#include "core/files.h"
#include "core/rng.h"
#include "learning/learner_config.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::string kHeader =
    "t_s,x_m,y_m,yaw_rad,cmd_v_mps,cmd_omega_radps,cmd_angle_rad,meas_v_mps,meas_omega_radps,avoid_x,avoid_y,wander_x,wander_y";

TEST(Recording, HeaderIsDesignsExactly) {
  RecordingWriter w({"avoid", "wander"});
  EXPECT_EQ(w.text(), kHeader + "\n");
  RecordingWriter extra({"avoid"}, {"odom_x_m"});
  EXPECT_EQ(extra.text(),
            "t_s,x_m,y_m,yaw_rad,cmd_v_mps,cmd_omega_radps,cmd_angle_rad,meas_v_mps,meas_omega_radps,avoid_x,avoid_y,odom_x_m\n");
}

TEST(Recording, RowFormatAndEmptyAngle) {
  RecordingWriter w({"avoid", "wander"});
  RecordingRow row;
  row.t_s = 0.1;
  row.X_WR = {1.5, -2.0, 0.25};
  row.cmd_v_mps = 0.0;
  row.cmd_omega_radps = 0.7;
  row.meas_v_mps = -0.0;  // written as 0
  w.append(row, {{-1.0, 0.5}, {3.0, 1e-300}});
  EXPECT_EQ(w.text(), kHeader + "\n0.1,1.5,-2,0.25,0,0.7,,0,0,-1,0.5,3,1e-300\n");
  EXPECT_EQ(w.rows(), 1u);
}

TEST(Recording, WriteReadRoundTripGivesTheSameDoubles) {
  Rng rng(99);
  RecordingWriter w({"avoid", "wander"});
  w.reserve(500);
  std::vector<RecordingRow> rows;
  std::vector<std::vector<Vec2>> vecs;
  for (int i = 0; i < 500; ++i) {
    RecordingRow r;
    r.t_s = 0.1 * i;  // 0.1·i is not a short decimal: exercises shortest round trip
    r.X_WR = {rng.normal(0.0, 10.0), rng.normal(0.0, 1e-7), rng.uniform(-3.2, 3.2)};
    r.cmd_v_mps = i % 5 == 0 ? 0.0 : 0.3;
    r.cmd_omega_radps = rng.normal();
    if (r.cmd_v_mps != 0.0) r.cmd_angle_rad = rng.uniform(-3.2, 3.2) / 3.0;
    r.meas_v_mps = rng.normal(0.3, 0.01);
    r.meas_omega_radps = rng.normal() * 1e10;
    rows.push_back(r);
    vecs.push_back({{rng.normal() * 100.0, rng.normal()}, {std::ldexp(rng.uniform(), -1000), -rng.uniform()}});
    w.append(r, vecs.back());
  }
  const auto dir = std::filesystem::temp_directory_path() / ("fuselab_rec_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "recording.csv").string();
  w.write(path);
  const Recording back = read_recording(path, {"wander", "avoid"});  // any order asked
  std::filesystem::remove_all(dir);
  EXPECT_EQ(back.behaviors_in_file, (std::vector<std::string>{"avoid", "wander"}));
  ASSERT_EQ(back.records.size(), 500u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Record& r = back.records[i];
    EXPECT_TRUE(same_bits(r.t_s, rows[i].t_s));
    EXPECT_TRUE(same_bits(back.rows[i].X_WR.x, rows[i].X_WR.x));
    EXPECT_TRUE(same_bits(back.rows[i].X_WR.y, rows[i].X_WR.y));
    EXPECT_TRUE(same_bits(back.rows[i].X_WR.yaw, rows[i].X_WR.yaw));
    EXPECT_TRUE(same_bits(r.cmd_omega_radps, rows[i].cmd_omega_radps));
    EXPECT_TRUE(same_bits(back.rows[i].meas_omega_radps, rows[i].meas_omega_radps));
    ASSERT_EQ(r.cmd_angle_rad.has_value(), rows[i].cmd_angle_rad.has_value());
    if (r.cmd_angle_rad) {
      EXPECT_TRUE(same_bits(*r.cmd_angle_rad, *rows[i].cmd_angle_rad));
    }
    EXPECT_TRUE(same_bits(r.vectors_R[0].x, vecs[i][1].x));  // wander first, as asked
    EXPECT_TRUE(same_bits(r.vectors_R[1].y, vecs[i][0].y));
  }
}

void expect_bad(const std::string& text, int line, const std::string& fragment,
                const std::vector<std::string>& behaviors = {"avoid", "wander"}) {
  EXPECT_INPUT_ERROR(parse_recording(text, "rec.csv", behaviors), "rec.csv", line, fragment) << text;
}

TEST(Recording, BadRecordingsNameLineAndColumn) {
  const std::string good = "0,0,0,0,0.3,0.1,0.1,0.3,0.1,1,2,3,4\n";
  expect_bad("", 0, "empty");
  expect_bad(kHeader + "\n", 0, "no rows");
  expect_bad("t_s,x_m,y_m,yaw_rad,cmd_v_mps,cmd_omega_radps,meas_v_mps,meas_omega_radps,avoid_x,avoid_y,wander_x,wander_y\n"
             "0,0,0,0,0.3,0.1,0.3,0.1,1,2,3,4\n",
             1, "missing column 'cmd_angle_rad'");
  expect_bad(kHeader + "\n" + good + "0.1,0,0,0,0.3,nan,0.1,0.3,0.1,1,2,3,4\n", 3, "column cmd_omega_radps");
  expect_bad(kHeader + "\n" + good + "0.1,0,0,0,0.3,0.1,0.1,0.3,0.1,1,2,3,inf\n", 3, "column wander_y");
  expect_bad(kHeader + "\n" + good + "0.1,0,0,0,0.3,x,0.1,0.3,0.1,1,2,3,4\n", 3, "expected a number");
  expect_bad(kHeader + "\n" + good + "0.1,0,0,0,0.3,0.1,0.1,0.3,0.1,1,2,3\n", 3, "ragged row");
  expect_bad(kHeader + "\n" + good, 1, "behavior 'attract' is not in the recording (it has: avoid, wander)",
             {"avoid", "attract"});
  expect_bad(kHeader + "\n" + good, 1, "asked for twice", {"avoid", "avoid"});
  EXPECT_THROW(read_recording("/nonexistent/fuselab/recording.csv"), InputError);
  EXPECT_INPUT_ERROR(parse_method("mean"), "--method", 0, "paper, median, lsq");
}

TEST(Recording, EmptyAngleReadsAsUnknownAndWindowsLineEndsAreFine) {
  const Recording r = parse_recording(kHeader + "\r\n0,0,0,0,0,0.5,,0,0.5,1,2,3,4\r\n", "rec.csv");
  ASSERT_EQ(r.records.size(), 1u);
  EXPECT_FALSE(r.records[0].cmd_angle_rad);
  EXPECT_EQ(r.records[0].vectors_R[1], Vec2(3.0, 4.0));
}

}  // namespace
}  // namespace fuselab
