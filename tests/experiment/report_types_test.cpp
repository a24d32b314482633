// The report's typed view of the run's files (experiment/report.h): a hand-written unit file and
// experiment descriptor parse into their fields, a malformed one is InputError naming its file, and
// a descriptor goes through to_json and from_json unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "experiment/report.h"
#include "support/expect_input_error.h"

namespace fuselab {
namespace {

nlohmann::json descriptor_json() {
  return nlohmann::json::parse(R"({
    "name": "scenario1", "behaviors": ["avoid", "wander"], "methods": ["paper", "median", "knee"],
    "default_method": "knee", "repetitions": 3, "world": "worlds/scenario1.sdf",
    "validation_world": "worlds/scenario1_validation.sdf", "demos": ["narrow", "medium", "wide"],
    "starts": ["n", "m"], "layout": {"corridor_width_m": [1.0, 1.5, 2.25]},
    "generalization": {"method": "knee", "widths_m": [0.6, 0.7, 2.4], "band_m": 0.1,
                       "demonstrated_width_m": {"narrow": 1.0, "medium": 1.5, "wide": 2.25}}})");
}

nlohmann::json unit_json_text() {
  return nlohmann::json::parse(R"({
    "experiment": "scenario1", "demo": "medium", "rep": 2, "seed": 7, "arrived": true, "outcome": {},
    "learned": [{"method": "paper", "weights": {"avoid": 1.0, "wander": 3.5}},
                {"method": "knee", "weights": {"avoid": 1.0, "wander": null}}],
    "validations": [{"method": "paper", "start": "n", "expected": "traversed", "observed": "refused",
                     "success": false, "weights": [1.0, 3.5], "outcome": {}},
                    {"method": "knee", "start": "m", "expected": "", "observed": "via_door",
                     "success": false, "weights": [1.0, null], "outcome": {}}],
    "generalization": [{"width_m": 0.7, "method": "knee", "expected": "", "observed": "traversed",
                        "success": false, "judged": false, "weights": [1.0, 2.0], "outcome": {}}],
    "reproduction": {"method": "knee", "starts": [{}, {}, {}], "successes": 2, "every_s": 5,
                     "horizon_s": 10, "share": 0.8}})");
}

TEST(ReportTypes, ADescriptorGivesItsFields) {
  const ExperimentDescriptor d = ExperimentDescriptor::from_json(descriptor_json(), "manifest.json");
  EXPECT_EQ(d.name, "scenario1");
  EXPECT_EQ(d.behaviors, (std::vector<std::string>{"avoid", "wander"}));
  EXPECT_EQ(d.methods, (std::vector<Method>{Method::kPaper, Method::kMedian, Method::kKnee}));
  EXPECT_EQ(d.default_method, Method::kKnee);
  EXPECT_EQ(d.repetitions, 3);
  EXPECT_EQ(d.world, "worlds/scenario1.sdf");
  EXPECT_EQ(d.validation_world, "worlds/scenario1_validation.sdf");
  EXPECT_EQ(d.demos, (std::vector<std::string>{"narrow", "medium", "wide"}));
  EXPECT_EQ(d.starts, (std::vector<std::string>{"n", "m"}));
  ASSERT_TRUE(d.layout.corridor_width_m.has_value());
  EXPECT_EQ(*d.layout.corridor_width_m, (std::vector<double>{1.0, 1.5, 2.25}));
  EXPECT_FALSE(d.layout.gap_width_m.has_value());
  ASSERT_TRUE(d.generalization.has_value());
  EXPECT_EQ(d.generalization->method, Method::kKnee);
  EXPECT_EQ(d.generalization->widths_m, (std::vector<double>{0.6, 0.7, 2.4}));
  EXPECT_EQ(d.generalization->band_m, 0.1);
  EXPECT_EQ(d.generalization->demonstrated_width_m.at("wide"), 2.25);
}

TEST(ReportTypes, ADescriptorRoundTripsExactly) {
  const nlohmann::json j = descriptor_json();
  EXPECT_EQ(to_json(ExperimentDescriptor::from_json(j, "manifest.json")).dump(), j.dump());
  nlohmann::json plain = j;  // without generalisation, with a gap
  plain.erase("generalization");
  plain["layout"] = {{"gap_width_m", 0.85}};
  EXPECT_EQ(to_json(ExperimentDescriptor::from_json(plain, "manifest.json")).dump(), plain.dump());
  plain["layout"] = nlohmann::json::object();
  EXPECT_EQ(to_json(ExperimentDescriptor::from_json(plain, "manifest.json")).dump(), plain.dump());
}

TEST(ReportTypes, AManifestRoundTripsExactly) {
  const nlohmann::json j{{"kind", "paper"}, {"shard", "1/2"}, {"experiments", {descriptor_json()}},
                         {"provenance", {{"fuselab_version", "0.1.0"}, {"commit", "abc"}, {"inputs", {"a.yaml"}}}}};
  const RunManifest m = RunManifest::from_json(j, "manifest.json");
  EXPECT_TRUE(m.paper());
  EXPECT_EQ(m.shard, "1/2");
  ASSERT_EQ(m.experiments.size(), 1u);
  EXPECT_EQ(to_json(m).dump(), j.dump());
}

TEST(ReportTypes, AUnitGivesItsFields) {
  const UnitRecord u = UnitRecord::from_json(unit_json_text(), "units/u.json");
  EXPECT_EQ(u.experiment, "scenario1");
  EXPECT_EQ(u.demo, "medium");
  EXPECT_EQ(u.rep, 2);
  ASSERT_EQ(u.learned.size(), 2u);
  EXPECT_EQ(u.learned[0].method, Method::kPaper);
  EXPECT_EQ(u.learned[0].weights.at("wander"), 3.5);
  EXPECT_EQ(u.learned[1].method, Method::kKnee);
  EXPECT_FALSE(u.learned[1].weights.at("wander").has_value());
  ASSERT_EQ(u.validations.size(), 2u);
  EXPECT_EQ(u.validations[0].method, Method::kPaper);
  EXPECT_EQ(u.validations[0].start, "n");
  EXPECT_EQ(u.validations[0].expected, std::optional<ValidationOutcome>(OutcomeKind::kTraversed));
  EXPECT_EQ(u.validations[0].observed, OutcomeKind::kRefused);
  EXPECT_FALSE(u.validations[0].success);
  EXPECT_FALSE(u.validations[1].expected.has_value());
  EXPECT_EQ(u.validations[1].observed, ValidationOutcome::via("door"));
  ASSERT_EQ(u.generalization.size(), 1u);
  EXPECT_EQ(u.generalization[0].width_m, 0.7);
  EXPECT_EQ(u.generalization[0].observed, OutcomeKind::kTraversed);
  EXPECT_FALSE(u.generalization[0].judged);
  ASSERT_TRUE(u.reproduction.has_value());
  EXPECT_EQ(u.reproduction->method, Method::kKnee);
  EXPECT_EQ(u.reproduction->successes, 2);
  EXPECT_EQ(u.reproduction->starts, 3);
}

// A validation's path (the default method's runs) goes into the unit file and back as it was.
TEST(ReportTypes, AValidationsPathRoundTrips) {
  ValidationResult v;
  v.method = Method::kKnee;
  v.start = "n";
  v.observed = OutcomeKind::kTraversed;
  v.path_m = std::vector<Vec2>{{0.6, 0.0}, {1.23, -0.05}, {5.31, 0.02}};
  nlohmann::json u = unit_json_text();
  u["validations"] = nlohmann::json::array({validation_json(v)});
  EXPECT_EQ(u["validations"][0]["path_m"], nlohmann::json::parse("[[0.6, 0.0], [1.23, -0.05], [5.31, 0.02]]"));
  const UnitRecord r = UnitRecord::from_json(u, "units/u.json");
  ASSERT_TRUE(r.validations[0].path_m.has_value());
  ASSERT_EQ(r.validations[0].path_m->size(), 3u);
  EXPECT_EQ((*r.validations[0].path_m)[1].x, 1.23);
  EXPECT_EQ((*r.validations[0].path_m)[1].y, -0.05);
  // a run of another method keeps none, and writes none
  v.path_m.reset();
  EXPECT_FALSE(validation_json(v).contains("path_m"));
  EXPECT_FALSE(UnitRecord::from_json(unit_json_text(), "units/u.json").validations[0].path_m.has_value());
}

TEST(ReportTypes, AUnitWithoutGeneralizationOrReproductionHasNone) {
  nlohmann::json j = unit_json_text();
  j.erase("generalization");
  j.erase("reproduction");
  const UnitRecord u = UnitRecord::from_json(j, "units/u.json");
  EXPECT_TRUE(u.generalization.empty());
  EXPECT_FALSE(u.reproduction.has_value());
}

TEST(ReportTypes, AMalformedUnitIsAnInputErrorNamingItsFile) {
  nlohmann::json missing = unit_json_text();
  missing.erase("demo");
  EXPECT_INPUT_ERROR(UnitRecord::from_json(missing, "units/u.json"), "units/u.json", 0, "not a FuseLab unit file: ");
  nlohmann::json method = unit_json_text();
  method["learned"][0]["method"] = "guess";
  EXPECT_INPUT_ERROR(UnitRecord::from_json(method, "units/u.json"), "units/u.json", 0, "unknown method 'guess'");
  nlohmann::json outcome = unit_json_text();
  outcome["validations"][0]["observed"] = "flew";
  EXPECT_INPUT_ERROR(UnitRecord::from_json(outcome, "units/u.json"), "units/u.json", 0, "unknown outcome 'flew'");
  EXPECT_INPUT_ERROR(UnitRecord::from_json(nlohmann::json::array(), "units/u.json"), "units/u.json", 0, "not a FuseLab unit file");
}

TEST(ReportTypes, AMalformedDescriptorIsAnInputErrorNamingItsFile) {
  nlohmann::json reps = descriptor_json();
  reps["repetitions"] = "three";
  EXPECT_INPUT_ERROR(ExperimentDescriptor::from_json(reps, "m/manifest.json"), "m/manifest.json", 0, "not a FuseLab experiment descriptor: ");
  nlohmann::json layout = descriptor_json();
  layout.erase("layout");
  EXPECT_INPUT_ERROR(ExperimentDescriptor::from_json(layout, "m/manifest.json"), "m/manifest.json", 0, "not a FuseLab experiment descriptor: ");
  const nlohmann::json no_experiments{{"kind", "run"}, {"shard", "1/1"}, {"provenance", nlohmann::json::object()}};
  EXPECT_INPUT_ERROR(RunManifest::from_json(no_experiments, "m/manifest.json"), "m/manifest.json", 0, "not a FuseLab manifest: ");
}

}  // namespace
}  // namespace fuselab
