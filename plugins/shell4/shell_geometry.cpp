#include "shell_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shell4 {

namespace {

void shape(double xi, double eta, PointData& p) {
  p.xi = xi;
  p.eta = eta;
  for (int n = 0; n < 4; ++n) {
    const double a = kNodeXi[n], b = kNodeEta[n];
    p.N[static_cast<std::size_t>(n)] = 0.25 * (1.0 + a * xi) * (1.0 + b * eta);
    p.dN_dxi(n, 0) = 0.25 * a * (1.0 + b * eta);
    p.dN_dxi(n, 1) = 0.25 * b * (1.0 + a * xi);
  }
}

}  // namespace

PointData point_data(const ElementGeometry& g, double xi, double eta) {
  PointData p;
  shape(xi, eta, p);
  // J(k, a) = d s_k / d xi_a.
  Mat2 J = Mat2::Zero();
  Eigen::Matrix<double, 3, 2> Y_nat = Eigen::Matrix<double, 3, 2>::Zero();
  for (int n = 0; n < 4; ++n) {
    const auto un = static_cast<std::size_t>(n);
    for (int a = 0; a < 2; ++a) {
      J.col(a) += g.s[un] * p.dN_dxi(n, a);
      Y_nat.col(a) += g.X[un] * p.dN_dxi(n, a);
    }
  }
  p.det_J = J.determinant();
  if (!(p.det_J > 0.0))
    throw std::invalid_argument(
        "the element is degenerate or not convex (Jacobian determinant " +
        std::to_string(p.det_J) + " at xi=" + std::to_string(xi) +
        ", eta=" + std::to_string(eta) + "); check the node order (counter-clockwise)");
  p.J_inv = J.inverse();  // (a, k) = d xi_a / d s_k
  p.dN_ds = p.dN_dxi * p.J_inv;
  p.ref_nat = g.t.transpose() * Y_nat;
  p.ref_cart = p.ref_nat * p.J_inv;
  return p;
}

ElementGeometry make_geometry(const std::array<Vec3, 4>& X, const Vec3& material_axis) {
  ElementGeometry g;
  g.X = X;
  g.centre = 0.25 * (X[0] + X[1] + X[2] + X[3]);
  const Vec3 g1 = 0.25 * (-X[0] + X[1] + X[2] - X[3]);
  const Vec3 g2 = 0.25 * (-X[0] - X[1] + X[2] + X[3]);
  Vec3 n = g1.cross(g2);
  const double scale = (X[2] - X[0]).norm() + (X[3] - X[1]).norm();
  if (!(n.norm() > 1e-12 * scale * scale))
    throw std::invalid_argument(
        "the element has no area (collinear or coincident nodes)");
  n.normalize();
  Vec3 e1 = material_axis - material_axis.dot(n) * n;
  if (material_axis.squaredNorm() == 0.0) e1 = g1 - g1.dot(n) * n;
  if (!(e1.norm() > 1e-6 * std::max(material_axis.norm(), g1.norm())))
    throw std::invalid_argument(
        "'material_axis' is normal to the element: its projection on the element "
        "plane defines the first material direction");
  e1.normalize();
  const Vec3 e2 = n.cross(e1);
  g.t.col(0) = e1;
  g.t.col(1) = e2;
  g.t.col(2) = n;
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec3 d = X[k] - g.centre;
    g.s[k] = Vec2(e1.dot(d), e2.dot(d));
    g.warp = std::max(g.warp, std::abs(n.dot(d)) / scale);
  }
  constexpr double gp = 0.57735026918962576451;  // 1/sqrt(3)
  for (std::size_t k = 0; k < 4; ++k)
    g.gauss[k] = point_data(g, kNodeXi[k] * gp, kNodeEta[k] * gp);
  g.tying[0] = point_data(g, 0.0, -1.0);  // A
  g.tying[1] = point_data(g, 0.0, 1.0);   // C
  g.tying[2] = point_data(g, -1.0, 0.0);  // B
  g.tying[3] = point_data(g, 1.0, 0.0);   // D
  g.centre_point = point_data(g, 0.0, 0.0);
  for (const auto& p : g.gauss) g.area += p.det_J;
  return g;
}

}  // namespace shell4
