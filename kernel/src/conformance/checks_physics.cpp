// What a type declares about its physics: zero forces for a rigidly moved unstressed
// configuration (RIGID_INVARIANT), forces that rotate with a superposed rigid rotation
// (OBJECTIVE), and node forces and moments in equilibrium (BALANCED).
#include <Eigen/Geometry>
#include <cmath>

#include "checks.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {
namespace {

bool declares(const Instance& inst, uint32_t flag) {
  return (inst.flags() & flag) != 0;
}

double max_abs(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

}  // namespace

Outcome check_rigid_invariance(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (!declares(inst, ALULA_FLAG_RIGID_INVARIANT))
    return Outcome::skip("does not declare RIGID_INVARIANT");
  // Scale: the residual of stressed (random) states.
  double scale = 0.0;
  for (int s = 0; s < kRandomStates; ++s)
    for (int level : residual_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      scale = std::max(scale, max_abs(residual(inst, p)));
    }
  const bool absolute = !(scale > 0.0);
  if (absolute) scale = 1.0;
  const Probe ref = reference_probe(inst);
  std::vector<std::pair<Probe, std::string>> probes = {{ref, "reference"}};
  for (const RigidMotion& m : rigid_motions(seed))
    probes.push_back({moved_rigidly(ref, m.Q, m.c),
                      "reference turned " + num(m.angle) + " rad and shifted"});
  double worst = -1.0;
  std::string worst_text;
  for (const auto& [probe, name] : probes) {
    for (int level : residual_levels(inst)) {
      Probe p = probe;
      p.level = level;
      const Eigen::VectorXd F = residual(inst, p);
      for (alula_index r = 0; r < F.size(); ++r) {
        const double m = std::isfinite(F[r]) ? std::abs(F[r]) / scale : HUGE_VAL;
        if (m > worst) {
          worst = m;
          worst_text =
              name + ", row " + std::to_string(r) + " (" + row_name(inst, r) +
              ") = " + exact(F[r]) +
              (inst.kind() == ALULA_KIND_CONSTRAINT ? ", level " + std::to_string(level)
                                                    : std::string());
        }
      }
    }
  }
  worst = std::max(worst, 0.0);
  const std::string figure =
      absolute ? "max |F| " + sci(worst) + " (absolute: the stressed states give zero)"
               : "max |F| / scale " + sci(worst) + " (scale: stressed residual " +
                     sci(scale) + ")";
  const std::string motion =
      " at rest in the reference and " + std::to_string(probes.size() - 1) +
      " rigid motions of it (2.5 rad and random angles in (pi, 2 pi))";
  if (worst <= kRigidLimit)
    return Outcome::pass(figure + " (limit " + sci(kRigidLimit) + ")" + motion)
        .with(worst, kRigidLimit);
  return Outcome::fail(figure + " > limit " + sci(kRigidLimit) + motion +
                       "; worst: " + worst_text)
      .with(worst, kRigidLimit);
}

Outcome check_objectivity(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (!declares(inst, ALULA_FLAG_OBJECTIVE))
    return Outcome::skip("does not declare OBJECTIVE");
  const std::vector<RigidMotion> motions = rigid_motions(seed);
  const alula_index nn = inst.info.n_nodes;
  double worst = 0.0;
  std::string worst_text;
  for (int s = 0; s < kRandomStates; ++s) {
    const RigidMotion& mo = motions[static_cast<std::size_t>(s) % motions.size()];
    const Eigen::Matrix3d& Q = mo.Q;
    for (int level : residual_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Eigen::VectorXd F = residual(inst, p);
      const Eigen::VectorXd G = residual(inst, moved_rigidly(p, Q, mo.c));
      Eigen::VectorXd want = F;
      for (alula_index n = 0; n < 2 * nn; ++n)
        want.segment<3>(3 * n) = Q * F.segment<3>(3 * n);
      const double scale = std::max(max_abs(F), max_abs(G));
      for (alula_index r = 0; r < F.size(); ++r) {
        const double d = std::abs(G[r] - want[r]);
        double m = d == 0.0 ? 0.0 : scale > 0.0 ? d / scale : HUGE_VAL;
        if (!std::isfinite(G[r]) || !std::isfinite(want[r])) m = HUGE_VAL;
        if (m > worst || worst_text.empty()) {
          worst = std::max(worst, m);
          worst_text = "row " + std::to_string(r) + " (" + row_name(inst, r) +
                       "): " + exact(G[r]) + ", expected " + exact(want[r]) +
                       (r < 6 * nn ? " (Q times the unrotated value)" : " (unchanged)") +
                       ", rotation " + num(mo.angle) + " rad" +
                       where_text(inst, s, level);
        }
      }
    }
  }
  const std::string what =
      " of the residual under superposed rigid motions (2.5 rad, random in (pi, 2 pi)): "
      "node forces and moments must rotate, internal rows stay";
  if (worst <= kObjectivityLimit)
    return Outcome::pass("max rel. deviation " + sci(worst) + what + " (limit " +
                         sci(kObjectivityLimit) + ") over " +
                         std::to_string(kRandomStates) + " stressed states")
        .with(worst, kObjectivityLimit);
  return Outcome::fail("rel. deviation " + sci(worst) + " > limit " +
                       sci(kObjectivityLimit) + what + "; worst at " + worst_text)
      .with(worst, kObjectivityLimit);
}

Outcome check_balance(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& inst = *f.inst;
  if (!declares(inst, ALULA_FLAG_BALANCED))
    return Outcome::skip("does not declare BALANCED");
  const alula_index nn = inst.info.n_nodes;
  double worst = 0.0;
  std::string worst_text;
  for (int s = 0; s < kRandomStates; ++s) {
    for (int level : residual_levels(inst)) {
      Probe p = random_probe(inst, seed, s);
      p.level = level;
      const Eigen::VectorXd F = residual(inst, p);
      Eigen::Vector3d sum_f = Eigen::Vector3d::Zero(), sum_m = sum_f;
      double scale_f = 0.0, scale_m = 0.0;
      for (alula_index n = 0; n < nn; ++n) {
        const Eigen::Vector3d fn = F.segment<3>(6 * n), mn = F.segment<3>(6 * n + 3);
        const Eigen::Vector3d xf = vec(p.nodes[static_cast<std::size_t>(n)].x).cross(fn);
        sum_f += fn;
        sum_m += mn + xf;
        scale_f += fn.cwiseAbs().maxCoeff();
        scale_m += mn.cwiseAbs().maxCoeff() + xf.cwiseAbs().maxCoeff();
      }
      for (int which = 0; which < 2; ++which) {
        const Eigen::Vector3d& sum = which == 0 ? sum_f : sum_m;
        const double scale = which == 0 ? scale_f : scale_m;
        const double a = sum.cwiseAbs().maxCoeff();
        double m = a == 0.0 ? 0.0 : scale > 0.0 ? a / scale : HUGE_VAL;
        if (!sum.allFinite()) m = HUGE_VAL;
        if (m > worst || worst_text.empty()) {
          worst = std::max(worst, m);
          worst_text = std::string(which == 0 ? "sum of node forces ("
                                              : "sum of moments about "
                                                "the origin (") +
                       exact(sum[0]) + ", " + exact(sum[1]) + ", " + exact(sum[2]) +
                       ") against " + sci(scale) + where_text(inst, s, level);
        }
      }
    }
  }
  if (worst <= kBalanceLimit)
    return Outcome::pass("max rel. imbalance " + sci(worst) + " (limit " +
                         sci(kBalanceLimit) +
                         ") of forces and moments about the origin " + "over " +
                         std::to_string(kRandomStates) + " states")
        .with(worst, kBalanceLimit);
  return Outcome::fail("rel. imbalance " + sci(worst) + " > limit " + sci(kBalanceLimit) +
                       ": " + worst_text)
      .with(worst, kBalanceLimit);
}

}  // namespace alula::kernel::conformance
