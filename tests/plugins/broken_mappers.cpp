// Mappers that each break one rule of the conformance harness's mapper checks
// (tests/cli/test_conformance.cpp asserts each fails exactly the check that guards it):
//
//   shepard_claims_linear  Shepard weights (partition of unity, degree 0) declaring
//                          degree 1: mapper_polynomials, mapper_rigid_motion,
//                          mapper_moment and mapper_convergence must fail;
//   max_norm_nearest       the nearest support point in the max norm, which depends on
//                          the axes: mapper_frame_invariance must fail;
//   segment_projection     each aero point projected on the segment of its two nearest
//                          support points (degree 0 declared): duplicated support points
//                          divide 0 by 0, so mapper_degenerate must fail.
//
// Dense H (n_a x n_s), fine for the harness's clouds.
#include <algorithm>
#include <alula/sdk.hpp>
#include <cmath>
#include <span>
#include <vector>

namespace {

using alula::Vec3;

Vec3 point(std::span<const double> s, std::size_t i) {
  return {s[3 * i], s[3 * i + 1], s[3 * i + 2]};
}

// The storage and applications every variant shares; build fills w_ (row-major).
class DenseMapper {
 public:
  std::size_t n_support() const { return ns_; }
  std::size_t n_target() const { return na_; }
  int built_order() const { return ns_ > 0 ? order_ : -1; }

  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    for (std::size_t p = 0; p < na_; ++p)
      for (std::size_t c = 0; c < 3; ++c) {
        double v = 0.0;
        for (std::size_t j = 0; j < ns_; ++j) v += w_[p * ns_ + j] * x_s[3 * j + c];
        x_a[3 * p + c] = v;
      }
  }
  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    for (std::size_t j = 0; j < ns_; ++j)
      for (std::size_t c = 0; c < 3; ++c) {
        double v = 0.0;
        for (std::size_t p = 0; p < na_; ++p) v += w_[p * ns_ + j] * f_a[3 * p + c];
        f_s[3 * j + c] = v;
      }
  }

 protected:
  void size(std::size_t ns, std::size_t na, int order) {
    ns_ = ns;
    na_ = na;
    order_ = order;
    w_.assign(ns * na, 0.0);
  }
  double& w(std::size_t p, std::size_t j) { return w_[p * ns_ + j]; }

 private:
  std::size_t ns_ = 0, na_ = 0;
  int order_ = -1;
  std::vector<double> w_;
};

class ShepardClaimsLinear : public DenseMapper {
 public:
  static constexpr const char* doc = "Test: Shepard weights declaring degree 1.";
  static constexpr const char* example = "{}";
  static void declare(alula::ParamSpec&) {}
  ShepardClaimsLinear(const alula::Params&, const alula::Host&) {}
  static int order() { return 1; }  // the lie under test: Shepard reproduces constants

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
    size(ns, na, 1);
    for (std::size_t p = 0; p < na; ++p) {
      double sum = 0.0;
      for (std::size_t j = 0; j < ns; ++j) {
        const double d2 = (point(x_a, p) - point(x_s, j)).squaredNorm();
        w(p, j) = 1.0 / (d2 * d2 + 1e-24);  // finite at coincident points
        sum += w(p, j);
      }
      for (std::size_t j = 0; j < ns; ++j) w(p, j) /= sum;
    }
  }
};

class MaxNormNearest : public DenseMapper {
 public:
  static constexpr const char* doc = "Test: nearest support point in the max norm.";
  static constexpr const char* example = "{}";
  static void declare(alula::ParamSpec&) {}
  MaxNormNearest(const alula::Params&, const alula::Host&) {}
  static int order() { return 0; }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
    size(ns, na, 0);
    for (std::size_t p = 0; p < na; ++p) {
      std::size_t best = 0;
      double d_best = HUGE_VAL;
      for (std::size_t j = 0; j < ns; ++j) {
        const double d = (point(x_a, p) - point(x_s, j)).cwiseAbs().maxCoeff();
        if (d < d_best * (1.0 - 1e-10)) {
          d_best = d;
          best = j;
        }
      }
      w(p, best) = 1.0;
    }
  }
};

class SegmentProjection : public DenseMapper {
 public:
  static constexpr const char* doc =
      "Test: projection on the segment of the two nearest support points.";
  static constexpr const char* example = "{}";
  static void declare(alula::ParamSpec&) {}
  SegmentProjection(const alula::Params&, const alula::Host&) {}
  static int order() { return 0; }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
    if (ns < 2) throw alula::Error("needs two support points");
    size(ns, na, 0);
    for (std::size_t p = 0; p < na; ++p) {
      const Vec3 x = point(x_a, p);
      std::size_t a = 0, b = 1;
      double da = HUGE_VAL, db = HUGE_VAL;
      for (std::size_t j = 0; j < ns; ++j) {
        const double d = (x - point(x_s, j)).squaredNorm();
        // Ties to 1e-9 keep the lower index (frame invariance is not this one's flaw).
        if (d < da * (1.0 - 1e-9)) {
          b = a;
          db = da;
          a = j;
          da = d;
        } else if (j != a && d < db * (1.0 - 1e-9)) {
          b = j;
          db = d;
        }
      }
      // The flaw: no guard for |s_b - s_a| = 0 (duplicated support points).
      const Vec3 e = point(x_s, b) - point(x_s, a);
      const double t = std::clamp((x - point(x_s, a)).dot(e) / e.squaredNorm(), 0.0, 1.0);
      w(p, a) += 1.0 - t;
      w(p, b) += t;
    }
  }
};

}  // namespace

ALULA_REGISTER_MAPPER(ShepardClaimsLinear, "shepard_claims_linear")
ALULA_REGISTER_MAPPER(MaxNormNearest, "max_norm_nearest")
ALULA_REGISTER_MAPPER(SegmentProjection, "segment_projection")
ALULA_PLUGIN("test_broken_mappers", "1.0.0")
