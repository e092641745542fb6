#include "shell_inertia.hpp"

#include <alula/rigid_inertia.hpp>

namespace shell4 {

namespace {

struct Quadrant {
  double area = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 lamina = Mat3::Zero();  // int (|r|^2 I - r r^T) dA about the centroid
};

// The quadrant of the natural square at node n, xi in [0, xi_n], eta in [0, eta_n]:
// 2x2 Gauss on it integrates the (cubic in each variable) integrands exactly.
Quadrant quadrant(const ElementGeometry& g, int n) {
  constexpr double gp[2] = {0.5 - 0.5 / 1.7320508075688772935,
                            0.5 + 0.5 / 1.7320508075688772935};
  struct Sample {
    Vec3 X;
    double w;
  };
  std::array<Sample, 4> s{};
  Quadrant q;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const PointData p = point_data(g, gp[i] * kNodeXi[n], gp[j] * kNodeEta[n]);
      Vec3 X = Vec3::Zero();
      for (std::size_t m = 0; m < 4; ++m) X += p.N[m] * g.X[m];
      const double w = 0.25 * p.det_J;  // weight 1/4 on the unit square, |d xi d eta| = 1
      s[static_cast<std::size_t>(2 * i + j)] = {X, w};
      q.area += w;
      q.centroid += w * X;
    }
  q.centroid /= q.area;
  for (const Sample& k : s) {
    const Vec3 r = k.X - q.centroid;
    q.lamina += k.w * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  return q;
}

}  // namespace

ShellInertia make_inertia(const ElementGeometry& g, const std::array<Mat3, 4>& R0,
                          double rho_h, double h, bool lumped) {
  ShellInertia in;
  in.lumped = lumped;
  for (int n = 0; n < 4; ++n) {
    const auto un = static_cast<std::size_t>(n);
    const Quadrant q = quadrant(g, n);
    alula::NodeBody& b = in.bodies[un];
    const Mat3& R = R0[un];
    if (lumped) {
      b.m = rho_h * q.area;
      b.c0 = R.transpose() * (q.centroid - g.X[un]);
      b.J_cm = R.transpose() * (rho_h * q.lamina) * R;
    } else {
      const double Jr = rho_h * h * h / 12.0 * q.area;
      b.m = 0.0;
      b.J_cm = Jr * Mat3::Identity();  // isotropic: the same in every frame
    }
    b.J_o = alula::inertia_about_node(b.m, b.c0, b.J_cm);
    in.total_mass += rho_h * q.area;
  }
  if (!lumped)
    for (const PointData& p : g.gauss)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          in.M(a, c) += rho_h * p.N[static_cast<std::size_t>(a)] *
                        p.N[static_cast<std::size_t>(c)] * p.det_J;
  return in;
}

}  // namespace shell4
