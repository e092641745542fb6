// beam3: unstressed references (straight, curved), exact strain states (stretch,
// twist, bending) against the section law, rigid-body modes, rigid motions and
// objectivity, work conjugacy (also at zero relative rotation), the curvature formula,
// inertia, damping rates, section properties, the section-law contract and parameter
// refusals.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <string>

#include "../beam3_kinematics.hpp"
#include "../beam3_section.hpp"
#include "alula/autodiff.hpp"
#include "alula/rotation.hpp"
#include "model_fixture.hpp"
#include "plugin_checks.hpp"

namespace {

// A diagonal matrix section (EA, GA2, GA3, GJ, EI2, EI3) keeps the analytic values
// readable; the circle and rectangle instances check the section formulas.
const char* kConfig = R"({
  "alula": 1,
  "nodes": [
    {"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [0.5, 0, 0]},
    {"label": "c", "position": [1, 0, 0]},
    {"label": "p", "position": [1, 0, 0], "orientation": {"axis": [1, 2, 3], "angle": 0.7}},
    {"label": "q", "position": [0.70710678118654752, 0.70710678118654752, 0.1]},
    {"label": "r", "position": [0, 1, 0.2], "orientation": {"axis": [0, 1, 0], "angle": 2.5}}
  ],
  "contributions": [
    {"type": "beam3", "label": "straight", "nodes": ["a", "b", "c"], "section": "matrix",
     "stiffness": [100, 0, 0, 0, 0, 0,  0, 50, 0, 0, 0, 0,  0, 0, 40, 0, 0, 0,
                   0, 0, 0, 3, 0, 0,  0, 0, 0, 0, 2, 0,  0, 0, 0, 0, 0, 5]},
    {"type": "beam3", "label": "damped", "nodes": ["a", "b", "c"], "section": "matrix",
     "stiffness": [100, 0, 0, 0, 0, 0,  0, 50, 0, 0, 0, 0,  0, 0, 40, 0, 0, 0,
                   0, 0, 0, 3, 0, 0,  0, 0, 0, 0, 2, 0,  0, 0, 0, 0, 0, 5],
     "damping_time": 0.02},
    {"type": "beam3", "label": "offset", "nodes": ["a", "b", "c"], "section": "matrix",
     "stiffness": [100, 0, 0, 0, 0, 0,  0, 50, 0, 0, 0, 0,  0, 0, 40, 0, 0, 0,
                   0, 0, 0, 3, 0, 0,  0, 0, 0, 0, 2, 0,  0, 0, 0, 0, 0, 5],
     "offset": [0.1, 0]},
    {"type": "beam3", "label": "circle", "nodes": ["a", "b", "c"], "section": "circle",
     "diameter": 0.0015, "young_modulus": 2.2e11, "shear_modulus": 5e9, "density": 1600},
    {"type": "beam3", "label": "rib", "nodes": ["a", "b", "c"], "section": "rectangle",
     "width": 0.00508, "thickness": 0.00254, "young_modulus": 2.2e11,
     "shear_modulus": 5e9, "density": 1600, "mass": "lumped"},
    {"type": "beam3", "label": "curved", "nodes": ["p", "q", "r"], "section": "rectangle",
     "width": 0.05, "thickness": 0.02, "young_modulus": 7e4, "shear_modulus": 3e4,
     "orientation": [0.3, 0.2, 1], "offset": [0.004, -0.003], "damping_time": 0.01,
     "density": 900},
    {"type": "beam3", "label": "curved_lumped", "nodes": ["p", "q", "r"],
     "section": "circle", "diameter": 0.04, "young_modulus": 7e4, "shear_modulus": 3e4,
     "damping": [1, 0.1, 0, 0, 0, 0,  0.1, 1, 0, 0, 0, 0,  0, 0, 1, 0, 0, 0,
                 0, 0, 0, 0.01, 0, 0,  0, 0, 0, 0, 0.02, 0,  0, 0, 0, 0, 0, 0.03],
     "density": 900, "mass": "lumped", "mass_offset": [0.01, -0.02]}
  ],
  "analysis": {"type": "check"}
})";

ModelFixture fixture() {
  return ModelFixture({"beam3"}, kConfig);
}

// The outputs at the midpoint: section forces (N, Q2, Q3), moments (T, M2, M3),
// strains (Gamma, K).
struct Section {
  Vector3d n, m;
  Eigen::Matrix<double, 6, 1> eps;
};
Section section(ModelFixture& f, const std::string& label, const InstanceEvalInput& in) {
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  double v[12];
  alula_message msg{};
  EXPECT_EQ(inst.vt().output(inst.self, &ev, v, &msg), ALULA_OK) << msg.text;
  Section s;
  s.n = Vector3d(v[0], v[1], v[2]);
  s.m = Vector3d(v[3], v[4], v[5]);
  for (int i = 0; i < 6; ++i) s.eps[i] = v[6 + i];
  return s;
}

struct Energies {
  double kinetic = 0.0, potential = 0.0;
};
Energies energy(ModelFixture& f, const std::string& label, const InstanceEvalInput& in) {
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula::kernel::Instance& inst = f.instance(label);
  Energies e;
  alula_message msg{};
  EXPECT_EQ(inst.vt().energy(inst.self, &ev, &e.kinetic, &e.potential, &msg), ALULA_OK)
      << msg.text;
  return e;
}

// A generic strained, moving state: a common rotation beyond pi, relative rotations of
// the nodes up to ~0.5 rad, stretched and bent, with velocities and rates.
void set_generic(InstanceEvalInput& in) {
  const Matrix3d Q = rot(Vector3d(2.9, -1.7, 1.2));  // 3.58 rad
  const Vector3d rel[3] = {Vector3d(0.3, -0.2, 0.25), Vector3d(-0.1, 0.15, 0.05),
                           Vector3d(0.2, 0.3, -0.35)};
  const Vector3d du[3] = {Vector3d(0.02, -0.03, 0.01), Vector3d(-0.01, 0.04, 0.03),
                          Vector3d(0.05, 0.01, -0.02)};
  for (std::size_t n = 0; n < 3; ++n) {
    auto& s = in.nodes[n];
    x_of(s) = Q * (x_of(s) + du[n]) + Vector3d(0.3, -0.2, 0.1);
    R_of(s) = Q * rot(rel[n]) * R_of(s);
    const double k = 1.0 + 0.5 * static_cast<double>(n);
    v_of(s) = Vector3d(0.4, 1.1, -0.6) * k;
    w_of(s) = Vector3d(-1.2, 0.3, 1.1) / k;
    a_of(s) = Vector3d(1.5, -0.3, 0.8) * k;
    wd_of(s) = Vector3d(0.7, 2.4, -1.9) / k;
  }
}

// Nodes of the straight element (along x, length 1) placed on the exact state
// x(s) = pos(s), R(s) = rot(s) at s = 0, 1/2, 1.
template <class P, class Q>
void place(InstanceEvalInput& in, P pos, Q orient) {
  for (std::size_t n = 0; n < 3; ++n) {
    const double s = 0.5 * static_cast<double>(n);
    x_of(in.nodes[n]) = pos(s);
    R_of(in.nodes[n]) = orient(s);
  }
}

double max_abs(const VectorXd& v) {
  return v.cwiseAbs().maxCoeff();
}

}  // namespace

// (1) The reference is unstressed, straight (psi = 0) and curved/twisted alike (the
// reference strains are subtracted; the curved element's nodes also have reference
// orientations unrelated to the section triads). Only rounding remains: 1e-14 of the
// stiffness scale (EA = 100 N here; 7e4 * 1e-3 = 70 N for the curved element).
TEST(Beam3, ReferenceIsUnstressed) {
  ModelFixture f = fixture();
  for (const char* label : {"straight", "offset", "circle", "rib"}) {
    SCOPED_TRACE(label);
    EXPECT_LE(max_abs(f.residual(label, f.input(label))), 1e-14 * 100.0);
  }
  for (const char* label : {"curved", "curved_lumped"}) {
    SCOPED_TRACE(label);
    const InstanceEvalInput in = f.input(label);
    EXPECT_LE(max_abs(f.residual(label, in)), 1e-14 * 70.0);
    EXPECT_LE(section(f, label, in).eps.cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LE(energy(f, label, in).potential, 1e-28);  // (1e-15 strain)^2 * 70 N
  }
}

// (2a) A uniform stretch (1 + e) with the rotations unchanged: Gamma = (e, 0, 0)
// exactly, N = EA e; the end nodes supply -+N e1 and the middle node nothing (2-point
// Gauss integrates the linear dN exactly). Rounding only: 1e-13.
TEST(Beam3, UniformStretchGivesEAe) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("straight");
  const double e = 0.013;
  place(
      in, [&](double s) { return Vector3d((1 + e) * s, 0, 0); },
      [](double) { return Matrix3d::Identity(); });
  const Section sc = section(f, "straight", in);
  EXPECT_NEAR(sc.eps[0], e, 1e-15);
  EXPECT_NEAR(sc.n[0], 100.0 * e, 1e-13);
  EXPECT_LE(sc.n.tail<2>().norm() + sc.m.norm(), 1e-13);
  const VectorXd r = f.residual("straight", in);
  VectorXd want = VectorXd::Zero(18);
  want[0] = -100.0 * e;
  want[12] = 100.0 * e;
  EXPECT_LE(max_abs(r - want), 1e-13);
  // W = 1/2 EA e^2 L.
  EXPECT_NEAR(energy(f, "straight", in).potential, 0.5 * 100.0 * e * e, 1e-15);
}

// (2b) A uniform twist: R(s) = exp(k s e1): psi = k (s - 1/2) e1 is linear and
// parallel to its derivative, so K = (k, 0, 0) exactly and Gamma = 0; T = GJ k and the
// end nodes supply the moments -+T e1. Rounding: 1e-13.
TEST(Beam3, UniformTwistGivesGJk) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("straight");
  const double k = 0.8;
  place(
      in, [](double s) { return Vector3d(s, 0, 0); },
      [&](double s) { return rot(Vector3d(k * s, 0, 0)); });
  const Section sc = section(f, "straight", in);
  EXPECT_NEAR(sc.eps[3], k, 1e-15);
  EXPECT_NEAR(sc.m[0], 3.0 * k, 1e-13);
  EXPECT_LE(sc.n.norm() + sc.m.tail<2>().norm(), 1e-13);
  const VectorXd r = f.residual("straight", in);
  VectorXd want = VectorXd::Zero(18);
  want[3] = -3.0 * k;
  want[15] = 3.0 * k;
  EXPECT_LE(max_abs(r - want), 1e-13);
}

// (2c) Bending to a circle of radius rho about e3 (nodes on the circle, rotations
// turning with the tangent): K = (0, 0, 1/rho) exactly, M3 = EI3 / rho. At the
// midpoint the chord direction x'(0) = (x3 - x1)/2 is the tangent by symmetry, so the
// transverse shear is zero; the axial strain is that of the parabola through three
// points of the arc, Gamma1 = sin(h)/h - 1 (h = L / (2 rho)), O(h^2) and not zero.
TEST(Beam3, ConstantCurvatureGivesEIkappa) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("straight");
  const double rho = 4.0, h = 0.5 / rho;
  place(
      in,
      [&](double s) {
        return Vector3d(rho * std::sin(s / rho), rho * (1 - std::cos(s / rho)), 0);
      },
      [&](double s) { return rot(Vector3d(0, 0, s / rho)); });
  const Section sc = section(f, "straight", in);
  EXPECT_NEAR(sc.eps[5], 1.0 / rho, 1e-15);
  EXPECT_NEAR(sc.m[2], 5.0 / rho, 1e-14);
  EXPECT_LE(std::abs(sc.n[1]) + std::abs(sc.n[2]), 1e-13);
  EXPECT_LE(std::abs(sc.m[0]) + std::abs(sc.m[1]), 1e-14);
  EXPECT_NEAR(sc.eps[0], std::sin(h) / h - 1.0, 1e-15);
  // Out of plane: the same about e2 gives M2 = EI2 / rho (signs: bending towards -z
  // is a positive rotation about y).
  place(
      in,
      [&](double s) {
        return Vector3d(rho * std::sin(s / rho), 0, -rho * (1 - std::cos(s / rho)));
      },
      [&](double s) { return rot(Vector3d(0, s / rho, 0)); });
  const Section s2 = section(f, "straight", in);
  EXPECT_NEAR(s2.eps[4], 1.0 / rho, 1e-15);
  EXPECT_NEAR(s2.m[1], 2.0 / rho, 1e-14);
}

// (2d) The offset reference line: with the elastic centre at d = (0, 0.1, 0), pure
// bending about e3 of the node line stretches the centre line by -d2 K3, so
// N = -EA d2 K3 and M3 = (EI3 + EA d2^2) K3 (parallel axes); the transform directly.
TEST(Beam3, OffsetTransform) {
  const beam3::Mat6 C = beam3::diagonal_stiffness(100, 50, 40, 3, 2, 5);
  const beam3::Mat6 Cr = beam3::offset_transform(C, 0.1, 0.0);
  beam3::Vec6 eps = beam3::Vec6::Zero();
  eps[5] = 0.25;
  const beam3::Vec6 s = Cr * eps;
  EXPECT_NEAR(s[0], -100 * 0.1 * 0.25, 1e-14);
  EXPECT_NEAR(s[5], (5 + 100 * 0.01) * 0.25, 1e-14);
  EXPECT_LE((Cr - Cr.transpose()).cwiseAbs().maxCoeff(), 0.0);
  // The same through the element: uniform twist-free bending about e3.
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("offset");
  const double rho = 4.0;
  place(
      in,
      [&](double s) {
        return Vector3d(rho * std::sin(s / rho), rho * (1 - std::cos(s / rho)), 0);
      },
      [&](double s) { return rot(Vector3d(0, 0, s / rho)); });
  const Section sc = section(f, "offset", in);
  const double g1 = sc.eps[0];  // the parabola's own axial strain (2c)
  EXPECT_NEAR(sc.n[0], 100 * (g1 - 0.1 / rho), 1e-13);
  EXPECT_NEAR(sc.m[2], -0.1 * 100 * (g1 - 0.1 / rho) + 5 / rho, 1e-13);
}

// (2e) Rigid-body modes: the tangent stiffness at the (unstressed) reference is
// symmetric positive semi-definite with exactly six zero eigenvalues (3 translations,
// 3 rotations); the other twelve are well above them. Zero to 1e-12 of the largest
// eigenvalue (rounding of a matrix with entries ~ 1e3).
TEST(Beam3, SixRigidBodyModes) {
  ModelFixture f = fixture();
  for (const char* label : {"straight", "curved"}) {
    SCOPED_TRACE(label);
    const MatrixXd J = f.jacobian(label, f.input(label), 1.0, 0.0);
    MatrixXd K(18, 18);
    for (int r = 0; r < 18; ++r)
      for (int c = 0; c < 18; ++c) K(r, c) = J(r, 12 * (c / 6) + c % 6);
    EXPECT_LE((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (K + K.transpose()));
    const VectorXd ev = es.eigenvalues();
    const double big = ev.cwiseAbs().maxCoeff();
    for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(ev[i]), 1e-12 * big) << ev.transpose();
    EXPECT_GT(ev[6], 1e-8 * big) << ev.transpose();
  }
}

// (3) Rigid motions: the reference turned 3.58 rad and shifted stays unstressed
// (rounding, as in (1)); from a strained, moving state the residual turns with a
// superposed rotation (plugin_checks: 1e-12 relative) and forces and moments balance
// without inertia (rounding: 1e-13 of the largest entry).
TEST(Beam3, RigidMotionAndObjectivity) {
  ModelFixture f = fixture();
  const Matrix3d Q = rot(Vector3d(2.9, -1.7, 1.2));
  for (const char* label : {"straight", "curved", "curved_lumped"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    for (auto& s : in.nodes) {
      x_of(s) = Q * x_of(s) + Vector3d(1, -2, 3);
      R_of(s) = Q * R_of(s);
    }
    EXPECT_LE(max_abs(f.residual(label, in)), 1e-13 * 100.0);
    InstanceEvalInput g = f.input(label);
    set_generic(g);
    expect_objective(f, label, g);
  }
  for (const char* label : {"straight", "damped", "offset"}) {
    InstanceEvalInput g = f.input(label);
    set_generic(g);
    const VectorXd r = f.residual(label, g);
    Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
    for (int n = 0; n < 3; ++n) {
      F += r.segment<3>(6 * n);
      M += r.segment<3>(6 * n + 3) + Vector3d(x_of(g.nodes[static_cast<std::size_t>(n)]))
                                         .cross(Vector3d(r.segment<3>(6 * n)));
    }
    EXPECT_LE(F.norm() + M.norm(), 1e-13 * max_abs(r)) << label;
  }
}

// The internal forces are the gradient of the strain energy with respect to positions
// and spatial virtual rotations (at rest, no inertia or damping), also where the
// relative rotations psi are exactly zero (the stretched straight beam: the gradient
// of log at the identity). Central differences of W with h = 1e-6: truncation
// h^2 |W'''| ~ 1e-10 and round-off eps W / h ~ 1e-11, against forces ~ 1: 1e-8.
TEST(Beam3, ForcesAreTheEnergyGradient) {
  ModelFixture f = fixture();
  InstanceEvalInput stretched = f.input("straight");
  place(
      stretched, [](double s) { return Vector3d(1.01 * s, 0.02 * s * s, 0); },
      [](double) { return Matrix3d::Identity(); });
  InstanceEvalInput generic = f.input("curved");
  set_generic(generic);
  for (auto& s : generic.nodes) {
    v_of(s).setZero();
    w_of(s).setZero();
    a_of(s).setZero();
    wd_of(s).setZero();
  }
  const std::pair<const char*, InstanceEvalInput*> cases[] = {{"straight", &stretched},
                                                              {"curved", &generic}};
  for (const auto& c_ : cases) {
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one.
    const char* const label = c_.first;
    const InstanceEvalInput* const in = c_.second;
    SCOPED_TRACE(label);
    const VectorXd r = f.residual(label, *in);
    const double h = 1e-6;
    for (std::size_t n = 0; n < 3; ++n)
      for (int c = 0; c < 6; ++c) {
        auto W = [&](double s) {
          InstanceEvalInput p = *in;
          if (c < 3)
            x_of(p.nodes[n])[c] += s;
          else
            R_of(p.nodes[n]) = rot(s * Vector3d::Unit(c - 3)) * R_of(p.nodes[n]);
          return energy(f, label, p).potential;
        };
        EXPECT_NEAR(r[static_cast<int>(6 * n) + c], (W(h) - W(-h)) / (2 * h), 1e-8)
            << "node " << n << " dof " << c;
      }
  }
}

// The Jacobian (the SDK's AD of residual_t, nested over the inner Dual<18>) against
// central differences (plugin_checks: 1e-7 of the largest entry), at generic states
// with inertia (consistent, lumped with a mass offset) and damping, and at the
// straight reference, where psi = 0 exactly.
TEST(Beam3, JacobianMatchesCentralDifferences) {
  ModelFixture f = fixture();
  for (const char* label : {"straight", "damped", "circle", "rib"}) {
    SCOPED_TRACE(label);
    expect_jacobian_matches(f, label, f.input(label));
  }
  for (const char* label : {"straight", "damped", "curved", "curved_lumped"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    expect_jacobian_matches(f, label, in);
  }
}

// Exact, not merely consistent with differences: Richardson-extrapolated central
// differences (h = 1e-3 and 5e-4) have truncation ~h^4 |F^(5)| ~ 1e-12 and round-off
// ~eps |F| / h ~ 1e-13 of the entries, so agreement to 1e-9 of the largest entry would
// expose any missing term 100x smaller than the plain check's 1e-7 can.
TEST(Beam3, JacobianIsExactToRichardsonDifferences) {
  ModelFixture f = fixture();
  for (const char* label : {"damped", "curved", "curved_lumped"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    set_generic(in);
    for (bool rates : {false, true}) {
      const MatrixXd J = f.jacobian(label, in, rates ? 0.0 : 1.0, rates ? 1.0 : 0.0);
      const MatrixXd D1 = central_differences(f, label, in, rates, 1e-3);
      const MatrixXd D2 = central_differences(f, label, in, rates, 5e-4);
      const MatrixXd D = (4.0 * D2 - D1) / 3.0;
      const double scale = J.cwiseAbs().maxCoeff();
      EXPECT_LE((J - D).cwiseAbs().maxCoeff(), 1e-9 * scale) << (rates ? "rates" : "y");
    }
  }
}

// (4) The curvature: Lambda^T dLambda/dxi = [k x] with k = Gamma_R(psi) psi', against
// central differences of Lambda(xi) = Lambda_r exp(psi(xi)) at large relative
// rotations (|psi| ~ 1 rad). h = 1e-5: truncation h^2 |Lambda'''| / 6 ~ 1e-11,
// round-off eps / h ~ 1e-11: 1e-9.
TEST(Beam3, CurvatureIsTheRightTangentOperator) {
  beam3::Triads<double> tr;
  tr.Lr = rot(Vector3d(2.1, -0.4, 1.3));
  tr.psi = {Vector3d(0.6, -0.7, 0.4), Vector3d(0, 0, 0), Vector3d(-0.5, 0.9, 0.3)};
  for (double xi : {-0.8, -0.3, 0.0, 0.45, 1.0}) {
    const double h = 1e-5;
    const Matrix3d L = beam3::triad_at(tr, beam3::shape(xi));
    const Matrix3d dL = (beam3::triad_at(tr, beam3::shape(xi + h)) -
                         beam3::triad_at(tr, beam3::shape(xi - h))) /
                        (2 * h);
    const Matrix3d S = L.transpose() * dL;
    EXPECT_LE((S + S.transpose()).cwiseAbs().maxCoeff(), 1e-9);  // skew
    Vector3d psi, dpsi;
    beam3::interpolate(tr, beam3::shape(xi), psi, dpsi);
    const Vector3d k = beam3::curvature_per_xi(psi, dpsi);
    EXPECT_LE((alula::so3::unskew(S) - k).cwiseAbs().maxCoeff(), 1e-9) << xi;
    // The left operator would be wrong here (psi and psi' are not parallel), except at
    // xi = 0 where psi = 0 and both are the identity.
    if (xi != 0.0) {
      EXPECT_GT((alula::so3::tangent(psi) * dpsi - k).norm(), 1e-3);
    }
  }
}

// (5) Inertia: a rigid translational acceleration a gives the total force m a with
// m = rho A L for both mass schemes, and the consistent matrix of the straight element
// is the textbook rho A L / 30 [[4, 2, -1], [2, 16, 2], [-1, 2, 4]] (4-point Gauss is
// exact for N_a N_b on a straight line). Rounding only: 1e-12 relative.
TEST(Beam3, InertiaOfTranslation) {
  ModelFixture f = fixture();
  const Vector3d acc(0.3, -1.2, 2.0);
  const double pi = std::numbers::pi;
  const double m_circle = 1600 * pi * 0.0015 * 0.0015 / 4;  // L = 1
  const double m_rib = 1600 * 0.00508 * 0.00254;
  for (const auto& [label, m] :
       {std::pair{"circle", m_circle}, std::pair{"rib", m_rib}}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    for (auto& s : in.nodes) a_of(s) = acc;
    const VectorXd r = f.residual(label, in);
    const Vector3d F = r.segment<3>(0) + r.segment<3>(6) + r.segment<3>(12);
    EXPECT_LE((F - m * acc).norm(), 1e-12 * m * acc.norm());
    EXPECT_LE(r.segment<3>(3).norm() + r.segment<3>(9).norm() + r.segment<3>(15).norm(),
              1e-12 * m * acc.norm());
    alula::kernel::Instance& inst = f.instance(label);
    const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
    double mass = 0, first[3], J[9];
    alula_message msg{};
    ASSERT_EQ(inst.vt().mass(inst.self, &ev, &mass, first, J, &msg), ALULA_OK);
    EXPECT_NEAR(mass, m, 1e-12 * m);
    EXPECT_NEAR(first[0], 0.5 * m, 1e-12 * m);  // centre at x = L/2
  }
  // Consistent matrix, column by column: acceleration at one node only.
  const double M[3][3] = {{4, 2, -1}, {2, 16, 2}, {-1, 2, 4}};
  for (std::size_t c = 0; c < 3; ++c) {
    InstanceEvalInput in = f.input("circle");
    a_of(in.nodes[c]) = acc;
    const VectorXd r = f.residual("circle", in);
    for (int a = 0; a < 3; ++a)
      EXPECT_LE((r.segment<3>(6 * a) - m_circle / 30 * M[a][c] * acc).norm(),
                1e-12 * m_circle * acc.norm());
  }
  // Lumped: the tributary masses (1/6, 2/3, 1/6) m.
  InstanceEvalInput in = f.input("rib");
  a_of(in.nodes[1]) = acc;
  EXPECT_LE((f.residual("rib", in).segment<3>(6) - 2.0 / 3.0 * m_rib * acc).norm(),
            1e-12 * m_rib * acc.norm());
  // Kinetic energy of a rigid translation: 1/2 m |v|^2.
  InstanceEvalInput mv = f.input("circle");
  for (auto& s : mv.nodes) v_of(s) = acc;
  EXPECT_NEAR(energy(f, "circle", mv).kinetic, 0.5 * m_circle * acc.squaredNorm(),
              1e-12 * m_circle);
}

// (6) Damping: the viscous stress is damping_time C eps_dot with eps_dot = B (v, w) the
// rate of the strains along the motion x + t v, exp(t w) R: the section forces of the
// damped element minus the elastic ones, against central differences of the strains
// (h = 1e-6; error ~ h^2 |eps'''| + eps / h ~ 1e-10 of eps_dot ~ 1: 1e-8).
TEST(Beam3, DampingUsesTheStrainRate) {
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("damped");
  set_generic(in);
  auto strains_at = [&](double t) {
    InstanceEvalInput p = in;
    for (auto& s : p.nodes) {
      x_of(s) += t * Vector3d(v_of(s));
      R_of(s) = rot(t * Vector3d(w_of(s))) * R_of(s);
    }
    return section(f, "damped", p).eps;
  };
  const double h = 1e-6;
  const Eigen::Matrix<double, 6, 1> rate = (strains_at(h) - strains_at(-h)) / (2 * h);
  const Section damped = section(f, "damped", in), elastic = section(f, "straight", in);
  const double C[6] = {100, 50, 40, 3, 2, 5};
  for (int i = 0; i < 6; ++i) {
    const double viscous =
        i < 3 ? damped.n[i] - elastic.n[i] : damped.m[i - 3] - elastic.m[i - 3];
    EXPECT_NEAR(viscous / (0.02 * C[i]), rate[i], 1e-8) << i;
  }
  EXPECT_GT(rate.norm(), 0.1);
  // A rigid velocity field (v = u + W x, w = W) gives no viscous force.
  InstanceEvalInput rig = f.input("damped");
  set_generic(rig);
  for (auto& s : rig.nodes) {
    w_of(s) = Vector3d(0.4, -1.3, 0.8);
    v_of(s) = Vector3d(1, 2, 3) + Vector3d(w_of(s)).cross(Vector3d(x_of(s)));
    a_of(s).setZero();
    wd_of(s).setZero();
  }
  EXPECT_LE(max_abs(f.residual("damped", rig) - f.residual("straight", rig)),
            1e-13 * max_abs(f.residual("straight", rig)));
}

// Section formulas: the seed's spar (circle d = 1.5 mm) and rib (rectangle 5.08 mm
// wide along e2, 2.54 mm thick along e3), E = 220 GPa, G = 5 GPa; the torsion constant
// of a square, 0.1406 a^4 by the series (Roark), within the formula's 0.5 %.
TEST(Beam3, SectionProperties) {
  const double pi = std::numbers::pi, d = 0.0015;
  const beam3::Mat6 Cc = beam3::circle_stiffness(d, 2.2e11, 5e9, 6.0 / 7.0);
  EXPECT_NEAR(Cc(0, 0), 2.2e11 * pi * d * d / 4, 1e-6);
  EXPECT_NEAR(Cc(1, 1), 6.0 / 7.0 * 5e9 * pi * d * d / 4, 1e-6);
  EXPECT_NEAR(Cc(3, 3), 5e9 * pi * std::pow(d, 4) / 32, 1e-12);
  EXPECT_NEAR(Cc(4, 4), 2.2e11 * pi * std::pow(d, 4) / 64, 1e-12);
  const double b = 0.00508, t = 0.00254;
  const beam3::Mat6 Cr = beam3::rectangle_stiffness(b, t, 2.2e11, 5e9, 5.0 / 6.0);
  EXPECT_NEAR(Cr(4, 4), 2.2e11 * b * t * t * t / 12, 1e-9);  // about e2: thin way
  EXPECT_NEAR(Cr(5, 5), 2.2e11 * t * b * b * b / 12, 1e-9);
  // b/t = 2: series value 0.229 b t^3 (Roark: beta = 0.229 for a/b = 2).
  EXPECT_NEAR(Cr(3, 3) / (5e9 * b * t * t * t), 0.229, 0.005 * 0.229);
  EXPECT_NEAR(beam3::rectangle_torsion_constant(1.0, 1.0), 0.1406, 0.005 * 0.1406);
  // Through the element: the spar's axial stiffness.
  ModelFixture f = fixture();
  InstanceEvalInput in = f.input("circle");
  place(
      in, [](double s) { return Vector3d(1.001 * s, 0, 0); },
      [](double) { return Matrix3d::Identity(); });
  EXPECT_NEAR(section(f, "circle", in).n[0], 1e-3 * Cc(0, 0), 1e-9 * Cc(0, 0));
}

// (7) Refusals, each with its message.
TEST(Beam3, RefusesBadParameters) {
  auto refused = [](const std::string& params, const std::string& what,
                    const char* nodes = R"(["a", "b", "c"])") {
    try {
      ModelFixture({"beam3"}, std::string(R"({"alula": 1,
        "nodes": [{"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [0.5, 0, 0]},
                  {"label": "c", "position": [1, 0, 0]}, {"label": "d", "position": [-3, 0, 0]}],
        "contributions": [{"type": "beam3", "nodes": )") +
                                  nodes + ", " + params +
                                  R"(}], "analysis": {"type": "check"}})");
      ADD_FAILURE() << params << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string mat =
      R"("section": "matrix", "stiffness": [1,0,0,0,0,0, 0,1,0,0,0,0, 0,0,1,0,0,0,
          0,0,0,1,0,0, 0,0,0,0,1,0, 0,0,0,0,0,1])";
  refused(R"("young_modulus": 1, "shear_modulus": 1)", "needs 'diameter'");
  refused(R"("diameter": 0.01, "shear_modulus": 1)", "needs 'young_modulus'");
  refused(R"("diameter": 0.01, "young_modulus": 1, "shear_modulus": 1, "width": 1)",
          "'width' does not apply");
  refused(
      R"("section": "rectangle", "width": 0.01, "young_modulus": 1, "shear_modulus": 1)",
      "needs 'thickness'");
  refused(R"("section": "matrix")", "needs 'stiffness'");
  refused(mat.substr(mat.find("\"stiffness\"")), "needs \"section\": \"matrix\"");
  refused(mat + R"(, "young_modulus": 1)", "'young_modulus' does not apply");
  refused(R"("section": "matrix", "stiffness": [1,2,0,0,0,0, 0,1,0,0,0,0, 0,0,1,0,0,0,
          0,0,0,1,0,0, 0,0,0,0,1,0, 0,0,0,0,0,1])",
          "not symmetric");
  refused(R"("section": "matrix", "stiffness": [1,2,0,0,0,0, 2,1,0,0,0,0, 0,0,1,0,0,0,
          0,0,0,1,0,0, 0,0,0,0,1,0, 0,0,0,0,0,1])",
          "not positive semi-definite");
  refused(mat + R"(, "density": 10)", "needs 'area' and 'inertia'");
  refused(
      mat + R"(, "density": 10, "area": 1, "inertia": [1, 1], "mass_offset": [0, 0.1])",
      "'mass_offset' needs mass 'lumped'");
  refused(mat + R"(, "orientation": [2, 0, 0])", "parallel to the beam tangent");
  refused(mat + R"(, "damping": [1,0,0,0,0,0, 0,1,0,0,0,0, 0,0,-1,0,0,0,
          0,0,0,1,0,0, 0,0,0,0,1,0, 0,0,0,0,0,1])",
          "'damping' is not positive semi-definite");
  refused(mat, "distinct", R"(["a", "b", "a"])");
  refused(mat, "folds back", R"(["a", "d", "c"])");
}

// The section-law contract (beam3_section.hpp) that any section law must meet, on the
// linear law with the test's diagonal section: resultants = dW/deps and tangent =
// d resultants/deps by central differences, the dual-number resultants (residual_t's
// path) equal to the double ones, and the analytic values sigma_i = C_ii eps_i,
// W = sum C_ii eps_i^2 / 2. W is quadratic, so central differences have no truncation
// error: rounding only, eps |W| / step ~ 1e-12 of the largest resultant; 1e-8 leaves
// margin.
TEST(Beam3, LinearSectionMeetsTheLawContract) {
  const double c[6] = {100, 50, 40, 3, 2, 5};
  const beam3::LinearSection law(
      beam3::diagonal_stiffness(c[0], c[1], c[2], c[3], c[4], c[5]));
  beam3::Vec6 eps;
  eps << 0.02, -0.01, 0.005, 0.3, -0.2, 0.1;
  const beam3::Vec6 s = law.resultants(eps);
  const beam3::Mat6 C = law.tangent(eps);
  double W = 0.0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(s[i], c[i] * eps[i], 1e-14 * c[i]) << "resultant " << i;
    W += 0.5 * c[i] * eps[i] * eps[i];
  }
  EXPECT_NEAR(law.energy_density(eps), W, 1e-14 * W);
  EXPECT_EQ(law.energy_density(beam3::Vec6::Zero()), 0.0);
  const double scale = s.cwiseAbs().maxCoeff(), step = 1e-4;
  for (int i = 0; i < 6; ++i) {
    beam3::Vec6 ep = eps, em = eps;
    ep[i] += step;
    em[i] -= step;
    const double dW = (law.energy_density(ep) - law.energy_density(em)) / (2 * step);
    EXPECT_NEAR(s[i], dW, 1e-8 * scale) << "resultant " << i;
    const beam3::Vec6 ds = (law.resultants(ep) - law.resultants(em)) / (2 * step);
    EXPECT_LE((C.col(i) - ds).cwiseAbs().maxCoeff(), 1e-8 * C.cwiseAbs().maxCoeff())
        << "tangent column " << i;
  }
  // The same law in dual numbers: values equal, gradient = tangent times the seed.
  using D = alula::ad::Dual<1>;
  beam3::Vec6T<D> ed;
  for (int i = 0; i < 6; ++i) {
    ed[i] = D(eps[i]);
    ed[i].grad[0] = i == 3 ? 1.0 : 0.0;
  }
  const beam3::Vec6T<D> sd = law.resultants(ed);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(sd[i].val, s[i]) << "dual resultant " << i;
    EXPECT_EQ(sd[i].grad[0], C(i, 3)) << "dual tangent " << i;
  }
}
