// The support points aero_coupling hands to its mapper: for each node, the node position
// and then its offset points, which move with the node's rotation (README.md,
// "Support points").
//
// Offset k of a node has the body-fixed vector o_k (node axes) and, at the node state
// (x, R, v, w, a, w_dot), the global offset d = R o_k and
//     s      = x + d
//     s_dot  = v + w x d
//     s_ddot = a + w_dot x d + w x (w x d).
// The node itself is the offset o = 0. Their variations (spatial rotations
// delta R R^T = [theta x], so delta d = theta x d = -[d] theta):
//     delta s      = delta x - [d] theta
//     delta s_dot  = delta v - [d] delta w - [w][d] theta
//     delta s_ddot = delta a - [d] delta w_dot - ([w_dot] + [w][w]) [d] theta
//                    - ([w x d] + [w][d]) delta w
#pragma once

#include <algorithm>
#include <alula/sdk.hpp>
#include <cmath>
#include <vector>

namespace aero_coupling {

using alula::Mat3;
using alula::Vec3;

inline Mat3 skew(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// The offsets of one node in its own axes: the node (0), then "triad" l e_1, l e_2,
// l e_3 or "normal" +l e_3, -l e_3.
inline std::vector<Vec3> body_offsets(bool triad, double l) {
  std::vector<Vec3> o{Vec3::Zero()};
  if (triad) {
    for (int i = 0; i < 3; ++i) o.push_back(l * Vec3::Unit(i));
  } else {
    o.push_back(l * Vec3::UnitZ());
    o.push_back(-l * Vec3::UnitZ());
  }
  return o;
}

// The structure's spacing: the median over the nodes of the distance to the nearest
// other node (O(N^2), once at create). Coincident nodes count as distance 0; the median
// ignores a few of them. Needs two nodes or more.
inline double median_spacing(const std::vector<Vec3>& x) {
  std::vector<double> nearest(x.size(), HUGE_VAL);
  for (std::size_t a = 0; a < x.size(); ++a)
    for (std::size_t b = a + 1; b < x.size(); ++b) {
      const double d = (x[a] - x[b]).norm();
      nearest[a] = std::min(nearest[a], d);
      nearest[b] = std::min(nearest[b], d);
    }
  const auto mid = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
  std::nth_element(nearest.begin(), mid, nearest.end());
  return *mid;
}

// One support point's kinematics at a node state.
struct SupportKinematics {
  Vec3 d, s, s_dot, s_ddot;
};

inline SupportKinematics support_kinematics(const alula::Node& n, const Vec3& o) {
  SupportKinematics k;
  k.d = n.R * o;
  k.s = n.x + k.d;
  k.s_dot = n.v + n.w.cross(k.d);
  k.s_ddot = n.a + n.w_dot.cross(k.d) + n.w.cross(n.w.cross(k.d));
  return k;
}

// The partial derivatives of (s, s_dot, s_ddot) with respect to the node's unknowns,
// from the variations in the header comment (the blocks not listed are I or 0).
struct SupportVariation {
  Mat3 s_theta;      // d s / d theta              = -[d]
  Mat3 sdot_theta;   // d s_dot / d theta          = -[w][d]
  Mat3 sdot_w;       // d s_dot / d w              = -[d]
  Mat3 sddot_theta;  // d s_ddot / d theta         = -([w_dot] + [w][w]) [d]
  Mat3 sddot_w;      // d s_ddot / d w             = -([w x d] + [w][d])
  Mat3 sddot_wdot;   // d s_ddot / d w_dot         = -[d]
};

inline SupportVariation support_variation(const alula::Node& n, const Vec3& d) {
  const Mat3 D = skew(d), W = skew(n.w);
  SupportVariation v;
  v.s_theta = -D;
  v.sdot_theta = -W * D;
  v.sdot_w = -D;
  v.sddot_theta = -(skew(n.w_dot) + W * W) * D;
  v.sddot_w = -(skew(n.w.cross(d)) + W * D);
  v.sddot_wdot = -D;
  return v;
}

}  // namespace aero_coupling
