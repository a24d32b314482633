#pragma once
/// \file An axis-aligned box of the world's floor plane, as experiments name them (docs/experiments.md):
/// YAML [x_min, x_max, y_min, y_max] (unit: m).
#include "core/vec2.h"

namespace fuselab {

struct Region {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  /// Closed: a point on the boundary is inside.
  bool contains(Vec2 p) const { return p.x >= x_min && p.x <= x_max && p.y >= y_min && p.y <= y_max; }
  /// The interiors meet (boxes that only touch do not overlap).
  bool overlaps(const Region& o) const {
    return (x_min > o.x_min ? x_min : o.x_min) < (x_max < o.x_max ? x_max : o.x_max) &&
           (y_min > o.y_min ? y_min : o.y_min) < (y_max < o.y_max ? y_max : o.y_max);
  }
  bool operator==(const Region& o) const { return x_min == o.x_min && x_max == o.x_max && y_min == o.y_min && y_max == o.y_max; }
  bool operator!=(const Region& o) const { return !(*this == o); }
};

}  // namespace fuselab
