// shell4: the geometrically nonlinear four-node shell of the seed (section 2.1), after
// Witkowski's EAS/ANS element, with six nodal unknowns (drilling rotation included).
// README.md derives what the seed leaves open; this file wires the pieces:
//   shell_geometry   reference geometry, shape functions, element frame
//   orientation_field  nodal triads, their polar mean, relative rotation vectors
//   shell_strain     Biot-like strains, ANS transverse shear, EAS modes (as formulas
//                    of the scalar: energy, outputs, and the tests' reference)
//   shell_variation  the same strains with B = de/dq by hand, and the forces B^T sigma
//                    in reverse
//   shell_material   constitutive law interface (ShellLaw) and the linear laws
//                    (seed eq. 16, general 12x12)
//   shell_inertia    lumped (the seed's scheme) or consistent inertia
//
// Residual. The internal forces are the gradient of the strain energy
//   W = sum_gp det J_gp W_law(e_gp)        (1/2 e^T D e for the linear laws)
// with respect to the nodal positions, the spatial virtual rotations of the nodes and
// the EAS parameters: F = sum_gp det J B^T sigma, formed in reverse in double
// (shell_variation.hpp). The Jacobian is its exact derivative: the material part from
// B in double, the geometric part from one Dual<12> pass of the reverse forces over the
// rotation columns, seeded from the double pass (see stiffness()); consistent with the
// residual to rounding.
#include <alula/sdk.hpp>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "orientation_field.hpp"
#include "shell_geometry.hpp"
#include "shell_inertia.hpp"
#include "shell_material.hpp"
#include "shell_stiffness.hpp"
#include "shell_strain.hpp"
#include "shell_variation.hpp"

namespace shell4 {

namespace {

using alula::ad::Dual;

class Shell4 {
 public:
  static constexpr const char* doc =
      "Geometrically nonlinear 4-node shell (seed section 2.1): Biot-like strains, "
      "interpolated relative rotations about the polar mean of the nodal triads, EAS "
      "membrane/bending modes and ANS transverse shear, isotropic (seed eq. 16) or "
      "general 12x12 law, lumped (seed scheme) or consistent inertia; exact Jacobian "
      "by hand-written strain variations and one forward-mode dual pass.";
  // Rigid invariance and objectivity hold without a surface load, balance also needs
  // no inertia; info() declares them per instance.
  static constexpr uint32_t flags = ALULA_FLAG_CONTINUUM;
  static constexpr const char* example =
      R"({"nodes": ["n0", "n3", "n2", "n1"], "thickness": 0.05,
          "young_modulus": 2.0e5, "poisson_ratio": 0.3, "density": 800})";

  static void declare(alula::ParamSpec& p) {
    p.nodes("nodes", "the four corner nodes, counter-clockwise about the shell normal",
            4);
    p.real("thickness", "m", "shell thickness h").positive();
    p.real("young_modulus", "Pa", "isotropic law (seed eq. 16): Young's modulus E")
        .positive()
        .optional();
    p.real("poisson_ratio", "-", "isotropic law: Poisson's ratio nu (required with E)")
        .min(-1.0, true)
        .max(0.5, true)
        .optional();
    p.real("shear_factor", "-", "isotropic law: transverse shear factor alpha")
        .positive()
        .defaults(5.0 / 6.0);
    p.real("drilling_factor", "-",
           "isotropic law: drilling-curvature stiffness factor beta (of G h^3/12)")
        .min(0.0)
        .defaults(1.0);
    p.real("drilling_penalty", "-",
           "isotropic law: factor gamma_d of the in-plane skew-strain (drilling) "
           "penalty gamma_d G h (eps_12 - eps_21)^2 / 2; 1 is eq. 16 as printed")
        .positive()
        .defaults(1.0);
    p.reals("stiffness", "SI",
            "general law instead of E, nu: the 12x12 matrix D of sigma = D e, row by "
            "row, e = (eps_1, eps_2, kappa_1, kappa_2) in the element frame",
            144)
        .optional();
    p.choice("formulation", "eas_ans|eas|ans|displacement",
             "eas_ans: EAS membrane/bending and ANS transverse shear; eas: EAS only; "
             "ans: ANS only; displacement: neither (locks; for comparison)")
        .defaults_json("\"eas_ans\"");
    p.real("density", "kg/m^3", "mass density rho; 0: no inertia").min(0.0).defaults(0.0);
    p.choice("mass", "lumped|consistent",
             "lumped: the seed's tributary rigid bodies at the nodes; consistent: "
             "consistent translational mass plus nodal rotary inertia")
        .defaults_json("\"lumped\"");
    p.vec3("material_axis", "-",
           "global direction whose projection on the element is the first material "
           "axis e1; [0,0,0]: the element's xi direction")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("surface_load", "N/m^2",
           "dead load per unit reference area (global), as consistent nodal forces "
           "int N_n q dA, scaled by load_drive")
        .defaults({0.0, 0.0, 0.0});
    p.drive("load_drive", "scale s(t, lambda) of the surface load").defaults("lambda");
  }

  Shell4(const alula::Params& p, const alula::Host& host)
      : host_(host), load_(p.vec3("surface_load")), load_drive_(p.drive("load_drive")) {
    const auto ids = p.nodes("nodes");
    std::array<Vec3, 4> X;
    for (std::size_t n = 0; n < 4; ++n) {
      nodes_[n] = ids[n];
      host.reference(ids[n], X[n], R0_[n]);
    }
    h_ = p.real("thickness");
    const int f = p.choice_index("formulation");
    form_.eas = f == 0 || f == 1;
    form_.ans = f == 0 || f == 2;
    try {
      geo_ = make_geometry(X, p.vec3("material_axis"));
      if (p.given("stiffness")) {
        if (p.given("young_modulus") || p.given("poisson_ratio"))
          throw std::invalid_argument(
              "give either 'stiffness' (general law) or 'young_modulus' and "
              "'poisson_ratio' (isotropic law), not both");
        law_ = std::make_shared<const LinearShellLaw>(general_law(p.reals("stiffness")));
      } else {
        if (!p.given("young_modulus") || !p.given("poisson_ratio"))
          throw std::invalid_argument(
              "the material needs 'young_modulus' and 'poisson_ratio' (isotropic law) "
              "or 'stiffness' (general 12x12 law)");
        law_ = std::make_shared<const LinearShellLaw>(isotropic_plate(
            p.real("young_modulus"), p.real("poisson_ratio"), h_, p.real("shear_factor"),
            p.real("drilling_factor"), p.real("drilling_penalty")));
      }
      const double rho = p.real("density");
      has_mass_ = rho > 0.0;
      inertia_ = make_inertia(geo_, R0_, rho * h_, h_, p.choice_index("mass") == 0);
    } catch (const std::invalid_argument& e) {
      throw alula::Error(e.what());
    }
    for (std::size_t n = 0; n < 4; ++n) A_[n] = R0_[n].transpose() * geo_.t;
    for (std::size_t q = 0; q < 4; ++q) {
      const PointData& p = geo_.gauss[q];
      for (std::size_t n = 0; n < 4; ++n) load_area_[n] += p.N[n] * p.det_J;
      eas_[q] = eas_rows(geo_, p);
    }
    // A flat facet with a constant frame represents a warped quad less well; say so.
    if (geo_.warp > 0.05)
      host.warn("element is strongly warped: a node lies " +
                std::to_string(static_cast<int>(100.0 * geo_.warp)) +
                "% of the diagonals off the mean plane (refine the mesh)");
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes.assign(nodes_.begin(), nodes_.end());
    i.n_internal = form_.eas ? kEasParameters : 0;
    // The enhanced-strain parameters have no rate: algebraic (condensed per element).
    i.internal_class.assign(static_cast<std::size_t>(i.n_internal),
                            ALULA_INTERNAL_ALGEBRAIC);
    i.cell_type = ALULA_CELL_QUAD;
    // Inertia forces turn with a superposed rotation but do not balance (they are the
    // rates of momentum); a dead surface load does neither.
    if (load_.squaredNorm() == 0.0)
      i.flags = ALULA_FLAG_RIGID_INVARIANT | ALULA_FLAG_OBJECTIVE |
                (has_mass_ ? 0u : ALULA_FLAG_BALANCED);
    i.outputs = {{"membrane_forces", "N/m", ALULA_OUTPUT_INSTANCE, 3},
                 {"bending_moments", "N", ALULA_OUTPUT_INSTANCE, 3},
                 {"shear_forces", "N/m", ALULA_OUTPUT_INSTANCE, 2}};
    return i;
  }

  void residual(const alula::Eval& e, std::span<double> f) const {
    const auto [x, R] = pose(e);
    const double* alpha = form_.eas ? e.q.data() : nullptr;
    internal_forces(x, R, alpha, f.data());
    if (has_mass_) inertia_forces<double>(e.nodes, f.data());
    if (load_.squaredNorm() > 0.0) {
      const double scale = host_.drive(load_drive_, e.t, e.lambda).value;
      for (std::size_t n = 0; n < 4; ++n)
        for (std::size_t i = 0; i < 3; ++i)
          f[6 * n + i] -= scale * load_area_[n] * load_[static_cast<int>(i)];
    }
  }

  void jacobian(const alula::Eval& e, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    if (alpha != 0.0) {
      if (form_.eas)
        stiffness<24 + kEasParameters>(e, alpha, jw);
      else
        stiffness<24>(e, alpha, jw);
    }
    if (has_mass_) inertia_jacobian(e, alpha, beta, jw);
  }

  alula::Energy energy(const alula::Eval& e) const {
    alula::Energy en;
    const auto eg = evaluate_strains(e);
    for (std::size_t q = 0; q < 4; ++q)
      en.potential += geo_.gauss[q].det_J * law_->energy_density(eg[q]);
    if (!has_mass_) return en;
    for (std::size_t n = 0; n < 4; ++n) {
      const alula::NodeBody& b = inertia_.bodies[n];
      en.kinetic += alula::rigid_kinetic_energy(e.nodes[n], b.m, b.c0, b.J_cm);
    }
    if (!inertia_.lumped)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          en.kinetic += 0.5 * inertia_.M(a, c) *
                        e.nodes[static_cast<std::size_t>(a)].v.dot(
                            e.nodes[static_cast<std::size_t>(c)].v);
    return en;
  }

  alula::MassProperties mass(const alula::Eval& e) const {
    alula::MassProperties mp;
    for (std::size_t n = 0; n < 4; ++n) {
      const alula::NodeBody& b = inertia_.bodies[n];
      const alula::Node& nd = e.nodes[n];
      const Vec3 xc = nd.x + nd.R * b.c0;
      mp.mass += b.m;
      mp.first_moment += b.m * xc;
      mp.inertia += nd.R * b.J_cm * nd.R.transpose() +
                    b.m * (xc.squaredNorm() * Mat3::Identity() - xc * xc.transpose());
    }
    if (!inertia_.lumped)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c) {
          const Vec3& xa = e.nodes[static_cast<std::size_t>(a)].x;
          const Vec3& xb = e.nodes[static_cast<std::size_t>(c)].x;
          const double m = inertia_.M(a, c);
          mp.mass += m;
          mp.first_moment += m * xa;
          mp.inertia += m * (xa.dot(xb) * Mat3::Identity() - xa * xb.transpose());
        }
    return mp;
  }

  // Stress resultants averaged over the Gauss points (exact for a constant state), in
  // the element frame (e1, e2, n) of the reference: plate conventions
  //   N = (N11, N22, N12), N12 = (n_12 + n_21) / 2;  Q = (n_13, n_23)
  //   M = (M11, M22, M12): M11 = m_12, M22 = -m_21, M12 = (m_22 - m_11) / 2
  // (m_kj: moment about axis j on the section normal to k), so M11 = int sigma_11 z dz.
  void output(const alula::Eval& e, std::span<double> out) const {
    const auto eg = evaluate_strains(e);
    Strain<double> s = Strain<double>::Zero();
    for (std::size_t q = 0; q < 4; ++q) s += 0.25 * law_->resultants(eg[q]);
    out[0] = s[0];
    out[1] = s[4];
    out[2] = 0.5 * (s[1] + s[3]);
    out[3] = s[7];
    out[4] = -s[9];
    out[5] = 0.5 * (s[10] - s[6]);
    out[6] = s[2];
    out[7] = s[5];
  }

 private:
  // Positions and orientations of the four nodes.
  static std::pair<std::array<V3<double>, 4>, std::array<M3<double>, 4>> pose(
      const alula::Eval& e) {
    std::pair<std::array<V3<double>, 4>, std::array<M3<double>, 4>> p;
    for (std::size_t n = 0; n < 4; ++n) {
      p.first[n] = e.nodes[n].x;
      p.second[n] = e.nodes[n].R;
    }
    return p;
  }

  std::array<Strain<double>, 4> evaluate_strains(const alula::Eval& e) const {
    const auto [x, R] = pose(e);
    const OrientationField<double> f = orientation_field(R, A_);
    return gauss_strains<double, double, double>(geo_, form_, x, f,
                                                 form_.eas ? e.q.data() : nullptr);
  }

  // ADDS the internal forces sum_gp det J B^T sigma (24 node rows, then the EAS rows
  // if alpha is given) into out.
  void internal_forces(const std::array<V3<double>, 4>& x,
                       const std::array<M3<double>, 4>& R, const double* alpha,
                       double* out) const {
    ElementState<double> s;
    element_state<double>(geo_, form_, x, R, A_, alpha, eas_, s);
    std::array<Strain<double>, 4> sigma;
    for (std::size_t q = 0; q < 4; ++q)
      sigma[q] = geo_.gauss[q].det_J * law_->resultants(s.e[q]);
    add_node_forces<double>(geo_, form_, s, sigma, out);
    if (alpha != nullptr) {
      Eigen::Map<Eigen::Matrix<double, kEasParameters, 1>> fa(out + kNodeDirections);
      for (std::size_t q = 0; q < 4; ++q) fa.noalias() += eas_[q].transpose() * sigma[q];
    }
  }

  // alpha dF/dy of the internal forces F = sum_gp w B^T sigma, B = de/dq:
  //   dF/dq = sum_gp w B^T D B  +  sum_gp w (dB/dq)^T sigma  (material + geometric).
  // The material part comes from B in double (shell_variation.hpp). The strains are
  // affine in the positions and the EAS parameters at fixed rotations, so the geometric
  // part has no position-position or EAS entries, and its rotation-position block is
  // the transpose of the position-rotation one (mixed partials of e(x, exp(theta) R)
  // commute). Its 12 rotation columns are the derivative of B^T sigma (sigma held
  // fixed) along R -> exp(theta) R: the reverse forces evaluated once in a dual over
  // the 12 nodal rotations, seeded from the double pass's values and variations
  // (seeded_element_state()). The rotation-rotation block keeps the non-symmetry of
  // spatial increments away from equilibrium.
  template <int K>
  void stiffness(const alula::Eval& e, double alpha,
                 const alula::JacobianWriter& jw) const {
    const auto [x, R] = pose(e);
    const double* q_eas = K > kNodeDirections ? e.q.data() : nullptr;
    GroupedStiffness Kt;
    std::array<Strain<double>, 4> sigma;
    StrainVariations<double> s;
    strain_variations<double>(geo_, form_, x, R, A_, q_eas, eas_, s);
    for (std::size_t q = 0; q < 4; ++q) {
      sigma[q] = geo_.gauss[q].det_J * law_->resultants(s.e[q]);
      const Mat12 D = geo_.gauss[q].det_J * law_->tangent(s.e[q]);
      Kt.add_material(s.B[q], q_eas != nullptr ? &eas_[q] : nullptr, D);
    }
    using S = Dual<kNodalDirections>;
    ElementState<S> sd;
    seeded_element_state<S>(form_, s, R, A_, sd);
    std::array<S, kNodeDirections> Fd{};
    add_node_forces<S>(geo_, form_, sd, sigma, Fd.data());
    // G(c, j) = d F_c / d theta_j with sigma held fixed.
    Eigen::Matrix<double, kNodeDirections, kNodalDirections> G;
    for (int c = 0; c < kNodeDirections; ++c)
      G.row(c) = Fd[static_cast<std::size_t>(c)].grad.transpose();
    Kt.add_geometric(G);
    Kt.write(jw, alpha, K > kNodeDirections);
  }

  // ADDS the inertia forces of every node.
  template <class S>
  void inertia_forces(std::span<const alula::NodeT<S>> nodes, S* f) const {
    for (std::size_t n = 0; n < 4; ++n) {
      const alula::NodeBody& b = inertia_.bodies[n];
      alula::add_rigid_inertia(nodes[n], b.m, b.c0, b.J_o, f + 6 * n);
    }
    if (!inertia_.lumped)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          for (int i = 0; i < 3; ++i)
            f[6 * a + i] += inertia_.M(a, c) * nodes[static_cast<std::size_t>(c)].a[i];
  }

  // alpha dF/dy + beta dF/dy' of the inertia forces: each node's body by
  // alula::rigid_inertia_jacobian, and the consistent translational mass beta M by
  // hand.
  void inertia_jacobian(const alula::Eval& e, double alpha, double beta,
                        const alula::JacobianWriter& jw) const {
    for (std::size_t n = 0; n < 4; ++n) {
      const alula::NodeBody& b = inertia_.bodies[n];
      const auto ni = static_cast<alula_index>(n);
      jw.add_block(
          alula::row_of(ni, 0), alula::col_of(ni, 0),
          alula::rigid_inertia_jacobian(e.nodes[n], b.m, b.c0, b.J_o, alpha, beta));
    }
    if (!inertia_.lumped && beta != 0.0)
      for (int a = 0; a < 4; ++a)
        for (int c = 0; c < 4; ++c)
          for (int i = 0; i < 3; ++i)
            jw.add(alula::row_of(a, i), alula::col_of(c, alula::kColV + i),
                   beta * inertia_.M(a, c));
  }

  alula::Host host_;
  Vec3 load_;
  alula_index load_drive_;
  std::array<double, 4> load_area_{};  // int N_n dA
  std::array<alula_index, 4> nodes_{};
  std::array<Mat3, 4> R0_{};
  std::array<Mat3, 4> A_{};  // R_0n^T t
  ElementGeometry geo_;
  std::array<EasRows, 4> eas_{};  // de/d alpha at the Gauss points
  Formulation form_;
  std::shared_ptr<const ShellLaw> law_;  // shell_material.hpp
  double h_ = 0.0;
  bool has_mass_ = false;
  ShellInertia inertia_;
};

}  // namespace

}  // namespace shell4

ALULA_REGISTER_CONTRIBUTION(shell4::Shell4, "shell4")
ALULA_PLUGIN("shell4", "1.0.0")
