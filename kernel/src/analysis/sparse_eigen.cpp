#include "sparse_eigen.hpp"

#include <Spectra/GenEigsRealShiftSolver.h>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <chrono>
#include <complex>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "alula/kernel/error.hpp"
#include "alula/kernel/solver/sparse_lu.hpp"
#include "mass_factor.hpp"
#include "sparse_null_space.hpp"

namespace alula::kernel {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The n x idx.size() matrix selecting the unknowns idx.
SpMat selection(Eigen::Index n, const std::vector<int>& idx) {
  SpMat S(n, static_cast<Eigen::Index>(idx.size()));
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(idx.size());
  for (std::size_t j = 0; j < idx.size(); ++j)
    t.emplace_back(idx[j], static_cast<Eigen::Index>(j), 1.0);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

double max_abs(const SpMat& A) {
  double m = 0.0;
  for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
    m = std::max(m, std::abs(A.valuePtr()[k]));
  return m;
}

// C = L^T (A - sigma B)^-1 L as Spectra's shift-solve operators present it (rows, cols,
// set_shift, perform_op): set_shift factors A - sigma B, perform_op applies C.
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const SpMat& A, const SpMat& B, const SpMat& L)
      : A_(A), B_(B), L_(L), work_(A.rows()) {}

  Eigen::Index rows() const { return L_.cols(); }
  Eigen::Index cols() const { return L_.cols(); }

  void set_shift(double sigma) {
    SpMat S = A_ - sigma * B_;
    S.makeCompressed();
    nonzeros_ = S.nonZeros();
    const Eigen::Index n = S.rows();
    std::vector<alula_index> cp(S.outerIndexPtr(), S.outerIndexPtr() + n + 1),
        ri(S.innerIndexPtr(), S.innerIndexPtr() + S.nonZeros());
    lu_ = std::make_unique<SparseLU>(n, cp, ri);
    if (!lu_->factor(S.valuePtr()))
      throw KernelError(
          "eigen (sparse): K - sigma M is singular at sigma = " + std::to_string(sigma) +
          " (reduced column " + std::to_string(lu_->singular_column()) +
          "): sigma is an eigenvalue, a rigid-body mode at sigma = 0 for "
          "example; set 'shift' below the lowest omega^2");
    rcond_ = lu_->rcond();
  }

  void perform_op(const double* x_in, double* y_out) const {
    ++applications_;
    solve(Eigen::Map<const Eigen::VectorXd>(x_in, cols()));
    Eigen::Map<Eigen::VectorXd>(y_out, rows()) = L_.transpose() * work_.head(L_.rows());
  }

  // (A - sigma B)^-1 L w: the eigenvector of the pencil belonging to w (up to a scale).
  Eigen::VectorXd pencil_vector(const Eigen::VectorXd& w) const {
    solve(w);
    return work_;
  }

  Eigen::Index nonzeros() const { return nonzeros_; }
  double rcond() const { return rcond_; }
  long applications() const { return applications_; }

 private:
  void solve(const Eigen::Ref<const Eigen::VectorXd>& w) const {
    work_.setZero();
    work_.head(L_.rows()) = L_ * w;
    lu_->solve(work_.data());
  }

  const SpMat &A_, &B_, &L_;
  std::unique_ptr<SparseLU> lu_;
  mutable Eigen::VectorXd work_;
  mutable long applications_ = 0;
  Eigen::Index nonzeros_ = 0;
  double rcond_ = 0.0;
};

// Runs a Spectra shift solver and returns its eigenvalues and vectors as complex.
template <class Solver>
void iterate(Solver& eigs, Eigen::VectorXcd& values, Eigen::MatrixXcd& vectors,
             nlohmann::json& stats) {
  eigs.init();  // Spectra's fixed-seed start vector: runs are reproducible
  // tol: Ritz residuals below 1e-10 |nu|; the eigenvalues are then good to ~1e-10
  // relative (Arnoldi) or its square (Lanczos), far inside the 1e-8 the dense and
  // sparse paths are held to.
  const Eigen::Index nconv = eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10);
  stats["iterations"] = static_cast<long>(eigs.num_iterations());
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw KernelError("eigen (sparse): the shift-invert iteration converged " +
                      std::to_string(nconv) + " of the requested modes in " +
                      std::to_string(eigs.num_iterations()) + " restarts");
  values = eigs.eigenvalues().template cast<std::complex<double>>();
  vectors = eigs.eigenvectors().template cast<std::complex<double>>();
}

}  // namespace

EigenModes sparse_eigen(const SpMat& K, const SpMat& M, const EigenProblem& p) {
  const auto t0 = Clock::now();
  EigenModes out;
  const Eigen::Index n = K.rows();
  const SpMat Sn = selection(n, p.node), Sq = selection(n, p.internal),
              Sm = selection(n, p.mult);
  // 1. Constraints.
  const SpMat G = Sm.transpose() * K * Sn;
  const SparseNullSpace ns = sparse_null_space(G);
  const SpMat& Z = ns.Z;
  const Eigen::Index nz = Z.cols(), nq = Sq.cols(), nr = nz + nq;
  // 2. The reduced pencil: W maps (v, q) to the static-layout unknowns.
  SpMat W(n, nr);
  {
    const SpMat SnZ = Sn * Z;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(SnZ.nonZeros() + nq));
    for (Eigen::Index k = 0; k < SnZ.outerSize(); ++k)
      for (SpMat::InnerIterator it(SnZ, k); it; ++it)
        t.emplace_back(it.row(), k, it.value());
    for (Eigen::Index k = 0; k < nq; ++k)
      t.emplace_back(p.internal[static_cast<std::size_t>(k)], nz + k, 1.0);
    W.setFromTriplets(t.begin(), t.end());
  }
  SpMat A = W.transpose() * K * W;
  const SpMat At = A.transpose();
  out.asymmetry = max_abs(SpMat(A - At)) / std::max(1e-300, max_abs(A));
  out.general = p.prestressed && out.asymmetry > 1e-10;
  if (!out.general) A = 0.5 * (A + At);
  SpMat Bv = Z.transpose() * (Sn.transpose() * M * Sn) * Z;
  Bv = 0.5 * (Bv + SpMat(Bv.transpose()));
  // B: Bv in the (v, q) space, zero on q.
  const SpMat Ev = selection(nr, [&] {
    std::vector<int> v(static_cast<std::size_t>(nz));
    std::iota(v.begin(), v.end(), 0);
    return v;
  }());
  const SpMat B = Ev * Bv * Ev.transpose();
  // 3. The mass factor and the operator.
  const MassFactor mf = mass_factor(Bv);
  const SpMat L = Ev * mf.L;
  const double t_reduce = seconds_since(t0);
  const Eigen::Index r = L.cols();
  const bool general = out.general;
  if (r < 3)
    throw KernelError("eigen (sparse): " + std::to_string(r) +
                      " massive directions; use method dense");
  const Eigen::Index nev = std::min<Eigen::Index>(p.modes, r - 2);
  const Eigen::Index ncv =
      std::min<Eigen::Index>(r, std::max<Eigen::Index>(2 * nev + 1, 20));
  ShiftInvert op(A, B, L);
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
  nlohmann::json it;
  const auto t1 = Clock::now();
  if (!general) {
    Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, nev, ncv, p.shift);
    iterate(eigs, values, vectors, it);
  } else {
    Spectra::GenEigsRealShiftSolver<ShiftInvert> eigs(op, nev, ncv, p.shift);
    iterate(eigs, values, vectors, it);
  }
  const double t_solve = seconds_since(t1);
  // 4. Ascending in Re omega^2; 5. the shapes on the node unknowns.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
    return values[a].real() < values[b].real();
  });
  out.omega2.resize(values.size());
  out.shapes.resize(Sn.cols(), values.size());
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    const Eigen::Index j = order[static_cast<std::size_t>(k)];
    out.omega2[k] = values[j];
    // A complex eigenvector's phase turned so that its largest entry is real; its real
    // part is the shape (a real one is unchanged).
    Eigen::VectorXcd w = vectors.col(j);
    Eigen::Index big = 0;
    w.cwiseAbs().maxCoeff(&big);
    if (std::abs(w[big]) > 0.0) w *= std::conj(w[big]) / std::abs(w[big]);
    const Eigen::VectorXd y = op.pencil_vector(w.real());
    const Eigen::VectorXd u = Z * y.head(nz);
    out.shapes.col(k) = u / std::max(1e-300, u.norm());
  }
  out.statistics = {{"reduced_unknowns", static_cast<long>(r)},
                    {"condensed_internal", static_cast<long>(nq)},
                    {"condensed_massless", static_cast<long>(mf.massless)},
                    {"constraint_rank", static_cast<long>(ns.rank)},
                    {"constraint_block_max", static_cast<long>(ns.largest_block)},
                    {"mass_cholesky_block", static_cast<long>(mf.cholesky_block)},
                    {"pencil_unknowns", static_cast<long>(nr)},
                    {"pencil_nonzeros", static_cast<long>(op.nonzeros())},
                    {"shift", p.shift},
                    {"pencil_rcond", op.rcond()},
                    {"krylov_dimension", static_cast<long>(ncv)},
                    {"restarts", it["iterations"]},
                    {"operator_applications", op.applications()},
                    {"reduce_s", t_reduce},
                    {"factor_and_iterate_s", t_solve}};
  return out;
}

}  // namespace alula::kernel
