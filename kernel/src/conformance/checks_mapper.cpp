// Mappers: built on a fixture cloud, apply_transpose the exact transpose of apply, the
// weights equal to apply, and a rigid translation reproduced exactly.
#include <cmath>
#include <string>

#include "aero_calls.hpp"
#include "checks.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {
namespace {

// The fixture cloud: support points in aero_coupling's triad layout on nodes n0..n3 of
// the conformance model (each node, then x0 + R0 (0.1 e_i), i = 1..3: 16 points), and
// 12 aerodynamic points within 0.15 of a node each, random from the seed.
struct Cloud {
  Eigen::VectorXd x_s, x_a;
  Eigen::Index n_s = 16, n_a = 12;
};

Cloud cloud(const Model& model, std::uint64_t seed) {
  Cloud c;
  c.x_s.resize(3 * c.n_s);
  for (Eigen::Index n = 0; n < 4; ++n) {
    const NodeRecord& r = model.nodes[static_cast<std::size_t>(n)];
    c.x_s.segment<3>(12 * n) = r.x0;
    for (Eigen::Index k = 0; k < 3; ++k)
      c.x_s.segment<3>(12 * n + 3 + 3 * k) = r.x0 + 0.1 * r.R0.col(k);
  }
  Rng rng(seed ^ 0x3A99ull);
  c.x_a.resize(3 * c.n_a);
  for (Eigen::Index p = 0; p < c.n_a; ++p)
    c.x_a.segment<3>(3 * p) = model.nodes[static_cast<std::size_t>(p % 4)].x0 +
                              rng.vector(0.15 / std::sqrt(3.0));
  return c;
}

struct Built {
  Fixture f;
  Cloud c;
};

Built built(const TypeEntry& e, std::uint64_t seed) {
  Built b{make_fixture(e), {}};
  b.c = cloud(*b.f.model, seed);
  mapper_build(*b.f.inst, b.c.x_s, b.c.x_a);
  return b;
}

// H column by column from apply on unit support points (scalar weights: the x
// coordinates carry them).
Eigen::MatrixXd matrix_of_apply(Instance& m, const Cloud& c) {
  Eigen::MatrixXd H(c.n_a, c.n_s);
  for (Eigen::Index j = 0; j < c.n_s; ++j) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * c.n_s);
    u[3 * j] = 1.0;
    const Eigen::VectorXd col = mapper_apply(m, u, c.n_a);
    for (Eigen::Index p = 0; p < c.n_a; ++p) H(p, j) = col[3 * p];
  }
  return H;
}

}  // namespace

Outcome check_mapper_transpose(const TypeEntry& e, std::uint64_t seed) {
  Built b = built(e, seed);
  Instance& m = *b.f.inst;
  const Cloud& c = b.c;
  // Entry by entry: (H^T)_{jp} from apply_transpose of unit loads against H_{pj}.
  const Eigen::MatrixXd H = matrix_of_apply(m, c);
  Eigen::MatrixXd Ht(c.n_s, c.n_a);
  for (Eigen::Index p = 0; p < c.n_a; ++p) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * c.n_a);
    u[3 * p] = 1.0;
    const Eigen::VectorXd col = mapper_apply_transpose(m, u, c.n_s);
    if (!col.allFinite())
      return Outcome::fail(
          "apply_transpose left non-finite entries in f_s (it must write every entry, "
          "not add into it)");
    for (Eigen::Index j = 0; j < c.n_s; ++j) Ht(j, p) = col[3 * j];
  }
  const double scale = std::max(H.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index r = 0, col = 0;
  const double entry = (Ht - H.transpose()).cwiseAbs().maxCoeff(&r, &col) / scale;
  // And with every coordinate at once: f_a . H x_s = H^T f_a . x_s.
  Rng rng(seed ^ 0x7A11ull);
  Eigen::VectorXd xs(3 * c.n_s), fa(3 * c.n_a);
  for (Eigen::Index i = 0; i < xs.size(); ++i) xs[i] = rng.uniform(-1.0, 1.0);
  for (Eigen::Index i = 0; i < fa.size(); ++i) fa[i] = rng.uniform(-1.0, 1.0);
  const Eigen::VectorXd Hx = mapper_apply(m, xs, c.n_a);
  const Eigen::VectorXd Htf = mapper_apply_transpose(m, fa, c.n_s);
  const double size =
      fa.cwiseProduct(Hx).cwiseAbs().sum() + Htf.cwiseProduct(xs).cwiseAbs().sum();
  const double product = std::abs(fa.dot(Hx) - Htf.dot(xs)) / std::max(size, 1e-300);
  const double worst = std::max(entry, product);
  if (worst > kMapperLimit)
    return Outcome::fail("apply_transpose is not the transpose of apply: rel. error " +
                         sci(worst) + " > limit " + sci(kMapperLimit) +
                         (entry >= product
                              ? " at support point " + std::to_string(r) +
                                    ", aero point " + std::to_string(col) + ": H^T " +
                                    exact(Ht(r, col)) + ", H " + exact(H(col, r))
                              : " in f_a . H x_s against H^T f_a . x_s"));
  return Outcome::pass("max rel. error " + sci(worst) + " (limit " + sci(kMapperLimit) +
                       ") of H^T entry by entry and of f_a . H x_s = H^T f_a . x_s, " +
                       std::to_string(c.n_s) + " support and " + std::to_string(c.n_a) +
                       " aerodynamic points");
}

Outcome check_mapper_weights(const TypeEntry& e, std::uint64_t seed) {
  Built b = built(e, seed);
  Instance& m = *b.f.inst;
  if (m.vt().mapper_weights == nullptr) return Outcome::skip("no mapper_weights hook");
  const Eigen::MatrixXd H = matrix_of_apply(m, b.c);
  const Eigen::MatrixXd W = mapper_weights(m, b.c.n_a, b.c.n_s);
  const double scale = std::max(H.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index r = 0, c = 0;
  const double worst = (W - H).cwiseAbs().maxCoeff(&r, &c) / scale;
  if (worst > kMapperLimit)
    return Outcome::fail("weights differ from apply: rel. error " + sci(worst) +
                         " > limit " + sci(kMapperLimit) + " at aero point " +
                         std::to_string(r) + ", support point " + std::to_string(c) +
                         ": weight " + exact(W(r, c)) + ", apply " + exact(H(r, c)));
  return Outcome::pass("max rel. difference " + sci(worst) + " (limit " +
                       sci(kMapperLimit) + ") of the weights' triplets against apply");
}

Outcome check_mapper_constants(const TypeEntry& e, std::uint64_t seed) {
  Built b = built(e, seed);
  Instance& m = *b.f.inst;
  const Cloud& c = b.c;
  const Eigen::Vector3d shift(0.3, -1.2, 0.7);
  Eigen::VectorXd moved = c.x_s;
  for (Eigen::Index j = 0; j < c.n_s; ++j) moved.segment<3>(3 * j) += shift;
  const Eigen::VectorXd d = mapper_apply(m, moved, c.n_a) - mapper_apply(m, c.x_s, c.n_a);
  double worst = 0.0;
  Eigen::Index at = 0;
  for (Eigen::Index p = 0; p < c.n_a; ++p) {
    const double err = (d.segment<3>(3 * p) - shift).norm() / shift.norm();
    if (err > worst) {
      worst = err;
      at = p;
    }
  }
  if (worst > kMapperLimit)
    return Outcome::fail("a rigid translation of the support points moves aero point " +
                         std::to_string(at) + " by a rel. error " + sci(worst) +
                         " > limit " + sci(kMapperLimit) +
                         " (the weights of its row do not sum to one)");
  return Outcome::pass(
      "a translation (0.3, -1.2, 0.7) m of the support points moves every "
      "aero point by it to " +
      sci(worst) + " relative (limit " + sci(kMapperLimit) + ")");
}

}  // namespace alula::kernel::conformance
