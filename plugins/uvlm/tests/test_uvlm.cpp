// uvlm: the Biot-Savart kernel against closed forms (a straight segment, the far field
// of a ring), steady wings against lifting-line bounds, zero lift at zero incidence,
// Galilean invariance (prescribed and free wakes), rigid rotation, mirror symmetry,
// scaling with rho U^2, save/load, dGamma/dt along a prescribed motion and the
// Jacobian against central differences, all through the plugin's C hooks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

// The kernels are compiled into the plugin; the test builds its own copy of them.
#include "../biot_savart.cpp"  // NOLINT(bugprone-suspicious-include)
#include "../biot_savart.hpp"
#include "uvlm_fixture.hpp"

namespace {

Vector3d kernel_velocity(const uvlm::Segments& s, const Vector3d& p,
                         uvlm::Core core = uvlm::Core::vatistas) {
  uvlm::Targets t;
  t.reserve(1);
  t.push(p.data());
  uvlm::induce(core, s, t);
  return {t.ux[0], t.uy[0], t.uz[0]};
}

TEST(UvlmBiotSavart, StraightSegmentMatchesTheClosedForm) {
  uvlm::Segments s;
  s.reserve(1);
  const Vector3d a(0.1, -0.3, 0.2), b(1.3, 0.4, -0.1);
  s.push(a.data(), b.data(), 2.5, uvlm::kCutoff * (b - a).squaredNorm());
  for (const Vector3d& p : {Vector3d(0.5, 1.0, 0.3), Vector3d(-2.0, 0.1, 1.0),
                            Vector3d(3.0, -1.0, -2.0), Vector3d(0.7, 0.05, 0.25)}) {
    const Vector3d u = kernel_velocity(s, p), ref = segment_closed_form(a, b, p, 2.5);
    // Two forms of the same expression (with the cut-off's core factor K, itself
    // (1e-3 |r0| / h)^4 / 2 < 1e-9 from 1 here): round-off only.
    EXPECT_LT((u - ref).norm(), 1e-13 * ref.norm()) << p.transpose();
  }
  // On the segment's line (round-off of r1 x r2 only), and at an end point: zero, no
  // NaN.
  EXPECT_LT(kernel_velocity(s, a + 2.0 * (b - a)).norm(), 1e-12);
  EXPECT_EQ(kernel_velocity(s, b).norm(), 0.0);
}

TEST(UvlmBiotSavart, CoresAtTheCoreRadius) {
  // A long segment (2 x 1e4 m) seen from its middle at h = r_c: nearly a 2D vortex of
  // speed Gamma / (2 pi h) times K(h): Vatistas n = 2 K = 1/sqrt(2), Lamb-Oseen
  // K = 1 - 1/e. The finite length changes the 2D value by (h / 1e4)^2 ~ 1e-10.
  const double rc = 0.1, gamma = 3.0;
  uvlm::Segments s;
  s.reserve(1);
  const Vector3d a(-1e4, 0, 0), b(1e4, 0, 0);
  s.push(a.data(), b.data(), gamma, rc * rc);
  const double u2d = gamma / (2.0 * M_PI * rc);
  EXPECT_NEAR(kernel_velocity(s, Vector3d(0, rc, 0)).norm() / u2d, 1.0 / std::sqrt(2.0),
              1e-8);
  EXPECT_NEAR(kernel_velocity(s, Vector3d(0, rc, 0), uvlm::Core::lamb_oseen).norm() / u2d,
              1.0 - std::exp(-1.0), 1e-8);
}

TEST(UvlmBiotSavart, RingFarFieldIsADipole) {
  // A square ring of side 0.2 m (area A) with Gamma = 1.5 in the x-y plane: far away
  // u = (3 (m . e) e - m) / (4 pi R^3), m = Gamma A n. Relative error O((s / R)^2):
  // at R = 40 m, (0.2 / 40)^2 = 2.5e-5; checked to 1e-4.
  uvlm::Segments s;
  s.reserve(4);
  const double h = 0.1, gamma = 1.5;
  const Vector3d c[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  for (int k = 0; k < 4; ++k) s.push(c[k].data(), c[(k + 1) % 4].data(), gamma, 0.0);
  const Vector3d m = gamma * (2 * h) * (2 * h) * Vector3d::UnitZ();  // counter-clockwise
  for (const Vector3d& dir : {Vector3d(0, 0, 1), Vector3d(1, 0, 0), Vector3d(1, 2, -2)}) {
    const Vector3d e = dir.normalized(), p = 40.0 * e;
    const Vector3d ref = (3.0 * m.dot(e) * e - m) / (4.0 * M_PI * std::pow(40.0, 3));
    EXPECT_LT((kernel_velocity(s, p) - ref).norm(), 1e-4 * ref.norm()) << dir.transpose();
  }
}

// The explicit rate kernel (velocity_and_rate_at) against the dual-number reference
// (velocity_and_rate_at_dual): random segments and targets with random rates of every
// datum, per segment and summed, both cores; plus segments of zero length (the limit
// branch), targets within 1e-3 .. 1e-12 of a segment's length off its line, and on it.
struct RateCase {
  uvlm::Segments s, r;
  Vector3d p, pd;
};

// u, u_dot of the explicit kernel and of the reference for the segments in c.
void both_rates(uvlm::Core core, const RateCase& c, Vector3d& u, Vector3d& ud,
                Vector3d& u_ref, Vector3d& ud_ref) {
  u.setZero();
  ud.setZero();
  uvlm::velocity_and_rate_at(core, c.s, c.r, c.p.data(), c.pd.data(), u.data(),
                             ud.data());
  if (core == uvlm::Core::vatistas)
    uvlm::velocity_and_rate_at_dual<uvlm::Core::vatistas>(
        c.s, c.r, c.p.data(), c.pd.data(), u_ref.data(), ud_ref.data());
  else
    uvlm::velocity_and_rate_at_dual<uvlm::Core::lamb_oseen>(
        c.s, c.r, c.p.data(), c.pd.data(), u_ref.data(), ud_ref.data());
}

// A deterministic pseudo-random number in [-1, 1) (a 64-bit LCG, so the cases do not
// depend on the standard library's distributions).
struct Lcg {
  unsigned long long x = 0x9E3779B97F4A7C15ull;
  double operator()() {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(x >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
  Vector3d v() {
    const double a = (*this)(), b = (*this)(), c = (*this)();
    return {a, b, c};
  }
};

TEST(UvlmBiotSavart, ExplicitRateKernelMatchesTheDualReference) {
  Lcg rnd;
  const int n = 400;
  // Segment k of kind k % 4: 0 generic, 1 zero length (a == b, moving ends), 2 a
  // target near the line (set below per target), 3 generic with zero rates of the ends.
  RateCase all;
  all.s.reserve(n);
  all.r.reserve(n);
  for (int k = 0; k < n; ++k) {
    const Vector3d a = rnd.v(), b = k % 4 == 1 ? a : Vector3d(a + 0.5 * rnd.v());
    const Vector3d ad = k % 4 == 3 ? Vector3d::Zero() : Vector3d(3.0 * rnd.v()),
                   bd = k % 4 == 3 ? Vector3d::Zero() : Vector3d(3.0 * rnd.v());
    const double l2 = (b - a).squaredNorm() + 0.01;  // a core for zero-length ones too
    const double c2 = (0.5 + 0.5 * rnd()) * (k % 8 < 4 ? uvlm::kCutoff : 0.05) * l2;
    all.s.push(a.data(), b.data(), 1.0 + rnd(), c2);
    all.r.push(ad.data(), bd.data(), 2.0 * rnd(), 0.1 * rnd() * c2);
  }
  // Round-off only: the two evaluate the same formulas, in a different order within
  // the derivative terms (the dual's product rule against the written-out one) and with
  // different FMA contraction, so each term differs by a few ulps of itself. The scale
  // is the sum of the magnitudes of the per-segment contributions (what the round-off
  // is relative to; a sum of cancelling contributions may be much smaller than it):
  // 1e-12 of it is ~1e4 ulps, measured 2e-16.
  double worst = 0.0, worst_cond = 0.0, worst_sum = 0.0;
  for (uvlm::Core core : {uvlm::Core::vatistas, uvlm::Core::lamb_oseen}) {
    for (int t = 0; t < 40; ++t) {
      all.p = 1.5 * rnd.v();
      all.pd = 2.0 * rnd.v();
      double scale_u = 0.0, scale_ud = 0.0;
      // Per segment (and its scale for the sum).
      for (int k = 0; k < n; ++k) {
        RateCase one;
        one.s.reserve(1);
        one.r.reserve(1);
        const std::size_t i = static_cast<std::size_t>(k);
        const double a[3] = {all.s.ax[i], all.s.ay[i], all.s.az[i]},
                     b[3] = {all.s.bx[i], all.s.by[i], all.s.bz[i]};
        const double ad[3] = {all.r.ax[i], all.r.ay[i], all.r.az[i]},
                     bd[3] = {all.r.bx[i], all.r.by[i], all.r.bz[i]};
        one.s.push(a, b, all.s.gamma[i], all.s.core2[i]);
        one.r.push(ad, bd, all.r.gamma[i], all.r.core2[i]);
        one.p = all.p;
        one.pd = all.pd;
        if (k % 4 == 2) {
          // Off the line by eps |r0| at a random station (also beyond the ends), or on
          // it (eps = 0): in the cut-off's core, where the formula has its largest
          // cancellation.
          const Vector3d A(a[0], a[1], a[2]), B(b[0], b[1], b[2]);
          const Vector3d r0 = B - A, perp = r0.cross(rnd.v()).normalized();
          const double eps = t % 5 == 4 ? 0.0 : std::pow(10.0, -3.0 * (1 + t % 4));
          one.p = A + (0.5 + rnd()) * r0 + eps * r0.norm() * perp;
        }
        Vector3d u, ud, ur, udr;
        both_rates(core, one, u, ud, ur, udr);
        ASSERT_TRUE(ud.allFinite() && udr.allFinite()) << "segment " << k;
        const double su = ur.norm(), sud = udr.norm();
        // Near the line r1 x r2 is a difference of nearly equal products: its round-off,
        // ~1e-16 |r1| |r2|, is the fraction 1e-16 cond of it, cond = |r1| |r2| /
        // |r1 x r2| (1e12 at 1e-12 of the length off the line, infinite on it), and the
        // rate's terms (c', e', the core factor's rate) inherit it: u agrees bit for bit,
        // u_dot by 3e-15 cond at most (measured). Allowed 3e-14 cond on top of the 1e-12
        // of a well-conditioned segment (measured 1.1e-13); on the line (cond infinite)
        // only finiteness is checked.
        const Vector3d r1 = one.p - Vector3d(a[0], a[1], a[2]),
                       r2 = one.p - Vector3d(b[0], b[1], b[2]);
        const double cross = r1.cross(r2).norm();
        // (A segment of zero length has r1 = r2: its rate is the limit formula, not
        // this cross product, and well conditioned.)
        const double cond = k % 4 == 1    ? 1.0
                            : cross > 0.0 ? r1.norm() * r2.norm() / cross
                                          : 1e300;
        const double rel = 1e-12 + 3e-14 * cond;
        EXPECT_LE((u - ur).norm(), rel * su) << "segment " << k << " target " << t;
        EXPECT_LE((ud - udr).norm(), rel * sud) << "segment " << k << " target " << t;
        if (sud > 0.0) {
          if (cond < 100.0)
            worst = std::max(worst, (ud - udr).norm() / sud);
          else
            worst_cond = std::max(worst_cond, (ud - udr).norm() / sud / cond);
        }
        if (k % 4 != 2) {
          scale_u += su;
          scale_ud += sud;
        }
      }
      // All segments but the near-line ones (whose target is their own) at once: the
      // vector loop's reduction against the serial sum.
      RateCase sum;
      sum.s.reserve(n);
      sum.r.reserve(n);
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        if (i % 4 == 2) continue;
        const double a[3] = {all.s.ax[i], all.s.ay[i], all.s.az[i]},
                     b[3] = {all.s.bx[i], all.s.by[i], all.s.bz[i]};
        const double ad[3] = {all.r.ax[i], all.r.ay[i], all.r.az[i]},
                     bd[3] = {all.r.bx[i], all.r.by[i], all.r.bz[i]};
        sum.s.push(a, b, all.s.gamma[i], all.s.core2[i]);
        sum.r.push(ad, bd, all.r.gamma[i], all.r.core2[i]);
      }
      sum.p = all.p;
      sum.pd = all.pd;
      Vector3d u, ud, ur, udr;
      both_rates(core, sum, u, ud, ur, udr);
      EXPECT_LE((u - ur).norm(), 1e-12 * scale_u) << "target " << t;
      EXPECT_LE((ud - udr).norm(), 1e-12 * scale_ud) << "target " << t;
      worst_sum = std::max(worst_sum, (ud - udr).norm() / scale_ud);
    }
  }
  std::printf(
      "worst relative difference of the rate: a segment %.3g (well conditioned), %.3g "
      "cond (near the line); the sums %.3g\n",
      worst, worst_cond, worst_sum);
}

TEST(UvlmBiotSavart, ZeroLengthSegmentRateIsTheGrowingElementLimit) {
  // A segment born at zero length (a == b) with end rates ad, bd: its velocity at time
  // eps is that of the segment a + eps ad -> b + eps bd (core2 + eps core2'), so
  // u(eps) / eps -> u_dot as eps -> 0 (u(0) = 0). A forward difference, independent of
  // the limit formula both kernels use: error O(eps) relative, 1e-6 at eps = 1e-7.
  const Vector3d a(0.2, -0.1, 0.3), ad(1.0, 0.5, -0.2), bd(-0.5, 2.0, 0.7);
  const Vector3d p(1.0, 0.7, -0.4), pd(0.0, 0.0, 0.0);
  for (uvlm::Core core : {uvlm::Core::vatistas, uvlm::Core::lamb_oseen}) {
    const double c2 = 0.3 * 0.3;
    RateCase c;
    c.s.reserve(1);
    c.r.reserve(1);
    c.s.push(a.data(), a.data(), 1.7, c2);
    c.r.push(ad.data(), bd.data(), 0.0, 0.0);
    c.p = p;
    c.pd = pd;
    Vector3d u, ud, ur, udr;
    both_rates(core, c, u, ud, ur, udr);
    EXPECT_EQ(u.norm(), 0.0);
    const double eps = 1e-7;
    uvlm::Segments g;
    g.reserve(1);
    const Vector3d ae = a + eps * ad, be = a + eps * bd;
    g.push(ae.data(), be.data(), 1.7, c2);
    const Vector3d fd = kernel_velocity(g, p, core) / eps;
    EXPECT_LT((ud - fd).norm(), 1e-5 * fd.norm())
        << ud.transpose() << " / " << fd.transpose();
  }
}

// ------------------------------------------------------------------ steady wings

// Runs a wing at rest in U along x to a steady state with a prescribed wake (n_steps
// advances of U dt = c / 2, so the wake is n_steps / 2 chords long) and returns the
// outputs at the last event.
Vec steady(Aero& w, double dt, int n_steps) {
  const Vec x = w.reference(), zero(x.size(), 0.0);
  for (int k = 0; k <= n_steps; ++k) w.advance(k * dt, x, zero);
  w.loads(n_steps * dt, x, zero, zero);
  return w.outputs();
}

TEST(UvlmSteady, LiftSlopeBelowLiftingLineAndRisingWithAspectRatio) {
  const double alpha = 5.0 * M_PI / 180.0;
  double previous = 0.0;
  for (double A : {4.0, 8.0, 20.0}) {
    Aero w(R"("surfaces": [)" + rectangle(1.0, A, 4, 16, alpha) +
           R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 80)");
    const Vec o = steady(w, 0.05, 80);  // 40 chords of wake
    const double slope = o[kCL] / alpha;
    const double lifting_line = 2.0 * M_PI * A / (A + 2.0);
    const double helmbold = 2.0 * M_PI * A / (2.0 + std::sqrt(A * A + 4.0));
    std::printf("A = %g: CL_alpha = %.4f /rad, lifting line %.4f, Helmbold %.4f\n", A,
                slope, lifting_line, helmbold);
    EXPECT_LT(slope, lifting_line);
    // Helmbold's formula is within a few percent of lifting-surface results for
    // rectangular wings; a 4 x 16 lattice is within 5% of it.
    EXPECT_NEAR(slope / helmbold, 1.0, 0.05);
    EXPECT_GT(slope, previous);
    previous = slope;
    // The pressure jump p_u - p_l is negative on every panel of the lifting wing
    // (n points up, the suction side is the upper one).
    const Vec dp = w.cell_field(1);
    for (std::size_t p = 0; p < 64; ++p) EXPECT_LT(dp[p], 0.0) << "panel " << p;
  }
  EXPECT_GT(previous / (2.0 * M_PI), 0.8);
}

TEST(UvlmSteady, ZeroLiftAtZeroIncidence) {
  Aero w(R"("surfaces": [)" + rectangle(1.0, 6.0, 4, 8, 0.0) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 20)");
  const Vec o = steady(w, 0.05, 20);
  // A flat plate in its own plane: zero right-hand side, Gamma = 0 exactly.
  EXPECT_EQ(o[kCirculation], 0.0);
  EXPECT_LT(std::abs(o[kLift]) + std::abs(o[kDrag]) + std::abs(o[kSide]), 1e-12);
}

// ------------------------------------------------------------------ the wake's end

// wake_fade_rows F: the oldest F rings of a full wake of M rows carry their circulation
// times w(k) = (1 + cos(pi s)) / 2, s = (k - (M - 1 - F)) / (F + 1), before they are
// dropped. In a steady state every ring was shed with the same circulation, so the
// drawn ring circulations (the weighted ones) divided by the newest ring's are w(k).
// 100 steps of a 20-row wake: the rings were shed after 60 steps of a full-length wake,
// when the trailing-edge circulation had settled to 1e-9 of itself (measured
// differences of 1e-11).
TEST(UvlmWake, FadedEndWeighsTheOldestRingsByAHalfCosine) {
  const int rows = 20, fade = 6, ns = 4;
  Aero w(R"("surfaces": [)" + rectangle(1.0, 4.0, 2, ns, 0.1) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 20, )"
         R"("wake_fade_rows": 6)");
  steady(w, 0.05, 100);
  const Vec g = w.cell_field(kCellGamma);
  const std::size_t panels = 2 * ns;
  ASSERT_EQ(g.size(), panels + static_cast<std::size_t>(rows * ns));
  for (int k = 1; k < rows; ++k) {
    const double s = static_cast<double>(k - (rows - 1 - fade)) / (fade + 1);
    const double weight = k <= rows - 1 - fade ? 1.0 : 0.5 * (1.0 + std::cos(M_PI * s));
    for (int j = 0; j < ns; ++j) {
      const double ring = g[panels + static_cast<std::size_t>(k * ns + j)];
      const double newest = g[panels + static_cast<std::size_t>(ns + j)];
      EXPECT_NEAR(ring / newest, weight, 1e-9) << "ring " << k << " column " << j;
    }
  }
}

// The faded wake is, to first order in its influence, a mixture of wakes truncated
// between M - F and M rows with the positive weights w(k) - w(k + 1): its steady lift
// lies between theirs. The lift grows with the wake's length here (the end's starting
// vortex induces a downwash that fades with distance), so fading must not give more
// lift than keeping the F rings whole, nor less than dropping them.
TEST(UvlmWake, FadedEndLiesBetweenTheTruncatedWakes) {
  auto lift = [](int rows, int fade) {
    Aero w(R"("surfaces": [)" + rectangle(1.0, 4.0, 2, 4, 0.1) +
           R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": )" +
           std::to_string(rows) + R"(, "wake_fade_rows": )" + std::to_string(fade));
    return steady(w, 0.05, 60)[kLift];
  };
  const double shorter = lift(6, 0), faded = lift(10, 4), whole = lift(10, 0);
  std::printf("lift: 6 rows %.6f N, 10 rows fading the last 4 %.6f N, 10 rows %.6f N\n",
              shorter, faded, whole);
  EXPECT_LT(shorter, whole);
  EXPECT_GT(faded, shorter);
  EXPECT_LT(faded, whole);
}

// ------------------------------------------------------------------ invariances

// Galilean invariance: the wing at rest in a stream U against the same wing flying at
// -U through still air (points x0 - U t, velocities -U), at every event and between
// events. Both see the same relative geometry and velocities; the wake of the flying
// wing stays in place (prescribed: u = U_inf = 0) or moves with its own induced
// velocity only (free), so the two wakes are the same relative to the wing. Only
// round-off separates them: positions differ by U t ~ 10 m on a 1 m wing, so a relative
// 1e-9 of the largest load bounds it (measured ~1e-12).
void galilean(const std::string& wake) {
  const std::string surf = R"("surfaces": [)" +
                           rectangle(1.0, 4.0, 3, 6, 0.1, R"(, "dihedral_deg": 5)") +
                           R"(], "dt": 0.05, "wake_rows": 30, "core_radius": 0.02, )"
                           R"("reference_speed": 10, "wake": ")" +
                           wake + "\"";
  Aero rest(surf + R"(, "free_stream": [10, 0, 1])");
  Aero fly(surf);
  const Vec x0 = rest.reference(), zero(x0.size(), 0.0);
  Vec xf = x0, vf = x0;
  const Vector3d U(10, 0, 1);
  auto flying = [&](double t) {
    for (std::size_t q = 0; q < x0.size() / 3; ++q)
      for (int c = 0; c < 3; ++c) {
        xf[3 * q + c] = x0[3 * q + c] - U[c] * t;
        vf[3 * q + c] = -U[c];
      }
  };
  for (int k = 0; k <= 12; ++k) {
    const double t = 0.05 * k;
    flying(t);
    const Vec fr = rest.loads(t, x0, zero, zero), ff = fly.loads(t, xf, vf, zero);
    EXPECT_LT(max_abs_diff(fr, ff), 1e-9 * max_abs(fr)) << wake << " event " << k;
    rest.advance(t, x0, zero);
    fly.advance(t, xf, vf);
    const double tm = t + 0.02;  // between events
    flying(tm);
    const Vec gr = rest.loads(tm, x0, zero, zero), gf = fly.loads(tm, xf, vf, zero);
    EXPECT_LT(max_abs_diff(gr, gf), 1e-9 * max_abs(gr)) << wake << " after " << k;
  }
}

TEST(UvlmInvariance, GalileanPrescribedWake) {
  galilean("prescribed");
}
TEST(UvlmInvariance, GalileanFreeWake) {
  galilean("free");
}

TEST(UvlmInvariance, RigidRotationRotatesTheLoads) {
  // The whole problem (points, velocities, free stream) turned by Q: loads turn by Q.
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d U(8, 1, 0.5), QU = Q * U;
  const std::string surf = R"("surfaces": [)" + rectangle(1.0, 3.0, 3, 5, 0.08) +
                           R"(], "dt": 0.05, "wake_rows": 20, "wake": "free", )"
                           R"("core_radius": 0.02, "free_stream": )";
  Aero a(surf + "[" + num(U[0]) + ", " + num(U[1]) + ", " + num(U[2]) + "]");
  Aero b(surf + "[" + num(QU[0]) + ", " + num(QU[1]) + ", " + num(QU[2]) + "]");
  const Vec x = a.reference();
  const std::size_t n = x.size() / 3;
  // A heaving, rolling motion of the points so velocities and accelerations matter.
  auto motion = [&](double t, Vec& xa, Vec& va, Vec& aa, Vec& xb, Vec& vb, Vec& ab) {
    for (std::size_t q = 0; q < n; ++q) {
      const Vector3d p(x[3 * q], x[3 * q + 1], x[3 * q + 2]);
      const double w = 6.0, h = 0.1 * std::sin(w * t) * (1.0 + 0.2 * p.y());
      const Vector3d X = p + Vector3d(0, 0, h);
      const Vector3d V(0, 0, 0.1 * w * std::cos(w * t) * (1.0 + 0.2 * p.y()));
      const Vector3d A(0, 0, -0.1 * w * w * std::sin(w * t) * (1.0 + 0.2 * p.y()));
      for (int c = 0; c < 3; ++c) {
        xa[3 * q + c] = X[c];
        va[3 * q + c] = V[c];
        aa[3 * q + c] = A[c];
        xb[3 * q + c] = (Q * X)[c];
        vb[3 * q + c] = (Q * V)[c];
        ab[3 * q + c] = (Q * A)[c];
      }
    }
  };
  Vec xa(3 * n), va(3 * n), aa(3 * n), xb(3 * n), vb(3 * n), ab(3 * n);
  for (int k = 0; k <= 8; ++k) {
    const double t = 0.05 * k + 0.01;
    motion(t, xa, va, aa, xb, vb, ab);
    a.advance(t, xa, va);
    b.advance(t, xb, vb);
    motion(t + 0.03, xa, va, aa, xb, vb, ab);
    const Vec fa = a.loads(t + 0.03, xa, va, aa), fb = b.loads(t + 0.03, xb, vb, ab);
    Vec qfa(3 * n);
    for (std::size_t q = 0; q < n; ++q) {
      const Vector3d r = Q * Vector3d(fa[3 * q], fa[3 * q + 1], fa[3 * q + 2]);
      for (int c = 0; c < 3; ++c) qfa[3 * q + c] = r[c];
    }
    // Round-off of the rotated arithmetic: 1e-10 of the largest load.
    EXPECT_LT(max_abs_diff(qfa, fb), 1e-10 * max_abs(fa)) << "step " << k;
  }
}

TEST(UvlmInvariance, HalfWingWithSymmetryPlaneEqualsFullWing) {
  // Full wing over y in [-2, 2] (8 spanwise panels) against its half over [0, 2]
  // (4 panels) with the plane y = 0: the same stations, the image supplies the other
  // half. Free wake, so the images act on the wake too. Forces: x, z of the half are
  // half those of the full wing; CL (reference area = the modelled area) equal.
  const std::string common =
      R"("free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 15, "wake": "free", )"
      R"("core_radius": 0.02, "reference_chord": 1)";
  Aero full(R"("surfaces": [)" + rectangle(1.0, 4.0, 3, 8, 0.1) + "], " + common);
  Aero half(R"("surfaces": [)" +
            rectangle(1.0, 2.0, 3, 4, 0.1, R"(, "centered": false)") +
            R"(], "symmetry": "y", )" + common);
  const Vec xf = full.reference(), xh = half.reference();
  const Vec zf(xf.size(), 0.0), zh(xh.size(), 0.0);
  for (int k = 0; k <= 10; ++k) {
    full.advance(0.05 * k, xf, zf);
    half.advance(0.05 * k, xh, zh);
    const double t = 0.05 * k + 0.025;
    const Vector3d Ff = total(full.loads(t, xf, zf, zf)),
                   Fh = total(half.loads(t, xh, zh, zh));
    // Round-off: the image sums in another order (1e-10 of the lift).
    EXPECT_NEAR(2.0 * Fh.x(), Ff.x(), 1e-10 * Ff.norm()) << k;
    EXPECT_NEAR(2.0 * Fh.z(), Ff.z(), 1e-10 * Ff.norm()) << k;
    EXPECT_NEAR(Ff.y(), 0.0, 1e-10 * Ff.norm()) << k;
    EXPECT_NEAR(half.outputs()[kCL], full.outputs()[kCL], 1e-10) << k;
  }
}

TEST(UvlmInvariance, LoadsScaleWithRhoUSquared) {
  // rho x 2, U x 3 and dt / 3 (the same wake geometry at every event): every load
  // x 18 at the corresponding times, also with a heaving motion whose time runs 3 x
  // faster (velocities x 3, accelerations x 9).
  auto make = [&](double rho, double U, double dt) {
    return R"("surfaces": [)" + rectangle(1.0, 3.0, 3, 5, 0.1) + R"(], "density": )" +
           num(rho) + R"(, "free_stream": [)" + num(U) + R"(, 0, 0], "dt": )" + num(dt) +
           R"(, "wake_rows": 20, "wake": "free", "core_radius": 0.02)";
  };
  Aero a(make(1.2, 10.0, 0.06)), b(make(2.4, 30.0, 0.02));
  const Vec x = a.reference();
  const std::size_t n = x.size() / 3;
  auto motion = [&](double s, double speed, Vec& X, Vec& V, Vec& A) {
    // s: time of wing a; wing b at s / speed moves the same: x(s), v speed, a speed^2.
    for (std::size_t q = 0; q < n; ++q) {
      X[3 * q] = x[3 * q];
      X[3 * q + 1] = x[3 * q + 1];
      X[3 * q + 2] = x[3 * q + 2] + 0.05 * std::sin(5.0 * s);
      V[3 * q] = V[3 * q + 1] = A[3 * q] = A[3 * q + 1] = 0.0;
      V[3 * q + 2] = speed * 0.25 * std::cos(5.0 * s);
      A[3 * q + 2] = -speed * speed * 1.25 * std::sin(5.0 * s);
    }
  };
  Vec X(3 * n), V(3 * n), A(3 * n);
  for (int k = 0; k <= 10; ++k) {
    const double s = 0.06 * k;
    motion(s, 1.0, X, V, A);
    a.advance(s, X, V);
    const Vec fa0 = a.loads(s, X, V, A);
    motion(s, 3.0, X, V, A);
    b.advance(s / 3.0, X, V);
    const Vec fb0 = b.loads(s / 3.0, X, V, A);
    Vec fa18 = fa0;
    for (double& f : fa18) f *= 18.0;
    // Round-off only: 1e-10 of the largest load.
    EXPECT_LT(max_abs_diff(fa18, fb0), 1e-10 * max_abs(fa18)) << k;
  }
}

// ------------------------------------------------------------------ state

TEST(UvlmState, SaveLoadRoundTripAndSideEffectFreeEvaluations) {
  Aero w(R"("surfaces": [)" + rectangle(1.0, 3.0, 2, 4, 0.1) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 6, "wake": "free",
            "core_radius": 0.02, "core_growth_viscosity": 1e-3)");
  const Vec x = w.reference(), zero(x.size(), 0.0);
  for (int k = 0; k < 4; ++k) w.advance(0.05 * k, x, zero);
  const auto saved = w.save();
  const Vec f0 = w.loads(0.17, x, zero, zero);
  // Evaluations change nothing that is saved.
  w.jacobian(0.17, x, zero, zero, 1.0, 30.0);
  EXPECT_EQ(w.save(), saved);
  // Advance on (past the truncation at 6 rows), then restore: bit-identical state and
  // loads.
  for (int k = 4; k < 12; ++k) w.advance(0.05 * k, x, zero);
  EXPECT_EQ(w.outputs()[kWakeRows], 6.0);
  EXPECT_NE(w.save(), saved);
  w.load(saved);
  EXPECT_EQ(w.save(), saved);
  const Vec f1 = w.loads(0.17, x, zero, zero);
  EXPECT_EQ(std::memcmp(f0.data(), f1.data(), f0.size() * sizeof(double)), 0);
}

TEST(UvlmState, EventTimesAreMultiplesOfDt) {
  Aero w(R"("surfaces": [)" + rectangle(1.0, 3.0, 2, 4, 0.1) +
         R"(], "steps_per_cycle": 40, "frequency": 2.5)");
  // dt = 1 / (2.5 * 40) = 0.01 s; from an event time itself the next one (no sliver).
  EXPECT_DOUBLE_EQ(w.next_event(0.0), 0.01);
  EXPECT_DOUBLE_EQ(w.next_event(0.03), 0.04);
  EXPECT_DOUBLE_EQ(w.next_event(3 * 0.01), 0.04);  // 0.03 rounded below: still 0.04
  EXPECT_DOUBLE_EQ(w.next_event(0.0349), 0.04);
  EXPECT_DOUBLE_EQ(w.next_event(1234.5671), 1234.57);
  // 0.29 / 0.01 = 28.999999999999996 in floating point: the 1e-9 keeps 0.29 an event
  // time (next 0.30), not a sliver step to 0.29 itself.
  EXPECT_DOUBLE_EQ(w.next_event(0.29), 0.30);
}

TEST(UvlmState, RefusesBadParameters) {
  auto message = [](const std::string& params) {
    try {
      Aero w(params);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(R"("surfaces": [{"type": "rectangle", "chord": 1, "span": 2, "nc": 2,
      "ns": 2}, {"type": "rectangle", "chord": -1, "span": 2, "nc": 2, "ns": 2}],
      "dt": 0.1)")
                .find("surfaces[1].chord"),
            std::string::npos);
  EXPECT_NE(message(R"("surfaces": [{"type": "rectangle", "chord": 1, "span": 2,
      "ns": 2}], "dt": 0.1)")
                .find("surfaces[0]: missing field 'nc'"),
            std::string::npos);
  EXPECT_NE(message(R"("surfaces": [)" + rectangle(1, 2, 2, 2, 0) + "]").find("'dt'"),
            std::string::npos);
  // The fade must leave at least one ring whole-weighted or dropped: F < wake_rows.
  EXPECT_NE(message(R"("surfaces": [)" + rectangle(1, 2, 2, 2, 0) +
                    R"(], "dt": 0.1, "wake_rows": 5, "wake_fade_rows": 5)")
                .find("wake_fade_rows: must be below wake_rows (5)"),
            std::string::npos);
  EXPECT_NE(message(R"("surfaces": [)" + rectangle(1, 2, 2, 2, 0) +
                    R"(], "dt": 0.1, "inflow_radii": [0.5, 0.2])")
                .find("inflow_radii"),
            std::string::npos);
  EXPECT_NE(
      message(R"("surfaces": [)" + rectangle(1, 2, 2, 2, 0) +
              R"(], "dt": 0.1, "inflow_radii": [0.1, 0.2], "inflow_bisector": [0, 0, 1])")
          .find("inflow_bisector"),
      std::string::npos);
}

// ------------------------------------------------------------------ rates, Jacobian

TEST(UvlmRates, CirculationRateMatchesDifferencesAlongTheMotion) {
  // A pitching and heaving wing between two events (wake frozen in between, rows
  // moving with their velocities): the circulation rate from the forward-mode solve
  // against the central difference of the circulation along the same trajectory
  // (x(t), v(t) exact), Richardson-extrapolated from the steps 2e-4 s and 1e-4 s.
  Aero w(R"("surfaces": [)" + rectangle(1.0, 3.0, 3, 5, 0.05) +
         R"j(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 20, "wake": "free",
            "core_radius": 0.02, "core_growth_viscosity": 1e-3, "free_stream_scale":
            "1 + 0.3 * sin(4 * t)")j");
  const Vec x0 = w.reference();
  const std::size_t n = x0.size() / 3;
  const double om = 8.0;
  Vec X(3 * n), V(3 * n), A(3 * n);
  // pitch th(t) about y through x = 0.25, heave h(t)
  auto motion = [&](double t) { pitch_heave(x0, om, t, X, V, A); };
  for (int k = 0; k <= 6; ++k) {
    motion(0.05 * k);
    w.advance(0.05 * k, X, V);
  }
  for (double t : {0.31, 0.335}) {
    auto gamma_at = [&](double s) {
      motion(s);
      w.loads(s, X, V, A);
      return w.outputs()[kCirculation];
    };
    // Richardson on the central differences at h and h / 2 (error O(h^4)).
    const double h = 2e-4;
    const double d1 = (gamma_at(t + h) - gamma_at(t - h)) / (2.0 * h);
    const double d2 = (gamma_at(t + h / 2) - gamma_at(t - h / 2)) / h;
    const double fd = (4.0 * d2 - d1) / 3.0;
    motion(t);
    w.loads(t, X, V, A);
    const double rate = w.outputs()[kCirculationRate];
    std::printf("t = %g: dGamma/dt %.10g, differences %.10g %.10g, extrapolated %.10g\n",
                t, rate, d1, d2, fd);
    // Measured agreement ~1e-10 relative; the extrapolation error is ~1e-11.
    EXPECT_NEAR(rate, fd, 1e-8 * std::abs(fd));
  }
}

TEST(UvlmJacobian, FullAgainstCentralDifferencesOfTheLoads) {
  Aero w(R"("surfaces": [)" + rectangle(1.0, 2.0, 2, 3, 0.1) +
         R"(], "free_stream": [10, 0, 0], "dt": 0.05, "wake_rows": 10, "wake": "free",
            "core_radius": 0.05)");
  const Vec x0 = w.reference();
  const std::size_t n = x0.size() / 3;
  Vec x = x0, v(3 * n), a(3 * n);
  for (std::size_t i = 0; i < 3 * n; ++i) {
    v[i] = 0.3 * std::sin(1.0 + i);
    a[i] = 2.0 * std::cos(2.0 + i);
  }
  for (int k = 0; k <= 5; ++k) w.advance(0.05 * k, x, v);
  const double t = 0.27, alpha = 1.0, beta = 40.0;
  const Eigen::MatrixXd J = w.jacobian(t, x, v, a, alpha, beta);
  // Independent central differences with other steps (x: 1e-5 m, v: 1e-2 m/s, a:
  // 1 m/s^2): truncation in x ~ (1e-5)^2 relative; v and a exact (quadratic, linear).
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * n, 6 * n);
  auto diff = [&](Vec& y, std::size_t k, double h) {
    const double y0 = y[k];
    y[k] = y0 + h;
    const Vec fp = w.loads(t, x, v, a);
    y[k] = y0 - h;
    const Vec fm = w.loads(t, x, v, a);
    y[k] = y0;
    Eigen::VectorXd d(3 * n);
    for (std::size_t r = 0; r < 3 * n; ++r) d[r] = (fp[r] - fm[r]) / (2 * h);
    return d;
  };
  for (std::size_t k = 0; k < 3 * n; ++k) {
    D.col(k) = alpha * diff(x, k, 1e-5);
    D.col(3 * n + k) = alpha * diff(v, k, 1e-2) + beta * diff(a, k, 1.0);
  }
  const double scale = D.cwiseAbs().maxCoeff();
  EXPECT_LT((J - D).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // The added-mass block alone is the beta part: the same instance in "added_mass"
  // mode writes exactly the dF/da columns (checked against D with alpha = 0).
}

}  // namespace

namespace {

TEST(UvlmJacobian, AddedMassIsTheAccelerationDifferences) {
  // jacobian "added_mass" writes beta dF/da from the lattice's LU (no loads
  // evaluation): against central differences of the loads in a (F is linear in a, so
  // they are exact but for round-off: h = 1 m/s^2, |F| ~ 1e2 N, error ~1e-14 of the
  // block), on a deformed, moving half wing with a symmetry plane and a free wake, and
  // on two surfaces (a wing and a tail, each solving with the other) with a prescribed
  // wake. Nothing in the x columns.
  const std::string half = R"("surfaces": [)" +
                           rectangle(1.0, 2.0, 3, 4, 0.1, R"(, "centered": false)") +
                           R"(], "symmetry": "y", "free_stream": [10, 0, 0], "dt": 0.05,
      "wake_rows": 10, "wake": "free", "core_radius": 0.05, "jacobian": "added_mass")";
  const std::string two =
      R"("surfaces": [)" + rectangle(1.0, 3.0, 2, 3, 0.08) + ", " +
      rectangle(0.5, 1.0, 2, 2, 0.0, R"(, "origin": [2.5, 0, 0.3])") +
      R"(], "free_stream": [10, 0, 1], "dt": 0.05, "wake_rows": 10, "jacobian": "added_mass")";
  for (const std::string& params : {half, two}) {
    Aero w(params);
    const Vec x0 = w.reference();
    const std::size_t n = x0.size() / 3;
    Vec x = x0, v(3 * n), a(3 * n);
    for (std::size_t i = 0; i < 3 * n; ++i) {
      x[i] += 0.02 * std::sin(3.0 + 1.7 * i);  // a deformed lattice: normals vary
      v[i] = 0.3 * std::sin(1.0 + i);
      a[i] = 2.0 * std::cos(2.0 + i);
    }
    for (int k = 0; k <= 5; ++k) w.advance(0.05 * k, x, v);
    const double t = 0.27, alpha = 0.7, beta = 40.0;
    const Eigen::MatrixXd J = w.jacobian(t, x, v, a, alpha, beta);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * n, 6 * n);
    for (std::size_t k = 0; k < 3 * n; ++k) {
      const double a0 = a[k];
      a[k] = a0 + 1.0;
      const Vec fp = w.loads(t, x, v, a);
      a[k] = a0 - 1.0;
      const Vec fm = w.loads(t, x, v, a);
      a[k] = a0;
      for (std::size_t r = 0; r < 3 * n; ++r)
        D(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(3 * n + k)) =
            beta * (fp[r] - fm[r]) / 2.0;
    }
    const double scale = D.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.0);
    const double err = (J - D).cwiseAbs().maxCoeff();
    std::printf("added mass: %zu points, max |J - D| / max |D| = %.3g\n", n, err / scale);
    EXPECT_LT(err, 1e-12 * scale);  // measured 2e-14
    EXPECT_EQ(J.leftCols(static_cast<Eigen::Index>(3 * n)).cwiseAbs().maxCoeff(), 0.0);
  }
}

}  // namespace
