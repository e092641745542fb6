// Rotational spring: the deformable hinge between two node frames (README.md derives
// the work-conjugate moments).
//
// Hinge frames A = R1 Q1 and B = R2 Q2 (Q_i = exp(orientation_i), constant offsets in
// the node frames). The relative rotation, in A's components, and its rate are
//     phi     = log(A^T B)                           (|phi| <= pi)
//     phi_dot = Gamma^{-1}(phi) A^T (w2 - w1)
// because with spatial virtual rotations (delta R_i R_i^T = [theta_i x])
//     delta(A^T B) (A^T B)^T = [A^T (theta2 - theta1) x]
// is a spatial (left) perturbation of exp(phi), and alula::so3::tangent is the left
// tangent operator: delta phi = Gamma^{-1}(phi) A^T (delta theta2 - delta theta1).
// On the chosen axes i the hinge torque (hinge components) is
//     M_i = k_i phi_i + c_i phi_dot_i         or      M_i = f(phi_i, phi_dot_i)
// with f a user expression of theta and theta_dot; other axes carry none. The virtual
// work M . delta phi = (A Gamma^{-T} M) . (delta theta2 - delta theta1) gives the node
// moments (the node supplies the element's resistance, alula/abi.h):
//     r_M,2 = +A Gamma^{-T}(phi) M,      r_M,1 = -A Gamma^{-T}(phi) M,  no forces.
// The Jacobian comes from the templated residual by forward-mode AD: exact for the
// linear law; for an expression, exact to the accuracy of the host's gradient (the
// expression's value and gradient are turned into a first-order dual).
#include <alula/sdk.hpp>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;

// The scalar of an evaluation (double, or a dual number in the Jacobian pass).
template <class E>
using Scalar =
    typename std::remove_cvref_t<decltype(std::declval<E>().nodes[0].x)>::Scalar;

// The expression's value v and gradient (g0, g1) in (theta, theta_dot) as a scalar of
// the evaluation type: a first-order dual, like alula::ad::drive_value.
inline double law_value(double v, double, double, double, double) {
  return v;
}
template <int N>
alula::ad::Dual<N> law_value(double v, double g0, double g1, const alula::ad::Dual<N>& th,
                             const alula::ad::Dual<N>& thd) {
  return alula::ad::Dual<N>(v, th.grad * g0 + thd.grad * g1);
}

class RotationalSpring {
 public:
  static constexpr const char* doc =
      "Deformable hinge between two node frames (with orientation offsets): linear "
      "spring-damper or a user torque law of theta and theta_dot on chosen axes of "
      "the relative rotation vector, with work-conjugate node moments.";
  // The relative rotation and rate are invariant under a superposed rotation, the
  // moments turn with it, and they are equal and opposite. Rigid-invariant when the
  // reference state is unstressed: added per instance in info().
  static constexpr uint32_t flags = ALULA_FLAG_OBJECTIVE | ALULA_FLAG_BALANCED;
  // The seed's pitch spring.
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "axes": "y", "stiffness": [1.0],
          "damping": [5e-3]})";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node (hinge frame A = R1 exp(orientation1))");
    p.node("node2", "second node (hinge frame B = R2 exp(orientation2))");
    p.vec3("orientation1", "rad", "rotation vector of hinge frame A in node-1 frame")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("orientation2", "rad", "rotation vector of hinge frame B in node-2 frame")
        .defaults({0.0, 0.0, 0.0});
    p.choice("axes", "x|y|z|xy|xz|yz|xyz", "hinge axes that carry a torque")
        .defaults("xyz");
    p.reals("stiffness", "N m/rad", "k per chosen axis, or one value for all")
        .optional()
        .min(0.0);
    p.reals("damping", "N m s/rad", "c per chosen axis, or one value for all")
        .defaults({0.0})
        .min(0.0);
    p.string("torque",
             "torque law M(theta, theta_dot) on each chosen axis, in N m (instead of "
             "stiffness and damping)")
        .optional();
  }

  RotationalSpring(const alula::Params& p, const alula::Host& host)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        Q1_(alula::so3::exp(p.vec3("orientation1"))),
        Q2_(alula::so3::exp(p.vec3("orientation2"))) {
    if (n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    const std::string axes = p.choice("axes");
    for (char a : axes) active_[static_cast<std::size_t>(a - 'x')] = true;

    if (p.given("torque")) {
      if (p.given("stiffness") || p.given("damping"))
        throw alula::Error("give either 'torque' or 'stiffness'/'damping', not both");
      const alula_host* h = host.raw();
      if (h == nullptr || h->expression_compile == nullptr ||
          h->expression_eval == nullptr)
        throw alula::Error(
            "'torque' needs the host's user-expression service, which this kernel does "
            "not provide");
      law_.emplace(host.expression(p.string("torque"), {"theta", "theta_dot"}));
    } else {
      if (!p.given("stiffness"))
        throw alula::Error("give 'stiffness' (with optional 'damping') or 'torque'");
      k_ = per_axis(p.reals("stiffness"), "stiffness", axes);
      c_ = per_axis(p.reals("damping"), "damping", axes);
    }

    // Unstressed at the reference (zero torque at zero rate) -> rigid-invariant.
    Vec3 x;
    Mat3 R1, R2;
    host.reference(n1_, x, R1);
    host.reference(n2_, x, R2);
    const Vec3 phi_ref = alula::so3::log(((R1 * Q1_).transpose() * (R2 * Q2_)).eval());
    unstressed_at_reference_ = true;
    for (int i = 0; i < 3; ++i) {
      if (!active_[static_cast<std::size_t>(i)]) continue;
      const double M = law(i, phi_ref[i], 0.0);
      const double scale = law_ ? 1e-12 : 1e-12 * k_[static_cast<std::size_t>(i)];
      if (std::abs(M) > scale) unstressed_at_reference_ = false;
    }
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    i.cell_type = ALULA_CELL_LINE;
    if (unstressed_at_reference_) i.flags = ALULA_FLAG_RIGID_INVARIANT;
    i.outputs = {{"relative_rotation", "rad", ALULA_OUTPUT_INSTANCE, 3},
                 {"relative_rate", "rad/s", ALULA_OUTPUT_INSTANCE, 3},
                 {"torque", "N m", ALULA_OUTPUT_INSTANCE, 3}};
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const Hinge<S> h = hinge(e);
    const Vec3T<S> m = h.A * (h.Ginv.transpose() * h.M);
    for (int i = 0; i < 3; ++i) {
      f[3 + i] -= m[i];
      f[9 + i] += m[i];
    }
  }

  // phi, phi_dot and M, all in hinge (A) components.
  void output(const alula::Eval& e, std::span<double> out) const {
    const Hinge<double> h = hinge(e);
    for (int i = 0; i < 3; ++i) {
      out[i] = h.phi[i];
      out[3 + i] = h.phi_dot[i];
      out[6 + i] = h.M[i];
    }
  }

  // Linear law: V = 1/2 sum k_i phi_i^2. Expression: the work of its elastic part,
  // V = sum int_0^phi_i f(theta, 0) d theta (8-point Gauss-Legendre: exact for
  // polynomial laws up to degree 15).
  alula::Energy energy(const alula::Eval& e) const {
    const Hinge<double> h = hinge(e);
    double V = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (!active_[static_cast<std::size_t>(i)]) continue;
      const double p = h.phi[i];
      if (!law_) {
        V += 0.5 * k_[static_cast<std::size_t>(i)] * p * p;
        continue;
      }
      static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290,
                                      0.7966664774136268, 0.9602898564975363};
      static constexpr double w[4] = {0.3626837833783620, 0.3137066458778874,
                                      0.2223810344533745, 0.1012285362903762};
      for (int q = 0; q < 4; ++q)
        V += 0.5 * p * w[q] *
             (law(i, 0.5 * p * (1.0 + x[q]), 0.0) + law(i, 0.5 * p * (1.0 - x[q]), 0.0));
    }
    return {0.0, V};
  }

 private:
  template <class S>
  struct Hinge {
    Mat3T<S> A, Ginv;
    Vec3T<S> phi, phi_dot, M;
  };

  template <class E, class S = Scalar<E>>
  Hinge<S> hinge(const E& ev) const {
    const auto& n1 = ev.nodes[0];
    const auto& n2 = ev.nodes[1];
    Hinge<S> h;
    h.A = n1.R * Q1_.cast<S>();
    const Mat3T<S> B = n2.R * Q2_.cast<S>();
    h.phi = alula::so3::log((h.A.transpose() * B).eval());
    h.Ginv = alula::so3::tangent_inverse(h.phi);
    h.phi_dot = h.Ginv * (h.A.transpose() * (n2.w - n1.w));
    for (int i = 0; i < 3; ++i)
      h.M[i] =
          active_[static_cast<std::size_t>(i)] ? law(i, h.phi[i], h.phi_dot[i]) : S(0.0);
    return h;
  }

  // Torque on hinge axis i at (theta, theta_dot).
  template <class S>
  S law(int i, const S& th, const S& thd) const {
    if (!law_) {
      const auto k = static_cast<std::size_t>(i);
      return k_[k] * th + c_[k] * thd;
    }
    const double vars[2] = {alula::ad::value(th), alula::ad::value(thd)};
    double g[2] = {0.0, 0.0};
    const double v = (*law_)(std::span<const double>(vars, 2), std::span<double>(g, 2));
    return law_value(v, g[0], g[1], th, thd);
  }

  // One value for all chosen axes, or one per chosen axis in the order of `axes`.
  static std::array<double, 3> per_axis(std::span<const double> v, const char* name,
                                        const std::string& axes) {
    if (v.size() != 1 && v.size() != axes.size())
      throw alula::Error(std::string("'") + name + "' takes 1 value or " +
                         std::to_string(axes.size()) + " (one per axis of '" + axes +
                         "'), got " + std::to_string(v.size()));
    std::array<double, 3> out{0.0, 0.0, 0.0};
    for (std::size_t j = 0; j < axes.size(); ++j)
      out[static_cast<std::size_t>(axes[j] - 'x')] = v.size() == 1 ? v[0] : v[j];
    return out;
  }

  alula_index n1_, n2_;
  Mat3 Q1_, Q2_;
  std::array<bool, 3> active_{false, false, false};
  std::array<double, 3> k_{0.0, 0.0, 0.0}, c_{0.0, 0.0, 0.0};
  std::optional<alula::Expression> law_;
  bool unstressed_at_reference_ = false;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(RotationalSpring, "rotational_spring")
ALULA_PLUGIN("rotational_spring", "1.0.0")
