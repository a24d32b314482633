// format_double's contract (core/format.h): the shortest decimal text that reads back to exactly the
// same double, on the doubles that are hard to print: subnormals, the extremes, 17-digit values,
// integers beyond 2^53. Expected texts are the shortest round-trip forms (as an independent
// shortest-repr printer gives them); bit patterns are the IEEE 754 ones. The one exception to "the
// same double" is -0, which prints "0" (core/format.cpp: no "-0" in outputs).
#include "core/format.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "core/rng.h"

namespace fuselab {
namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
double from_bits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

// Significant digits of a decimal text ("-1.25e-05" → 3, "9007199254740992" → 16, "100" → 1).
int significant_digits(const std::string& s) {
  std::string digits;
  for (char c : s) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') digits += c;
  }
  const auto first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  const auto last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

// `text` reads back to v's exact bits, and no decimal with fewer significant digits does (the
// correctly rounded n-digit decimal of v is the best n-digit candidate).
void expect_shortest_round_trip(double v, const std::string& text) {
  double back = 0.0;
  ASSERT_TRUE(parse_double(text, back)) << text;
  EXPECT_EQ(bits(back), bits(v)) << text;
  const int n = significant_digits(text);
  EXPECT_LE(n, 17) << text;
  for (int k = 1; k < n; ++k) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*e", k - 1, v);
    double shorter = 0.0;
    if (!parse_double(buf, shorter)) continue;  // rounded beyond DBL_MAX ("2e+308"): no round trip either
    EXPECT_NE(bits(shorter), bits(v)) << text << " is not the shortest: " << buf << " reads back too";
  }
}

TEST(FormatDouble, HardDoublesPrintShortestAndReadBackBitExact) {
  struct Case {
    std::uint64_t bits;
    const char* text;
  };
  const Case cases[] = {
      {0x3fd3333333333334ull, "0.30000000000000004"},      // 0.1 + 0.2
      {0x0000000000000001ull, "5e-324"},                   // the smallest subnormal (4.9e-324)
      {0x000fffffffffffffull, "2.225073858507201e-308"},   // the largest subnormal (2.2250738585072009e-308)
      {0x0010000000000000ull, "2.2250738585072014e-308"},  // DBL_MIN
      {0x7fefffffffffffffull, "1.7976931348623157e+308"},  // DBL_MAX
      {0x3ff0000000000001ull, "1.0000000000000002"},       // 1 + DBL_EPSILON
      {0x4340000000000000ull, "9007199254740992"},         // 2^53
      {0x44b52d02c7e14af6ull, "1e+23"},
      {0x3ff8000000000000ull, "1.5"},
      {0x3fb999999999999aull, "0.1"},
      {0xbee4f8b588e368f1ull, "-1e-05"},
  };
  for (const Case& c : cases) {
    const double v = from_bits(c.bits);
    SCOPED_TRACE(c.text);
    EXPECT_EQ(format_double(v), c.text);
    expect_shortest_round_trip(v, format_double(v));
  }
  EXPECT_EQ(format_double(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_double(DBL_MAX), "1.7976931348623157e+308");
  EXPECT_EQ(format_double(DBL_MIN), "2.2250738585072014e-308");
  EXPECT_EQ(format_double(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(format_double(4.9e-324), "5e-324");  // the same double as 5e-324
  EXPECT_EQ(format_double(2.2250738585072009e-308), "2.225073858507201e-308");
  EXPECT_EQ(format_double(1.0 + DBL_EPSILON), "1.0000000000000002");
}

TEST(FormatDouble, IntegersBeyondTwoToThe53RoundToEven) {
  // 2^53 + 1 is not a double: the literal rounds to the even neighbour 2^53, and 2^53 + 3 to 2^53 + 4.
  EXPECT_EQ(format_double(9007199254740993.0), "9007199254740992");
  EXPECT_EQ(format_double(9007199254740995.0), "9007199254740996");
  EXPECT_EQ(bits(9007199254740993.0), 0x4340000000000000ull);
  double back = 0.0;
  ASSERT_TRUE(parse_double("9007199254740993", back));
  EXPECT_EQ(bits(back), 0x4340000000000000ull);
}

TEST(FormatDouble, ZeroHasNoSign) {
  EXPECT_EQ(format_double(0.0), "0");
  EXPECT_EQ(format_double(-0.0), "0");  // -0 prints as 0: equal in value, not in sign bit
  double back = 1.0;
  ASSERT_TRUE(parse_double(format_double(-0.0), back));
  EXPECT_EQ(bits(back), 0ull);
  // the text "-0" still reads as -0
  ASSERT_TRUE(parse_double("-0", back));
  EXPECT_EQ(bits(back), 0x8000000000000000ull);
}

TEST(FormatDouble, RandomBitPatternsRoundTripExactly) {
  Rng rng(20240601);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double v = from_bits(rng.next_u64());
    if (!std::isfinite(v) || v == 0.0) continue;
    const std::string s = format_double(v);
    double back = 0.0;
    ASSERT_TRUE(parse_double(s, back)) << s;
    ASSERT_EQ(bits(back), bits(v)) << s;
    // never longer than the 17 significant digits that always round-trip; more digits only when an
    // integer of 18+ digits written out ("972314388172399232") is shorter than its exponent form
    char g17[64];
    std::snprintf(g17, sizeof g17, "%.17g", v);
    ASSERT_LE(s.size(), std::strlen(g17)) << s << " vs " << g17;
    if (s.find_first_of(".e") != std::string::npos) {
      ASSERT_LE(significant_digits(s), 17) << s;
    }
    ++checked;
  }
  EXPECT_GT(checked, 190000);  // 2^-11 of patterns have the all-ones exponent (NaN/Inf)
  // and the shortest property on a sample
  for (int i = 0; i < 2000; ++i) {
    const double v = rng.uniform(-1e6, 1e6);
    expect_shortest_round_trip(v, format_double(v));
  }
}

TEST(FormatDouble, AppendAppends) {
  std::string out = "x=";
  append_double(out, 0.25);
  out += ',';
  append_double(out, -3e-5);
  EXPECT_EQ(out, "x=0.25,-3e-05");
}

TEST(FormatFixed, DigitsAfterThePointRoundedAsPrintf) {
  EXPECT_EQ(format_fixed(3.14159, 2), "3.14");
  EXPECT_EQ(format_fixed(1000.0, 0), "1000");
  EXPECT_EQ(format_fixed(0.5, 0), "0");  // ties to even, as printf
  EXPECT_EQ(format_fixed(1.5, 0), "2");
  EXPECT_EQ(format_fixed(-0.004, 2), "-0.00");
  EXPECT_EQ(format_fixed(1.145, 3), "1.145");
  EXPECT_EQ(format_fixed(0.1 + 0.2, 17), "0.30000000000000004");
  for (const double v : {0.0, 2.675, 1e-7, 123456.789, -7.25, 1e15 + 0.3})
    for (int digits = 0; digits <= 6; ++digits) {
      char want[64];
      std::snprintf(want, sizeof want, "%.*f", digits, v);
      EXPECT_EQ(format_fixed(v, digits), want) << v << " with " << digits;
    }
}

TEST(ParseDouble, AcceptsWhatFormatWritesAndRejectsTheRest) {
  double v = 0.0;
  EXPECT_TRUE(parse_double("  1.5\t", v));
  EXPECT_EQ(v, 1.5);
  EXPECT_TRUE(parse_double("+2", v));
  EXPECT_EQ(v, 2.0);
  EXPECT_TRUE(parse_double("-3e-05\r", v));
  EXPECT_EQ(v, -3e-05);
  EXPECT_TRUE(parse_double("5e-324", v));
  EXPECT_EQ(bits(v), 1ull);
  for (const char* bad : {"", " ", "1.5x", "1,5", "nan", "NaN", "inf", "-inf", "1e400", "--1", "0x10", "1 2"}) {
    v = 7.0;
    EXPECT_FALSE(parse_double(bad, v)) << "'" << bad << "'";
  }
}

TEST(ParseDouble, AnyAcceptsNanAndInfinity) {
  double v = 0.0;
  EXPECT_TRUE(parse_double_any("nan", v));
  EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(parse_double_any("inf", v));
  EXPECT_EQ(v, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(parse_double_any("-inf", v));
  EXPECT_EQ(v, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(parse_double_any("0.5", v));
  EXPECT_EQ(v, 0.5);
  EXPECT_FALSE(parse_double_any("nanx", v));
  EXPECT_FALSE(parse_double_any("", v));
}

TEST(ParseInt, WholeSignedSixtyFourBitNumbers) {
  long long v = 0;
  EXPECT_TRUE(parse_int("42", v));
  EXPECT_EQ(v, 42);
  EXPECT_TRUE(parse_int(" -7\r", v));
  EXPECT_EQ(v, -7);
  EXPECT_TRUE(parse_int("+3", v));
  EXPECT_EQ(v, 3);
  EXPECT_TRUE(parse_int("9223372036854775807", v));
  EXPECT_EQ(v, 9223372036854775807LL);
  EXPECT_TRUE(parse_int("-9223372036854775808", v));
  EXPECT_EQ(v, -9223372036854775807LL - 1);
  for (const char* bad : {"", "9223372036854775808", "1.5", "1e3", "12a", "0x1f", "--2"}) {
    EXPECT_FALSE(parse_int(bad, v)) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace fuselab
