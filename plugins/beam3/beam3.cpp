// beam3: the geometrically exact (Simo-Reissner) three-node beam, with the objective
// interpolation of rotations of Crisfield & Jelenic (1999). README.md derives what is
// not textbook; beam3_kinematics.hpp holds the strains, beam3_section.hpp the section
// law (LinearSection: sigma = C eps, called at every site below).
//
// Residual. The internal forces are the gradient of the strain energy
//   W = sum_gp w_gp J_gp 1/2 eps^T C eps            (2-point Gauss, reduced)
// with respect to the nodal positions and spatial virtual rotations (the node rows of
// alula/abi.h), plus the Kelvin-Voigt stress Cd eps_dot, eps_dot = B (v, w), B the
// same gradient:
//   F = sum_gp w_gp J_gp B^T (C eps + Cd B (v, w)).
// B comes exactly from forward-mode AD: the positions and the rotations are seeded in
// a Dual<18> (dR = [e_k x] R for a spatial virtual rotation), the strains evaluated in
// it. Inertia: consistent translational mass and lumped rotary inertia, or lumped
// rigid bodies (alula::add_rigid_inertia). The Jacobian is exact to rounding, velocity
// columns included: material and damping parts from the same first-order pass, the
// geometric part from a nested Dual<18, Dual<9>> over the rotation columns only
// (jacobian()); residual_t, differentiated by the SDK, would give the same, 4x slower.
#include <algorithm>
#include <alula/rigid_inertia.hpp>
#include <alula/sdk.hpp>
#include <array>
#include <cmath>
#include <string>

#include "beam3_kinematics.hpp"
#include "beam3_section.hpp"

namespace beam3 {

namespace {

using alula::ad::Dual;

constexpr int kDirections = 18;  // 3 nodes x (position, spatial virtual rotation)

// A quadrature point of the reference line.
struct Point {
  Shape s;
  double wJ = 0.0;  // weight times J
  double J = 0.0;   // |dX/dxi|
  Vec6 eps0 = Vec6::Zero();
};

class Beam3 {
 public:
  static constexpr const char* doc =
      "Geometrically exact (Simo-Reissner) 3-node beam: quadratic reference line, "
      "objective interpolation of the section rotations about the middle node "
      "(Crisfield & Jelenic 1999), shear-deformable, 2-point reduced Gauss "
      "integration, reference strains subtracted (curved and twisted references are "
      "unstressed), circle, rectangle or general 6x6 section with an offset reference "
      "line, Kelvin-Voigt section damping, consistent or lumped inertia; exact "
      "Jacobian by nested forward-mode AD.";
  // Rigid invariance and objectivity always; balance without inertia (info()).
  static constexpr uint32_t flags = ALULA_FLAG_CONTINUUM;
  // A curved element (conformance nodes n5, n6, n7: the middle one 0.22 m off the
  // chord of 1.64 m) with a reference twist from the orientation, an offset rectangle,
  // damping and consistent inertia, so the harness covers every term.
  static constexpr const char* example =
      R"({"nodes": ["n5", "n6", "n7"], "section": "rectangle", "width": 0.12,
          "thickness": 0.08, "young_modulus": 2.0e4, "shear_modulus": 8.0e3,
          "orientation": [1.0, 0.5, 0.2], "offset": [0.01, -0.005],
          "damping_time": 0.01, "density": 900})";

  static void declare(alula::ParamSpec& p) {
    p.nodes("nodes", "the three nodes: end, middle, end", 3);
    p.choice("section", "circle|rectangle|matrix",
             "circle: solid circle (diameter); rectangle: width along e2, thickness "
             "along e3; matrix: general 6x6 stiffness")
        .defaults("circle");
    p.real("diameter", "m", "circle: diameter d").positive().optional();
    p.real("width", "m", "rectangle: side along the section axis e2")
        .positive()
        .optional();
    p.real("thickness", "m", "rectangle: side along the section axis e3")
        .positive()
        .optional();
    p.real("young_modulus", "Pa", "circle, rectangle: Young's modulus E")
        .positive()
        .optional();
    p.real("shear_modulus", "Pa", "circle, rectangle: shear modulus G")
        .positive()
        .optional();
    p.real(
         "shear_factor", "-",
         "circle, rectangle: Timoshenko shear factor kappa (default Cowper's at nu = 0: "
         "6/7 circle, 5/6 rectangle)")
        .positive()
        .optional();
    p.reals("stiffness", "SI",
            "matrix: 6x6 C, row by row, (N, Q2, Q3, T, M2, M3) = C (Gamma_1..3, K_1..3) "
            "about the elastic centre; symmetric positive semi-definite",
            36)
        .optional();
    p.real("area", "m^2", "matrix: section area A (for the mass)").positive().optional();
    p.reals("inertia", "m^4",
            "matrix: second moments of area [I22, I33] about e2 and e3 (for the mass)", 2)
        .min(0.0)
        .optional();
    p.vec3("orientation", "-",
           "global direction whose part across the tangent is the section axis e2; "
           "[0,0,0]: the global axis least parallel to the chord")
        .defaults({0.0, 0.0, 0.0});
    p.reals("offset", "m",
            "elastic centre in the section frame (e2, e3 components) relative to the "
            "node line",
            2)
        .defaults({0.0, 0.0});
    p.real("damping_time", "s",
           "Kelvin-Voigt section damping: stress C (eps + eta eps_dot)")
        .min(0.0)
        .defaults(0.0);
    p.reals("damping", "SI",
            "general 6x6 section damping Cd (row by row, symmetric positive "
            "semi-definite, about the elastic centre), added to damping_time C",
            36)
        .optional();
    p.real("density", "kg/m^3", "mass density rho; 0: no inertia").min(0.0).defaults(0.0);
    p.choice("mass", "consistent|lumped",
             "consistent: consistent translational mass with lumped rotary inertia; "
             "lumped: tributary rigid bodies at the nodes")
        .defaults("consistent");
    p.reals("mass_offset", "m",
            "lumped mass only: mass centre of the section (e2, e3 components) relative "
            "to the node line",
            2)
        .defaults({0.0, 0.0});
  }

  Beam3(const alula::Params& p, const alula::Host& host) {
    const auto ids = p.nodes("nodes");
    std::array<Vec3, 3> X;
    std::array<Mat3, 3> R0;
    for (std::size_t n = 0; n < 3; ++n) {
      nodes_[n] = ids[n];
      host.reference(ids[n], X[n], R0[n]);
    }
    if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2])
      throw alula::Error("the three nodes must be distinct");
    make_geometry(X, R0, p.vec3("orientation"));
    Mat6 C = Mat6::Zero();
    const SectionGeometry sg = make_section(p, C);
    const auto off = p.reals("offset");
    section_ = LinearSection(offset_transform(C, off[0], off[1]));
    // Kelvin-Voigt: the damping scales the section's stiffness at the reference.
    Cd_ = p.real("damping_time") * section_.tangent(Vec6::Zero());
    if (p.given("damping"))
      Cd_ += offset_transform(symmetric_psd_matrix(p.reals("damping"), "damping"), off[0],
                              off[1]);
    damped_ = Cd_.cwiseAbs().maxCoeff() > 0.0;
    make_inertia(p, X, sg);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes.assign(nodes_.begin(), nodes_.end());
    // VTK_POLY_LINE (4): the nodes in their order end, middle, end. (A VTK quadratic
    // edge would want end, end, middle.)
    i.cell_type = 4;
    i.flags = ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE |
              (has_mass_ ? 0u : ALULA_FLAG_BALANCED);
    i.outputs = {{"section_forces", "N", ALULA_OUTPUT_INSTANCE, 3},
                 {"section_moments", "N m", ALULA_OUTPUT_INSTANCE, 3},
                 {"strains", "-", ALULA_OUTPUT_INSTANCE, 6}};
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    std::array<Vec3T<S>, 3> x;
    std::array<Mat3T<S>, 3> R;
    Eigen::Matrix<S, kDirections, 1> rate;
    for (std::size_t n = 0; n < 3; ++n) {
      const auto& nd = e.nodes[n];
      x[n] = nd.x;
      R[n] = nd.R;
      rate.template segment<3>(6 * static_cast<int>(n)) = nd.v;
      rate.template segment<3>(6 * static_cast<int>(n) + 3) = nd.w;
    }
    using T = Dual<kDirections, S>;
    std::array<Vec3T<T>, 3> xd;
    std::array<Mat3T<T>, 3> Rd;
    seed(x, R, xd, Rd);
    const Triads<T> tr = relative_rotations(Rd, offsets_);
    const Mat6T<S> Cd = Cd_.template cast<S>();
    for (const Point& g : gauss_) {
      const Vec6T<T> eps = strain(tr, xd, g.s, g.J, g.eps0);
      Vec6T<S> ev;
      Eigen::Matrix<S, 6, kDirections> B;
      for (int i = 0; i < 6; ++i) {
        ev[i] = eps[i].val;
        B.row(i) = eps[i].grad.transpose();
      }
      Vec6T<S> sigma = section_.resultants(ev);
      if (damped_) sigma += Cd * (B * rate);
      const Eigen::Matrix<S, kDirections, 1> r = B.transpose() * sigma;
      for (int c = 0; c < kDirections; ++c) f[c] += g.wJ * r[c];
    }
    if (has_mass_) inertia_forces(e.nodes, f);
  }

  // alpha dF/dy + beta dF/dy', assembled from two AD passes (4x faster than the SDK's
  // nested AD of residual_t; both are exact).
  // With F = sum_gp w J B^T sigma, sigma = C eps + Cd B r, r = (v, w):
  //   dF/dq = sum w J [B^T C B + (dB^T/dq) sigma + B^T Cd d(B r)/dq]
  //   dF/dr = sum w J B^T Cd B
  // The first pass (Dual<18>) gives eps, B and sigma. The strains are affine in the
  // positions at fixed rotations, so the second derivatives of eps have no
  // position-position entries and the rotation-position ones are the transposes of the
  // position-rotation ones (mixed partials of eps(x, exp(theta) R) commute): one nested
  // pass over the 9 rotation columns (Dual<18, Dual<9>>) gives every second derivative
  // H_i(c, j) = d/dtheta_j (d eps_i / dq_c), including those of the rotation seeds.
#ifndef ALULA_BEAM3_SDK_AD
  void jacobian(const alula::Eval& e, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    Eigen::Matrix<double, kDirections, 36> Jm =
        Eigen::Matrix<double, kDirections, 36>::Zero();
    if (alpha != 0.0) stiffness(e, alpha, Jm);
    if (has_mass_) inertia_jacobian(e, alpha, beta, Jm);
    jw.add_block(0, 0, Jm);
  }
#endif

  // At the element midpoint (xi = 0): the stress resultants n = (N, Q2, Q3) and
  // m = (T, M2, M3) work-conjugate to the strains of the node line (about it, section
  // frame), elastic plus viscous, and the strains eps - eps0 (Gamma, K).
  void output(const alula::Eval& e, std::span<double> out) const {
    const auto [x, R, rate] = node_states(e);
    using T = Dual<kDirections>;
    std::array<Vec3T<T>, 3> xd;
    std::array<Mat3T<T>, 3> Rd;
    seed(x, R, xd, Rd);
    const Vec6T<T> eps =
        strain(relative_rotations(Rd, offsets_), xd, mid_.s, mid_.J, mid_.eps0);
    Vec6 ev;
    Eigen::Matrix<double, 6, kDirections> B;
    for (int i = 0; i < 6; ++i) {
      ev[i] = eps[i].val;
      B.row(i) = eps[i].grad.transpose();
    }
    const Vec6 sigma = section_.resultants(ev) + Cd_ * (B * rate);
    for (int i = 0; i < 6; ++i) {
      out[static_cast<std::size_t>(i)] = sigma[i];
      out[static_cast<std::size_t>(6 + i)] = ev[i];
    }
  }

  alula::Energy energy(const alula::Eval& e) const {
    alula::Energy en;
    const auto [x, R, rate] = node_states(e);
    const Triads<double> tr = relative_rotations(R, offsets_);
    for (const Point& g : gauss_) {
      const Vec6 ev = strain(tr, x, g.s, g.J, g.eps0);
      en.potential += g.wJ * section_.energy_density(ev);
    }
    if (!has_mass_) return en;
    for (std::size_t n = 0; n < 3; ++n) {
      const alula::NodeBody& b = bodies_[n];
      en.kinetic += alula::rigid_kinetic_energy(e.nodes[n], b.m, b.c0, b.J_cm);
    }
    if (consistent_)
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t c = 0; c < 3; ++c)
          en.kinetic += 0.5 * M_(static_cast<int>(a), static_cast<int>(c)) *
                        e.nodes[a].v.dot(e.nodes[c].v);
    return en;
  }

  alula::MassProperties mass(const alula::Eval& e) const {
    alula::MassProperties mp;
    for (std::size_t n = 0; n < 3; ++n) {
      const alula::NodeBody& b = bodies_[n];
      const alula::Node& nd = e.nodes[n];
      const Vec3 xc = nd.x + nd.R * b.c0;
      mp.mass += b.m;
      mp.first_moment += b.m * xc;
      mp.inertia += nd.R * b.J_cm * nd.R.transpose() +
                    b.m * (xc.squaredNorm() * Mat3::Identity() - xc * xc.transpose());
    }
    if (consistent_)
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t c = 0; c < 3; ++c) {
          const Vec3& xa = e.nodes[a].x;
          const Vec3& xb = e.nodes[c].x;
          const double m = M_(static_cast<int>(a), static_cast<int>(c));
          mp.mass += m;
          mp.first_moment += m * xa;
          mp.inertia += m * (xa.dot(xb) * Mat3::Identity() - xa * xb.transpose());
        }
    return mp;
  }

 private:
  template <class S>
  using Mat6T = Eigen::Matrix<S, 6, 6>;

  // The nodes' positions, orientations and rates (v, w) in the 18 node directions.
  struct NodeStates {
    std::array<Vec3, 3> x;
    std::array<Mat3, 3> R;
    Eigen::Matrix<double, kDirections, 1> rate;
  };
  static NodeStates node_states(const alula::Eval& e) {
    NodeStates s;
    for (std::size_t n = 0; n < 3; ++n) {
      s.x[n] = e.nodes[n].x;
      s.R[n] = e.nodes[n].R;
      s.rate.segment<3>(6 * static_cast<int>(n)) = e.nodes[n].v;
      s.rate.segment<3>(6 * static_cast<int>(n) + 3) = e.nodes[n].w;
    }
    return s;
  }

  // Positions and orientations as duals over the 18 node directions: x_n in 6n + i,
  // the spatial virtual rotation theta_n in 6n + 3 + k (dR = [e_k x] R).
  template <class S, class T>
  static void seed(const std::array<Vec3T<S>, 3>& x, const std::array<Mat3T<S>, 3>& R,
                   std::array<Vec3T<T>, 3>& xd, std::array<Mat3T<T>, 3>& Rd) {
    for (std::size_t n = 0; n < 3; ++n) {
      const int c = 6 * static_cast<int>(n);
      for (int i = 0; i < 3; ++i) {
        xd[n][i] = T(x[n][i]);
        xd[n][i].grad[c + i] = S(1.0);
        for (int j = 0; j < 3; ++j) Rd[n](i, j) = T(R[n](i, j));
      }
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) {
          const Vec3T<S> d = Vec3T<S>::Unit(k).cross(R[n].col(m));
          for (int i = 0; i < 3; ++i) Rd[n](i, m).grad[c + 3 + k] = d[i];
        }
    }
  }

  // Reference line, section triads, quadrature points and reference strains.
  void make_geometry(const std::array<Vec3, 3>& X, const std::array<Mat3, 3>& R0,
                     const Vec3& orientation_in) {
    const Vec3 chord = X[2] - X[0];
    if (!(chord.norm() > 0.0)) throw alula::Error("the end nodes coincide");
    // A regular parametrisation: dX/dxi = a + xi b is linear in xi, its smallest norm
    // on [-1, 1] (at xi* = -a.b / b.b, clipped) must stay above a tenth of |a|; a
    // middle node far off the middle of the chord folds the quadratic line (J -> 0).
    const Vec3 a = line_derivative(X, 0.0), b = X[0] + X[2] - 2.0 * X[1];
    const double xs =
        b.squaredNorm() > 0.0 ? std::clamp(-a.dot(b) / b.squaredNorm(), -1.0, 1.0) : 0.0;
    if (!((a + xs * b).norm() > 0.1 * a.norm()))
      throw alula::Error(
          "the reference line folds back (middle node too far from the middle of "
          "the element)");
    Vec3 orientation = orientation_in;
    if (orientation.squaredNorm() == 0.0) {
      const Vec3 c = chord.normalized().cwiseAbs();
      int axis = 0;
      c.minCoeff(&axis);
      orientation = Vec3::Unit(axis);
    }
    const char* names[3] = {"node 1", "node 2", "node 3"};
    std::array<Mat3, 3> E;
    for (std::size_t n = 0; n < 3; ++n) {
      const double xi = static_cast<double>(n) - 1.0;
      E[n] = section_triad(line_derivative(X, xi).normalized(), orientation, names[n]);
      offsets_[n] = R0[n].transpose() * E[n];
    }
    // Reference strains, from the same functions and the reference state, so that the
    // reference is unstressed to rounding.
    const Triads<double> tr = relative_rotations(R0, offsets_);
    auto make_point = [&](double xi, double w) {
      Point q;
      q.s = shape(xi);
      q.J = line_derivative(X, xi).norm();
      q.wJ = w * q.J;
      q.eps0 = strain(tr, X, q.s, q.J, Vec6::Zero());
      return q;
    };
    const double g = 1.0 / std::sqrt(3.0);
    gauss_ = {make_point(-g, 1.0), make_point(g, 1.0)};
    mid_ = make_point(0.0, 0.0);
  }

  // The section's stiffness C about the elastic centre, into C.
  SectionGeometry make_section(const alula::Params& p, Mat6& C) {
    const int type = p.choice_index("section");
    const char* names[3] = {"circle", "rectangle", "matrix"};
    auto need = [&](const char* name) {
      if (!p.given(name))
        throw alula::Error(std::string("section '") + names[type] + "' needs '" + name +
                           "'");
    };
    auto refuse = [&](const char* name) {
      if (p.given(name))
        throw alula::Error(std::string("'") + name + "' does not apply to section '" +
                           names[type] + "'");
    };
    if (type == 0 || type == 1) {
      if (p.given("stiffness"))
        throw alula::Error(std::string("'stiffness' does not apply to section '") +
                           names[type] + "' (a 6x6 law needs \"section\": \"matrix\")");
      for (const char* n : {"area", "inertia"}) refuse(n);
      need("young_modulus");
      need("shear_modulus");
      const double E = p.real("young_modulus"), G = p.real("shear_modulus");
      if (type == 0) {
        need("diameter");
        refuse("width");
        refuse("thickness");
        const double kappa = p.given("shear_factor") ? p.real("shear_factor") : 6.0 / 7.0;
        const double d = p.real("diameter");
        C = circle_stiffness(d, E, G, kappa);
        return circle_geometry(d);
      }
      need("width");
      need("thickness");
      refuse("diameter");
      const double kappa = p.given("shear_factor") ? p.real("shear_factor") : 5.0 / 6.0;
      const double b = p.real("width"), h = p.real("thickness");
      C = rectangle_stiffness(b, h, E, G, kappa);
      return rectangle_geometry(b, h);
    }
    need("stiffness");
    for (const char* n : {"diameter", "width", "thickness", "young_modulus",
                          "shear_modulus", "shear_factor"})
      refuse(n);
    C = symmetric_psd_matrix(p.reals("stiffness"), "stiffness");
    SectionGeometry g;
    if (p.given("area")) g.area = p.real("area");
    if (p.given("inertia")) {
      g.I22 = p.reals("inertia")[0];
      g.I33 = p.reals("inertia")[1];
    }
    if (p.real("density") > 0.0 && (!p.given("area") || !p.given("inertia")))
      throw alula::Error(
          "section 'matrix' with a density needs 'area' and 'inertia' (the mass "
          "properties)");
    return g;
  }

  // Tributary weights w_n = int N_n J dxi and the consistent matrix
  // M_ab = rho A int N_a N_b J dxi, by 4-point Gauss (exact for a straight element).
  void make_inertia(const alula::Params& p, const std::array<Vec3, 3>& X,
                    const SectionGeometry& sg) {
    const double rho = p.real("density");
    const auto moff = p.reals("mass_offset");
    const Vec3 dm(0.0, moff[0], moff[1]);
    consistent_ = p.choice_index("mass") == 0;
    if (consistent_ && dm.squaredNorm() > 0.0)
      throw alula::Error(
          "'mass_offset' needs mass 'lumped' (the consistent mass is about the node "
          "line)");
    has_mass_ = rho > 0.0;
    if (!has_mass_) return;
    static constexpr double xg[4] = {-0.8611363115940526, -0.3399810435848563,
                                     0.3399810435848563, 0.8611363115940526};
    static constexpr double wg[4] = {0.3478548451374538, 0.6521451548625461,
                                     0.6521451548625461, 0.3478548451374538};
    std::array<double, 3> w{};
    Mat3 M = Mat3::Zero();
    for (int q = 0; q < 4; ++q) {
      const Shape s = shape(xg[q]);
      const double wJ = wg[q] * line_derivative(X, xg[q]).norm();
      for (int a = 0; a < 3; ++a) {
        w[static_cast<std::size_t>(a)] += wJ * s.N[static_cast<std::size_t>(a)];
        for (int b = 0; b < 3; ++b)
          M(a, b) += rho * sg.area * wJ * s.N[static_cast<std::size_t>(a)] *
                     s.N[static_cast<std::size_t>(b)];
      }
    }
    M_ = M;
    // Rotary inertia per unit length about the mass centre, section frame.
    const Mat3 Js = rho * Vec3(sg.I22 + sg.I33, sg.I22, sg.I33).asDiagonal();
    for (std::size_t n = 0; n < 3; ++n) {
      alula::NodeBody& b = bodies_[n];
      b.J_cm = w[n] * offsets_[n] * Js * offsets_[n].transpose();
      if (!consistent_) {
        b.m = rho * sg.area * w[n];
        b.c0 = offsets_[n] * dm;
      }
      b.J_o = alula::inertia_about_node(b.m, b.c0, b.J_cm);
    }
  }

  // Local column of inner direction c (x, theta of node c / 6), plus `shift` (6: the
  // velocity columns v, w).
  static int column(int c, int shift = 0) {
    return 12 * (c / 6) + c % 6 + shift;
  }

  // ADDS alpha (dF/dq, dF/dr) of the internal forces into J.
  void stiffness(const alula::Eval& e, double alpha,
                 Eigen::Matrix<double, kDirections, 36>& Jm) const {
    using Mat18 = Eigen::Matrix<double, kDirections, kDirections>;
    using B6 = Eigen::Matrix<double, 6, kDirections>;
    const auto [x, R, rate] = node_states(e);
    std::array<B6, 2> B;
    std::array<Vec6, 2> sigma;
    Mat18 K = Mat18::Zero(), Kv = Mat18::Zero();
    {
      using T = Dual<kDirections>;
      std::array<Vec3T<T>, 3> xd;
      std::array<Mat3T<T>, 3> Rd;
      seed(x, R, xd, Rd);
      const Triads<T> tr = relative_rotations(Rd, offsets_);
      for (std::size_t g = 0; g < 2; ++g) {
        const Point& q = gauss_[g];
        const Vec6T<T> eps = strain(tr, xd, q.s, q.J, q.eps0);
        Vec6 ev;
        for (int i = 0; i < 6; ++i) {
          ev[i] = eps[i].val;
          B[g].row(i) = eps[i].grad.transpose();
        }
        sigma[g] = section_.resultants(ev);
        const Mat6& Ct = section_.tangent(ev);
        K.noalias() += q.wJ * (B[g].transpose() * (Ct * B[g]));
        if (damped_) {
          sigma[g] += Cd_ * (B[g] * rate);
          Kv.noalias() += q.wJ * (B[g].transpose() * (Cd_ * B[g]));
        }
      }
    }
    {
      using S = Dual<9>;
      using T = Dual<kDirections, S>;
      std::array<Vec3T<S>, 3> xs;
      std::array<Mat3T<S>, 3> Rs;
      for (std::size_t n = 0; n < 3; ++n) {
        for (int i = 0; i < 3; ++i) {
          xs[n][i] = S(x[n][i]);
          for (int j = 0; j < 3; ++j) Rs[n](i, j) = S(R[n](i, j));
        }
        for (int k = 0; k < 3; ++k)
          for (int m = 0; m < 3; ++m) {
            const Vec3 d = Vec3::Unit(k).cross(R[n].col(m));
            for (int i = 0; i < 3; ++i)
              Rs[n](i, m).grad[3 * static_cast<int>(n) + k] = d[i];
          }
      }
      std::array<Vec3T<T>, 3> xd;
      std::array<Mat3T<T>, 3> Rd;
      seed(xs, Rs, xd, Rd);
      const Triads<T> tr = relative_rotations(Rd, offsets_);
      for (std::size_t g = 0; g < 2; ++g) {
        const Point& q = gauss_[g];
        const Vec6T<T> eps = strain(tr, xd, q.s, q.J, q.eps0);
        // D = d(B r)/dq, 6 x 18, for the damping term.
        B6 D = B6::Zero();
        for (int j = 0; j < 9; ++j) {
          const int cj = 6 * (j / 3) + 3 + j % 3;  // inner direction of rotation j
          for (int c = 0; c < kDirections; ++c) {
            double g_sum = 0.0;
            for (int i = 0; i < 6; ++i) {
              const double h = eps[i].grad[c].grad[j];
              g_sum += h * sigma[g][i];
              if (damped_) {
                D(i, cj) += h * rate[c];
                if (c % 6 < 3) D(i, c) += h * rate[cj];
              }
            }
            K(c, cj) += q.wJ * g_sum;
            if (c % 6 < 3) K(cj, c) += q.wJ * g_sum;
          }
        }
        if (damped_) K.noalias() += q.wJ * (B[g].transpose() * (Cd_ * D));
      }
    }
    for (int c = 0; c < kDirections; ++c) {
      Jm.col(column(c)) += alpha * K.col(c);
      if (damped_) Jm.col(column(c, 6)) += alpha * Kv.col(c);
    }
  }

  // ADDS alpha dF/dy + beta dF/dy' of the inertia forces: each node's body by
  // alula::rigid_inertia_jacobian, the consistent translational mass beta M by hand.
  void inertia_jacobian(const alula::Eval& e, double alpha, double beta,
                        Eigen::Matrix<double, kDirections, 36>& Jm) const {
    for (std::size_t n = 0; n < 3; ++n) {
      const alula::NodeBody& b = bodies_[n];
      const int r0 = 6 * static_cast<int>(n), c0 = 12 * static_cast<int>(n);
      Jm.block<6, 12>(r0, c0) +=
          alula::rigid_inertia_jacobian(e.nodes[n], b.m, b.c0, b.J_o, alpha, beta);
    }
    if (consistent_ && beta != 0.0)
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c)
          for (int i = 0; i < 3; ++i) Jm(6 * a + i, 12 * c + 6 + i) += beta * M_(a, c);
  }

  // ADDS the inertia forces of the nodes.
  template <class S>
  void inertia_forces(std::span<const alula::NodeT<S>> nodes, S* f) const {
    for (std::size_t n = 0; n < 3; ++n) {
      const alula::NodeBody& b = bodies_[n];
      alula::add_rigid_inertia(nodes[n], b.m, b.c0, b.J_o, f + 6 * n);
    }
    if (consistent_)
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c)
          for (int i = 0; i < 3; ++i)
            f[6 * a + i] += M_(a, c) * nodes[static_cast<std::size_t>(c)].a[i];
  }

  std::array<alula_index, 3> nodes_{};
  std::array<Mat3, 3> offsets_{};  // T_n = R_n0^T E_n: section triad in the node frame
  std::array<Point, 2> gauss_{};
  Point mid_;
  LinearSection section_;   // about the node line (offset applied)
  Mat6 Cd_ = Mat6::Zero();  // viscous: sigma_v = Cd eps_dot
  bool damped_ = false;
  bool has_mass_ = false;
  bool consistent_ = true;
  Mat3 M_ = Mat3::Zero();
  std::array<alula::NodeBody, 3> bodies_{};  // lumped bodies, or rotary inertia only
};

}  // namespace

}  // namespace beam3

#ifndef ALULA_BEAM3_SDK_AD
ALULA_REGISTER_CONTRIBUTION(beam3::Beam3, "beam3")
ALULA_PLUGIN("beam3", "1.0.0")
#else
// bench/bench_beam3.cpp's reference: the same element without its Jacobian, so the SDK
// differentiates residual_t with its generic dual numbers (docs/sdk.md, the cost).
ALULA_REGISTER_CONTRIBUTION(beam3::Beam3, "beam3_sdk_ad")
ALULA_PLUGIN("beam3_sdk_ad", "1.0.0")
#endif
