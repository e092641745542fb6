// Reference geometry of one four-node shell element, computed once at construction:
// the element frame t = [e1 e2 n], the nodes' coordinates in its plane, and at every
// point the element evaluates (2x2 Gauss points, the four ANS tying points, the centre)
// the shape functions and their derivatives with respect to the arc-length
// coordinates s1, s2 of the reference surface (README.md, "Reference geometry").
#pragma once

#include <Eigen/Dense>
#include <array>

namespace shell4 {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

// Natural coordinates of the nodes: counter-clockwise about the normal.
inline constexpr double kNodeXi[4] = {-1.0, 1.0, 1.0, -1.0};
inline constexpr double kNodeEta[4] = {-1.0, -1.0, 1.0, 1.0};

// Shape functions and their derivatives at one natural point.
struct PointData {
  double xi = 0.0, eta = 0.0;
  std::array<double, 4> N{};
  Eigen::Matrix<double, 4, 2> dN_dxi = Eigen::Matrix<double, 4, 2>::Zero();  // (n, a)
  Eigen::Matrix<double, 4, 2> dN_ds = Eigen::Matrix<double, 4, 2>::Zero();   // (n, k)
  Mat2 J_inv = Mat2::Zero();  // (a, k) = d xi_a / d s_k
  double det_J = 0.0;         // d(s1, s2) / d(xi, eta)
  // Reference position derivatives back-rotated to the element frame: t^T Y,a (column
  // a) and t^T Y/k (column k). They are subtracted so the reference is strain-free
  // even when the element is warped.
  Eigen::Matrix<double, 3, 2> ref_nat = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix<double, 3, 2> ref_cart = Eigen::Matrix<double, 3, 2>::Zero();
};

struct ElementGeometry {
  std::array<Vec3, 4> X{};  // reference node positions, global
  Vec3 centre = Vec3::Zero();
  Mat3 t = Mat3::Identity();  // element frame: columns e1, e2, n (global components)
  std::array<Vec2, 4> s{};    // node coordinates in the element plane
  std::array<PointData, 4> gauss{};  // 2x2 Gauss points, weight 1 each
  std::array<PointData, 4> tying{};  // ANS: A(0,-1), C(0,1) for xi; B(-1,0), D(1,0)
  PointData centre_point;            // (0, 0): the EAS transformation and outputs
  double area = 0.0;
  double warp = 0.0;  // largest distance of a node from the element plane / diagonal
};

// Throws std::invalid_argument (with the reason) for a degenerate or non-convex quad.
// material_axis: a global vector whose projection on the element plane is e1; zero
// means "along the xi direction at the centre".
ElementGeometry make_geometry(const std::array<Vec3, 4>& X, const Vec3& material_axis);

PointData point_data(const ElementGeometry& g, double xi, double eta);

}  // namespace shell4
