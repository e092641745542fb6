// Moving a solver's state between its vectors and the State it hands to the assembler,
// the commit hooks and the output (node states, internal unknowns and their rates).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

// Static layout: x += dx, R <- exp(dtheta) R, internal q += dq (multipliers too).
void apply_static_increment(const DofMap& d, const Model& m, const double* delta,
                            double scale, State& s);

// Static layout: the unknowns read as accelerations (a, w_dot), internal unknowns as
// multipliers / algebraic values or, for differential internals, their rates.
void apply_acceleration_increment(const DofMap& d, const Model& m, const double* delta,
                                  State& s);

// Static layout: the unknowns read as velocities (v, w).
void apply_velocity_increment(const DofMap& d, const double* delta, State& s);

// Dynamic layout: y, y' at time t -> s (R from q/|q|, a = v', w_dot = w', internal q
// and q_dot; lambda = 1).
void load_dynamic(const DofMap& d, const Model& m, double t, const double* y,
                  const double* yp, State& s);

// Dynamic layout: s -> y, y' with the given quaternions (x' = v, q' = 1/2 Xi(q) w,
// v' = a, w' = w_dot, internal q, q_dot; GGL mu = 0).
void store_dynamic(const DofMap& d, const Model& m, const State& s,
                   const std::vector<Eigen::Vector4d>& quats, double* y, double* yp);

// Instances that implement commit, at state s (the host services report s).
void commit_instances(const Model& m, const State& s, int analysis);

}  // namespace alula::kernel
