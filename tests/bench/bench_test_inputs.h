#pragma once
/// \file The inputs the bench module's tests measure on: the default robot and scenario 1's world,
/// loaded once per test program.
#include "bench/bench_inputs.h"

namespace fuselab::bench::testing_inputs {

struct Inputs {
  DefaultRobot robot = load_default_robot();
  WorldDesc world = load_data_world("scenario1.sdf");
  BenchInputs in() const { return BenchInputs{world, robot.model, robot.config, 1}; }
};

inline const Inputs& inputs() {
  static const Inputs i;
  return i;
}

}  // namespace fuselab::bench::testing_inputs
