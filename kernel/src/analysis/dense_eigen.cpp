#include "dense_eigen.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace alula::kernel {

namespace {

// Static condensation of the index set `out` (rows and columns) into `keep`.
Eigen::MatrixXd condense(const Eigen::MatrixXd& K, const std::vector<int>& keep,
                         const std::vector<int>& out) {
  if (out.empty()) return K(keep, keep);
  return K(keep, keep) - K(keep, out) * K(out, out).fullPivLu().solve(K(out, keep));
}

}  // namespace

EigenModes dense_eigen(const Eigen::MatrixXd& K, const Eigen::MatrixXd& Macc,
                       const EigenProblem& p) {
  EigenModes r;
  const std::vector<int>& node = p.node;
  // 2. Internal unknowns condensed out of the node + multiplier system.
  const Eigen::MatrixXd Ku = condense(K, node, p.internal);
  const auto nu = static_cast<Eigen::Index>(node.size());
  const Eigen::MatrixXd Mu = Macc(node, node), G = K(p.mult, node);
  // 1. Null space of G (orthonormal, from the SVD).
  Eigen::MatrixXd Z;
  if (G.rows() == 0) {
    Z = Eigen::MatrixXd::Identity(nu, nu);
  } else {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullV);
    const double tol = 1e-10 * std::max(1.0, svd.singularValues().maxCoeff());
    Eigen::Index rank = 0;
    for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k)
      if (svd.singularValues()[k] > tol) ++rank;
    Z = svd.matrixV().rightCols(nu - rank);
  }
  Eigen::MatrixXd Kr = Z.transpose() * Ku * Z, Mr = Z.transpose() * Mu * Z;
  r.asymmetry = (Kr - Kr.transpose()).cwiseAbs().maxCoeff() /
                std::max(1e-300, Kr.cwiseAbs().maxCoeff());
  // At the unstressed reference K is symmetric up to rounding: symmetrise and use the
  // symmetric solver. A prestressed K is not (spatial rotation increments under
  // stress, follower loads): keep it and use the general one.
  r.general = p.prestressed && r.asymmetry > 1e-10;
  if (!r.general) Kr = 0.5 * (Kr + Kr.transpose()).eval();
  Mr = 0.5 * (Mr + Mr.transpose()).eval();
  // 3. Massless directions condensed in the eigenbasis of the reduced mass.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> me(Mr);
  const double mmax = std::max(1e-300, me.eigenvalues().cwiseAbs().maxCoeff());
  std::vector<int> massive, massless;
  for (Eigen::Index k = 0; k < me.eigenvalues().size(); ++k)
    (me.eigenvalues()[k] > 1e-12 * mmax ? massive : massless)
        .push_back(static_cast<int>(k));
  const Eigen::MatrixXd Kv = me.eigenvectors().transpose() * Kr * me.eigenvectors();
  const Eigen::MatrixXd Kc = condense(Kv, massive, massless);
  Eigen::VectorXd s(static_cast<Eigen::Index>(massive.size()));
  for (std::size_t k = 0; k < massive.size(); ++k)
    s[static_cast<Eigen::Index>(k)] = 1.0 / std::sqrt(me.eigenvalues()[massive[k]]);
  const Eigen::MatrixXd H = s.asDiagonal() * Kc * s.asDiagonal();
  // Eigenpairs of H, ascending omega^2. The general solver's may be complex: a
  // conservative state gives real ones up to rounding, a non-conservative load (a
  // follower force) complex pairs past its flutter load.
  Eigen::VectorXcd w2s;
  Eigen::MatrixXd vecs;
  if (!r.general) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
    w2s = es.eigenvalues().cast<std::complex<double>>();
    vecs = es.eigenvectors();
  } else {
    const Eigen::EigenSolver<Eigen::MatrixXd> es(H);
    const Eigen::VectorXcd ev = es.eigenvalues();
    std::vector<Eigen::Index> order(static_cast<std::size_t>(ev.size()));
    for (Eigen::Index k = 0; k < ev.size(); ++k) order[static_cast<std::size_t>(k)] = k;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index c) {
      return ev[a].real() < ev[c].real();
    });
    w2s.resize(ev.size());
    vecs.resize(H.rows(), ev.size());
    for (Eigen::Index k = 0; k < ev.size(); ++k) {
      const Eigen::Index j = order[static_cast<std::size_t>(k)];
      w2s[k] = ev[j];
      vecs.col(k) = es.eigenvectors().col(j).real().normalized();
    }
  }
  // Mode shapes: back through the condensations to the node unknowns.
  const Eigen::MatrixXd K0m = Kv(massless, massive);
  const auto K00_lu = Kv(massless, massless).fullPivLu();
  const int found = std::min<int>(p.modes, static_cast<int>(w2s.size()));
  r.omega2 = w2s.head(found);
  r.shapes.resize(nu, found);
  for (int k = 0; k < found; ++k) {
    const Eigen::VectorXd ym = s.asDiagonal() * vecs.col(k);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(me.eigenvalues().size());
    for (std::size_t j = 0; j < massive.size(); ++j)
      y[massive[j]] = ym[static_cast<Eigen::Index>(j)];
    if (!massless.empty()) {
      const Eigen::VectorXd y0 = -K00_lu.solve(K0m * ym);
      for (std::size_t j = 0; j < massless.size(); ++j)
        y[massless[j]] = y0[static_cast<Eigen::Index>(j)];
    }
    r.shapes.col(k) = Z * (me.eigenvectors() * y);
  }
  r.statistics = {{"reduced_unknowns", static_cast<long>(massive.size())},
                  {"condensed_internal", static_cast<long>(p.internal.size())},
                  {"condensed_massless", static_cast<long>(massless.size())},
                  {"constraint_rank", static_cast<long>(nu - Z.cols())}};
  return r;
}

}  // namespace alula::kernel
