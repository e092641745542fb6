// The Jacobian call: against central differences of the residual, by a Taylor
// remainder, and its linearity in alpha and beta.
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "finite_diff.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {
namespace {

bool approximate(const Instance& inst) {
  return (inst.flags() & ALULA_FLAG_APPROXIMATE_JACOBIAN) != 0;
}

const char* part(bool rate) {
  return rate ? "d/dy'" : "d/dy";
}

std::string levels_text(const Instance& inst) {
  return inst.kind() == ALULA_KIND_CONSTRAINT ? " x levels 0, 1" : "";
}

}  // namespace

Outcome check_jacobian(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (approximate(inst)) {
    // Not judged for exactness, but every entry must be finite; the measure is
    // reported so a reader sees how approximate it is.
    double measured = 0.0;
    for (int s = 0; s < kRandomStates; ++s) {
      const Probe p = random_probe(inst, seed, s);
      for (bool rate : {false, true}) {
        const Eigen::MatrixXd J = jacobian(inst, p, rate ? 0.0 : 1.0, rate ? 1.0 : 0.0);
        if (!J.allFinite())
          return Outcome::fail(
              "declares APPROXIMATE_JACOBIAN, but the Jacobian has a "
              "non-finite entry" +
              where_text(inst, s, 0) + ", " + part(rate));
        measured = std::max(
            measured,
            compare(inst, J, central_differences(inst, p, rate), kJacobianLimit).measure);
      }
    }
    return Outcome::skip(
        "declares APPROXIMATE_JACOBIAN; entries finite, max rel. error " + sci(measured) +
        " against central differences (not judged)");
  }
  Comparison worst;
  bool worst_rate = false;
  std::string worst_where;
  bool first = true;
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : jacobian_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      for (bool rate : {false, true}) {
        const Eigen::MatrixXd J = jacobian(inst, p, rate ? 0.0 : 1.0, rate ? 1.0 : 0.0);
        const Eigen::MatrixXd FD = central_differences(inst, p, rate);
        const Comparison c = compare(inst, J, FD, kJacobianLimit);
        if (first || c.measure > worst.measure) {
          worst = c;
          worst_rate = rate;
          worst_where = where_text(inst, s, level);
          first = false;
        }
      }
    }
  }
  const std::string block = "rows " + row_block(inst, worst.row) + ", cols " +
                            col_block(inst, worst.col, worst_rate);
  if (worst.measure <= kJacobianLimit)
    return Outcome::pass("max rel. error " + sci(worst.measure) + " (limit " +
                         sci(kJacobianLimit) + ") over " + std::to_string(kRandomStates) +
                         " states" + levels_text(inst) + " x d/dy, d/dy'; worst at " +
                         block);
  return Outcome::fail(
      "rel. error " + sci(worst.measure) + " > limit " + sci(kJacobianLimit) + " in " +
      std::to_string(worst.blocks_over) + " of " + std::to_string(worst.blocks) +
      " blocks; worst block: " + block + "; DOF: row " + std::to_string(worst.row) +
      " (" + row_name(inst, worst.row) + "), col " + std::to_string(worst.col) + " (" +
      col_name(inst, worst.col, worst_rate) + "): Jacobian " + exact(worst.analytic) +
      ", central difference " + exact(worst.differenced) + " (" + part(worst_rate) +
      ", " + worst_where.substr(2));
}

Outcome check_taylor(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (approximate(inst)) return Outcome::skip("declares APPROXIMATE_JACOBIAN");
  const alula_index nn = inst.info.n_nodes, nc = inst.n_cols();
  const Eigen::VectorXd scale = column_scales(inst);
  // Directions: every column kind at once, then each node's six kinds and the
  // internal unknowns alone (so a failure names where the Jacobian is wrong).
  struct Dir {
    std::string name;
    std::vector<std::pair<alula_index, bool>> cols;  // (column, rate part)
  };
  std::vector<Dir> dirs(1, Dir{"every column kind", {}});
  const char* kinds[] = {"position",         "rotation",     "velocity",
                         "angular velocity", "acceleration", "angular acceleration"};
  for (alula_index n = 0; n < nn; ++n) {
    for (int k = 0; k < 6; ++k) {
      Dir d{"node " + std::to_string(n) + " " + kinds[k], {}};
      const alula_index c0 = 12 * n + 3 * (k < 4 ? k : k - 2);
      for (alula_index c = c0; c < c0 + 3; ++c) d.cols.push_back({c, k >= 4});
      dirs[0].cols.insert(dirs[0].cols.end(), d.cols.begin(), d.cols.end());
      dirs.push_back(d);
    }
  }
  if (inst.info.n_internal > 0) {
    Dir q{"internal q", {}}, qd{"internal q_dot", {}};
    for (alula_index c = 12 * nn; c < nc; ++c) {
      q.cols.push_back({c, false});
      qd.cols.push_back({c, true});
    }
    dirs[0].cols.insert(dirs[0].cols.end(), q.cols.begin(), q.cols.end());
    dirs[0].cols.insert(dirs[0].cols.end(), qd.cols.begin(), qd.cols.end());
    dirs.push_back(q);
    dirs.push_back(qd);
  }

  double worst_ratio = HUGE_VAL;
  std::string worst_text;
  std::vector<std::string> failing;  // directions with a first-order remainder
  int counted = 0, total = 0;
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : jacobian_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Eigen::MatrixXd Jy = jacobian(inst, p, 1.0, 0.0);
      const Eigen::MatrixXd Jyp = jacobian(inst, p, 0.0, 1.0);
      Rng rng(seed * 7727ull + static_cast<std::uint64_t>(s * 3 + level));
      for (const Dir& d : dirs) {
        Eigen::VectorXd dy = Eigen::VectorXd::Zero(nc), dyp = dy;
        for (auto [c, rate] : d.cols)
          (rate ? dyp : dy)[c] = scale[c] * rng.uniform(-1, 1);
        const Taylor t = taylor_remainder(inst, p, dy, dyp, Jy, Jyp);
        ++total;
        if (t.last_valid < 0) continue;  // remainder at round-off: linear along d
        ++counted;
        if (!(t.ratio > kTaylorLimit) &&
            std::find(failing.begin(), failing.end(), d.name) == failing.end())
          failing.push_back(d.name);
        if (t.ratio < worst_ratio) {
          worst_ratio = t.ratio;
          const auto k = static_cast<std::size_t>(t.last_valid);
          worst_text = "along " + d.name + where_text(inst, s, level) + ": remainder " +
                       sci(t.remainder[k]) + " at eps " + sci(t.eps[k]) + ", " +
                       sci(t.remainder[k + 1]) + " at eps " + sci(t.eps[k + 1]);
        }
      }
    }
  }
  const std::string tail = " over " + std::to_string(total) + " directions (" +
                           std::to_string(total - counted) + " at round-off)";
  if (counted == 0)
    return Outcome::pass(
        "remainder at round-off along every direction (residual linear "
        "there)" +
        tail);
  const std::string figure = "min ratio r(eps)/r(eps/2) " + num(worst_ratio) +
                             " (order " + num(std::log2(worst_ratio)) + ")";
  if (worst_ratio > kTaylorLimit)
    return Outcome::pass(figure + " (limit > " + num(kTaylorLimit) + ")" + tail +
                         "; worst " + worst_text);
  std::string dirs_text;
  for (std::size_t k = 0; k < failing.size() && k < 8; ++k)
    dirs_text += (k == 0 ? "" : ", ") + failing[k];
  if (failing.size() > 8)
    dirs_text += " and " + std::to_string(failing.size() - 8) + " more";
  return Outcome::fail(
      figure + " <= limit " + num(kTaylorLimit) +
      " (first-order remainder: the Jacobian is wrong); failing directions: " +
      dirs_text + "; worst " + worst_text);
}

Outcome check_linearity(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  const double pairs[2][2] = {{2.5, -0.75}, {-1.25, 3.5}};
  double worst = 0.0;
  std::string worst_text;
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : jacobian_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Eigen::MatrixXd Jy = jacobian(inst, p, 1.0, 0.0);
      const Eigen::MatrixXd Jyp = jacobian(inst, p, 0.0, 1.0);
      for (const auto& ab : pairs) {
        const double a = ab[0], b = ab[1];
        const Eigen::MatrixXd J = jacobian(inst, p, a, b);
        const Eigen::MatrixXd want = a * Jy + b * Jyp;
        const double scale = std::abs(a) * Jy.cwiseAbs().maxCoeff() +
                             std::abs(b) * Jyp.cwiseAbs().maxCoeff();
        for (alula_index j = 0; j < J.cols(); ++j) {
          for (alula_index i = 0; i < J.rows(); ++i) {
            const double d = std::abs(J(i, j) - want(i, j));
            double m = d == 0.0 ? 0.0 : scale > 0.0 ? d / scale : HUGE_VAL;
            if (!std::isfinite(J(i, j)) || !std::isfinite(want(i, j))) m = HUGE_VAL;
            if (m > worst || (worst_text.empty() && m == worst)) {
              worst = m;
              worst_text = "alpha " + num(a) + ", beta " + num(b) + ", row " +
                           std::to_string(i) + " (" + row_name(inst, i) + "), col " +
                           std::to_string(j) + " (" + col_name(inst, j, false) +
                           "): J(alpha, beta) " + exact(J(i, j)) +
                           ", alpha J(1,0) + beta J(0,1) " + exact(want(i, j)) +
                           where_text(inst, s, level);
            }
          }
        }
      }
    }
  }
  if (worst <= kLinearityLimit)
    return Outcome::pass("max rel. deviation " + sci(worst) + " of J(alpha, beta) from " +
                         "alpha J(1,0) + beta J(0,1) (limit " + sci(kLinearityLimit) +
                         ") for 2 pairs x " + std::to_string(kRandomStates) + " states" +
                         levels_text(inst));
  return Outcome::fail("rel. deviation " + sci(worst) + " > limit " +
                       sci(kLinearityLimit) + " at " + worst_text);
}

}  // namespace alula::kernel::conformance
