// What IDA's error test sees of each unknown of a dynamic analysis: whether the
// unknown is differential and tested (id 1) or excluded (id 0: algebraic, or a rate
// the settings leave out), and its absolute tolerance, by the kind of the unknown.
#pragma once

#include "alula/kernel/analysis/dynamic_settings.hpp"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

// Fills id[i] and atol[i] for every unknown i of d (d.n entries each):
//   position             1, atol_position
//   quaternion           1, atol_rotation
//   velocity             1 unless index 3 or rates "none", atol_velocity
//   angular velocity     1 only with GGL and rates "all", atol_angular_velocity
//   internal             differential 1, algebraic 0; atol_internal * its scale
//   multiplier           0, 1 (excluded: the value is not used)
void error_test_vectors(const DofMap& d, const DynamicSettings& s, double* id,
                        double* atol);

}  // namespace alula::kernel
