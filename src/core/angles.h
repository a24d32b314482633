#pragma once
/// \file Angle helpers. Radians inside; degrees only at config and command-line boundaries.
#include <cmath>

namespace fuselab {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
inline constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle into (-pi, pi] (unit: radians).
inline double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// atan2(y, x) to within 1e-7 rad, in [-pi, pi], for bounds with a margin, never for results:
/// Abramowitz and Stegun 4.4.49 (atan on [0, 1], |error| <= 2e-8) and the octants' reflections.
inline double coarse_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  if (hi == 0.0) return 0.0;
  const double z = lo / hi, z2 = z * z;
  double a = z * (0.9999993329 +
                  z2 * (-0.3332985605 +
                        z2 * (0.1994653599 +
                              z2 * (-0.1390853351 +
                                    z2 * (0.0964200441 + z2 * (-0.0559098861 + z2 * (0.0218612288 + z2 * -0.0040540580)))))));
  if (ay > ax) a = kPi / 2 - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}

}  // namespace fuselab
