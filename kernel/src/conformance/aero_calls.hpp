// The hooks of aerodynamic models and mappers as the conformance checks call them: point
// arrays in, Eigen vectors out, every status checked (HookError naming the hook), and a
// smooth motion of the points to advance a model's wake along.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "alula/kernel/model.hpp"

namespace alula::kernel::conformance {

// Point kinematics of an aerodynamic model: 3 per point each.
struct PointState {
  double t = 0.0;
  Eigen::VectorXd x, v, a;
};

alula_index n_points(Instance& model);
Eigen::VectorXd reference_points(Instance& model);
// aero_loads_rates (aero_loads, without accelerations, for a model of ABI minor 0).
Eigen::VectorXd loads(Instance& model, const PointState& s);
bool has_aero_jacobian(const Instance& model);
// The 3n x 6n matrix written by aero_jacobian (alpha, beta), wake as it is.
Eigen::MatrixXd aero_jacobian(Instance& model, const PointState& s, double alpha,
                              double beta);
void advance(Instance& model, const PointState& s);  // no-op without aero_advance
bool has_next_event(const Instance& inst);
double next_event(Instance& inst, double t);

// A smooth motion of the points from their reference x0: a uniform drift V, a rotation
// rate W about the points' centroid (small: 0.3 rad/s) and a per-point oscillation of
// amplitude 0.02 (m) at 3 rad/s, random from the seed; at(t) is exact kinematics.
class PointMotion {
 public:
  PointMotion(const Eigen::VectorXd& x0, std::uint64_t seed);
  PointState at(double t) const;
  // The same motion moved rigidly: x -> Q x + c, v, a -> Q (.).
  PointMotion moved(const Eigen::Matrix3d& Q, const Eigen::Vector3d& c) const;

 private:
  Eigen::VectorXd x0_, u_;
  Eigen::Vector3d V_, W_, centre_;
  Eigen::Matrix3d Q_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c_ = Eigen::Vector3d::Zero();
};

// Advances a model at its first n event times after t0 (or at t0 + k 0.05 without
// next_event) along the motion; returns the last time.
double advance_events(Instance& model, const PointMotion& m, double t0, int n);

// Mapper hooks (sizes from the build).
void mapper_build(Instance& mapper, const Eigen::VectorXd& x_s,
                  const Eigen::VectorXd& x_a);
Eigen::VectorXd mapper_apply(Instance& mapper, const Eigen::VectorXd& x_s,
                             Eigen::Index n_a);
Eigen::VectorXd mapper_apply_transpose(Instance& mapper, const Eigen::VectorXd& f_a,
                                       Eigen::Index n_s);
// The polynomial degrees of mapper_order (ABI 1.2): declared, and built (-1 before the
// first build); has = false for a mapper without the hook (minor 0 or 1).
struct MapperOrder {
  bool has = false;
  int declared = 0, built = -1;
};
MapperOrder mapper_order(Instance& mapper);
// H (n_a x n_s) from mapper_weights; entries outside the range make it throw.
Eigen::MatrixXd mapper_weights(Instance& mapper, Eigen::Index n_a, Eigen::Index n_s);

}  // namespace alula::kernel::conformance
