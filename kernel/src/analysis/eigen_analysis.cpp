// Eigenanalysis about the reference configuration or a static equilibrium (`about:
// static`: prestress), dense (models up to a few thousand unknowns; the sparse
// shift-invert path for large models is still to come).
//
// The static layout gives, at the reference or the equilibrium,
//   K = dF/dy                 (node unknowns x, theta; internal unknowns; multipliers)
//   M = dF/d(a, w_dot)        (the node block of the acceleration Jacobian)
//   G = dg/du                 (the constraints' rows of K)
// and the undamped modes solve K u = omega^2 M u on the constraint manifold:
//   1. constraints: u = Z v with Z an orthonormal null-space basis of G;
//   2. internal algebraic unknowns (EAS parameters, ...) are condensed statically,
//      K_uu - K_uq K_qq^-1 K_qu; they carry no mass;
//   3. massless directions of Z^T M Z (rotations without rotary inertia) are condensed
//      the same way in the eigenbasis of the reduced mass;
//   4. the standard problem M^-1/2 K M^-1/2 w = omega^2 w: at the unstressed reference
//      K is symmetric and is symmetrised (Eigen's SelfAdjointEigenSolver; the asymmetry
//      found is reported); prestressed, K is in general not symmetric (the tangent
//      for spatial rotation increments under stress) and the general EigenSolver
//      takes it as it is, omega^2 the real parts.
// Frequencies (Hz) go to summary.json (section "eigen") and eigen.csv; the mode shapes
// are the output points "mode" = 1, 2, ... (probe rows, VTU frames).
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>

#include "alula/kernel/analysis.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/state_io.hpp"

namespace alula::kernel {

namespace {

Eigen::MatrixXd dense(const Assembler& A, const Eigen::VectorXd& values) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(A.n(), A.n());
  for (alula_index c = 0; c < A.n(); ++c)
    for (alula_index k = A.col_ptr()[static_cast<std::size_t>(c)];
         k < A.col_ptr()[static_cast<std::size_t>(c) + 1]; ++k)
      D(A.row_idx()[static_cast<std::size_t>(k)], c) += values[k];
  return D;
}

// The rows `rows` and columns `cols` of K.
Eigen::MatrixXd block(const Eigen::MatrixXd& K, const std::vector<int>& rows,
                      const std::vector<int>& cols) {
  return K(rows, cols);
}

// Static condensation of the index set `out` (rows and columns) into `keep`.
Eigen::MatrixXd condense(const Eigen::MatrixXd& K, const std::vector<int>& keep,
                         const std::vector<int>& out) {
  if (out.empty()) return block(K, keep, keep);
  return block(K, keep, keep) -
         block(K, keep, out) * block(K, out, out).fullPivLu().solve(block(K, out, keep));
}

}  // namespace

AnalysisResult run_eigen(BuiltModel& b, const std::filesystem::path& dir) {
  AnalysisResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const Model& m = *b.model;
  const EigenSettings& settings = b.analysis.get<EigenSettings>();
  const int modes = settings.modes;
  const bool prestressed = settings.about == EigenSettings::About::Static;
  // The state the modes are about (the reference, or the static equilibrium), to
  // which each mode shape is added for output.
  State base = m.reference_state();
  if (prestressed) {
    // The equilibrium at lambda = 1 by the static solver (load stepping with this
    // analysis's 'steps', the static defaults otherwise).
    std::filesystem::create_directories(dir / "static");
    StaticSettings st;
    st.steps = settings.steps;
    const AnalysisResult s = run_static(b, st, dir / "static", base);
    if (!s.ok) {
      r.ok = false;
      r.reason = "eigen: the static solve for the prestressed state failed: " + s.reason;
      r.where = s.where;
      return r;
    }
    r.details["static"] = s.statistics;
    base.lambda = 1.0;
  }
  const DofMap dofs = DofMap::build(m, Layout::Static);
  Assembler A(m, dofs);
  const alula_index n = A.n();
  if (n > 6000) {
    r.ok = false;
    r.reason = "eigen: " + std::to_string(n) +
               " unknowns is beyond the dense solver (the sparse one is not available "
               "yet)";
    return r;
  }
  EvalContext ctx;
  ctx.analysis = ALULA_ANALYSIS_STATIC;
  Eigen::VectorXd vals(A.nnz());
  try {
    A.jacobian(base, ctx, 1.0, 0.0, vals.data());
  } catch (const HookError& e) {
    r.ok = false;
    r.reason = std::string("eigen: stiffness at the reference: ") + e.what();
    return r;
  }
  const Eigen::MatrixXd K = dense(A, vals);
  A.acceleration_jacobian(base, ctx, vals.data());
  const Eigen::MatrixXd Macc = dense(A, vals);

  std::vector<int> node, internal, mult;
  for (alula_index i = 0; i < n; ++i) {
    switch (dofs.kind[static_cast<std::size_t>(i)]) {
      case DofKind::Position:
      case DofKind::Rotation:
        node.push_back(static_cast<int>(i));
        break;
      case DofKind::Multiplier:
        mult.push_back(static_cast<int>(i));
        break;
      default:
        internal.push_back(static_cast<int>(i));
    }
  }
  // 2. Internal unknowns condensed out of the node + multiplier system.
  std::vector<int> keep = node;
  const Eigen::MatrixXd Ku = condense(K, keep, internal);
  const auto nu = static_cast<Eigen::Index>(node.size());
  const Eigen::MatrixXd Mu = block(Macc, node, node), G = block(K, mult, node);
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
  const double asym = (Kr - Kr.transpose()).cwiseAbs().maxCoeff() /
                      std::max(1e-300, Kr.cwiseAbs().maxCoeff());
  // At the unstressed reference K is symmetric up to rounding: symmetrise and use the
  // symmetric solver. A prestressed K is not (spatial rotation increments under
  // stress, follower loads): keep it and use the general one.
  const bool general = prestressed && asym > 1e-10;
  if (!general) Kr = 0.5 * (Kr + Kr.transpose()).eval();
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
  // follower force) complex pairs past its flutter load. The frequency reported is
  // sqrt(Re omega^2) / 2 pi, and the largest |Im omega^2| / |omega^2| among the
  // reported modes goes to summary.json.
  Eigen::VectorXd w2s;
  Eigen::MatrixXd vecs;
  double imaginary = 0.0;
  if (!general) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H + H.transpose()));
    w2s = es.eigenvalues();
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
      w2s[k] = ev[j].real();
      if (k < modes)  // of the reported modes: |Im omega^2| / |omega^2|
        imaginary = std::max(imaginary,
                             std::abs(ev[j].imag()) / std::max(1e-300, std::abs(ev[j])));
      vecs.col(k) = es.eigenvectors().col(j).real().normalized();
    }
  }
  // Mode shapes: back through the condensations to the node unknowns, scaled so the
  // largest node displacement is a tenth of the model size (or the largest rotation
  // 0.1 rad when no node moves), written as the output points "mode" = 1, 2, ...
  // (probe rows and VTU frames of the displaced model).
  const Eigen::MatrixXd K0m = block(Kv, massless, massive);
  const Eigen::MatrixXd K00 = block(Kv, massless, massless);
  const auto K00_lu = K00.fullPivLu();
  Recorder rec(dir, b, "mode", 1.0, std::max(1.0, static_cast<double>(modes)));
  const double L = m.reference_size();
  nlohmann::json freqs = nlohmann::json::array();
  std::ofstream csv(dir / "eigen.csv");
  csv << "mode,frequency_hz,omega2\n";
  csv.precision(12);
  const int found = std::min<int>(modes, static_cast<int>(w2s.size()));
  for (int k = 0; k < found; ++k) {
    const double w2 = w2s[k];
    const double f = std::sqrt(std::max(0.0, w2)) / (2.0 * std::numbers::pi);
    freqs.push_back(f);
    csv << k + 1 << "," << f << "," << w2 << "\n";
    const Eigen::VectorXd ym = s.asDiagonal() * vecs.col(k);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(me.eigenvalues().size());
    for (std::size_t j = 0; j < massive.size(); ++j)
      y[massive[j]] = ym[static_cast<Eigen::Index>(j)];
    if (!massless.empty()) {
      const Eigen::VectorXd y0 = -K00_lu.solve(K0m * ym);
      for (std::size_t j = 0; j < massless.size(); ++j)
        y[massless[j]] = y0[static_cast<Eigen::Index>(j)];
    }
    const Eigen::VectorXd u = Z * (me.eigenvectors() * y);
    double xmax = 0.0, tmax = 0.0;
    for (Eigen::Index i = 0; i < nu; ++i) {
      const bool position =
          dofs.kind[static_cast<std::size_t>(node[i])] == DofKind::Position;
      double& largest = position ? xmax : tmax;
      largest = std::max(largest, std::abs(u[i]));
    }
    const double scale = xmax > 0.0 ? 0.1 * L / xmax : (tmax > 0.0 ? 0.1 / tmax : 0.0);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < nu; ++i) d[node[i]] = scale * u[i];
    State shape = base;
    apply_static_increment(dofs, m, d.data(), 1.0, shape);
    rec.write(shape, static_cast<double>(k + 1));
  }
  rec.done();
  r.details["frequencies_hz"] = freqs;
  r.details["stiffness_asymmetry"] = asym;
  r.details["about"] = prestressed ? "static" : "reference";
  r.details["solver"] = general ? "general" : "symmetric";
  if (general) r.details["largest_imaginary_part"] = imaginary;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.statistics = {{"unknowns", n},
                  {"reduced_unknowns", static_cast<long>(massive.size())},
                  {"condensed_internal", static_cast<long>(internal.size())},
                  {"condensed_massless", static_cast<long>(massless.size())},
                  {"constraint_rank", static_cast<long>(nu - Z.cols())},
                  {"eigen_wall_s", wall}};
  log().info("eigen: {} modes; first {:.6g} Hz ({} reduced unknowns)", found,
             found > 0 ? freqs[0].get<double>() : 0.0, massive.size());
  return r;
}

}  // namespace alula::kernel
