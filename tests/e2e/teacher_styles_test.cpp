// The default method is robust to the teacher's style: scenario 3 (config/scenario3.yaml) at 10
// repetitions, with the scripted teacher's delay and stick noise at the four corners of the box
// 0.1–0.35 s × σ 0.01–0.08 (linear and angular), validates at least 95 % of its runs in each
// (docs/learning.md, "Teacher styles"). Learning without the bootstrap (the spread does not change a
// weight) and the default method alone, to keep it to ~20 s.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../app/fuselab_process.h"
#include "core/csv.h"

namespace fuselab {
namespace {

const std::string kSource = FUSELAB_SOURCE_DIR;

// config/scenario3.yaml with one key's value replaced (the key must be there exactly once).
void set(std::string& yaml, const std::string& key_line, const std::string& with) {
  const std::size_t at = yaml.find(key_line);
  ASSERT_NE(at, std::string::npos) << key_line;
  ASSERT_EQ(yaml.find(key_line, at + 1), std::string::npos) << key_line;
  const std::size_t end = yaml.find('\n', at);
  yaml.replace(at, end - at, with);
}

struct Corner {
  const char* delay_s;
  const char* sigma;
};

TEST(TeacherStyles, TheDefaultMethodValidatesAtLeast95PercentInEachCornerOfTheBox) {
  test::TempDir tmp;
  for (const Corner c : {Corner{"0.1", "0.01"}, Corner{"0.1", "0.08"}, Corner{"0.35", "0.01"}, Corner{"0.35", "0.08"}}) {
    const std::string name = std::string("s3_") + c.delay_s + "_" + c.sigma;
    std::string yaml = test::slurp(kSource + "/config/scenario3.yaml");
    set(yaml, "world: worlds/scenario3.sdf", "world: " + kSource + "/worlds/scenario3.sdf");
    set(yaml, "repetitions: 3", "repetitions: 10");
    set(yaml, "methods: [knee, lsq]", "methods: [knee]");
    set(yaml, "  bootstrap_resamples: 200", "  bootstrap_resamples: 0");
    set(yaml, "  delay_s: 0.2", std::string("  delay_s: ") + c.delay_s);
    set(yaml, "  noise_lin_sigma: 0.02", std::string("  noise_lin_sigma: ") + c.sigma);
    set(yaml, "  noise_ang_sigma: 0.02", std::string("  noise_ang_sigma: ") + c.sigma);
    const std::filesystem::path file = tmp.path() / (name + ".yaml"), out = tmp.path() / name;
    std::ofstream(file) << yaml;
    const test::Result r = test::run_fuselab({"run", file.string(), "--no-snapshots", "--jobs", "2", "--out", out.string()},
                                             tmp.path(), tmp.path(), std::chrono::seconds(300));
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const CsvTable t = read_csv((out / "validation.csv").string());
    ASSERT_EQ(t.header, (std::vector<std::string>{"scenario", "demo", "rep", "method", "start", "expected", "observed", "success"}));
    int successes = 0;
    std::map<std::string, int> demos;
    for (const std::vector<std::string>& cell : t.rows) {
      EXPECT_EQ(cell[3], "knee");
      ++demos[cell[1]];
      successes += cell[7] == "1";
    }
    // 2 demonstrations × 10 repetitions × 3 starts
    EXPECT_EQ(t.rows.size(), 60u) << name;
    EXPECT_EQ(demos["direct"], 30) << name;
    EXPECT_EQ(demos["detour"], 30) << name;
    EXPECT_GE(successes, 57) << name << ": " << successes << "/60 as expected";
  }
}

}  // namespace
}  // namespace fuselab
