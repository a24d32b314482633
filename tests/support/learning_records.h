#pragma once
// A learner's record built by hand, for the learning tests: time, the behaviors' vectors in R and the
// command's direction (the teacher drives at 0.3 m/s).
#include <utility>
#include <vector>

#include "learning/record.h"

namespace fuselab::test {

inline Record record_of(double t, std::vector<Vec2> v, double angle) {
  Record r;
  r.t_s = t;
  r.cmd_v_mps = 0.3;
  r.cmd_angle_rad = angle;
  r.vectors_R = std::move(v);
  return r;
}

}  // namespace fuselab::test
