// Aerodynamic models: side effects of the load hooks, checkpoints of the wake, loads
// under a rigid translation and rotation of the points, aero_jacobian against
// differences, the event times, and the model carried by aero_coupling.
#include <cmath>
#include <cstring>
#include <string>

#include "aero_calls.hpp"
#include "checks.hpp"
#include "finite_diff.hpp"
#include "fixture.hpp"

namespace alula::kernel::conformance {
namespace {

constexpr int kAdvances = 3;  // events advanced before a check where history matters

// A random point state near the reference: x0 + 0.05 u, v and a in [-1, 1]^3, t = 0.37.
PointState random_points(const Eigen::VectorXd& x0, std::uint64_t seed, int index) {
  Rng rng(seed * 7919u + static_cast<std::uint64_t>(index) + 0xA1u);
  PointState s;
  s.t = kTime;
  s.x = x0;
  s.v.resize(x0.size());
  s.a.resize(x0.size());
  for (Eigen::Index i = 0; i < x0.size(); i += 3) {
    s.x.segment<3>(i) += rng.vector(0.05);
    s.v.segment<3>(i) = rng.vector(1.0);
    s.a.segment<3>(i) = rng.vector(1.0);
  }
  return s;
}

PointState after(const PointState& s, double t) {
  PointState r = s;
  r.t = t;
  return r;
}

std::string point_name(Eigen::Index i) {
  static const char* xyz[] = {"x", "y", "z"};
  return "point " + std::to_string(i / 3) + " " + xyz[i % 3];
}

// The first bit difference of two vectors, "" if identical.
std::string bit_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int* n) {
  std::string first;
  *n = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) == 0) continue;
    if ((*n)++ == 0)
      first = "load on " + point_name(i) + ": " + exact(a[i]) + " then " + exact(b[i]);
  }
  return first;
}

std::string byte_difference(const std::vector<std::byte>& a,
                            const std::vector<std::byte>& b) {
  if (a.size() != b.size())
    return "size " + std::to_string(b.size()) + " bytes, was " + std::to_string(a.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] != b[k])
      return "first difference at byte " + std::to_string(k) + " of " +
             std::to_string(a.size());
  return "";
}

// max |a - b| / max(max |a|, max |b|), and where; 0 when both are zero.
struct Relative {
  double measure = 0.0, scale = 0.0;
  Eigen::Index at = 0;
};
Relative relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Relative r;
  r.scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  if (!(r.scale > 0.0)) return r;
  r.measure = (a - b).cwiseAbs().maxCoeff(&r.at) / r.scale;
  return r;
}

Eigen::VectorXd rotate_points(const Eigen::Matrix3d& Q, const Eigen::VectorXd& f) {
  Eigen::VectorXd r(f.size());
  for (Eigen::Index i = 0; i < f.size(); i += 3) r.segment<3>(i) = Q * f.segment<3>(i);
  return r;
}

PointState moved(const PointState& s, const Eigen::Matrix3d& Q,
                 const Eigen::Vector3d& c) {
  PointState r = s;
  r.x = rotate_points(Q, s.x);
  for (Eigen::Index i = 0; i < s.x.size(); i += 3) r.x.segment<3>(i) += c;
  r.v = rotate_points(Q, s.v);
  r.a = rotate_points(Q, s.a);
  return r;
}

}  // namespace

Outcome check_aero_side_effects(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& m = *f.inst;
  const Eigen::VectorXd x0 = reference_points(m);
  const PointMotion motion(x0, seed);
  const double t = advance_events(m, motion, 0.0, 2);  // a history to disturb
  const PointState p = after(random_points(x0, seed, 0), t + 0.01);
  const PointState q = after(random_points(x0, seed, 1), t + 0.02);
  const bool state = has_state_hooks(m);
  const std::vector<std::byte> s0 = state ? save(m) : std::vector<std::byte>{};
  const Eigen::VectorXd L0 = loads(m, p);
  std::string hooks = "aero_loads_rates";
  // Every hook that must not change the model, at another state.
  loads(m, q);
  {
    Eigen::VectorXd f0 = Eigen::VectorXd::Zero(q.x.size());
    alula_message msg{};
    check_status(m,
                 m.vt().aero_loads(m.self, q.t, q.x.data(), q.v.data(), f0.data(), &msg),
                 msg, "aero_loads");
    hooks = "aero_loads, " + hooks;
  }
  if (has_aero_jacobian(m)) {
    aero_jacobian(m, q, 1.0, 0.625);
    hooks += ", aero_jacobian";
  }
  if (has_next_event(m)) {
    next_event(m, q.t);
    next_event(m, 0.0);
    hooks += ", next_event";
  }
  if (state) {
    const std::string d = byte_difference(s0, save(m));
    if (!d.empty())
      return Outcome::fail("saved state changed after calls of " + hooks +
                           " at another state: " + d);
  }
  int n = 0;
  const std::string d = bit_difference(L0, loads(m, p), &n);
  if (!d.empty())
    return Outcome::fail(std::to_string(n) + " of " + std::to_string(L0.size()) +
                         " loads changed after calls of " + hooks +
                         " at another state; first: " + d);
  return Outcome::pass(
      std::to_string(L0.size()) + " loads" +
      (state ? " and " + std::to_string(s0.size()) + " state bytes" : std::string()) +
      " bit-identical after calls of " + hooks + " at another state, after " +
      std::to_string(2) + " advances (limit: 0 differences)");
}

Outcome check_aero_save_load(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& m = *f.inst;
  if (!has_state_hooks(m)) return Outcome::skip("no state hooks (nothing to save)");
  const Eigen::VectorXd x0 = reference_points(m);
  const PointMotion motion(x0, seed);
  const double t = advance_events(m, motion, 0.0, kAdvances);
  const std::vector<std::byte> saved = save(m);
  const PointState p = after(random_points(x0, seed, 2), t + 0.01);
  const Eigen::VectorXd L = loads(m, p);
  advance_events(m, motion, t, kAdvances);
  load(m, saved);
  std::string d = byte_difference(saved, save(m));
  if (!d.empty())
    return Outcome::fail("save after " + std::to_string(kAdvances) +
                         " more advances and load of the first save: " + d);
  int n = 0;
  d = bit_difference(L, loads(m, p), &n);
  if (!d.empty())
    return Outcome::fail(std::to_string(n) +
                         " loads differ after load from those at save: " + d);
  Fixture fresh = make_fixture(e);
  load(*fresh.inst, saved);
  d = bit_difference(L, loads(*fresh.inst, p), &n);
  if (!d.empty())
    return Outcome::fail(std::to_string(n) +
                         " loads of a fresh instance loaded with the save differ: " + d);
  return Outcome::pass(std::to_string(saved.size()) + " bytes after " +
                       std::to_string(kAdvances) +
                       " advances: " + std::to_string(kAdvances) +
                       " more, load, save identical; loads bit-identical to those at the "
                       "save, also in a fresh instance (limit: 0 differences)");
}

Outcome check_aero_translation(const TypeEntry& e, std::uint64_t seed) {
  const Eigen::Vector3d c(0.3, -1.2, 0.7);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // A fresh instance: loads at a random state and at the same state translated.
  Fixture f = make_fixture(e);
  const Eigen::VectorXd x0 = reference_points(*f.inst);
  const PointState p = random_points(x0, seed, 0);
  const Relative fresh = relative(loads(*f.inst, p), loads(*f.inst, moved(p, I, c)));
  // Two instances advanced along a motion and along the same motion translated.
  Fixture g = make_fixture(e);
  const PointMotion motion(x0, seed);
  const double t = advance_events(*f.inst, motion, 0.0, kAdvances);
  advance_events(*g.inst, motion.moved(I, c), 0.0, kAdvances);
  const PointState q = after(random_points(x0, seed, 1), t + 0.01);
  const Relative hist = relative(loads(*f.inst, q), loads(*g.inst, moved(q, I, c)));
  const Relative& worst = fresh.measure >= hist.measure ? fresh : hist;
  const std::string where = &worst == &fresh
                                ? "fresh instance"
                                : "after " + std::to_string(kAdvances) +
                                      " advances along the translated motion";
  if (fresh.scale == 0.0 && hist.scale == 0.0)
    return Outcome::fail("every load is zero at the random states: nothing to compare");
  if (worst.measure > kAeroInvarianceLimit)
    return Outcome::fail("rel. change " + sci(worst.measure) + " > limit " +
                         sci(kAeroInvarianceLimit) +
                         " under the translation (0.3, -1.2, "
                         "0.7) m, " +
                         where + ", at the load on " + point_name(worst.at))
        .with(worst.measure, kAeroInvarianceLimit);
  return Outcome::pass("max rel. change " + sci(worst.measure) + " (limit " +
                       sci(kAeroInvarianceLimit) +
                       ") under a translation (0.3, -1.2, 0.7) m, fresh and after " +
                       std::to_string(kAdvances) + " advances")
      .with(worst.measure, kAeroInvarianceLimit);
}

Outcome check_aero_rotation(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  const Eigen::VectorXd x0 = reference_points(*f.inst);
  // A field fixed in the global frame (a free stream) does not turn with the points:
  // the loads at rest at the reference show it.
  PointState rest;
  rest.t = kTime;
  rest.x = x0;
  rest.v = rest.a = Eigen::VectorXd::Zero(x0.size());
  const double at_rest = loads(*f.inst, rest).cwiseAbs().maxCoeff();
  if (at_rest != 0.0)
    return Outcome::skip(
        "loads at rest at the reference are not zero (max |f| = " + sci(at_rest) +
        " N): the example sees a free stream or another field fixed in the global frame, "
        "which a rotation of the points alone does not turn");
  const Eigen::Matrix3d Q = generic_rotation(2.5);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const PointState p = random_points(x0, seed, 0);
  const Relative fresh =
      relative(rotate_points(Q, loads(*f.inst, p)), loads(*f.inst, moved(p, Q, zero)));
  Fixture g = make_fixture(e);
  const PointMotion motion(x0, seed);
  const double t = advance_events(*f.inst, motion, 0.0, kAdvances);
  advance_events(*g.inst, motion.moved(Q, zero), 0.0, kAdvances);
  const PointState q = after(random_points(x0, seed, 1), t + 0.01);
  const Relative hist =
      relative(rotate_points(Q, loads(*f.inst, q)), loads(*g.inst, moved(q, Q, zero)));
  const Relative& worst = fresh.measure >= hist.measure ? fresh : hist;
  const std::string where = &worst == &fresh ? "fresh instance"
                                             : "after " + std::to_string(kAdvances) +
                                                   " advances along the rotated motion";
  if (worst.measure > kAeroInvarianceLimit)
    return Outcome::fail("rel. error " + sci(worst.measure) + " > limit " +
                         sci(kAeroInvarianceLimit) +
                         " of f(Q x, Q v, Q a) against Q f, " + where +
                         ", at the load on " + point_name(worst.at))
        .with(worst.measure, kAeroInvarianceLimit);
  return Outcome::pass("max rel. error " + sci(worst.measure) + " (limit " +
                       sci(kAeroInvarianceLimit) +
                       ") of f(Q x, Q v, Q a) against Q f(x, v, a), Q 2.5 rad, fresh and "
                       "after " +
                       std::to_string(kAdvances) + " advances")
      .with(worst.measure, kAeroInvarianceLimit);
}

Outcome check_aero_jacobian(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_fixture(e);
  Instance& m = *f.inst;
  if (!has_aero_jacobian(m)) return Outcome::skip("no aero_jacobian hook");
  const Eigen::VectorXd x0 = reference_points(m);
  const Eigen::Index n3 = x0.size();
  const bool approx = (m.flags() & ALULA_FLAG_APPROXIMATE_JACOBIAN) != 0;
  struct Worst {
    double measure = -1.0;
    Eigen::Index row = 0, col = 0;
    double J = 0.0, D = 0.0;
    std::string where;
  } worst;
  long declared = 0;
  for (int stage = 0; stage < 2; ++stage) {
    // Fresh, then after advances (the wake frozen between them: no advance below).
    double t = kTime;
    if (stage == 1) t = advance_events(m, PointMotion(x0, seed), 0.0, kAdvances) + 0.01;
    const PointState p = after(random_points(x0, seed, stage), t);
    const Eigen::MatrixXd Jxv = aero_jacobian(m, p, 1.0, 0.0);
    const Eigen::MatrixXd Ja = aero_jacobian(m, p, 0.0, 1.0);
    Eigen::MatrixXd J(n3, 3 * n3), D(n3, 3 * n3);
    J << Jxv, Ja.rightCols(n3);
    for (Eigen::Index k = 0; k < J.size(); ++k)
      if (J.data()[k] != 0.0) ++declared;
    if (!J.allFinite())
      return Outcome::fail(
          "aero_jacobian wrote a non-finite entry" +
          std::string(stage == 0 ? " (fresh instance)" : " (after advances)"));
    if (approx) continue;
    for (Eigen::Index c = 0; c < 3 * n3; ++c) {
      auto at = [&](double h) {
        PointState s = p;
        (c < n3 ? s.x : c < 2 * n3 ? s.v : s.a)[c % n3] += h;
        return loads(m, s);
      };
      D.col(c) = (at(kStep) - at(-kStep)) / (2.0 * kStep);
    }
    const double S = std::max(J.cwiseAbs().maxCoeff(), D.cwiseAbs().maxCoeff());
    if (!(S > 0.0)) continue;
    Eigen::Index r = 0, c = 0;
    const double worst_here = (J - D).cwiseAbs().maxCoeff(&r, &c) / S;
    if (worst_here > worst.measure) {
      worst = {worst_here,
               r,
               c,
               J(r, c),
               D(r, c),
               stage == 0 ? "fresh instance"
                          : "after " + std::to_string(kAdvances) + " advances"};
    }
  }
  if (approx)
    return Outcome::skip("declares APPROXIMATE_JACOBIAN (" + std::to_string(declared) +
                         " non-zero entries written, all finite)");
  auto col_name = [&](Eigen::Index c) {
    static const char* kinds[] = {"position", "velocity", "acceleration"};
    static const char* xyz[] = {"x", "y", "z"};
    const Eigen::Index k = c % n3;
    return "point " + std::to_string(k / 3) + " " + kinds[c / n3] + " " + xyz[k % 3];
  };
  if (worst.measure > kJacobianLimit)
    return Outcome::fail("rel. error " + sci(worst.measure) + " > limit " +
                         sci(kJacobianLimit) + " at row " + std::to_string(worst.row) +
                         " (load on " + point_name(worst.row) + "), col " +
                         std::to_string(worst.col) + " (" + col_name(worst.col) +
                         "): aero_jacobian " + exact(worst.J) + ", central difference " +
                         exact(worst.D) + " (" + worst.where + ")")
        .with(worst.measure, kJacobianLimit);
  return Outcome::pass("max rel. error " + sci(std::max(0.0, worst.measure)) +
                       " (limit " + sci(kJacobianLimit) +
                       ") against central differences in x, v and a, fresh and after " +
                       std::to_string(kAdvances) + " advances (wake frozen)")
      .with(std::max(0.0, worst.measure), kJacobianLimit);
}

Outcome check_next_event(const TypeEntry& e, std::uint64_t) {
  Fixture f = make_fixture(e);
  Instance& m = *f.inst;
  if (!has_next_event(m)) return Outcome::skip("no next_event hook (no events)");
  constexpr int kEvents = 20;
  std::vector<double> times;
  double t = 0.0;
  for (int k = 0; k < kEvents; ++k) {
    const double te = next_event(m, t);
    if (te == HUGE_VAL) break;
    if (!(te > t) || !std::isfinite(te))
      return Outcome::fail("next_event(" + exact(t) + ") returned " + exact(te) +
                           ": not a finite time strictly after t");
    times.push_back(te);
    t = te;
  }
  // Between two events the next one is the later of them.
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    const double mid = 0.5 * (times[k] + times[k + 1]);
    const double te = next_event(m, mid);
    if (te != times[k + 1])
      return Outcome::fail("next_event(" + exact(mid) + ") returned " + exact(te) +
                           ", but the sequence from 0 has " + exact(times[k + 1]) +
                           " as the first event after it");
  }
  if (times.empty()) return Outcome::pass("no events after t = 0 (HUGE_VAL)");
  return Outcome::pass(std::to_string(times.size()) +
                       " events strictly increasing from t = 0 (first " +
                       sci(times.front()) + " s, last " + sci(times.back()) +
                       " s); midpoints give the next event");
}

Outcome check_aero_coupling(const TypeEntry& e, std::uint64_t seed) {
  Fixture f = make_coupling_fixture(e);
  Instance& c = *f.inst;
  // The coupling's Jacobian chains the model's exactly (aero_coupling README), so it
  // matches differences when the model's is exact; otherwise only its finiteness and
  // the virtual-work identity are judged.
  // The model's own Jacobian is judged by aero_jacobian; the coupling's exactness only
  // when that one passes, so a wrong model Jacobian fails one check, not two.
  const bool exact_model =
      has_aero_jacobian(*f.aero_model) &&
      (f.aero_model->flags() & ALULA_FLAG_APPROXIMATE_JACOBIAN) == 0 &&
      check_aero_jacobian(e, seed).status == Status::Pass;
  double worst = 0.0, worst_power = 0.0;
  for (int s = 0; s < kRandomStates; ++s) {
    const Probe p = random_probe(c, seed, s);
    const Eigen::VectorXd r = residual(c, p);
    if (!r.allFinite())
      return Outcome::fail("coupling residual not finite" + where_text(c, s, 0));
    // Virtual work: the coupling's power output equals -r . (v, w) of its node rows.
    const std::vector<double> out = output(c, p);
    double minus_rv = 0.0, size = 0.0;
    for (std::size_t n = 0; n < p.nodes.size(); ++n) {
      for (int k = 0; k < 3; ++k) {
        const double a = r[static_cast<Eigen::Index>(6 * n) + k] * p.nodes[n].v[k];
        const double b = r[static_cast<Eigen::Index>(6 * n + 3) + k] * p.nodes[n].w[k];
        minus_rv -= a + b;
        size += std::abs(a) + std::abs(b);
      }
    }
    if (out.size() >= 7 && size > 0.0)
      worst_power = std::max(worst_power, std::abs(out[6] - minus_rv) / size);
    Eigen::MatrixXd J[2], FD[2], roundoff[2];
    for (int rate = 0; rate < 2; ++rate) {
      J[rate] = jacobian(c, p, rate ? 0.0 : 1.0, rate ? 1.0 : 0.0);
      if (!J[rate].allFinite())
        return Outcome::fail("coupling Jacobian not finite" + where_text(c, s, 0));
      if (exact_model) FD[rate] = central_differences(c, p, rate != 0, &roundoff[rate]);
    }
    if (!exact_model) continue;
    const double scale = instance_scale({&J[0], &J[1], &FD[0], &FD[1]});
    for (int rate = 0; rate < 2; ++rate)
      worst = std::max(
          worst,
          compare(c, J[rate], FD[rate], kJacobianLimit, scale, &roundoff[rate]).measure);
  }
  if (worst_power > kBalanceLimit)
    return Outcome::fail("coupling power output differs from -r . (v, w) by " +
                         sci(worst_power) + " relative > limit " + sci(kBalanceLimit));
  if (exact_model && worst > kJacobianLimit)
    return Outcome::fail("aero_coupling's Jacobian with this model: rel. error " +
                         sci(worst) + " > limit " + sci(kJacobianLimit) +
                         " against central differences of its residual");
  return Outcome::pass(
      "carried by aero_coupling on 3 nodes (rigid_attachment): residual and Jacobian "
      "finite, power = -r . (v, w) to " +
      sci(worst_power) + " (limit " + sci(kBalanceLimit) + ")" +
      (exact_model ? ", Jacobian rel. error " + sci(worst) + " (limit " +
                         sci(kJacobianLimit) + ")"
                   : ", Jacobian exactness not judged (the model's aero_jacobian is "
                     "absent, approximate or fails aero_jacobian)") +
      " over " + std::to_string(kRandomStates) + " states");
}

}  // namespace alula::kernel::conformance
