#include "learning/learn_result.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

std::vector<Record> three_records() {
  std::vector<Record> r(3);
  r[0].vectors_R = {{1.0, 0.0}, {0.0, 1.0}};
  r[0].cmd_angle_rad = std::atan(2.0);  // w = 2
  r[1].vectors_R = {{1.0, 0.0}, {0.0, 1.0}};
  r[1].cmd_angle_rad = std::atan(4.0);  // w = 4
  r[1].t_s = 0.1;
  r[2].vectors_R = {{1.0, 0.0}, {0.0, 1.0}};
  r[2].t_s = 0.2;  // turning in place
  return r;
}

TEST(LearnJson, ShapeOfDesign) {
  const LearnResult res = learn(Method::kPaper, {"avoid", "wander"}, three_records());
  const nlohmann::json j = learn_json(res, true);
  EXPECT_EQ(j["method"], "paper");
  EXPECT_EQ(j["reference"], "avoid");
  EXPECT_EQ(j["weights"]["avoid"], 1.0);
  EXPECT_NEAR(j["weights"]["wander"].get<double>(), 3.0, 1e-14);
  EXPECT_EQ(j["used_records"], 2);
  EXPECT_EQ(j["dropped_records"], 1);
  EXPECT_EQ(j["dropped_by_reason"]["angle_unknown"], 1);
  EXPECT_EQ(j["spread"]["avoid"], 0.0);
  EXPECT_GT(j["spread"]["wander"].get<double>(), 0.0);
  EXPECT_EQ(j["bootstrap_resamples"], 200);
  EXPECT_FALSE(j.contains("objective"));
  ASSERT_EQ(j["per_record"].size(), 3u);
  EXPECT_NEAR(j["per_record"][1]["weight"].get<double>(), 4.0, 1e-13);
  EXPECT_TRUE(j["per_record"][1]["dropped"].is_null());
  EXPECT_TRUE(j["per_record"][2]["weight"].is_null());
  EXPECT_EQ(j["per_record"][2]["dropped"], "angle_unknown");
  EXPECT_FALSE(learn_json(res).contains("per_record"));
}

TEST(LearnJson, LsqHasObjectiveAndResiduals) {
  const LearnResult res = learn(Method::kLsq, {"avoid", "wander"}, three_records());
  const nlohmann::json j = learn_json(res, true);
  EXPECT_EQ(j["method"], "lsq");
  EXPECT_TRUE(j.contains("objective"));
  EXPECT_TRUE(j["per_record"][0].contains("residual_rad"));
  // two records, w = 2 and w = 4: the optimum lies between them
  const double w = j["weights"]["wander"].get<double>();
  EXPECT_GT(w, 2.0);
  EXPECT_LT(w, 4.0);
}

TEST(LearnJson, PairMethodsNeedTwoBehaviors) {
  std::vector<Record> r(1);
  r[0].vectors_R = {{1.0, 0.0}, {0.0, 1.0}, {1.0, 1.0}};
  r[0].cmd_angle_rad = 0.3;
  EXPECT_INPUT_ERROR(learn(Method::kMedian, {"avoid", "wander", "attract"}, r), "--behaviors", 0, "");
  EXPECT_THROW(learn(Method::kLsq, {"avoid", "wander"}, r), RunError);  // a record with 3 vectors
}

}  // namespace
}  // namespace fuselab
