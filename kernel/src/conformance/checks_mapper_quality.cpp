// Mappers, quality beyond exactness: the interpolation error of a smooth field falls at
// the rate its declared degree promises when both meshes are refined, and degenerate
// clouds give a finite H or a clear refusal, never NaN.
#include <cmath>
#include <string>
#include <vector>

#include "checks.hpp"
#include "mapper_built.hpp"

namespace alula::kernel::conformance {
namespace {

// A smooth field of the scaled coordinates, one per component, with no polynomial
// part any degree could reproduce.
Eigen::Vector3d smooth_field(const MapperCloud& c, const Eigen::Vector3d& x) {
  const Eigen::Vector3d u = (x - c.centre) / (0.5 * c.size);
  return {std::sin(2.0 * u.x() + 1.3 * u.y() + 0.4), std::cos(1.7 * u.y() - u.z() + 0.3),
          std::sin(u.x() - 1.9 * u.y() + 2.2 * u.z())};
}

// The largest error at the aerodynamic points of the smooth field mapped from the
// support points (its values are O(1), so the error is relative).
double interpolation_error(BuiltMapper& b) {
  const MapperCloud& c = b.cloud;
  Eigen::VectorXd fs(c.x_s.size()), fa(c.x_a.size());
  for (Eigen::Index j = 0; j < c.n_s(); ++j)
    fs.segment<3>(3 * j) = smooth_field(c, c.x_s.segment<3>(3 * j));
  for (Eigen::Index p = 0; p < c.n_a(); ++p)
    fa.segment<3>(3 * p) = smooth_field(c, c.x_a.segment<3>(3 * p));
  return (mapper_apply(b.mapper(), fs, c.n_a()) - fa).cwiseAbs().maxCoeff();
}

}  // namespace

Outcome check_mapper_convergence(const TypeEntry& e, std::uint64_t) {
  // The plate refined in both meshes together (elements 2m x 6m, lattice 3m x 10m,
  // offsets half the spacing: the support scales with the spacing), m = 2, 4, 8: 195
  // to 2499 support points, under rbf_global's dense limit. A mapper reproducing degree
  // p interpolates with an error O(h^(p+1)); the rate of the finest pair may fall short
  // of it by 0.3 (pre-asymptotic terms on three levels, and the plate's edges, where the
  // neighbourhoods are one-sided). A mapper that refuses normal offsets is refined with
  // triads in the plate's axes.
  std::vector<double> err;
  std::vector<Eigen::Index> points;
  bool triad = false;
  int order = 0;
  for (int m : {2, 4, 8}) {
    BuiltMapper b = build_on(e, shell_cloud(2 * m, 6 * m, 3 * m, 10 * m, triad));
    if (!b.refused.empty() && m == 2 && !triad) {
      triad = true;
      b = build_on(e, shell_cloud(2 * m, 6 * m, 3 * m, 10 * m, triad));
    }
    if (!b.refused.empty())
      return Outcome::fail("the refined plate " + b.cloud.name +
                           " was refused: " + b.refused);
    order = declared_order(b);
    err.push_back(interpolation_error(b));
    points.push_back(b.cloud.n_s());
  }
  const double rate = std::log2(err[1] / err[2]);
  const double want = order + 1.0, margin = 0.3;
  std::string table;
  for (std::size_t i = 0; i < err.size(); ++i)
    table += (i ? ", " : "") + sci(err[i]) + " (" + std::to_string(points[i]) + " pts)";
  const std::string detail =
      "errors " + table + "; rate " + num(std::log2(err[0] / err[1])) + " then " +
      num(rate) + " (declared degree " + std::to_string(order) + ": expected " +
      num(want) + ", at least " + num(want - margin) + ")" +
      (triad ? ", triad offsets" : ", normal offsets");
  if (!std::isfinite(rate) || rate < want - margin)
    return Outcome::fail(detail).with(rate, want - margin);
  return Outcome::pass(detail).with(rate, want - margin);
}

Outcome check_mapper_degenerate(const TypeEntry& e, std::uint64_t) {
  // Duplicated points, flat and collinear supports, a point far outside: the build
  // either refuses with a message (the fixture throws it with the hook's text) or gives
  // an H with finite entries everywhere (a fallback may lower its degree).
  std::string detail;
  for (const MapperCloud& c : degenerate_clouds()) {
    BuiltMapper b = build_on(e, c);
    if (!b.refused.empty()) {
      detail += (detail.empty() ? "" : "; ") + c.tag + ": refused (" +
                b.refused.substr(0, 160) + ")";
      continue;
    }
    const Eigen::MatrixXd H = matrix_of_apply(b.mapper(), c);
    if (!H.allFinite()) {
      Eigen::Index r = 0, col = 0;
      (H.array().isFinite() == false).cast<int>().maxCoeff(&r, &col);
      return Outcome::fail(c.name + ": H has a non-finite entry at aero point " +
                           std::to_string(r) + ", support point " + std::to_string(col) +
                           " (" + exact(H(r, col)) + ")");
    }
    const double rows = (H.rowwise().sum().array() - 1.0).abs().maxCoeff();
    detail += (detail.empty() ? "" : "; ") + c.tag + ": finite, built degree " +
              (b.order.has ? std::to_string(b.order.built) : std::string("?")) +
              ", row sums within " + sci(rows);
  }
  return Outcome::pass(detail);
}

}  // namespace alula::kernel::conformance
