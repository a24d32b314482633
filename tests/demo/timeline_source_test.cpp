// Timeline: step-held stick positions from CSV, and its errors with file and line.
#include "demo/timeline_source.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

DriveState at_time(double t) {
  DriveState s;
  s.time_s = t;
  return s;
}

TEST(TimelineSource, HoldsEachRowUntilTheNext) {
  TimelineSource src = TimelineSource::from_csv_text(
      "t_s,axis_lin,axis_ang\n0.5,0.25,0\n1.0,0.5,-0.125\n2.0,0,1\n", "script.csv");
  ASSERT_EQ(src.rows().size(), 3u);
  struct Case { double t, lin, ang; bool finished; };
  const Case cases[] = {
      {0.0, 0.0, 0.0, false},    // before the first row: centred
      {0.4, 0.0, 0.0, false},
      {0.5, 0.25, 0.0, false},   // a row holds from its own time
      {0.99, 0.25, 0.0, false},
      {1.0, 0.5, -0.125, false},
      {1.7, 0.5, -0.125, false},
      {2.0, 0.0, 1.0, true},     // the last row reached: finished, and it keeps holding
      {5.0, 0.0, 1.0, true},
  };
  for (const Case& c : cases) {
    const StickAxes a = src.next(at_time(c.t));
    EXPECT_EQ(a.axis_lin, c.lin) << "t " << c.t;
    EXPECT_EQ(a.axis_ang, c.ang) << "t " << c.t;
    EXPECT_EQ(src.finished(), c.finished) << "t " << c.t;
    const StickAxes b = src.at(c.t);
    EXPECT_EQ(b.axis_lin, c.lin) << "t " << c.t;
    EXPECT_EQ(b.axis_ang, c.ang) << "t " << c.t;
  }
  EXPECT_EQ(src.end_time_s(), 2.0);
}

TEST(TimelineSource, TickTimesASumAwayStillPickTheirRow) {
  // 0.1 summed three times is 0.30000000000000004, a row written as 0.3 must hold there, and
  // 0.1 * 3 computed the other way must pick it too
  TimelineSource src = TimelineSource::from_csv_text("t_s,axis_lin,axis_ang\n0,0,0\n0.3,1,0\n", "s.csv");
  double t = 0.0;
  for (int i = 0; i < 3; ++i) t += 0.1;
  EXPECT_EQ(src.at(t).axis_lin, 1.0);
  EXPECT_EQ(src.at(0.3 - 1e-12).axis_lin, 1.0);  // within the tolerance
  EXPECT_EQ(src.at(0.3 - 1e-6).axis_lin, 0.0);   // beyond it: still the previous row
}

TEST(TimelineSource, IgnoresExtraColumnsAndCrLf) {
  TimelineSource src = TimelineSource::from_csv_text("axis_ang,t_s,note,axis_lin\r\n0.5,0,a,-1\r\n", "s.csv");
  EXPECT_EQ(src.at(0.0).axis_lin, -1.0);
  EXPECT_EQ(src.at(0.0).axis_ang, 0.5);
}

// Expects InputError at file:line with `fragment` in the message.
void expect_error(const std::string& text, int line, const std::string& fragment) {
  EXPECT_INPUT_ERROR(TimelineSource::from_csv_text(text, "bad.csv"), "bad.csv", line, fragment) << text;
}

TEST(TimelineSource, RejectsBadFilesWithTheLine) {
  expect_error("t_s,axis_lin,axis_ang\n0,0,0\n2,0.5,0\n1,0,0\n", 4, "increasing time order");
  expect_error("t_s,axis_lin,axis_ang\n0,0,0\n0,0.5,0\n", 3, "increasing time order");  // equal times
  expect_error("t_s,axis_lin,axis_ang\n0,1.5,0\n", 2, "axis_lin 1.5 is outside [-1, 1]");
  expect_error("t_s,axis_lin,axis_ang\n0,0,0\n\n1,0,-1.01\n", 4, "axis_ang -1.01 is outside");
  expect_error("t_s,axis_lin,axis_ang\n0,0,0\n1,nan,0\n", 3, "not a finite number");
  expect_error("t_s,axis_lin,axis_ang\n0,0,0\n1,0,inf\n", 3, "not a finite number");
  expect_error("t_s,axis_lin,axis_ang\n0,0,x\n", 2, "expected a number");
  expect_error("t_s,axis_lin,axis_ang\n-1,0,0\n", 2, "negative");
  expect_error("t_s,axis_lin,axis_ang\n0,0\n", 2, "ragged row");
  expect_error("t_s,axis_lin\n0,0\n", 1, "missing column 'axis_ang'");
  expect_error("t_s,axis_lin,axis_ang\n", 0, "no rows");
  expect_error("", 0, "empty file");
}

TEST(TimelineSource, RejectsBadRowsGivenInCode) {
  using Rows = std::vector<TimedAxes>;
  EXPECT_THROW(TimelineSource(Rows{}), InputError);
  EXPECT_THROW(TimelineSource(Rows{{0.0, {2.0, 0.0}}}), InputError);
  EXPECT_THROW(TimelineSource(Rows{{1.0, {0.0, 0.0}}, {0.5, {0.0, 0.0}}}), InputError);
  EXPECT_NO_THROW(TimelineSource(Rows{{0.0, {1.0, -1.0}}, {0.5, {0.0, 0.0}}}));
}

TEST(TimelineSource, MissingFileIsAnInputError) {
  EXPECT_INPUT_ERROR(TimelineSource::from_csv("/nonexistent/fuselab/script.csv"), "/nonexistent/fuselab/script.csv", 0,
                     "cannot read file");
}

}  // namespace
}  // namespace fuselab
