// What IDA's error test sees of each unknown of a dynamic analysis: whether the
// unknown is differential and tested (id 1) or excluded (id 0: algebraic, or a rate
// the settings leave out), and its absolute tolerance, by the kind of the unknown.
#pragma once

#include "alula/kernel/analysis/dynamic_settings.hpp"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

// Fills id[i] and atol[i] for every unknown i of d (d.n entries each):
//   position             1, atol_position
//   quaternion           1, atol_rotation (radians: see error_weights)
//   velocity             1 unless index 3 or rates "none", atol_velocity
//   angular velocity     1 only with GGL and rates "all", atol_angular_velocity
//   internal             differential 1, algebraic 0; atol_internal * its scale
//   multiplier           0, 1 (excluded: the value is not used)
void error_test_vectors(const DofMap& d, const DynamicSettings& s, double* id,
                        double* atol);

// IDA's error weights at the unknowns y (IDAWFtolerances): ewt[i] = 1 / (rtol |y_i| +
// atol_i) for every unknown but the quaternions. A node's orientation error is measured
// as a rotation, in the tangent space: the local error dq of q maps to the rotation
// vector d theta = (2 / |q|^2) E(q) dq, |d theta| = 2 |dq_perp| / |q|, so the four
// components of q share one weight
//   ewt = 2 / (|q| (rtol angle(q) + atol_rotation)),   angle(q) in [0, pi],
// and sum_c (ewt dq_c)^2 = (|d theta|^2 + (2 dq_par / |q|)^2) / tol^2: the rotation
// error over its tolerance in radians, whatever the orientation, plus the error along
// q itself, which changes no rotation (measured on the flapping plate: about 1e-3 of
// the rotation part, so it is left in rather than masked out).
void error_weights(const DofMap& d, const DynamicSettings& s, const double* atol,
                   const double* y, double* ewt);

}  // namespace alula::kernel
