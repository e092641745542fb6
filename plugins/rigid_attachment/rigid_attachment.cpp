// rigid_attachment: a mapper that writes each aerodynamic point as an affine combination
// of its nearest node and that node's three offset points (README.md has the
// derivation). Support points come in groups of `points_per_node`: point g k is node g
// (the group leader), g k + 1 .. g k + 3 its offsets (aero_coupling's "triad" layout).
//
// build: for aero point p, g = the nearest leader (ties: the lowest index), then
//     D = [o1 - x_g, o2 - x_g, o3 - x_g],   c = D^-1 (x_p - x_g),
//     x_p = (1 - c1 - c2 - c3) x_g + c1 o1 + c2 o2 + c3 o3.
// The weights sum to one and reproduce x_p on the reference, so the map reproduces
// every affine motion of the group exactly, a finite rigid motion among them.
#include <Eigen/LU>
#include <alula/sdk.hpp>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using alula::Mat3;
using alula::Vec3;

class RigidAttachment {
 public:
  static constexpr const char* doc =
      "Mapper: each aerodynamic point an affine combination of its nearest node and "
      "that node's three offset points (exact for rigid motion of each group).";
  static constexpr const char* example = R"({"points_per_node": 4})";

  static void declare(alula::ParamSpec& p) {
    p.integer("points_per_node",
              "support points per node: the node, then its offsets (4: aero_coupling's "
              "triad layout; only the first three offsets are used)")
        .defaults(4.0)
        .min(1.0);
  }

  RigidAttachment(const alula::Params& p, const alula::Host&)
      : ppn_(static_cast<std::size_t>(p.integer("points_per_node"))) {
    if (ppn_ < 4)
      throw alula::Error(
          "points_per_node " + std::to_string(ppn_) + " gives " +
          std::to_string(ppn_ - 1) +
          " offset point(s) per node: an affine combination exact for rigid motion needs "
          "a node and three non-coplanar offsets (aero_coupling offsets 'triad', 4 per "
          "node; the 'normal' layout of 3 is for the meshless mappers)");
  }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
    if (ns == 0 || ns % ppn_ != 0)
      throw alula::Error(std::to_string(ns) +
                         " support points are not whole groups of points_per_node = " +
                         std::to_string(ppn_));
    const std::size_t groups = ns / ppn_;
    auto point = [](std::span<const double> s, std::size_t i) {
      return Vec3(s[3 * i], s[3 * i + 1], s[3 * i + 2]);
    };
    // Each group's inverse offset matrix, refused when (nearly) singular: the
    // determinant against the product of the column lengths is the sine-like measure
    // of how far the offsets are from coplanar (1 for an orthogonal triad).
    std::vector<Mat3> inv(groups);
    for (std::size_t g = 0; g < groups; ++g) {
      const Vec3 xg = point(x_s, g * ppn_);
      Mat3 D;
      for (int k = 0; k < 3; ++k)
        D.col(k) = point(x_s, g * ppn_ + 1 + static_cast<std::size_t>(k)) - xg;
      const double scale = D.col(0).norm() * D.col(1).norm() * D.col(2).norm();
      if (!(std::abs(D.determinant()) > 1e-8 * scale))
        throw alula::Error("support group " + std::to_string(g) + " (support points " +
                           std::to_string(g * ppn_) + ".." +
                           std::to_string(g * ppn_ + 3) +
                           ") is degenerate: its three offsets are coplanar with its "
                           "node (or coincide), so they carry no rotation");
      inv[g] = D.inverse();
    }
    group_.assign(na, 0);
    w_.assign(na, {});
    for (std::size_t p = 0; p < na; ++p) {
      const Vec3 xp = point(x_a, p);
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t g = 0; g < groups; ++g) {
        const double d = (xp - point(x_s, g * ppn_)).squaredNorm();
        // A tie (to 1e-10 relative, so that round-off in a rigidly moved copy of the
        // clouds does not pick another group) keeps the lowest index.
        if (d < best * (1.0 - 1e-10)) {
          best = d;
          group_[p] = g;
        }
      }
      const Vec3 c = inv[group_[p]] * (xp - point(x_s, group_[p] * ppn_));
      w_[p] = {1.0 - c.sum(), c[0], c[1], c[2]};
    }
    ns_ = ns;
    na_ = na;
  }

  // Affine fields are reproduced exactly (ABI 1.2 mapper_order); no row falls back.
  static int order() { return 1; }

  std::size_t n_support() const { return ns_; }
  std::size_t n_target() const { return na_; }

  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    for (std::size_t p = 0; p < na_; ++p) {
      const std::size_t s0 = group_[p] * ppn_;
      for (std::size_t c = 0; c < 3; ++c) {
        double v = 0.0;
        for (std::size_t j = 0; j < 4; ++j) v += w_[p][j] * x_s[3 * (s0 + j) + c];
        x_a[3 * p + c] = v;
      }
    }
  }

  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    std::fill(f_s.begin(), f_s.end(), 0.0);
    for (std::size_t p = 0; p < na_; ++p) {
      const std::size_t s0 = group_[p] * ppn_;
      for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t c = 0; c < 3; ++c)
          f_s[3 * (s0 + j) + c] += w_[p][j] * f_a[3 * p + c];
    }
  }

  void weights(const alula::JacobianWriter& jw) const {
    for (std::size_t p = 0; p < na_; ++p)
      for (std::size_t j = 0; j < 4; ++j)
        jw.add(static_cast<alula_index>(p),
               static_cast<alula_index>(group_[p] * ppn_ + j), w_[p][j]);
  }

 private:
  std::size_t ppn_;
  std::size_t ns_ = 0, na_ = 0;
  std::vector<std::size_t> group_;        // per aero point: its group
  std::vector<std::array<double, 4>> w_;  // per aero point: node, offsets 1..3
};

}  // namespace

ALULA_REGISTER_MAPPER(RigidAttachment, "rigid_attachment")
ALULA_PLUGIN("rigid_attachment", "1.0.0")
