// Hasher (core/hash.h) is 64-bit FNV-1a: the published test vectors of the FNV reference suite, the
// hex form, incremental feeding, and the doubles' hashing by bit pattern with -0 folded into +0.
#include "core/hash.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace fuselab {
namespace {

std::uint64_t fnv(const std::string& s) {
  Hasher h;
  h.add(s);
  return h.value();
}

TEST(Hasher, PublishedFnv1a64Vectors) {
  EXPECT_EQ(fnv(""), 0xcbf29ce484222325ull);  // the offset basis
  EXPECT_EQ(fnv("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(fnv("b"), 0xaf63df4c8601f1a5ull);
  EXPECT_EQ(fnv("foo"), 0xdcb27518fed9d577ull);
  EXPECT_EQ(fnv("fooba"), 0xcac165afa2fef40aull);
  EXPECT_EQ(fnv("foobar"), 0x85944171f73967e8ull);
}

TEST(Hasher, OneStepByHand) {
  // FNV-1a of one byte b: (basis ^ b) * prime mod 2^64, here with b = 'a' = 0x61
  const std::uint64_t expect = (0xcbf29ce484222325ull ^ 0x61ull) * 0x100000001b3ull;
  EXPECT_EQ(fnv("a"), expect);
}

TEST(Hasher, HexIsSixteenLowercaseDigits) {
  Hasher h;
  EXPECT_EQ(h.hex(), "cbf29ce484222325");
  h.add(std::string("foobar"));
  EXPECT_EQ(h.hex(), "85944171f73967e8");
  // leading zeros are kept: find a value below 2^60 among a few inputs
  std::string with_zero;
  for (int i = 0; i < 100000 && with_zero.empty(); ++i) {
    Hasher t;
    t.add(std::to_string(i));
    if (t.value() < (1ull << 60)) with_zero = t.hex();
  }
  ASSERT_EQ(with_zero.size(), 16u);
  EXPECT_EQ(with_zero[0], '0');
}

TEST(Hasher, FeedingInPiecesEqualsFeedingAtOnce) {
  Hasher a, b;
  a.add(std::string("foo"));
  a.add(std::string("bar"));
  b.add("foobar", 6);
  EXPECT_EQ(a.value(), b.value());
  EXPECT_EQ(a.value(), 0x85944171f73967e8ull);
}

TEST(Hasher, DoublesHashTheirBitPatternWithZeroUnsigned) {
  // 1.5 is 0x3ff8000000000000: the hash of its 8 bytes in memory order
  const std::uint64_t bits = 0x3ff8000000000000ull;
  Hasher by_bits, by_double;
  by_bits.add(&bits, sizeof bits);
  by_double.add_double(1.5);
  EXPECT_EQ(by_double.value(), by_bits.value());
  Hasher u64;
  u64.add_u64(bits);
  EXPECT_EQ(u64.value(), by_bits.value());
  Hasher pz, nz;
  pz.add_double(0.0);
  nz.add_double(-0.0);
  EXPECT_EQ(pz.value(), nz.value());
  Hasher zero_bits;
  zero_bits.add_u64(0);
  EXPECT_EQ(pz.value(), zero_bits.value());
  Hasher other;
  other.add_double(1.5000000000000002);  // the next double: a different hash
  EXPECT_NE(other.value(), by_double.value());
}

}  // namespace
}  // namespace fuselab
