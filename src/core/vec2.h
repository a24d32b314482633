#pragma once
/// \file Plane vectors and poses in SI units (metres, radians).
#include <cmath>

namespace fuselab {

/// A vector in a plane frame (x, y); the frame is in the variable's name (v_R: robot frame).
struct Vec2 {
  double x = 0.0;  ///< (unit: as the quantity, usually metres or dimensionless)
  double y = 0.0;

  constexpr Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}
  constexpr Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2 operator/(double s) const { return {x / s, y / s}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  Vec2& operator+=(Vec2 o) { x += o.x; y += o.y; return *this; }
  Vec2& operator-=(Vec2 o) { x -= o.x; y -= o.y; return *this; }
  Vec2& operator*=(double s) { x *= s; y *= s; return *this; }
  constexpr bool operator==(Vec2 o) const { return x == o.x && y == o.y; }
  constexpr bool operator!=(Vec2 o) const { return !(*this == o); }
  double norm() const { return std::hypot(x, y); }
  constexpr double squared_norm() const { return x * x + y * y; }
  /// Angle of the vector, atan2(y, x) (unit: radians).
  double angle() const { return std::atan2(y, x); }
  /// Unit vector at angle a (unit: radians).
  static Vec2 polar(double a, double r = 1.0) { return {r * std::cos(a), r * std::sin(a)}; }
};

inline constexpr Vec2 operator*(double s, Vec2 v) { return v * s; }
/// z-component of the 3-D cross product a × b.
inline constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }

}  // namespace fuselab
