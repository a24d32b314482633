// report.md as `fuselab merge` writes it from shard folders made here by hand (a manifest and unit
// files, docs/formats.md): the order sentence where mean weights are equal, the world named without
// the machine's absolute path, a validation that left the world listed as a failure, and the paper.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuselab_process.h"

namespace fs = std::filesystem;
using namespace fuselab::test;

namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

// One unit of experiment `exp`: demonstration `demo`, repetition 1, the paper method's weight `w` of
// `behavior`, and validations.
nlohmann::json unit(const std::string& exp, const std::string& demo, const std::string& behavior, double w,
                    nlohmann::json validations = nlohmann::json::array()) {
  return {{"experiment", exp},
          {"demo", demo},
          {"rep", 0},
          {"seed", 1},
          {"arrived", true},
          {"learned", {{{"method", "paper"}, {"weights", {{"avoid", 1.0}, {behavior, w}}}}}},
          {"validations", validations}};
}

nlohmann::json experiment(const std::string& name, const std::string& behavior, const std::vector<std::string>& demos,
                          const std::vector<std::string>& starts, const std::string& world) {
  return {{"name", name},           {"behaviors", {"avoid", behavior}}, {"methods", {"paper"}},
          {"default_method", "paper"}, {"repetitions", 1},               {"demos", demos},
          {"starts", starts},        {"world", world},                   {"validation_world", world},
          {"layout", nlohmann::json::object()}};
}

void write(const fs::path& p, const nlohmann::json& j) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << j.dump(2) << "\n";
}

// Three experiments: "corridors" (world in the data folder, all three means equal), "gap" (a world
// beside its experiment file, outside the data folder: 5 > 3 = 3) and "order" (4 > 2 > 1). A
// validation of "gap" left the world where it was expected to traverse.
class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path shard = dir_.path() / "shard", mine = dir_.path() / "mine";
    const std::string own_world = (mine / "open.sdf").string();
    nlohmann::json man{{"kind", "run"}, {"shard", "1/1"}};
    man["experiments"] = {experiment("corridors", "wander", {"narrow", "medium", "wide"}, {}, kSource + "/worlds/scenario1.sdf"),
                          experiment("gap", "attract", {"a", "b", "c"}, {"se"}, own_world),
                          experiment("order", "wander", {"x", "y", "z"}, {}, kSource + "/worlds/scenario2.sdf")};
    const std::string rc = kSource + "/config/pioneer3dx.yaml", urdf = kSource + "/models/pioneer3dx/pioneer3dx.urdf";
    man["provenance"] = {{"fuselab_version", "0.1.0"}, {"commit", "abc"}, {"inputs_hash", "0123456789abcdef"}, {"seed", 1},
                         {"inputs", {kSource + "/config/scenario1.yaml", kSource + "/worlds/scenario1.sdf", rc, urdf,
                                     (mine / "gap.yaml").string(), own_world, rc, urdf,
                                     kSource + "/config/scenario2.yaml", kSource + "/worlds/scenario2.sdf", rc, urdf}}};
    write(shard / "manifest.json", man);
    int n = 0;
    auto put = [&](const nlohmann::json& u) { write(shard / "units" / ("u" + std::to_string(n++) + ".json"), u); };
    for (const char* d : {"narrow", "medium", "wide"}) put(unit("corridors", d, "wander", 1000.0));
    const nlohmann::json left = {{"method", "paper"}, {"start", "se"}, {"expected", "traversed"}, {"observed", "left_world"},
                                 {"success", false}, {"weights", {1.0, 5.0}}, {"outcome", nlohmann::json::object()}};
    put(unit("gap", "a", "attract", 5.0, {left}));
    put(unit("gap", "b", "attract", 3.0));
    put(unit("gap", "c", "attract", 3.0));
    put(unit("order", "x", "wander", 4.0));
    put(unit("order", "y", "wander", 2.0));
    put(unit("order", "z", "wander", 1.0));
    result_ = run_fuselab({"merge", shard.string(), "--out", "out"}, dir_.path(), dir_.path());
    report_ = slurp(dir_.path() / "out/report.md");
    validation_ = slurp(dir_.path() / "out/validation.csv");
  }
  TempDir dir_;
  Result result_;
  std::string report_, validation_;
};

TEST_F(Report, EqualMeansAreEqualAndBreakThePaperOrder) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(report_.find("- corridors, paper: mean wander weight narrow 1000.00 = medium 1000.00 = wide 1000.00: equal, "
                         "the paper's order does NOT hold.\n"),
            std::string::npos)
      << report_;
  EXPECT_NE(report_.find("- gap, paper: mean attract weight a 5.00 > b 3.00 = c 3.00: b and c equal, the paper's order "
                         "does NOT hold.\n"),
            std::string::npos)
      << report_;
  EXPECT_NE(report_.find("- order, paper: mean wander weight x 4.00 > y 2.00 > z 1.00: the paper's order holds.\n"),
            std::string::npos)
      << report_;
  EXPECT_EQ(report_.find(" > medium 1000.00"), std::string::npos);
}

TEST_F(Report, WorldsAreNamedWithoutTheMachinesAbsolutePaths) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(report_.find("; world `worlds/scenario1.sdf`.\n"), std::string::npos) << report_;
  EXPECT_NE(report_.find("; world `worlds/scenario2.sdf`.\n"), std::string::npos) << report_;
  EXPECT_NE(report_.find("; world `open.sdf`.\n"), std::string::npos) << report_;  // beside its experiment
  EXPECT_EQ(report_.find(kSource), std::string::npos) << report_;
  EXPECT_EQ(report_.find(dir_.path().string()), std::string::npos) << report_;
}

TEST_F(Report, AValidationThatLeftTheWorldIsAListedFailure) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(validation_.find("\ngap,a,1,paper,se,traversed,left_world,0\n"), std::string::npos) << validation_;
  EXPECT_NE(report_.find("- gap, method paper failed: a-trained from se: expected traversed, observed left_world (×1);\n"),
            std::string::npos)
      << report_;
  EXPECT_NE(report_.find("| gap | paper (default) | 0 % of 1 | 0/1, 95 % CI"), std::string::npos) << report_;
}

TEST_F(Report, NamesThePaperWithItsAuthors) {
  ASSERT_EQ(result_.exit_code, 0) << result_.err;
  EXPECT_NE(report_.find("Adam Olenderski, Monica Nicolescu, Sushil Louis, \"Robot learning by demonstration using "
                         "forward models of schema-based behaviors\", Proceedings of the 2nd International Conference on "
                         "Informatics in Control, Automation and Robotics (ICINCO 2005), SciTePress"),
            std::string::npos)
      << report_;
}

}  // namespace
