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

// Updates the model's node states (x, R, v, w, a, w_dot) and each instance's q, q_dot.
InitialConditionReport consistent_initial_conditions(Model& m, double t0,
                                                     double length_scale);

}  // namespace alula::kernel
