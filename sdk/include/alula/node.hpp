// Node state views: what a plugin sees of a structural node.
//
// A node is a rigid frame. Every quantity is in global (inertial) components:
//   x      position of the node origin
//   R      orientation; columns are the node axes, so a_global = R * a_node
//   v      velocity, dx/dt
//   w      angular velocity (spatial): dR/dt * R^T = [w x]
//   a      dv/dt
//   w_dot  dw/dt (time derivative of the global components of w)
// The "rate" of a node is (a, w_dot): the time derivative of its velocity pair.
// Virtual rotations are spatial, delta R * R^T = [theta_delta x]; every Jacobian column
// of an orientation is with respect to theta_delta (see alula/abi.h).
#pragma once

#include <Eigen/Core>
#include <span>

#include "alula/abi.h"

namespace alula {

template <class S>
using Vec3T = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3T = Eigen::Matrix<S, 3, 3>;
using Vec3 = Vec3T<double>;
using Mat3 = Mat3T<double>;

template <class S>
struct NodeT {
  Vec3T<S> x, v, w, a, w_dot;
  Mat3T<S> R;
};
using Node = NodeT<double>;

// Copy a boundary node state into a (double) node view.
inline Node to_node(const alula_node_state& s) {
  Node n;
  n.x = Eigen::Map<const Vec3>(s.x);
  n.R = Eigen::Map<const Mat3>(s.R);
  n.v = Eigen::Map<const Vec3>(s.v);
  n.w = Eigen::Map<const Vec3>(s.w);
  n.a = Eigen::Map<const Vec3>(s.a);
  n.w_dot = Eigen::Map<const Vec3>(s.w_dot);
  return n;
}

inline alula_node_state to_state(const Node& n) {
  alula_node_state s;
  Eigen::Map<Vec3>(s.x) = n.x;
  Eigen::Map<Mat3>(s.R) = n.R;
  Eigen::Map<Vec3>(s.v) = n.v;
  Eigen::Map<Vec3>(s.w) = n.w;
  Eigen::Map<Vec3>(s.a) = n.a;
  Eigen::Map<Vec3>(s.w_dot) = n.w_dot;
  return s;
}

// The evaluation an element sees, over a scalar type S (double, or a dual number when
// the SDK differentiates a templated residual). Spans point into kernel or SDK storage
// valid for the call only.
template <class S>
struct EvalT {
  double t = 0.0;
  double lambda = 1.0;
  int analysis = ALULA_ANALYSIS_CHECK;
  int level = 0;
  std::span<const NodeT<S>> nodes;
  std::span<const S> q;
  std::span<const S> q_dot;
};

}  // namespace alula
