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

namespace {

// J(1, 0) and J(0, 1) at a probe, their central differences, and the instance's scale
// over all four (the floor of the per-block normalisation).
struct Parts {
  Eigen::MatrixXd J[2], FD[2], roundoff[2];
  double scale = 0.0;
};

Parts parts(Instance& inst, const Probe& p) {
  Parts r;
  for (int rate = 0; rate < 2; ++rate) {
    r.J[rate] = jacobian(inst, p, rate ? 0.0 : 1.0, rate ? 1.0 : 0.0);
    r.FD[rate] = central_differences(inst, p, rate != 0, &r.roundoff[rate]);
  }
  r.scale = instance_scale({&r.J[0], &r.J[1], &r.FD[0], &r.FD[1]});
  return r;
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
      const Parts ps = parts(inst, p);
      for (int rate = 0; rate < 2; ++rate) {
        if (!ps.J[rate].allFinite())
          return Outcome::fail(
              "declares APPROXIMATE_JACOBIAN, but the Jacobian has a "
              "non-finite entry" +
              where_text(inst, s, 0) + ", " + part(rate != 0));
        measured =
            std::max(measured, compare(inst, ps.J[rate], ps.FD[rate], kJacobianLimit,
                                       ps.scale, &ps.roundoff[rate])
                                   .measure);
      }
    }
    return Outcome::skip(
               "declares APPROXIMATE_JACOBIAN; entries finite, max rel. error " +
               sci(measured) + " per block against central differences (not judged)")
        .with(measured, kJacobianLimit);
  }
  Comparison worst;
  bool worst_rate = false;
  std::string worst_where;
  bool first = true;
  double whole = 0.0;  // the worst error against the instance's scale
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : jacobian_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Parts ps = parts(inst, p);
      for (int rate = 0; rate < 2; ++rate) {
        const Comparison c = compare(inst, ps.J[rate], ps.FD[rate], kJacobianLimit,
                                     ps.scale, &ps.roundoff[rate]);
        whole = std::max(whole, c.whole);
        if (first || c.measure > worst.measure) {
          worst = c;
          worst_rate = rate != 0;
          worst_where = where_text(inst, s, level);
          first = false;
        }
      }
    }
  }
  const std::string block = "rows " + row_block(inst, worst.row) + ", cols " +
                            col_block(inst, worst.col, worst_rate);
  const std::string against_whole = sci(whole) + " against the instance's largest entry";
  if (worst.measure <= kJacobianLimit)
    return Outcome::pass("max rel. error " + sci(worst.measure) + " per block (limit " +
                         sci(kJacobianLimit) + ") over " + std::to_string(kRandomStates) +
                         " states" + levels_text(inst) + " x d/dy, d/dy'; worst at " +
                         block + "; " + against_whole)
        .with(worst.measure, kJacobianLimit);
  return Outcome::fail(
             "rel. error " + sci(worst.measure) + " > limit " + sci(kJacobianLimit) +
             " in " + std::to_string(worst.blocks_over) + " of " +
             std::to_string(worst.blocks) + " blocks; worst block: " + block +
             " (block scale " + sci(worst.block_scale) + "; " + against_whole +
             "); DOF: row " + std::to_string(worst.row) + " (" +
             row_name(inst, worst.row) + "), col " + std::to_string(worst.col) + " (" +
             col_name(inst, worst.col, worst_rate) + "): Jacobian " +
             exact(worst.analytic) + ", central difference " + exact(worst.differenced) +
             " (" + part(worst_rate) + ", " + worst_where.substr(2))
      .with(worst.measure, kJacobianLimit);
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
  // The figure of the report files: the ratio against its lower limit.
  const std::string figure = "min ratio r(eps)/r(eps/2) " + num(worst_ratio) +
                             " (order " + num(std::log2(worst_ratio)) + ")";
  if (worst_ratio > kTaylorLimit)
    return Outcome::pass(figure + " (limit > " + num(kTaylorLimit) + ")" + tail +
                         "; worst " + worst_text)
        .with(worst_ratio, kTaylorLimit);
  std::string dirs_text;
  for (std::size_t k = 0; k < failing.size() && k < 8; ++k)
    dirs_text += (k == 0 ? "" : ", ") + failing[k];
  if (failing.size() > 8)
    dirs_text += " and " + std::to_string(failing.size() - 8) + " more";
  return Outcome::fail(
             figure + " <= limit " + num(kTaylorLimit) +
             " (first-order remainder: the Jacobian is wrong); failing directions: " +
             dirs_text + "; worst " + worst_text)
      .with(worst_ratio, kTaylorLimit);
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
                         levels_text(inst))
        .with(worst, kLinearityLimit);
  return Outcome::fail("rel. deviation " + sci(worst) + " > limit " +
                       sci(kLinearityLimit) + " at " + worst_text)
      .with(worst, kLinearityLimit);
}

}  // namespace alula::kernel::conformance

namespace alula::kernel::conformance {

Outcome check_algebraic_rates(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  const alula_index nn = inst.info.n_nodes, ni = inst.info.n_internal;
  // NULL classes: algebraic for a contribution, multipliers for a constraint.
  std::vector<alula_index> algebraic;
  int differential = 0, multipliers = 0;
  for (alula_index k = 0; k < ni; ++k) {
    const int32_t c =
        inst.info.internal_class != nullptr
            ? inst.info.internal_class[k]
            : (inst.kind() == ALULA_KIND_CONSTRAINT ? ALULA_INTERNAL_MULTIPLIER
                                                    : ALULA_INTERNAL_ALGEBRAIC);
    if (c == ALULA_INTERNAL_ALGEBRAIC || c == 0)
      algebraic.push_back(k);
    else if (c == ALULA_INTERNAL_DIFFERENTIAL)
      ++differential;
    else
      ++multipliers;
  }
  if (algebraic.empty())
    return Outcome::skip(ni == 0 ? "no internal unknowns"
                                 : "no internal unknown declared algebraic (" +
                                       std::to_string(differential) + " differential, " +
                                       std::to_string(multipliers) + " multipliers)");
  double worst = 0.0;
  std::string worst_text;
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : jacobian_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Parts ps = parts(inst, p);
      const double S = ps.scale;
      for (alula_index k : algebraic) {
        const alula_index col = 12 * nn + k;
        for (alula_index i = 0; i < inst.n_rows(); ++i) {
          const double a = ps.J[1](i, col), d = ps.FD[1](i, col);
          const double v = std::max(std::isfinite(a) ? std::abs(a) : HUGE_VAL,
                                    std::isfinite(d) ? std::abs(d) : HUGE_VAL);
          const double m = v == 0.0 ? 0.0 : S > 0.0 ? v / S : HUGE_VAL;
          if (m > worst) {
            worst = m;
            worst_text = "internal " + std::to_string(k) + ": row " + std::to_string(i) +
                         " (" + row_name(inst, i) + "), dF/dq_dot " + std::to_string(k) +
                         " = " + exact(a) + " (Jacobian), " + exact(d) +
                         " (central difference)" + where_text(inst, s, level);
          }
        }
      }
    }
  }
  const std::string what = " of " + std::to_string(algebraic.size()) +
                           " algebraic internal unknown(s) over the instance's scale";
  if (worst <= kBlockFloor)
    return Outcome::pass("max |dF/dq_dot| " + sci(worst) + what + " (limit " +
                         sci(kBlockFloor) + ") over " + std::to_string(kRandomStates) +
                         " states" + levels_text(inst) + ", Jacobian and differences")
        .with(worst, kBlockFloor);
  return Outcome::fail(worst_text.substr(0, worst_text.find(':')) +
                       " declared algebraic but its equation has a rate: declare it "
                       "differential in internal_class (|dF/dq_dot| " +
                       sci(worst) + " of the instance's scale > limit " +
                       sci(kBlockFloor) + "; " + worst_text + ")")
      .with(worst, kBlockFloor);
}

}  // namespace alula::kernel::conformance
