// Consistent initial conditions of a dynamic analysis (see initial_conditions.cpp).
#pragma once

#include "alula/kernel/model.hpp"

namespace alula::kernel {

struct InitialConditionReport {
  double position_violation_before = 0.0, position_violation_after = 0.0;
  double velocity_violation_before = 0.0, velocity_violation_after = 0.0;
  double acceleration_residual = 0.0;
  int iterations = 0;
};

// Makes s consistent at its time s.t: updates its node states (x, R, v, w, a, w_dot)
// and internal unknowns q, q_dot.
InitialConditionReport consistent_initial_conditions(const Model& m, State& s,
                                                     double length_scale);

}  // namespace alula::kernel
