// Moving the state between the solvers' vectors and the model (Model::state and each
// instance's q, q_dot), which is what the host services and the output read.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

// Static layout: x += dx, R <- exp(dtheta) R, internal q += dq (multipliers too).
void apply_static_increment(const DofMap& d, const double* delta, double scale, Model& m);

// Static layout: the unknowns read as accelerations (a, w_dot), internal unknowns as
// multipliers / algebraic values or, for differential internals, their rates.
void apply_acceleration_increment(const DofMap& d, const double* delta, Model& m);

// Static layout: the unknowns read as velocities (v, w).
void apply_velocity_increment(const DofMap& d, const double* delta, Model& m);

// Dynamic layout: y, y' -> model (R from q/|q|, a = v', w_dot = w').
void load_dynamic(const DofMap& d, const double* y, const double* yp, Model& m);

// Dynamic layout: model -> y, y' with the given quaternions (x' = v, q' = 1/2 Xi(q) w,
// v' = a, w' = w_dot, internal q, q_dot; GGL mu = 0).
void store_dynamic(const DofMap& d, const Model& m,
                   const std::vector<Eigen::Vector4d>& quats, double* y, double* yp);

// Instances that implement commit, at the model's current state.
void commit_instances(Model& m, double t, double lambda, int analysis);

}  // namespace alula::kernel
