// rbf_global: a mapper interpolating the support-point motion to the aerodynamic points
// with one global radial-basis interpolant plus a linear polynomial, solved once, dense
// (rbf_global_operator.hpp builds H; README.md has the derivation). This class holds
// the parameters, logs the build's warnings once and applies the stored H.
#include <alula/sdk.hpp>
#include <span>
#include <string>
#include <vector>

#include "rbf_global_operator.hpp"

namespace {

namespace rbf = alula::rbf_global;

class RbfGlobal {
 public:
  static constexpr const char* doc =
      "Mapper: global radial-basis interpolation (thin-plate spline or Wendland C2) with "
      "a linear polynomial, dense, reproduces affine motions (order 1).";
  static constexpr const char* example = R"({})";

  static void declare(alula::ParamSpec& p) {
    p.choice("kernel", "thin_plate|wendland",
             "radial function: thin_plate r^2 log r, or wendland C2 (1 - r/rho)^4 (4 "
             "r/rho + 1) (the default: it converges at rate 2 in the max norm on shell "
             "clouds, thin_plate at 1.6, held back by the cloud's edges)")
        .defaults("wendland");
    p.real("radius", "m",
           "wendland support radius rho; 0: the support cloud's size (largest distance "
           "from its centroid). Must be 0 for thin_plate")
        .defaults(0.0)
        .min(0.0);
    p.integer("max_support_points",
              "largest support cloud accepted (dense solve: memory n^2, time n^3)")
        .defaults(3000.0)
        .min(1.0);
  }

  RbfGlobal(const alula::Params& p, const alula::Host& host) : host_(host) {
    opt_.kernel = p.choice("kernel") == "wendland" ? rbf::Kernel::wendland
                                                   : rbf::Kernel::thin_plate;
    opt_.radius = p.real("radius");
    opt_.max_support_points = static_cast<std::size_t>(p.integer("max_support_points"));
    if (opt_.kernel == rbf::Kernel::thin_plate && opt_.radius != 0.0)
      throw alula::Error(
          "radius " + std::to_string(opt_.radius) +
          " given with kernel thin_plate: the thin-plate spline has no support radius "
          "(with its linear polynomial it is invariant to the scaling of r); set kernel "
          "wendland or drop radius");
  }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    op_ = rbf::Operator{};  // a refused build leaves the mapper unbuilt, not stale
    op_ = rbf::build_operator(x_s, x_a, opt_);
    for (const auto& w : op_.warnings) host_.warn(w);
  }

  static int order() { return 1; }
  int built_order() const { return op_.built_order; }

  std::size_t n_support() const { return op_.n_s; }
  std::size_t n_target() const { return op_.n_a; }

  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    const std::size_t ns = op_.n_s;
    for (std::size_t p = 0; p < op_.n_a; ++p) {
      const double* h = op_.H.data() + p * ns;
      double v0 = 0.0, v1 = 0.0, v2 = 0.0;
      for (std::size_t j = 0; j < ns; ++j) {
        v0 += h[j] * x_s[3 * j];
        v1 += h[j] * x_s[3 * j + 1];
        v2 += h[j] * x_s[3 * j + 2];
      }
      x_a[3 * p] = v0;
      x_a[3 * p + 1] = v1;
      x_a[3 * p + 2] = v2;
    }
  }

  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    const std::size_t ns = op_.n_s;
    std::fill(f_s.begin(), f_s.end(), 0.0);
    for (std::size_t p = 0; p < op_.n_a; ++p) {
      const double* h = op_.H.data() + p * ns;
      const double f0 = f_a[3 * p], f1 = f_a[3 * p + 1], f2 = f_a[3 * p + 2];
      for (std::size_t j = 0; j < ns; ++j) {
        f_s[3 * j] += h[j] * f0;
        f_s[3 * j + 1] += h[j] * f1;
        f_s[3 * j + 2] += h[j] * f2;
      }
    }
  }

  // Every non-zero of H (the thin-plate H is dense; a zero is only skipped, never
  // approximated).
  void weights(const alula::JacobianWriter& jw) const {
    for (std::size_t p = 0; p < op_.n_a; ++p)
      for (std::size_t j = 0; j < op_.n_s; ++j)
        if (const double w = op_.H[p * op_.n_s + j]; w != 0.0)
          jw.add(static_cast<alula_index>(p), static_cast<alula_index>(j), w);
  }

 private:
  alula::Host host_;
  rbf::Options opt_;
  rbf::Operator op_;
};

}  // namespace

ALULA_REGISTER_MAPPER(RbfGlobal, "rbf_global")
ALULA_PLUGIN("rbf_global", "1.0.0")
