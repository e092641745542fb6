// The states the checks evaluate an instance at: the reference of the conformance
// model, random non-trivial states (fixed seeds), and rigid motions of either.
//
// A random state (per model node, so a node an instance lists twice gets one state):
//   x = x0 + u, |u_i| <= 0.05 (the model's nodes are 0.3 .. 1 apart)
//   R = exp(theta) R0 with a random axis and |theta| in [1.1 pi, 1.9 pi], so every
//       node is turned beyond pi relative to its reference
//   v, w, a, w_dot uniform in [-1, 1] per component
//   q, q_dot uniform in [-1, 1] times the instance's internal_scale (default 1)
//   t = 0.37, lambda = 1, analysis DYNAMIC.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "alula/abi.h"
#include "alula/kernel/model.hpp"

namespace alula::kernel::conformance {

inline constexpr double kTime = 0.37;
inline constexpr int kRandomStates = 3;  // per check and seed

// Everything an evaluation of one instance depends on, in its local order.
struct Probe {
  std::vector<alula_node_state> nodes;
  std::vector<double> q, q_dot;
  double t = kTime;
  int level = 0;  // constraint level (contributions: always 0)
};

// Portable uniform numbers (mt19937_64 is specified bit for bit; the distributions of
// <random> are not), so a seed means the same state with every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  double uniform(double lo, double hi);
  Eigen::Vector3d vector(double half_width);  // components in [-h, h]
  Eigen::Vector3d unit();                     // uniform on the sphere

 private:
  std::uint64_t next();
  std::uint64_t s_[4];
};

// The reference: x0, R0, zero velocities and rates, the instance's q (zeros).
Probe reference_probe(const Instance& inst);
// Random state number `index` of a seed (see the header comment).
Probe random_probe(const Instance& inst, std::uint64_t seed, int index);

// Superposed rigid motion: x -> Q x + c, R -> Q R, and v, w, a, w_dot -> Q (.).
Probe moved_rigidly(const Probe& p, const Eigen::Matrix3d& Q, const Eigen::Vector3d& c);
// Q = exp(angle n) about a fixed generic axis n.
Eigen::Matrix3d generic_rotation(double angle);

// The superposed rigid motions of the physics checks: 2.5 rad about a fixed generic
// axis with a shift (0.3, -1.2, 0.7), then kRandomStates - 1 random ones (random axis,
// angle in [1.1 pi, 1.9 pi], shift in [-1, 1]^3) of the seed.
struct RigidMotion {
  Eigen::Matrix3d Q;
  Eigen::Vector3d c;
  double angle;
};
std::vector<RigidMotion> rigid_motions(std::uint64_t seed);
// Zero velocities, angular velocities and their rates.
Probe at_rest(Probe p);

// Model node state views.
inline Eigen::Map<Eigen::Vector3d> vec(double* p) {
  return Eigen::Map<Eigen::Vector3d>(p);
}
inline Eigen::Map<const Eigen::Vector3d> vec(const double* p) {
  return Eigen::Map<const Eigen::Vector3d>(p);
}
inline Eigen::Map<Eigen::Matrix3d> mat(double* p) {
  return Eigen::Map<Eigen::Matrix3d>(p);
}
inline Eigen::Map<const Eigen::Matrix3d> mat(const double* p) {
  return Eigen::Map<const Eigen::Matrix3d>(p);
}

}  // namespace alula::kernel::conformance
