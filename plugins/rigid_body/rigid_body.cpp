// Rigid body: the inertia of a rigid mass carried by one node (README.md derives it;
// the forces themselves are the SDK's alula/rigid_inertia.hpp, shared with shell4).
//
// The node is a reference point O of the body, not necessarily its centre of mass C.
// In the node frame the centre sits at c0 and the inertia about C is J_cm (both
// constant); in global components, with R the node orientation,
//     c   = R c0                                        (O -> C)
//     J_n = R (J_cm + m (|c0|^2 I - c0 c0^T)) R^T       (inertia about O, parallel axes)
// and the inertia forces are the rates of the linear momentum m (v + w x c) and of the
// angular momentum about the moving point O, J_n w + m c x v:
//     F = m (a + w_dot x c + w x (w x c))
//     M = m c x a + J_n w_dot + w x (J_n w)
// Residual convention (alula/abi.h): the node supplies F and M to the body, so the
// residual is +F, +M (inertia writes m a). The Jacobian comes from the templated
// residual by forward-mode AD (alula/ad_jacobian.hpp): exact, with spatial virtual
// rotations for the orientation columns and beta on the rate columns (the mass matrix).
#include <Eigen/Eigenvalues>
#include <alula/sdk.hpp>
#include <cmath>
#include <string>

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;

class RigidBody {
 public:
  static constexpr const char* doc =
      "Inertia of a rigid body attached to a node: mass, centre of mass offset and "
      "inertia tensor in the node frame; full gyroscopic and offset (centrifugal) "
      "terms, kinetic energy and mass properties.";
  // Inertia forces rotate with a superposed rotation of every node quantity; they are
  // not zero under rigid motion (they are the point of a body) and nothing balances.
  static constexpr uint32_t flags = ALULA_FLAG_OBJECTIVE;
  static constexpr const char* example =
      R"({"node": "n0", "mass": 2.5, "offset": [0.1, -0.05, 0.02],
          "inertia": [0.02, 0.001, -0.002, 0.001, 0.03, 0.0005, -0.002, 0.0005, 0.025]})";

  static void declare(alula::ParamSpec& p) {
    p.node("node", "node carrying the body (its reference point O)");
    p.real("mass", "kg", "mass m").positive();
    p.vec3("offset", "m", "centre of mass in the node frame (c0)")
        .defaults({0.0, 0.0, 0.0});
    p.reals("inertia", "kg m^2",
            "inertia about the centre of mass in the node frame: 3 principal values "
            "(node axes principal) or the 9 entries of a symmetric positive-"
            "semidefinite tensor");
  }

  RigidBody(const alula::Params& p, const alula::Host& host)
      : node_(p.node("node")), m_(p.real("mass")), c0_(p.vec3("offset")) {
    J_cm_ = inertia_tensor(p.reals("inertia"), host);
    J_o_ = alula::inertia_about_node(m_, c0_, J_cm_);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.cell_type = ALULA_CELL_VERTEX;
    i.outputs = {{"linear_momentum", "kg m/s", ALULA_OUTPUT_INSTANCE, 3},
                 {"angular_momentum", "kg m^2/s", ALULA_OUTPUT_INSTANCE, 3}};
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    alula::add_rigid_inertia(e.nodes[0], m_, c0_, J_o_, f);
  }

  // Linear momentum m v_C and angular momentum about the node point O.
  void output(const alula::Eval& e, std::span<double> out) const {
    const alula::Node& n = e.nodes[0];
    const Vec3 c = n.R * c0_;
    const Vec3 p = m_ * (n.v + n.w.cross(c));
    const Vec3 h = n.R * J_o_ * n.R.transpose() * n.w + m_ * c.cross(n.v);
    for (int i = 0; i < 3; ++i) {
      out[i] = p[i];
      out[3 + i] = h[i];
    }
  }

  // T = 1/2 m |v_C|^2 + 1/2 w^T J_C w, v_C = v + w x c, J_C = R J_cm R^T.
  alula::Energy energy(const alula::Eval& e) const {
    return {alula::rigid_kinetic_energy(e.nodes[0], m_, c0_, J_cm_), 0.0};
  }

  // Mass, first moment m x_C and inertia about the global origin (parallel axes).
  alula::MassProperties mass(const alula::Eval& e) const {
    const alula::Node& n = e.nodes[0];
    const Vec3 xc = n.x + n.R * c0_;
    alula::MassProperties mp;
    mp.mass = m_;
    mp.first_moment = m_ * xc;
    mp.inertia = n.R * J_cm_ * n.R.transpose() +
                 m_ * (xc.squaredNorm() * Mat3::Identity() - xc * xc.transpose());
    return mp;
  }

 private:
  // J_cm from 3 principal values or 9 entries; refuses what is not a symmetric
  // positive-semidefinite tensor, warns when it violates the triangle inequality
  // J_i + J_j >= J_k of a physical body (allowed: models sometimes lump inertia).
  static Mat3 inertia_tensor(std::span<const double> v, const alula::Host& host) {
    Mat3 J = Mat3::Zero();
    if (v.size() == 3) {
      for (int i = 0; i < 3; ++i) J(i, i) = v[static_cast<std::size_t>(i)];
    } else if (v.size() == 9) {
      for (int i = 0; i < 9; ++i) J(i / 3, i % 3) = v[static_cast<std::size_t>(i)];
    } else {
      throw alula::Error("'inertia' takes 3 principal values or 9 tensor entries, got " +
                         std::to_string(v.size()));
    }
    if (!J.allFinite()) throw alula::Error("'inertia' has a non-finite entry");
    const double scale = J.cwiseAbs().maxCoeff();
    if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
      throw alula::Error("'inertia' is not symmetric");
    J = 0.5 * (J + J.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(J, Eigen::EigenvaluesOnly);
    const Vec3 p = eig.eigenvalues();  // ascending
    if (p[0] < -1e-12 * scale)
      throw alula::Error("'inertia' is not positive semidefinite (principal value " +
                         std::to_string(p[0]) + " kg m^2)");
    if (p[0] + p[1] < p[2] * (1.0 - 1e-12))
      host.warn(
          "the inertia violates the triangle inequality J1 + J2 >= J3 of a physical "
          "body");
    return J;
  }

  alula_index node_;
  double m_;
  Vec3 c0_;
  Mat3 J_cm_ = Mat3::Zero();  // about the centre of mass, node frame
  Mat3 J_o_ = Mat3::Zero();   // about the node point, node frame
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(RigidBody, "rigid_body")
ALULA_PLUGIN("rigid_body", "1.0.0")
