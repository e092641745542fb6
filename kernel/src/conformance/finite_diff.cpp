#include "finite_diff.hpp"

#include <cmath>
#include <limits>

#include "alula/rotation.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {

Eigen::VectorXd column_scales(const Instance& inst) {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(inst.n_cols());
  const alula_index nn = inst.info.n_nodes;
  if (inst.info.internal_scale != nullptr)
    for (alula_index k = 0; k < inst.info.n_internal; ++k)
      s[12 * nn + k] = std::abs(inst.info.internal_scale[k]) > 0.0
                           ? std::abs(inst.info.internal_scale[k])
                           : 1.0;
  return s;
}

Probe displaced(const Probe& p, const Eigen::VectorXd& dy, const Eigen::VectorXd& dyp,
                double eps) {
  Probe out = p;
  const auto nn = static_cast<alula_index>(p.nodes.size());
  for (alula_index n = 0; n < nn; ++n) {
    alula_node_state& s = out.nodes[static_cast<std::size_t>(n)];
    const alula_index c = 12 * n;
    vec(s.x) += eps * dy.segment<3>(c);
    const Eigen::Vector3d th = eps * dy.segment<3>(c + 3);
    if (th.squaredNorm() > 0.0) mat(s.R) = so3::exp(th) * mat(s.R).eval();
    vec(s.v) += eps * dy.segment<3>(c + 6);
    vec(s.w) += eps * dy.segment<3>(c + 9);
    vec(s.a) += eps * dyp.segment<3>(c + 6);
    vec(s.w_dot) += eps * dyp.segment<3>(c + 9);
  }
  for (std::size_t k = 0; k < out.q.size(); ++k) {
    out.q[k] += eps * dy[12 * nn + static_cast<alula_index>(k)];
    out.q_dot[k] += eps * dyp[12 * nn + static_cast<alula_index>(k)];
  }
  return out;
}

Eigen::MatrixXd central_differences(Instance& inst, const Probe& p, bool rate,
                                    Eigen::MatrixXd* roundoff) {
  const alula_index nc = inst.n_cols();
  const Eigen::VectorXd scale = column_scales(inst);
  Eigen::MatrixXd FD = Eigen::MatrixXd::Zero(inst.n_rows(), nc);
  if (roundoff != nullptr) *roundoff = Eigen::MatrixXd::Zero(inst.n_rows(), nc);
  constexpr double u = std::numeric_limits<double>::epsilon();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nc);
  for (alula_index c = 0; c < nc; ++c) {
    const bool node_col = c < 12 * inst.info.n_nodes;
    if (rate && node_col && (c % 12) < 6) continue;  // no dependence on dx/dt
    Eigen::VectorXd e = zero;
    e[c] = 1.0;
    const double h = kStep * scale[c];
    const Probe plus = rate ? displaced(p, zero, e, h) : displaced(p, e, zero, h);
    const Probe minus = rate ? displaced(p, zero, e, -h) : displaced(p, e, zero, -h);
    const Eigen::VectorXd Fp = residual(inst, plus), Fm = residual(inst, minus);
    FD.col(c) = (Fp - Fm) / (2.0 * h);
    if (roundoff != nullptr)
      roundoff->col(c) =
          kRoundoffFactor * u * (Fp.cwiseAbs() + Fm.cwiseAbs()) / (2.0 * h);
  }
  return FD;
}

double instance_scale(std::initializer_list<const Eigen::MatrixXd*> matrices) {
  double S = 0.0;
  for (const Eigen::MatrixXd* m : matrices)
    for (Eigen::Index j = 0; j < m->cols(); ++j)
      for (Eigen::Index i = 0; i < m->rows(); ++i)
        if (std::isfinite((*m)(i, j))) S = std::max(S, std::abs((*m)(i, j)));
  return S;
}

Comparison compare(const Instance& inst, const Eigen::MatrixXd& J,
                   const Eigen::MatrixXd& FD, double limit, double scale,
                   const Eigen::MatrixXd* roundoff) {
  Comparison c;
  const int rb = row_block_index(inst, inst.n_rows() - 1) + 1;
  const int cb = col_block_index(inst, inst.n_cols() - 1) + 1;
  auto block_of = [&](alula_index i, alula_index j) {
    return static_cast<std::size_t>(row_block_index(inst, i) * cb +
                                    col_block_index(inst, j));
  };
  // Each block's scale: its largest finite magnitude, floored.
  std::vector<double> bscale(static_cast<std::size_t>(rb * cb), kBlockFloor * scale);
  for (alula_index j = 0; j < J.cols(); ++j)
    for (alula_index i = 0; i < J.rows(); ++i)
      for (double v : {J(i, j), FD(i, j)})
        if (std::isfinite(v))
          bscale[block_of(i, j)] = std::max(bscale[block_of(i, j)], std::abs(v));
  std::vector<double> block(static_cast<std::size_t>(rb * cb), 0.0);
  for (alula_index j = 0; j < J.cols(); ++j) {
    for (alula_index i = 0; i < J.rows(); ++i) {
      const std::size_t k = block_of(i, j);
      const double d = std::abs(J(i, j) - FD(i, j));
      // What the differences cannot resolve does not count as an error.
      const double r = roundoff != nullptr ? std::max(0.0, d - (*roundoff)(i, j)) : d;
      double e = bscale[k] > 0.0 ? r / bscale[k] : 0.0;
      double w = scale > 0.0 ? d / scale : 0.0;
      if (!std::isfinite(J(i, j)) || !std::isfinite(FD(i, j))) e = w = HUGE_VAL;
      block[k] = std::max(block[k], e);
      c.whole = std::max(c.whole, w);
      if (c.row < 0 || e > c.measure) {
        c.measure = e;
        c.row = i;
        c.col = j;
        c.analytic = J(i, j);
        c.differenced = FD(i, j);
        c.block_scale = bscale[k];
      }
    }
  }
  c.blocks = rb * cb;
  for (double b : block)
    if (!(b <= limit)) ++c.blocks_over;

  return c;
}

Taylor taylor_remainder(Instance& inst, const Probe& p, const Eigen::VectorXd& dy,
                        const Eigen::VectorXd& dyp, const Eigen::MatrixXd& J_y,
                        const Eigen::MatrixXd& J_yp) {
  Taylor t;
  const Eigen::VectorXd F0 = residual(inst, p);
  const Eigen::VectorXd Jd = J_y * dy + J_yp * dyp;
  const double jmax = std::max(J_y.cwiseAbs().maxCoeff(), J_yp.cwiseAbs().maxCoeff());
  std::vector<double> noise;
  for (int k = 0; k < kTaylorSteps; ++k) {
    const double eps = kTaylorEps0 / std::ldexp(1.0, k);
    const Eigen::VectorXd F = residual(inst, displaced(p, dy, dyp, eps));
    t.eps.push_back(eps);
    t.remainder.push_back((F - F0 - eps * Jd).cwiseAbs().maxCoeff());
    noise.push_back(1e-12 * (F0.cwiseAbs().maxCoeff() + F.cwiseAbs().maxCoeff() +
                             eps * Jd.cwiseAbs().maxCoeff() + jmax));
  }
  for (int k = 0; k + 1 < kTaylorSteps; ++k) {
    const auto a = static_cast<std::size_t>(k), b = a + 1;
    if (t.remainder[a] > 100.0 * noise[a] && t.remainder[b] > 100.0 * noise[b]) {
      t.last_valid = k;
      t.ratio = t.remainder[a] / t.remainder[b];
    }
  }
  return t;
}

}  // namespace alula::kernel::conformance
