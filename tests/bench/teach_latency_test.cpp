// `bench --teach`'s figures from latency.py's --json report (tests/web/browser/latency.py): the
// verdict against the targets of docs/performance.md (p95 latency at most the control period + 30 ms,
// the page's median frame rate at least 30), on both sides of each target; a report without a field
// is no report. The run itself (headless Chromium) is tests/web/browser/bench_teach_test.py.
#include "bench/teach_latency.h"

#include <gtest/gtest.h>

namespace fuselab::bench {
namespace {

nlohmann::json report(double period_ms, double median_ms, double p95_ms, double fps_median, double fps_p5) {
  return {{"events", 60},
          {"control_period_ms", period_ms},
          {"latency_ms", {{"median", median_ms}, {"p95", p95_ms}, {"max", p95_ms + 5.0}, {"min", 3.0}}},
          {"fps", {{"median", fps_median}, {"p5", fps_p5}, {"min", fps_p5 - 1.0}, {"samples", 300}}}};
}

TEST(TeachLatency, FiguresAreTheReportsAndTheVerdictIsAgainstOneTickPlus30ms) {
  const TeachFigures f = teach_figures_from_report(report(100.0, 84.0, 130.0, 61.0, 44.0));
  EXPECT_EQ(f.events, 60);
  EXPECT_DOUBLE_EQ(f.period_ms, 100.0);
  EXPECT_DOUBLE_EQ(f.median_ms, 84.0);
  EXPECT_DOUBLE_EQ(f.p95_ms, 130.0);
  EXPECT_DOUBLE_EQ(f.max_ms, 135.0);
  EXPECT_DOUBLE_EQ(f.fps_median, 61.0);
  EXPECT_DOUBLE_EQ(f.fps_p5, 44.0);
  EXPECT_TRUE(f.latency_ok);  // 130 = 100 + 30: met
  EXPECT_TRUE(f.fps_ok);
  const nlohmann::json j = to_json(f);
  EXPECT_EQ(j.at("meets_targets"), true);
  EXPECT_DOUBLE_EQ(j.at("targets").at("latency_p95_max_ms").get<double>(), 130.0);
  EXPECT_DOUBLE_EQ(j.at("targets").at("fps_median_min").get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(j.at("latency_ms").at("p95").get<double>(), 130.0);
  EXPECT_DOUBLE_EQ(j.at("fps").at("p5").get<double>(), 44.0);
}

TEST(TeachLatency, MissedTargetsAreSaid) {
  const TeachFigures slow = teach_figures_from_report(report(100.0, 84.0, 151.0, 61.0, 44.0));
  EXPECT_FALSE(slow.latency_ok);
  EXPECT_TRUE(slow.fps_ok);
  EXPECT_EQ(to_json(slow).at("meets_targets"), false);
  // the target follows the period: 151 ms is within 200 + 30
  EXPECT_TRUE(teach_figures_from_report(report(200.0, 84.0, 151.0, 61.0, 44.0)).latency_ok);
  const TeachFigures choppy = teach_figures_from_report(report(100.0, 60.0, 110.0, 29.5, 20.0));
  EXPECT_TRUE(choppy.latency_ok);
  EXPECT_FALSE(choppy.fps_ok);
  EXPECT_EQ(to_json(choppy).at("meets_targets"), false);
  EXPECT_TRUE(teach_figures_from_report(report(100.0, 60.0, 110.0, 30.0, 20.0)).fps_ok);
}

TEST(TeachLatency, AReportWithoutItsFiguresThrows) {
  nlohmann::json r = report(100.0, 84.0, 130.0, 61.0, 44.0);
  r["fps"].erase("p5");
  EXPECT_THROW(teach_figures_from_report(r), nlohmann::json::exception);
  EXPECT_THROW(teach_figures_from_report(nlohmann::json::object()), nlohmann::json::exception);
}

}  // namespace
}  // namespace fuselab::bench
