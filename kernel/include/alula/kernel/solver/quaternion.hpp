// The kernel's private orientation parametrisation: an unnormalised quaternion
// q = (s, u) per node with R = R(q/|q|), and the kinematics q' = 1/2 (0, w) (x) q
// (left product: w is the spatial angular velocity). It has no singularity at any
// rotation magnitude; |q| is preserved by the exact kinematics and irrelevant to R.
// Plugins never see q: their blocks are with respect to spatial virtual rotations
// theta_delta, chained here by  theta_delta = (2 / |q|^2) E(q) delta_q.
#pragma once

#include <Eigen/Core>

namespace alula::kernel::quat {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;  // (s, u_x, u_y, u_z)
using Mat3 = Eigen::Matrix3d;

inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// R of q/|q|.
inline Mat3 rotation(const Vec4& q) {
  const Vec4 p = q / q.norm();
  const double s = p[0];
  const Vec3 u = p.tail<3>();
  return (s * s - u.squaredNorm()) * Mat3::Identity() + 2.0 * u * u.transpose() +
         2.0 * s * skew(u);
}

// A unit quaternion of R (Shepperd's method, s >= 0).
Vec4 from_rotation(const Mat3& R);

// (0, w) (x) q = Omega_L(w) q = Xi(q) w.
inline Eigen::Matrix4d omega_left(const Vec3& w) {
  Eigen::Matrix4d m;
  m(0, 0) = 0.0;
  m.block<1, 3>(0, 1) = -w.transpose();
  m.block<3, 1>(1, 0) = w;
  m.block<3, 3>(1, 1) = skew(w);
  return m;
}
inline Eigen::Matrix<double, 4, 3> xi(const Vec4& q) {
  Eigen::Matrix<double, 4, 3> m;
  m.row(0) = -q.tail<3>().transpose();
  m.bottomRows<3>() = q[0] * Mat3::Identity() - skew(q.tail<3>());
  return m;
}

// theta_delta = tangent_of(q) delta_q = (2 / |q|^2) [-u, s I + [u x]] delta_q.
inline Eigen::Matrix<double, 3, 4> tangent_of(const Vec4& q) {
  Eigen::Matrix<double, 3, 4> E;
  E.col(0) = -q.tail<3>();
  E.rightCols<3>() = q[0] * Mat3::Identity() + skew(q.tail<3>());
  return (2.0 / q.squaredNorm()) * E;
}

// Multiplicative update q <- exp(theta) (x) q, keeping |q|.
Vec4 rotate(const Vec4& q, const Vec3& theta);

}  // namespace alula::kernel::quat
