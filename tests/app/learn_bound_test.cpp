// `fuselab learn` at the search bound and with identifiability (docs/learning.md "At the bound", "What
// each weight is known to"): on a cliff recording (the teacher drives ahead, avoid pushes back with
// 900–990, wander forward with 1) lsq's weight is the bound, kept and marked "at bound" in the text
// and in `at_bound`; the knee's would reach it (1.25 × ≈ 981): exit 2, one line, no estimate.
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/rng.h"
#include "fuselab_process.h"
#include "learning/recording.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

void write_cliff(const fs::path& path) {
  fuselab::RecordingWriter w({"avoid", "wander"});
  fuselab::Rng rng(7);
  for (int i = 0; i < 300; ++i) {
    fuselab::RecordingRow row;
    row.t_s = 0.1 * i;
    row.cmd_v_mps = 0.3;
    row.cmd_angle_rad = 0.0;
    w.append(row, {{-rng.uniform(900.0, 990.0), 0.01}, {1.0, 0.0}});
  }
  w.write(path.string());
}

class LearnBound : public ::testing::Test {
 protected:
  void SetUp() override { write_cliff(dir_.path() / "rec.csv"); }
  Result learn(std::vector<std::string> more) {
    std::vector<std::string> a = {"learn", "rec.csv", "--behaviors", "avoid,wander", "--bootstrap", "0"};
    a.insert(a.end(), more.begin(), more.end());
    return run_fuselab(a, dir_.path(), dir_.path());
  }
  TempDir dir_;
};

TEST_F(LearnBound, LsqAtTheBoundIsMarkedInTextAndJson) {
  const Result t = learn({"--method", "lsq"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto line = t.out.find("\nwander = 1000 (spread ");
  ASSERT_NE(line, std::string::npos) << t.out;
  EXPECT_EQ(t.out.substr(t.out.find('\n', line + 1) - 10, 10), ") at bound") << t.out;
  EXPECT_NE(t.out.find("\nwander known to ["), std::string::npos) << t.out;
  const Result j = learn({"--method", "lsq", "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json r = nlohmann::json::parse(j.out);
  EXPECT_EQ(r["weights"]["wander"], 1000.0);
  EXPECT_EQ(r["at_bound"], nlohmann::json({"wander"}));
  // the knee of the cliff is its 90th percentile: J stays within 10 % of its drop from there to the bound
  const nlohmann::json& id = r["identifiability"]["wander"];
  EXPECT_GT(id["interval"][0].get<double>(), 900.0);
  EXPECT_LT(id["interval"][0].get<double>(), 990.0);
  EXPECT_EQ(id["interval"][1], 1000.0);
  EXPECT_GT(id["drop"].get<double>(), 290 * 9.0);  // each record's angle falls from ≈ π to ≈ 0
  EXPECT_EQ(id["weak"], false);
}

TEST_F(LearnBound, AKneeWeightThatWouldReachTheBoundIsNoEstimate) {
  const Result r = learn({"--method", "knee"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("fuselab: rec.csv: no estimate (knee): wander's weight would reach the search bound (1000", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(LearnBound, AWeightClearOfTheBoundIsNotMarked) {
  // margin 1: the knee is the cliff's 90th percentile, ≈ 981
  const Result j = learn({"--method", "knee", "--knee-margin", "1", "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const nlohmann::json r = nlohmann::json::parse(j.out);
  EXPECT_GT(r["weights"]["wander"].get<double>(), 900.0);
  EXPECT_LT(r["weights"]["wander"].get<double>(), 990.0);
  EXPECT_EQ(r["at_bound"], nlohmann::json::array());
  EXPECT_TRUE(r["identifiability"]["wander"].is_object());
  const Result t = learn({"--method", "knee", "--knee-margin", "1"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.find("at bound"), std::string::npos) << t.out;
}

}  // namespace
