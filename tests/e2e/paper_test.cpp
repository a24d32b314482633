// The paper end to end through the built binary (every output and its invariants), on a reduced run
// (`fuselab paper --reps 1`): Table 1's order for the default method, its validation matrix and
// success rate, identical results whatever --jobs is and whether the run is sharded and merged, the
// --out/--force rule; and `fuselab scan` seeing the goal fiducial where the geometry puts it.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../app/fuselab_process.h"
#include "experiment/figures.h"
#include "experiment/sweep.h"
#include "plot/plot.h"
#include "render/image.h"

namespace fuselab {
namespace {

using test::Result;
using test::run_fuselab;
using test::slurp;
using test::TempDir;
namespace fs = std::filesystem;

const std::string kSource = FUSELAB_SOURCE_DIR;

std::string describe(const Result& r) { return "exit " + std::to_string(r.exit_code) + ", stderr: " + r.err; }

double mean(const nlohmann::json& a) {
  double s = 0.0;
  for (const auto& v : a) s += v.get<double>();  // a null (no estimate) throws: the test fails
  return a.empty() ? NAN : s / static_cast<double>(a.size());
}

/// validation.csv as rows of named cells.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& text) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!l.empty() && l.back() == ',') cells.push_back("");
    return cells;
  };
  if (!std::getline(in, line)) return rows;
  header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json without_provenance(nlohmann::json j) {
  j.erase("provenance");
  return j;
}

/// One reduced paper run shared by the tests of this suite: `paper --reps 1 --jobs 2`.
class Paper : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--out", out().string()}, tmp_->path(),
                                 tmp_->path(), std::chrono::seconds(500));
    exit_code_ = r.exit_code;
    err_ = r.err;
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  void SetUp() override { ASSERT_EQ(exit_code_, 0) << err_; }
  static fs::path out() { return tmp_->path() / "T1"; }
  static nlohmann::json table1() { return nlohmann::json::parse(slurp(out() / "table1.json")); }

  static TempDir* tmp_;
  static int exit_code_;
  static std::string err_;
};
TempDir* Paper::tmp_ = nullptr;
int Paper::exit_code_ = -1;
std::string Paper::err_;

TEST_F(Paper, WritesEveryOutput) {
  for (const char* f : {"table1.md", "table1.json", "validation.csv", "report.md"}) EXPECT_TRUE(fs::exists(out() / f)) << f;
  // one recording per demonstration and repetition: 3 + 2
  int recordings = 0;
  for (const auto& e : fs::directory_iterator(out() / "recordings"))
    if (e.path().extension() == ".csv") ++recordings;
  EXPECT_GE(recordings, 5);
}

// report.md names each scenario's world by its path in the repository, never by where this checkout
// happens to be (the run's folder is a temporary one, so the run cannot be in the report either).
TEST_F(Paper, TheReportNamesTheWorldsWithoutTheCheckoutsPath) {
  const std::string report = slurp(out() / "report.md");
  EXPECT_EQ(report.find(kSource), std::string::npos) << report;
  EXPECT_EQ(report.find(tmp_->path().string()), std::string::npos);
  for (const char* w : {"scenario1", "scenario2", "scenario3"})
    EXPECT_NE(report.find("; world `worlds/" + std::string(w) + ".sdf`.\n"), std::string::npos) << w << "\n" << report;
}

// report.md's figures: every one the run writes is a PNG of the stated size beside report.md, embedded
// in it with a line saying what to look at, and every PNG beside it is embedded: the weights, the
// thresholds, and per experiment its validation matrices and the default method's paths.
TEST_F(Paper, EveryFigureIsAPngOfTheStatedSizeEmbeddedInTheReport) {
  const std::string report = slurp(out() / "report.md");
  std::vector<std::string> expected = {"weights.png", "thresholds.png"};
  for (const char* e : {"scenario1", "scenario2", "scenario3"}) {
    expected.push_back(std::string("validation_") + e + ".png");
    expected.push_back(std::string("paths_") + e + ".png");
  }
  for (const auto& f : expected) {
    ASSERT_TRUE(fs::exists(out() / f)) << f;
    const Image img = read_png(out() / f);
    EXPECT_EQ(img.width, kFigureWidth_px) << f;
    EXPECT_EQ(img.height, kFigureHeight_px) << f;
    const std::size_t at = report.find("](" + f + ")\n\n");
    ASSERT_NE(at, std::string::npos) << f << " is not embedded in report.md";
    const std::size_t line = at + 2 + f.size() + 3, end = report.find('\n', line);
    EXPECT_GT(end - line, 40u) << f << ": no line saying what to look at";
  }
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(out()))
    if (e.path().extension() == ".png") {
      ++pngs;
      EXPECT_NE(report.find("](" + e.path().filename().string() + ")"), std::string::npos) << e.path().filename();
    }
  EXPECT_EQ(pngs, expected.size());
}

// The figures' labels are legible at the width report.md shows them: PLplot's own character height
// (plgchr, in pixels by the page's plgspa) in every figure the report draws from this run's units is
// at least 14 pixels, and each renders at the stated size.
TEST_F(Paper, TheFiguresLabelsAreAtLeastFourteenPixelsHigh) {
  const RunManifest man = RunManifest::from_json(read_manifest(out().string()), "manifest.json");
  std::vector<UnitRecord> units;
  for (const auto& u : read_units(out().string())) units.push_back(UnitRecord::from_json(u, "unit"));
  std::vector<ExperimentSummary> sums;
  for (const auto& d : man.experiments) {
    std::vector<UnitRecord> mine;
    for (const auto& u : units)
      if (u.experiment == d.name) mine.push_back(u);
    sums.push_back(summarize(d, mine));
  }
  const std::vector<ReportFigure> figures = report_figures(sums, {});
  ASSERT_EQ(figures.size(), 8u);
  for (const auto& f : figures) {
    const plot::Rendered r = plot::render(f.figure);
    EXPECT_GE(r.char_height_px, 14.0) << f.file;
    EXPECT_EQ(r.frames.size(), f.figure.panels.size()) << f.file;
  }
}

TEST_F(Paper, TheReportNamesThePaperWithItsAuthors) {
  const std::string report = slurp(out() / "report.md");
  EXPECT_NE(report.find("The paper reproduced here: Adam Olenderski, Monica Nicolescu, Sushil Louis, \"Robot learning by "
                        "demonstration using forward models of schema-based behaviors\", Proceedings of the 2nd "
                        "International Conference on Informatics in Control, Automation and Robotics (ICINCO 2005), "
                        "SciTePress, 2005.\n"),
            std::string::npos)
      << report;
}

TEST_F(Paper, Table1OrderForTheDefaultMethod) {
  const nlohmann::json t = table1();
  const std::string m = t.at("default_method").get<std::string>();
  ASSERT_TRUE(t.at("by_method").contains(m)) << m;
  const nlohmann::json& w = t["by_method"][m];
  const double narrow = mean(w["scenario1"]["narrow"]), medium = mean(w["scenario1"]["medium"]),
               wide = mean(w["scenario1"]["wide"]);
  const double traverse = mean(w["scenario2"]["traverse"]), avoid = mean(w["scenario2"]["avoid"]);
  EXPECT_EQ(w["scenario1"]["narrow"].size(), 1u);  // --reps 1
  EXPECT_GT(narrow, medium) << m;
  EXPECT_GT(medium, wide) << m;
  EXPECT_GT(wide, 0.0) << m;
  EXPECT_GT(traverse, avoid) << m;
  std::cerr << "[measured] " << m << ": wander narrow " << narrow << " medium " << medium << " wide " << wide
            << "; attract traverse " << traverse << " avoid " << avoid << "\n";
  // the top level is the paper's method, in the same shape
  EXPECT_EQ(t["scenario1"], t["by_method"]["paper"]["scenario1"]);
  EXPECT_EQ(t["scenario2"], t["by_method"]["paper"]["scenario2"]);
  EXPECT_DOUBLE_EQ(t["corridor_width_m"]["narrow"].get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(t["corridor_width_m"]["medium"].get<double>(), 1.2);
  EXPECT_DOUBLE_EQ(t["corridor_width_m"]["wide"].get<double>(), 2.0);
}

TEST_F(Paper, DefaultMethodValidationShowsThePapersPatternAndSucceeds) {
  const std::string m = table1().at("default_method").get<std::string>();
  const auto rows = read_csv(slurp(out() / "validation.csv"));
  // the paper's 3×3 pattern: trained narrow traverses all; medium refuses narrow only; wide traverses wide only
  const std::map<std::pair<std::string, std::string>, std::string> pattern = {
      {{"narrow", "narrow"}, "traversed"}, {{"narrow", "medium"}, "traversed"}, {{"narrow", "wide"}, "traversed"},
      {{"medium", "narrow"}, "refused"},   {{"medium", "medium"}, "traversed"}, {{"medium", "wide"}, "traversed"},
      {{"wide", "narrow"}, "refused"},     {{"wide", "medium"}, "refused"},     {{"wide", "wide"}, "traversed"}};
  int cells = 0, rows_m = 0, successes = 0;
  for (const auto& r : rows) {
    if (r.at("method") != m || r.at("scenario") == "scenario3") continue;  // the paper's two scenarios
    if (!r.at("expected").empty()) {
      ++rows_m;
      successes += r.at("success") == "1";
      EXPECT_EQ(r.at("success") == "1", r.at("expected") == r.at("observed")) << r.at("demo") << " from " << r.at("start");
    }
    if (r.at("scenario") != "scenario1") continue;
    const auto it = pattern.find({r.at("demo"), r.at("start")});
    ASSERT_NE(it, pattern.end()) << r.at("demo") << " " << r.at("start");
    ++cells;
    EXPECT_EQ(r.at("expected"), it->second) << "trained " << r.at("demo") << ", from " << r.at("start");
    EXPECT_EQ(r.at("observed"), it->second) << "trained " << r.at("demo") << ", from " << r.at("start");
  }
  EXPECT_EQ(cells, 9);
  EXPECT_EQ(rows_m, 9 + 4);  // scenario 1: 3 demos × 3 starts; scenario 2: 2 demos × 2 starts
  EXPECT_GE(successes, 0.9 * rows_m) << successes << " of " << rows_m;
  std::cerr << "[measured] " << m << ": " << successes << " of " << rows_m << " validation rows succeed\n";
}

TEST_F(Paper, OneJobGivesTheSameTable1BytesAsTwo) {
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "1", "--out", (tmp_->path() / "J1").string()},
                               tmp_->path(), tmp_->path(), std::chrono::seconds(500));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(slurp(tmp_->path() / "J1" / "table1.json"), slurp(out() / "table1.json"));
  EXPECT_EQ(slurp(tmp_->path() / "J1" / "validation.csv"), slurp(out() / "validation.csv"));
  // the figures too: the same run, the same PNG bytes (PLplot and cairo write no time into them)
  int figures = 0;
  for (const auto& e : fs::directory_iterator(out()))
    if (e.path().extension() == ".png") {
      EXPECT_EQ(slurp(tmp_->path() / "J1" / e.path().filename()), slurp(e.path())) << e.path().filename();
      ++figures;
    }
  EXPECT_EQ(figures, 8);
}

TEST_F(Paper, FiveWorkersWriteTheSameFilesAsOneProcess) {
  // --reps 1 has 5 units: each of 5 workers starts with a demonstration, and those that finish first
  // go on to validations of units whose demonstrations may still be running (waiting for their
  // weights). Every unit, recording and snapshot file must be the same bytes as the one-process run's,
  // and no task part may be left behind.
  const fs::path one = tmp_->path() / "W1", five = tmp_->path() / "W5";
  for (const auto& [jobs, dir] : {std::pair{"1", one}, std::pair{"5", five}}) {
    const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", jobs, "--out", dir.string()}, tmp_->path(), tmp_->path(),
                                 std::chrono::seconds(500));
    ASSERT_EQ(r.exit_code, 0) << jobs << " jobs: " << describe(r);
  }
  int compared = 0;
  for (const char* sub : {"units", "recordings", "snapshots"})
    for (const auto& e : fs::directory_iterator(one / sub)) {
      if (std::string(sub) == "recordings" && e.path().extension() == ".json") continue;  // provenance names --jobs
      const fs::path other = five / sub / e.path().filename();
      ASSERT_TRUE(fs::exists(other)) << other;
      EXPECT_EQ(slurp(e.path()), slurp(other)) << e.path().filename();
      ++compared;
    }
  // 7 unit files; 2 recordings each (the CSV and the joystick log); snapshots: a demonstration and
  // 4 methods × 3 starts for each of scenario 1's 3 units, 1 + 4 × 2 for each of scenario 2's 2, and
  // 1 + 2 × 3 for each of scenario 3's 2
  EXPECT_EQ(compared, 7 + 7 * 2 + 3 * (1 + 4 * 3) + 2 * (1 + 4 * 2) + 2 * (1 + 2 * 3)) << "files compared";
  for (const char* sub : {"units", "recordings", "snapshots"}) {
    std::size_t a = 0, b = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(one / sub)) ++a;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(five / sub)) ++b;
    EXPECT_EQ(a, b) << sub;
  }
  EXPECT_FALSE(fs::exists(five / ".parts"));
  EXPECT_EQ(slurp(one / "table1.json"), slurp(five / "table1.json"));
}

TEST_F(Paper, TwoShardsMergedEqualOneRun) {
  const fs::path s1 = tmp_->path() / "S1", s2 = tmp_->path() / "S2", merged = tmp_->path() / "M";
  for (const auto& [shard, dir] : {std::pair{"1/2", s1}, std::pair{"2/2", s2}}) {
    const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "1", "--shard", shard, "--out", dir.string()},
                                 tmp_->path(), tmp_->path(), std::chrono::seconds(500));
    ASSERT_EQ(r.exit_code, 0) << shard << ": " << describe(r);
  }
  const Result r = run_fuselab({"merge", s1.string(), s2.string(), "--out", merged.string()}, tmp_->path(), tmp_->path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string a = slurp(merged / "table1.json"), b = slurp(out() / "table1.json");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(without_provenance(nlohmann::json::parse(a)), without_provenance(nlohmann::json::parse(b)));
  std::cerr << "[measured] merged table1.json byte-identical to the unsharded one: " << (a == b ? "yes" : "no") << "\n";
  EXPECT_EQ(slurp(merged / "validation.csv"), slurp(out() / "validation.csv"));
}

TEST_F(Paper, AFullOutputFolderNeedsForce) {
  const fs::path dir = tmp_->path() / "F";
  const std::vector<std::string> args = {"paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", dir.string()};
  const Result first = run_fuselab(args, tmp_->path(), tmp_->path(), std::chrono::seconds(500));
  ASSERT_EQ(first.exit_code, 0) << describe(first);
  const std::string table = slurp(dir / "table1.json");
  const Result again = run_fuselab(args, tmp_->path(), tmp_->path(), std::chrono::seconds(500));
  EXPECT_EQ(again.exit_code, 2) << describe(again);
  // one line naming the folder, and the earlier outputs untouched
  EXPECT_EQ(std::count(again.err.begin(), again.err.end(), '\n'), 1) << again.err;
  EXPECT_EQ(again.err.rfind("fuselab: ", 0), 0u) << again.err;
  EXPECT_EQ(slurp(dir / "table1.json"), table);
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  const Result f = run_fuselab(forced, tmp_->path(), tmp_->path(), std::chrono::seconds(500));
  EXPECT_EQ(f.exit_code, 0) << describe(f);
  EXPECT_EQ(slurp(dir / "table1.json"), table);  // the same inputs give the same results
}

// The paper's three repetitions: the default method keeps every teacher's strategy (27/27 and 12/12),
// the paper's order holds in every repetition, and one job gives the bytes of two.
TEST(PaperThreeRepetitions, TheDefaultMethodValidatesEveryRunAndKeepsTheOrderInEachRepetition) {
  TempDir tmp;
  const fs::path two = tmp.path() / "J2", one = tmp.path() / "J1";
  for (const auto& [jobs, dir] : {std::pair{"2", two}, std::pair{"1", one}}) {
    const Result r = run_fuselab({"paper", "--jobs", jobs, "--no-snapshots", "--out", dir.string()}, tmp.path(), tmp.path(),
                                 std::chrono::seconds(500));
    ASSERT_EQ(r.exit_code, 0) << jobs << " jobs: " << describe(r);
  }
  EXPECT_EQ(slurp(one / "table1.json"), slurp(two / "table1.json"));
  EXPECT_EQ(slurp(one / "validation.csv"), slurp(two / "validation.csv"));
  for (const auto& e : fs::directory_iterator(two / "units")) EXPECT_EQ(slurp(e.path()), slurp(one / "units" / e.path().filename()));
  const nlohmann::json t = nlohmann::json::parse(slurp(two / "table1.json"));
  const std::string m = t.at("default_method").get<std::string>();
  EXPECT_EQ(t["validation_success"][m]["scenario1"]["successes"].get<int>(), 27) << m;
  EXPECT_EQ(t["validation_success"][m]["scenario1"]["rows"].get<int>(), 27) << m;
  EXPECT_EQ(t["validation_success"][m]["scenario2"]["successes"].get<int>(), 12) << m;
  EXPECT_EQ(t["validation_success"][m]["scenario2"]["rows"].get<int>(), 12) << m;
  const nlohmann::json& w = t["by_method"][m];
  ASSERT_EQ(w["scenario1"]["narrow"].size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    const double narrow = w["scenario1"]["narrow"][r].get<double>(), medium = w["scenario1"]["medium"][r].get<double>(),
                 wide = w["scenario1"]["wide"][r].get<double>();
    EXPECT_GT(narrow, medium) << "repetition " << r + 1;
    EXPECT_GT(medium, wide) << "repetition " << r + 1;
    EXPECT_GT(w["scenario2"]["traverse"][r].get<double>(), w["scenario2"]["avoid"][r].get<double>()) << "repetition " << r + 1;
  }
  // generalisation (scenario 1, the default method): 3 demonstrations × 3 repetitions × 19 widths,
  // of which 3 × 3 lie in a band and are not judged; the judged ones as expected
  const auto& g = t["generalization"]["scenario1"];
  EXPECT_EQ(g["method"], m);
  EXPECT_EQ(g["success"]["rows"].get<int>(), 3 * 3 * 19 - 3 * 3);
  EXPECT_GE(g["success"]["successes"].get<int>(), 0.97 * g["success"]["rows"].get<int>());
  EXPECT_EQ(slurp(one / "generalization.csv"), slurp(two / "generalization.csv"));
  // the Wilson interval beside the rate: 27 of 27 gives [27/(27 + z²), 1]
  const auto& ci = t["validation_success"][m]["scenario1"]["wilson95"];
  EXPECT_NEAR(ci[0].get<double>(), 27.0 / (27.0 + 1.959963984540054 * 1.959963984540054), 1e-12);
  EXPECT_EQ(ci[1].get<double>(), 1.0);
}

TEST(PaperSeed, SeedGivesEveryScenarioOtherTeacherSeedsAndOneIsTheDefault) {
  TempDir tmp;
  const fs::path a = tmp.path() / "A", b = tmp.path() / "B", c = tmp.path() / "C";
  const std::vector<std::pair<std::string, fs::path>> runs = {{"1", a}, {"4242", b}};
  for (const auto& [seed, dir] : runs) {
    const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--seed", seed, "--out", dir.string()},
                                 tmp.path(), tmp.path(), std::chrono::seconds(500));
    ASSERT_EQ(r.exit_code, 0) << describe(r);
  }
  const Result r = run_fuselab({"paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", c.string()}, tmp.path(),
                               tmp.path(), std::chrono::seconds(500));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(slurp(a / "validation.csv"), slurp(c / "validation.csv"));
  for (const char* stem : {"scenario1_medium_rep1.csv", "scenario2_traverse_rep1.csv"}) {
    EXPECT_EQ(slurp(a / "recordings" / stem), slurp(c / "recordings" / stem)) << stem;
    EXPECT_NE(slurp(a / "recordings" / stem), slurp(b / "recordings" / stem)) << stem << ": --seed 4242 changed nothing";
  }
}

TEST(Scan, SeesTheGoalFiducialStraightAheadAtItsGeometricRange) {
  TempDir tmp;
  const Result r = run_fuselab({"scan", kSource + "/worlds/scenario1.sdf", "--pose", "5.5,0,0", "--json"}, tmp.path(),
                               tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  // the goal fiducial: a cylinder of radius 0.1 m centred at (7, 0) (worlds/scenario1.sdf); the
  // laser's origin: 0.018 m ahead of base_link at x = 5.5 m, so the nearest point is 7 − 0.1 − 5.518 m
  // straight ahead, and a ray at bearing θ meets the cylinder at D cos θ − √(r² − D² sin² θ)
  const double r_m = 0.1, origin_x = 5.5 + 0.018, D = 7.0 - origin_x;
  const double range = 7.0 - 0.1 - origin_x;
  EXPECT_NEAR(j["laser"]["origin"]["x_m"].get<double>(), origin_x, 1e-4);
  const nlohmann::json* goal = nullptr;
  for (const auto& f : j["fiducials"])
    if (f["id"].get<int>() == 1) goal = &f;
  ASSERT_NE(goal, nullptr) << j["fiducials"].dump();
  EXPECT_NEAR((*goal)["bearing_rad"].get<double>(), 0.0, 0.5 * 3.14159265358979323846 / 180.0);
  // range_m is the mean of the bright readings: that mean from the reported bearings and the
  // cylinder's geometry, against the reported one (laser noise σ 5 mm, 1 mm quantisation)
  const auto& b = j["laser"]["bearing_rad"];
  const auto& rg = j["laser"]["range_m"];
  const auto& in = j["laser"]["intensity"];
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i].get<double>() >= 1.0) {
      const double th = b[i].get<double>();
      const double s = D * std::sin(th);
      ASSERT_LT(std::abs(s), r_m) << "a bright reading that misses the cylinder: bearing " << th;
      const double expect = D * std::cos(th) - std::sqrt(r_m * r_m - s * s);
      EXPECT_NEAR(rg[i].get<double>(), expect, 0.025) << "reading " << i;  // 5σ
      sum += expect;
      ++n;
    }
  // readings 1° apart within ±asin(r/D) = ±3.87°: 7 of them
  EXPECT_EQ(n, 7);
  ASSERT_GT(n, 0);
  EXPECT_NEAR((*goal)["range_m"].get<double>(), sum / n, 0.01);
  EXPECT_NEAR((*goal)["range_m"].get<double>(), range, 0.02);
  std::cerr << "[measured] goal fiducial range " << (*goal)["range_m"].get<double>() << " m over " << n
            << " bright readings; nearest surface at " << range << " m straight ahead\n";
}

}  // namespace
}  // namespace fuselab
