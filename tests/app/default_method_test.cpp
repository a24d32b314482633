// One default method (learning/learner_config.h's kDefaultMethod) at each entry point: `fuselab learn`
// without --method, an experiment YAML without default_method (which runs it even when its methods
// lack it), learn() without a method, and every shipped scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "experiment/experiment.h"
#include "fuselab_process.h"
#include "learning/learn_result.h"
#include "learning/recording.h"

namespace fuselab::test {
namespace {

namespace fs = std::filesystem;

class DefaultMethod : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fuselab-default-method-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DefaultMethod, TheFourEntryPointsUseTheSameMethod) {
  const std::string src = FUSELAB_SOURCE_DIR;
  const std::string want = method_name(kDefaultMethod);
  // every shipped scenario
  for (const char* s : {"scenario1", "scenario2", "scenario3"}) {
    const Experiment e = load_experiment(src + "/config/" + s + ".yaml");
    EXPECT_EQ(method_name(e.default_method), want) << s;
  }
  // an experiment YAML that names no default, and whose methods lack it
  {
    std::string text;
    {
      std::ifstream in(src + "/config/scenario1.yaml");
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("methods:", 0) == 0) line = "methods: [paper, lsq]";
        if (line.rfind("world:", 0) == 0) line = "world: " + src + "/worlds/scenario1.sdf";
        text += line + "\n";
      }
    }
    ASSERT_EQ(text.find("default_method"), std::string::npos);
    std::ofstream(dir_ / "exp.yaml") << text;
    const Experiment e = load_experiment((dir_ / "exp.yaml").string());
    EXPECT_EQ(method_name(e.default_method), want);
    ASSERT_EQ(e.methods.size(), 3u);  // its own two, then the default
    EXPECT_EQ(e.methods[0], Method::kPaper);
    EXPECT_EQ(e.methods[1], Method::kLsq);
    EXPECT_EQ(e.methods[2], kDefaultMethod);
  }
  // a recording: scenario 1's medium demonstration
  const Result demo = run_fuselab({"demo", src + "/config/scenario1.yaml", "--demo", "medium", "--out", (dir_ / "demo").string()}, dir_, dir_);
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  const std::string rec = (dir_ / "demo" / "recording.csv").string();
  // fuselab learn without --method
  const Result cli = run_fuselab({"learn", rec, "--behaviors", "avoid,wander", "--json"}, dir_, dir_);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const nlohmann::json j = nlohmann::json::parse(cli.out);
  EXPECT_EQ(j["method"], want);
  // learn() without a method: the same weights as the command's
  const LearnResult r = learn({"avoid", "wander"}, read_recording(rec, {"avoid", "wander"}).records);
  EXPECT_EQ(method_name(r.method), want);
  EXPECT_EQ(r.weights[1], j["weights"]["wander"].get<double>());
}

}  // namespace
}  // namespace fuselab::test
