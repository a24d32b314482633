// CsvWriter (core/csv.h): the exact text of known rows, numbers in format_double's shortest
// round-trip form, and what it writes reads back through parse_csv to the same cells and doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/format.h"

namespace fuselab {
namespace {

TEST(CsvWriter, HeaderOnly) {
  const CsvWriter csv{"t_s", "x_m", "y_m"};
  EXPECT_EQ(csv.str(), "t_s,x_m,y_m\n");
  EXPECT_EQ(csv.rows(), 0u);
  EXPECT_EQ(csv.columns(), 3u);
}

TEST(CsvWriter, HeaderFromNames) {
  const std::vector<std::string> names = {"start", "seed", "avoid", "wander"};
  EXPECT_EQ(CsvWriter(names).str(), "start,seed,avoid,wander\n");
}

TEST(CsvWriter, KnownRowsExactly) {
  CsvWriter csv{"name", "n", "seed", "x", "flag", "note"};
  csv.text("narrow").cell(3).cell(std::uint64_t{18446744073709551615ull}).cell(0.1).cell(true).empty();
  csv.end_row();
  csv.text("").cell(-7).cell(std::uint64_t{0}).cell(-3e-05).cell(false).text("via_detour");
  csv.end_row();
  EXPECT_EQ(csv.rows(), 2u);
  EXPECT_EQ(csv.str(),
            "name,n,seed,x,flag,note\n"
            "narrow,3,18446744073709551615,0.1,1,\n"
            ",-7,0,-3e-05,0,via_detour\n");
}

TEST(CsvWriter, HardDoublesAsFormatDouble) {
  // shortest round-trip text: 0.1 + 0.2, a third, the extremes, signed zero, an integer beyond 2^53
  const std::vector<double> hard = {0.1 + 0.2,
                                    1.0 / 3.0,
                                    -2.0 / 3.0,
                                    std::numeric_limits<double>::min(),
                                    std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::max(),
                                    -0.0,
                                    0.0,
                                    1e21,
                                    9007199254740993.0,
                                    5.3219766200929595,
                                    -0.20392253670786303,
                                    1.5,
                                    100.0};
  CsvWriter csv{"v"};
  for (double v : hard) {
    csv.cell(v);
    csv.end_row();
  }
  std::string expected = "v\n";
  for (double v : hard) expected += format_double(v) + "\n";
  EXPECT_EQ(csv.str(), expected);
  // a few spelled out, so a change of format_double shows here too
  const std::string& t = csv.str();
  EXPECT_NE(t.find("\n0.30000000000000004\n"), std::string::npos);
  EXPECT_NE(t.find("\n0.3333333333333333\n"), std::string::npos);
  EXPECT_NE(t.find("\n5.3219766200929595\n"), std::string::npos);
  EXPECT_NE(t.find("\n-0.20392253670786303\n"), std::string::npos);
  EXPECT_NE(t.find("\n1.5\n"), std::string::npos);
  EXPECT_NE(t.find("\n100\n"), std::string::npos);
}

TEST(CsvWriter, ReadsBackToTheSameDoubles) {
  CsvWriter csv{"a", "b", "c"};
  const double a = std::nextafter(1.0, 2.0), b = -1.0 / 7.0, c = 6.02214076e23;
  csv.cell(a).cell(b).cell(c);
  csv.end_row();
  csv.cell(0.5).empty().cell(2.0);
  csv.end_row();
  const CsvTable t = parse_csv(csv.str(), "test.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(t.number(0, 0), a);
  EXPECT_EQ(t.number(0, 1), b);
  EXPECT_EQ(t.number(0, 2), c);
  EXPECT_EQ(t.number_or(1, 1, -1.0), -1.0);
  EXPECT_EQ(t.row_lines, (std::vector<int>{2, 3}));
}

}  // namespace
}  // namespace fuselab
