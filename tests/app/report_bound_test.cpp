// The tables and the report at the bound and with identifiability, as `fuselab merge` writes them
// from a shard made here by hand: lsq's weight at the bound is kept and marked "(at bound)"; the
// knee's is no estimate, its validation observed no_estimate and listed as a failure; results.json
// has top-level `at_bound` and `identifiability` (method → experiment → demonstration → repetition →
// behavior) while `by_method` keeps only weights; report.md flags the weak weight.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "fuselab_process.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

nlohmann::json ident(double lo, double hi, double drop, bool weak) {
  return {{"wander", {{"interval", {lo, hi}}, {"drop", drop}, {"weak", weak}}}};
}

nlohmann::json learned(const std::string& method, const nlohmann::json& w, const nlohmann::json& at_bound, const nlohmann::json& id) {
  return {{"method", method}, {"weights", {{"avoid", 1.0}, {"wander", w}}}, {"at_bound", at_bound}, {"identifiability", id}};
}

nlohmann::json validation(const std::string& method, const std::string& observed, bool success) {
  return {{"method", method}, {"start", "s"}, {"expected", "traversed"}, {"observed", observed},
          {"success", success}, {"weights", {1.0, 5.0}}, {"outcome", nlohmann::json::object()}};
}

void write(const fs::path& p, const nlohmann::json& j) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << j.dump(2) << "\n";
}

class ReportBound : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path shard = dir_.path() / "shard";
    nlohmann::json man{{"kind", "run"}, {"shard", "1/1"}};
    man["experiments"] = {{{"name", "pair"}, {"behaviors", {"avoid", "wander"}}, {"methods", {"lsq", "knee"}},
                           {"default_method", "knee"}, {"repetitions", 2}, {"demos", {"narrow"}}, {"starts", {"s"}},
                           {"world", kSource + "/worlds/scenario1.sdf"}, {"validation_world", kSource + "/worlds/scenario1.sdf"},
                           {"layout", nlohmann::json::object()}}};
    const std::string rc = kSource + "/config/pioneer3dx.yaml", urdf = kSource + "/models/pioneer3dx/pioneer3dx.urdf";
    man["provenance"] = {{"fuselab_version", "0.1.0"}, {"commit", "abc"}, {"inputs_hash", "0123456789abcdef"}, {"seed", 1},
                         {"inputs", {kSource + "/config/scenario1.yaml", kSource + "/worlds/scenario1.sdf", rc, urdf}}};
    write(shard / "manifest.json", man);
    const nlohmann::json strong = ident(3.25, 1000.0, 2500.0, false), weak = ident(4.5, 6.5, 12.5, true);
    write(shard / "units/u0.json",
          {{"experiment", "pair"}, {"demo", "narrow"}, {"rep", 0}, {"seed", 1}, {"arrived", true},
           {"learned", {learned("lsq", 1000.0, {"wander"}, strong), learned("knee", nullptr, {"wander"}, strong)}},
           {"validations", {validation("lsq", "traversed", true), validation("knee", "no_estimate", false)}}});
    write(shard / "units/u1.json",
          {{"experiment", "pair"}, {"demo", "narrow"}, {"rep", 1}, {"seed", 2}, {"arrived", true},
           {"learned", {learned("lsq", 5.0, nlohmann::json::array(), weak), learned("knee", 4.25, nlohmann::json::array(), weak)}},
           {"validations", {validation("lsq", "traversed", true), validation("knee", "traversed", true)}}});
    result_ = run_fuselab({"merge", shard.string(), "--out", "out"}, dir_.path(), dir_.path());
    report_ = slurp(dir_.path() / "out/report.md");
    tables_ = slurp(dir_.path() / "out/results.md");
    json_ = nlohmann::json::parse(slurp(dir_.path() / "out/results.json"));
  }
  TempDir dir_;
  Result result_;
  std::string report_, tables_;
  nlohmann::json json_;
};

TEST_F(ReportBound, AtBoundIsMarkedInTheTablesAndListedInJson) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(tables_.find("| narrow |  | 1000.0 (at bound) | 5.0 | 502.5 |"), std::string::npos) << tables_;
  EXPECT_NE(tables_.find("| narrow |  | no estimate (at bound) | 4.2 |"), std::string::npos) << tables_;
  EXPECT_EQ(json_["at_bound"]["lsq"]["pair"]["narrow"], nlohmann::json::parse(R"([["wander"], []])"));
  EXPECT_EQ(json_["at_bound"]["knee"]["pair"]["narrow"], nlohmann::json::parse(R"([["wander"], []])"));
  // by_method holds only the weights
  EXPECT_EQ(json_["by_method"]["lsq"]["pair"]["narrow"], nlohmann::json::parse("[1000.0, 5.0]"));
  EXPECT_EQ(json_["by_method"]["knee"]["pair"]["narrow"], nlohmann::json::parse("[null, 4.25]"));
  // the reproduction table of report.md is not run here; the failure list names the knee's no estimate
  EXPECT_NE(report_.find("- pair, method knee failed: narrow-trained from s: expected traversed, observed no_estimate (×1);\n"),
            std::string::npos)
      << report_;
}

TEST_F(ReportBound, IdentifiabilityIsTopLevelAndTheReportFlagsWeakWeights) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  const nlohmann::json& id = json_.at("identifiability");
  EXPECT_EQ(id["lsq"]["pair"]["narrow"][0]["wander"]["interval"], nlohmann::json::parse("[3.25, 1000.0]"));
  EXPECT_EQ(id["knee"]["pair"]["narrow"][1]["wander"]["weak"], true);
  EXPECT_EQ(id["knee"]["pair"]["narrow"][1]["wander"]["drop"], 12.5);
  EXPECT_NE(report_.find("## What each weight is known to"), std::string::npos) << report_;
  // both methods have the same cells: one row
  EXPECT_NE(report_.find("| narrow | lsq, knee | wander [3.25, 1000.00], drop 2500.0 | wander [4.50, 6.50], drop 12.5 **weak** |\n"),
            std::string::npos)
      << report_;
}

}  // namespace
