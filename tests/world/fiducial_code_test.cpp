#include "world/fiducial_code.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"

namespace fuselab {
namespace {

TEST(FiducialCode, BandsAreBase4DigitsTopFirst) {
  EXPECT_EQ(fiducial_bands(0), (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(fiducial_bands(63), (std::array<int, 3>{3, 3, 3}));
  EXPECT_EQ(fiducial_bands(27), (std::array<int, 3>{1, 2, 3}));  // 16 + 8 + 3
  EXPECT_EQ(fiducial_bands(36), (std::array<int, 3>{2, 1, 0}));  // 32 + 4
}

TEST(FiducialCode, RoundTripsEveryId) {
  std::set<std::array<int, 3>> seen;
  for (int id = 0; id < 64; ++id) {
    const auto b = fiducial_bands(id);
    EXPECT_EQ(fiducial_id_from_bands(b), id);
    seen.insert(b);
  }
  EXPECT_EQ(seen.size(), 64u);
}

TEST(FiducialCode, RejectsOutOfRange) {
  EXPECT_THROW(fiducial_bands(-1), InputError);
  EXPECT_THROW(fiducial_bands(64), InputError);
  EXPECT_THROW(fiducial_id_from_bands({0, 4, 0}), InputError);
  EXPECT_THROW(band_color(4), InputError);
}

TEST(FiducialCode, ColoursAreWellSeparatedInChromaticity) {
  // Shading scales a colour; dividing by its brightest channel undoes that. Every pair of band
  // colours must stay far apart after it.
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      const Rgba ca = band_color(a), cb = band_color(b);
      const float ma = std::max({ca[0], ca[1], ca[2]}), mb = std::max({cb[0], cb[1], cb[2]});
      double d2 = 0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(ca[k] / ma - cb[k] / mb, 2);
      EXPECT_GT(std::sqrt(d2), 0.8) << band_color_name(a) << " vs " << band_color_name(b);
    }
}

}  // namespace
}  // namespace fuselab
