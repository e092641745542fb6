// Test plugin: a small analytic aerodynamic model (ABI 1.1), to test aero_coupling and
// the conformance checks of aerodynamic models without uvlm. On point p:
//
//     f_p = -c (v_p - U_inf) - m_a a_p - h v_mean,
//
// c a linear drag coefficient (N s/m per point), U_inf the free stream, m_a an added
// mass per point, and a history term: v_mean is the mean point velocity at the last
// aero_advance (zero on a fresh instance), h its gain. The history is the model's
// state (saved and loaded, so checkpoints matter), it changes only at advances, and it
// keeps the loads translation invariant and, with U_inf = 0, rotation covariant.
// Events every dt (n dt from an integer n); the number of advances and the time of the
// last one are outputs, so a run can count them.
//
// Deliberately broken variants (separate types, for the conformance tests), each
// breaking exactly one rule:
//   linear_aero_side_effect     every loads call bumps a counter kept in the saved state
//   linear_aero_wrong_jacobian  dF/dv written with the wrong sign
//   linear_aero_not_invariant   an extra -k x_p: loads change under a rigid translation
//                               (they still rotate with the points, exact Jacobian)
#include <alula/sdk.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace {

enum class Flaw { None, SideEffect, WrongJacobian, NotInvariant };

template <Flaw F>
class LinearAero {
 public:
  static constexpr const char* doc =
      "Analytic aerodynamic model for tests: f_p = -c (v_p - U_inf) - m_a a_p - h "
      "v_mean(last advance) (- k x_p in the not-invariant variant).";
  static constexpr const char* example =
      R"({"points": [0.1, -0.35, 0.02, 0.3, -0.45, -0.1, 0.55, -0.2, 0.3],
          "damping": 0.8, "added_mass": 0.3, "history": 0.5, "dt": 0.05})";

  static void declare(alula::ParamSpec& p) {
    p.reals("points", "m", "reference points, 3 coordinates each (global)");
    p.real("damping", "N s/m", "c: linear drag per point").defaults(1.0).min(0.0);
    p.real("added_mass", "kg", "m_a: added mass per point").defaults(0.0).min(0.0);
    p.real("history", "N s/m", "h: gain of the mean velocity at the last advance")
        .defaults(0.0);
    p.vec3("free_stream", "m/s", "U_inf").defaults({0.0, 0.0, 0.0});
    p.real("dt", "s", "event interval").defaults(0.1).positive();
    p.real("stiffness", "N/m", "k of the not-invariant variant (others ignore it)")
        .defaults(2.0);
  }

  LinearAero(const alula::Params& p, const alula::Host&)
      : c_(p.real("damping")),
        ma_(p.real("added_mass")),
        h_(p.real("history")),
        k_(p.real("stiffness")),
        dt_(p.real("dt")),
        U_(p.vec3("free_stream")) {
    const auto pts = p.reals("points");
    if (pts.empty() || pts.size() % 3 != 0)
      throw alula::Error("'points' needs 3 coordinates per point, got " +
                         std::to_string(pts.size()) + " numbers");
    x0_.assign(pts.begin(), pts.end());
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.outputs = {{"advances", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"last_advance", "s", ALULA_OUTPUT_INSTANCE, 1},
                 {"mean_velocity", "m/s", ALULA_OUTPUT_INSTANCE, 3}};
    return i;
  }

  std::size_t n_points() const { return x0_.size() / 3; }
  void reference_points(std::span<double> xyz) const {
    std::copy(x0_.begin(), x0_.end(), xyz.begin());
  }

  void loads(double, std::span<const double> x, std::span<const double> v,
             std::span<const double> a, std::span<double> f) const {
    if constexpr (F == Flaw::SideEffect) ++state_.calls;
    for (std::size_t p = 0; p < n_points(); ++p)
      for (std::size_t c = 0; c < 3; ++c) {
        const std::size_t i = 3 * p + c;
        f[i] = -c_ * (v[i] - U_[static_cast<Eigen::Index>(c)]) - ma_ * a[i] -
               h_ * state_.v_mean[c];
        if constexpr (F == Flaw::NotInvariant) f[i] -= k_ * x[i];
      }
  }

  void jacobian(double, std::span<const double>, std::span<const double>,
                std::span<const double>, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    const auto n = static_cast<alula_index>(n_points());
    const double dv = F == Flaw::WrongJacobian ? c_ : -c_;
    for (alula_index i = 0; i < 3 * n; ++i) {
      if constexpr (F == Flaw::NotInvariant) jw.add(i, i, -alpha * k_);
      jw.add(i, 3 * n + i, alpha * dv - beta * ma_);
    }
  }

  void advance(double t, std::span<const double>, std::span<const double> v) {
    const std::size_t n = n_points();
    for (std::size_t c = 0; c < 3; ++c) {
      double s = 0.0;
      for (std::size_t p = 0; p < n; ++p) s += v[3 * p + c];
      state_.v_mean[c] = s / static_cast<double>(n);
    }
    state_.advances += 1.0;
    state_.last_advance = t;
  }

  // The first n dt strictly after t (n an integer, so no accumulated sum).
  double next_event(double t) const {
    double n = std::floor(t / dt_) + 1.0;
    while (n * dt_ <= t) n += 1.0;
    return n * dt_;
  }

  void output(const alula::Eval&, std::span<double> out) const {
    out[0] = state_.advances;
    out[1] = state_.last_advance;
    for (std::size_t c = 0; c < 3; ++c) out[2 + c] = state_.v_mean[c];
  }

  std::size_t state_size() const { return sizeof(State); }
  void save(std::span<std::byte> b) const {
    std::memcpy(b.data(), &state_, sizeof state_);
  }
  void load(std::span<const std::byte> b) {
    std::memcpy(&state_, b.data(), sizeof state_);
  }

 private:
  struct State {
    double v_mean[3] = {0.0, 0.0, 0.0};
    double advances = 0.0;
    double last_advance = 0.0;
    double calls = 0.0;  // the side-effect variant's counter (a flaw, on purpose)
  };
  double c_, ma_, h_, k_, dt_;
  alula::Vec3 U_;
  std::vector<double> x0_;
  // mutable only for the side-effect variant, which changes it from a const hook.
  mutable State state_;
};

using Good = LinearAero<Flaw::None>;
using SideEffect = LinearAero<Flaw::SideEffect>;
using WrongJacobian = LinearAero<Flaw::WrongJacobian>;
using NotInvariant = LinearAero<Flaw::NotInvariant>;

}  // namespace

ALULA_REGISTER_AERO_MODEL(Good, "linear_aero")
ALULA_REGISTER_AERO_MODEL(SideEffect, "linear_aero_side_effect")
ALULA_REGISTER_AERO_MODEL(WrongJacobian, "linear_aero_wrong_jacobian")
ALULA_REGISTER_AERO_MODEL(NotInvariant, "linear_aero_not_invariant")
ALULA_PLUGIN("test_linear_aero", "1.0.0")
