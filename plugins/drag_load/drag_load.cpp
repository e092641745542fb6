// Drag load: the seed's "pure drag" on a flapping wing, a force on each node opposite to
// its absolute velocity (README.md has the physics and the choice of the coefficient).
//
// On node n, with the coefficient c_n (per node, or c times the node's tributary area)
// scaled by a drive s(t, lambda):
//     linear law     F_n = -s c_n v_n
//     quadratic law  F_n = -s c_n |v_n| v_n
// The node row is the element's resistance, minus the applied force (alula/abi.h), so
//     r_F,n = +s c_n g(v_n),    g(v) = v  or  |v| v,    no moments.
// |v| v is C1 at v = 0 with a zero derivative: d(|v| v)/dv = |v| I + v v^T / |v|, whose
// second term is bounded by |v|. The norm is therefore taken as 0, with a zero gradient,
// where v . v is exactly 0, so the dual-number Jacobian there is the exact 0 (never
// 0 * inf = NaN). The Jacobian comes from the templated residual by forward-mode AD.
#include <alula/sdk.hpp>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace {

using alula::Vec3;
using alula::Vec3T;

// |v|, 0 with a zero gradient at v = 0 (see above).
template <class S>
S speed(const Vec3T<S>& v) {
  using std::sqrt;
  const S vv = v.dot(v);
  if (alula::ad::value(vv) == 0.0) return S(0.0);
  return sqrt(vv);
}

// The tributary areas int N_a dA of the corners of a bilinear quad X(xi, eta) =
// sum N_a X_a over [-1, 1]^2, by 2 x 2 Gauss: exact for a plane quad (the area element
// |X_xi x X_eta| is then linear in xi and eta, N_a bilinear, so the integrand is at
// most cubic in each variable); for a warped quad the 2 x 2 rule approximates it. For
// a triangle, A/3 each (exact for linear shape functions). Either way they add up to
// the area.
std::vector<double> tributary_areas(const std::vector<Vec3>& X) {
  if (X.size() == 3) {
    const double A = 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
    return {A / 3.0, A / 3.0, A / 3.0};
  }
  static constexpr std::array<double, 4> xi_a = {-1.0, 1.0, 1.0, -1.0};
  static constexpr std::array<double, 4> eta_a = {-1.0, -1.0, 1.0, 1.0};
  const double g = 1.0 / std::sqrt(3.0);
  std::vector<double> A(4, 0.0);
  for (double xi : {-g, g})
    for (double eta : {-g, g}) {
      Vec3 X_xi = Vec3::Zero(), X_eta = Vec3::Zero();
      std::array<double, 4> N{};
      for (std::size_t a = 0; a < 4; ++a) {
        N[a] = 0.25 * (1.0 + xi_a[a] * xi) * (1.0 + eta_a[a] * eta);
        X_xi += 0.25 * xi_a[a] * (1.0 + eta_a[a] * eta) * X[a];
        X_eta += 0.25 * eta_a[a] * (1.0 + xi_a[a] * xi) * X[a];
      }
      const double dA = X_xi.cross(X_eta).norm();  // Gauss weights 1
      for (std::size_t a = 0; a < 4; ++a) A[a] += N[a] * dA;
    }
  return A;
}

class DragLoad {
 public:
  static constexpr const char* doc =
      "Drag on nodes opposite to their absolute velocity (still air): F = -c v "
      "(linear) or -c |v| v (quadratic), c per node or per unit reference area "
      "(tributary areas of a quad or triangle), scaled by a drive.";
  // Under a superposed rigid rotation Q of the state (x, R, v, w and rates turned by
  // the same constant Q, as the conformance harness applies it) the forces turn with
  // it: objective in that sense, like inertia. Not frame-indifferent under a
  // time-dependent superposed motion (v* = Q v + Q' x + c'), since it acts on the
  // velocity relative to the still air; an external load, so not balanced; and a
  // rigid translation at a velocity feels a drag, so not declared rigid-invariant.
  static constexpr uint32_t flags = ALULA_FLAG_OBJECTIVE;
  // The four corners of a quad of a wing skin, 1/2 rho C_D = 0.5 * 1.225 * 1.2.
  static constexpr const char* example =
      R"({"nodes": ["n0", "n1", "n2", "n3"], "law": "quadratic",
          "distribution": "area", "coefficient": 0.735})";

  static void declare(alula::ParamSpec& p) {
    p.nodes("nodes",
            "loaded nodes (labels or a node set); with distribution 'area' the 4 "
            "corners of a quad (counter-clockwise or clockwise) or the 3 of a triangle");
    p.choice("law", "linear|quadratic",
             "linear: F = -c v; quadratic: F = -c |v| v (v the node's absolute velocity)")
        .defaults("quadratic");
    p.real("coefficient", "N s/m or N s^2/m^2",
           "c, per node (distribution 'node') or per unit reference area ('area': "
           "N s/m^3 or N s^2/m^4); quadratic law from air: 1/2 rho_air C_D per area")
        .min(0.0);
    p.choice("distribution", "node|area",
             "node: every node gets c; area: each node gets c times its tributary "
             "reference area")
        .defaults("node");
    p.drive("drive", "scale s(t, lambda) of the coefficient (keep it >= 0)")
        .defaults("1");
  }

  DragLoad(const alula::Params& p, const alula::Host& host)
      : host_(host),
        quadratic_(p.choice("law") == "quadratic"),
        drive_(p.drive("drive")) {
    for (alula_index n : p.nodes("nodes")) nodes_.push_back(n);
    if (nodes_.empty()) throw alula::Error("'nodes' must list at least one node");
    for (std::size_t a = 0; a < nodes_.size(); ++a)
      for (std::size_t b = a + 1; b < nodes_.size(); ++b)
        if (nodes_[a] == nodes_[b])
          throw alula::Error("node " + std::to_string(a) + " and node " +
                             std::to_string(b) + " of 'nodes' are the same node");
    const double c = p.real("coefficient");
    if (p.choice("distribution") == "node") {
      c_.assign(nodes_.size(), c);
      return;
    }
    if (nodes_.size() != 4 && nodes_.size() != 3)
      throw alula::Error(
          "distribution 'area' needs the 4 corners of a quad (or the 3 of "
          "a triangle), got " +
          std::to_string(nodes_.size()) + " node" + (nodes_.size() == 1 ? "" : "s") +
          "; use distribution 'node' for a coefficient per node");
    std::vector<Vec3> X(nodes_.size());
    alula::Mat3 R;
    for (std::size_t a = 0; a < nodes_.size(); ++a) host.reference(nodes_[a], X[a], R);
    const std::vector<double> A = tributary_areas(X);
    double total = 0.0;
    for (double a : A) total += a;
    double size = 0.0;
    for (const Vec3& x : X) size = std::max(size, (x - X[0]).norm());
    if (!(total > 1e-12 * size * size))
      throw alula::Error("the nodes of 'nodes' span no area (a degenerate " +
                         std::string(nodes_.size() == 4 ? "quad" : "triangle") +
                         "): distribution 'area' needs a surface");
    for (double a : A) c_.push_back(c * a);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = nodes_;
    const std::size_t n = nodes_.size();
    i.cell_type = n == 1   ? ALULA_CELL_VERTEX
                  : n == 2 ? ALULA_CELL_LINE
                  : n == 4 ? ALULA_CELL_QUAD
                           : ALULA_CELL_NONE;
    // Node n's force rows depend on its velocity only.
    i.dense = false;
    for (std::size_t a = 0; a < n; ++a)
      for (alula_index r = 0; r < 3; ++r)
        for (alula_index c = 0; c < 3; ++c) {
          const auto node = static_cast<alula_index>(a);
          i.pattern_rows.push_back(alula::row_of(node, r));
          i.pattern_cols.push_back(alula::col_of(node, alula::kColV) + c);
        }
    i.outputs = {
        {"force", "N", ALULA_OUTPUT_INSTANCE, 3},
        {"power", "W", ALULA_OUTPUT_INSTANCE, 1},
        {"coefficient", quadratic_ ? "N s^2/m^2" : "N s/m", ALULA_OUTPUT_NODE, 1}};
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const double s = host_.drive(drive_, e.t, e.lambda).value;
    for (std::size_t a = 0; a < nodes_.size(); ++a) {
      const Vec3T<S>& v = e.nodes[a].v;
      const S k = (s * c_[a]) * (quadratic_ ? speed(v) : S(1.0));
      for (int i = 0; i < 3; ++i) f[6 * a + static_cast<std::size_t>(i)] += k * v[i];
    }
  }

  // The total drag force (global, N), the power it dissipates, -sum F_n . v_n >= 0
  // (W), and each node's coefficient s c_n (c, or c times the tributary area).
  void output(const alula::Eval& e, std::span<double> out) const {
    const double s = host_.drive(drive_, e.t, e.lambda).value;
    Vec3 F = Vec3::Zero();
    double P = 0.0;
    for (std::size_t a = 0; a < nodes_.size(); ++a) {
      const Vec3& v = e.nodes[a].v;
      const Vec3 Fa = -(s * c_[a]) * (quadratic_ ? v.norm() : 1.0) * v;
      F += Fa;
      P -= Fa.dot(v);
      out[4 + a] = s * c_[a];
    }
    for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = F[i];
    out[3] = P;
  }

 private:
  alula::Host host_;
  std::vector<alula_index> nodes_;
  std::vector<double> c_;  // per node: c, or c times the tributary area
  bool quadratic_;
  alula_index drive_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(DragLoad, "drag_load")
ALULA_PLUGIN("drag_load", "1.0.0")
