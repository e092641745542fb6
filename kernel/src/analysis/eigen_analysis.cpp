// Eigenanalysis about the reference configuration or a static equilibrium (`about:
// static`: prestress).
//
// The static layout gives, at the reference or the equilibrium,
//   K = dF/dy                 (node unknowns x, theta; internal unknowns; multipliers)
//   M = dF/d(a, w_dot)        (the node block of the acceleration Jacobian)
//   G = dg/du                 (the constraints' rows of K)
// and the undamped modes solve K u = omega^2 M u on the constraint manifold, the
// internal unknowns and massless directions condensed. Two solvers take it (method):
// dense_eigen.hpp, every eigenpair of the dense reduced problem, up to
// EigenSettings::kDenseLimit unknowns; sparse_eigen.hpp, shift-invert about `shift` on
// the sparse matrices, the `modes` nearest it. auto picks dense up to the limit.
// Frequencies (Hz) go to summary.json (section "eigen") and eigen.csv; the mode shapes
// are the output points "mode" = 1, 2, ... (probe rows, VTU frames).
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "alula/kernel/analysis.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/log.hpp"
#include "alula/kernel/recorder.hpp"
#include "alula/kernel/row_file.hpp"
#include "alula/kernel/solver/assembler.hpp"
#include "alula/kernel/solver/dof_map.hpp"
#include "alula/kernel/solver/state_io.hpp"
#include "dense_eigen.hpp"
#include "sparse_eigen.hpp"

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

Eigen::SparseMatrix<double> sparse(const Assembler& A, const Eigen::VectorXd& values) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(A.nnz()));
  for (alula_index c = 0; c < A.n(); ++c)
    for (alula_index k = A.col_ptr()[static_cast<std::size_t>(c)];
         k < A.col_ptr()[static_cast<std::size_t>(c) + 1]; ++k)
      t.emplace_back(A.row_idx()[static_cast<std::size_t>(k)], c, values[k]);
  Eigen::SparseMatrix<double> S(A.n(), A.n());
  S.setFromTriplets(t.begin(), t.end());
  return S;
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
  const bool use_sparse =
      settings.method == EigenSettings::Method::Sparse ||
      (settings.method == EigenSettings::Method::Auto && n > EigenSettings::kDenseLimit);
  if (!use_sparse && n > EigenSettings::kDenseLimit) {
    r.ok = false;
    r.reason = "eigen: " + std::to_string(n) + " unknowns is beyond the dense solver (" +
               std::to_string(EigenSettings::kDenseLimit) +
               "): set method sparse or auto";
    return r;
  }
  EvalContext ctx;
  ctx.analysis = ALULA_ANALYSIS_STATIC;
  Eigen::VectorXd kvals(A.nnz()), mvals(A.nnz());
  try {
    A.jacobian(base, ctx, 1.0, 0.0, kvals.data());
  } catch (const HookError& e) {
    r.ok = false;
    r.reason = std::string("eigen: stiffness at the reference: ") + e.what();
    return r;
  }
  A.acceleration_jacobian(base, ctx, mvals.data());

  EigenProblem problem;
  problem.modes = modes;
  problem.prestressed = prestressed;
  problem.shift = settings.shift;
  for (alula_index i = 0; i < n; ++i) {
    switch (dofs.kind[static_cast<std::size_t>(i)]) {
      case DofKind::Position:
      case DofKind::Rotation:
        problem.node.push_back(static_cast<int>(i));
        break;
      case DofKind::Multiplier:
        problem.mult.push_back(static_cast<int>(i));
        break;
      default:
        problem.internal.push_back(static_cast<int>(i));
    }
  }
  const std::vector<int>& node = problem.node;
  const auto nu = static_cast<Eigen::Index>(node.size());
  EigenModes em;
  try {
    em = use_sparse ? sparse_eigen(sparse(A, kvals), sparse(A, mvals), problem)
                    : dense_eigen(dense(A, kvals), dense(A, mvals), problem);
  } catch (const KernelError& e) {
    r.ok = false;
    r.reason = e.what();
    return r;
  }
  // The frequency reported is sqrt(Re omega^2) / 2 pi, and the largest
  // |Im omega^2| / |omega^2| among the reported modes goes to summary.json.
  double imaginary = 0.0;
  for (Eigen::Index k = 0; k < em.omega2.size(); ++k)
    imaginary = std::max(imaginary, std::abs(em.omega2[k].imag()) /
                                        std::max(1e-300, std::abs(em.omega2[k])));
  // Mode shapes: back through the condensations to the node unknowns, scaled so the
  // largest node displacement is a tenth of the model size (or the largest rotation
  // 0.1 rad when no node moves), written as the output points "mode" = 1, 2, ...
  // (probe rows and VTU frames of the displaced model).
  Recorder rec(dir, b, "mode", 1.0, std::max(1.0, static_cast<double>(modes)));
  const double L = m.reference_size();
  nlohmann::json freqs = nlohmann::json::array();
  std::string csv = "mode,frequency_hz,omega2\n";
  const auto found = static_cast<int>(em.omega2.size());
  for (int k = 0; k < found; ++k) {
    const double w2 = em.omega2[k].real();
    const double f = std::sqrt(std::max(0.0, w2)) / (2.0 * std::numbers::pi);
    freqs.push_back(f);
    char line[96];
    std::snprintf(line, sizeof line, "%d,%.12g,%.12g\n", k + 1, f, w2);
    csv += line;
    const Eigen::VectorXd u = em.shapes.col(k);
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
  write_file_atomically(dir / "eigen.csv", csv);  // a full disk fails the run
  r.details["frequencies_hz"] = freqs;
  r.details["stiffness_asymmetry"] = em.asymmetry;
  r.details["about"] = prestressed ? "static" : "reference";
  r.details["method"] = use_sparse ? "sparse" : "dense";
  r.details["solver"] = em.general ? "general" : "symmetric";
  if (em.general) r.details["largest_imaginary_part"] = imaginary;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.statistics = em.statistics;
  r.statistics["unknowns"] = n;
  r.statistics["eigen_wall_s"] = wall;
  log().info("eigen ({}): {} modes; first {:.6g} Hz ({} reduced unknowns)",
             use_sparse ? "sparse" : "dense", found,
             found > 0 ? freqs[0].get<double>() : 0.0,
             em.statistics.value("reduced_unknowns", 0L));
  return r;
}

}  // namespace alula::kernel
