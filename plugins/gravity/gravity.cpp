// Gravity: the weight of point masses attached to nodes (README.md has the derivation).
//
// Node i carries a point mass m_i at c0_i in its frame, so at x_i + c_i, c_i = R_i c0_i.
// Uniform gravity g scaled by a drive s(t, lambda) applies W_i = m_i g s at that point:
// at the node a force W_i and a moment c_i x W_i. Applied loads enter the residual with
// a minus sign (alula/abi.h):
//     r_F,i = -W_i,        r_M,i = -c_i x W_i = W_i x c_i.
// Only the moment depends on the state, through R_i: with the spatial virtual rotation
// delta c_i = theta_i x c_i,
//     d r_M,i / d theta_i = -[W_i x][c_i x]        (position columns x alpha).
// The Jacobian is written by hand with a block-diagonal sparsity pattern (one 3x3 block
// per node), so a gravity instance over thousands of nodes stays linear in their number.
// Potential energy V = -s sum m_i g . (x_i + c_i): with the inertia of rigid_body,
// T + V is conserved when s is constant.
#include <algorithm>
#include <alula/sdk.hpp>
#include <string>
#include <vector>

namespace {

using alula::Mat3;
using alula::Vec3;

class Gravity {
 public:
  static constexpr const char* doc =
      "Uniform gravity on point masses attached to nodes (optional offsets in the node "
      "frames), scaled by a drive; weight forces, their moments and potential energy. "
      "Carries no inertia: pair it with rigid_body or a structure's own masses.";
  // An external field: it neither vanishes under rigid motion nor turns with a
  // superposed rotation, and it does not balance. No flags.
  static constexpr uint32_t flags = 0;
  static constexpr const char* example =
      R"({"nodes": ["n0", "n1", "n2"], "masses": [1.0, 2.0, 0.5],
          "offsets": [0.1, 0, 0, 0, -0.2, 0.05, 0, 0, 0],
          "acceleration": [0.5, 0, -9.81], "drive": "lambda"})";

  static void declare(alula::ParamSpec& p) {
    p.nodes("nodes", "nodes carrying the masses (labels or a node set)");
    p.reals("masses", "kg", "one mass per node (or give 'mass')").optional().min(0.0);
    p.real("mass", "kg", "the same mass at every node (or give 'masses')")
        .optional()
        .min(0.0);
    p.reals("offsets", "m",
            "position of each mass in its node frame, 3 per node (default: at the node)")
        .optional();
    p.vec3("acceleration", "m/s^2", "gravitational acceleration g, global")
        .defaults({0.0, 0.0, -9.81});
    p.drive("drive", "scale s(t, lambda) of the acceleration").defaults("lambda");
  }

  Gravity(const alula::Params& p, const alula::Host& host)
      : host_(host), g_(p.vec3("acceleration")), drive_(p.drive("drive")) {
    const auto ids = p.nodes("nodes");
    nodes_.assign(ids.begin(), ids.end());
    const std::size_t n = nodes_.size();
    if (n == 0) throw alula::Error("'nodes' is empty");
    std::vector<alula_index> sorted = nodes_;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      throw alula::Error("'nodes' lists a node twice: give it the sum of the masses");

    if (p.given("masses") == p.given("mass"))
      throw alula::Error("give exactly one of 'masses' (one per node) and 'mass'");
    if (p.given("masses")) {
      const auto m = p.reals("masses");
      if (m.size() != n)
        throw alula::Error("'masses' has " + std::to_string(m.size()) + " values for " +
                           std::to_string(n) + " nodes");
      m_.assign(m.begin(), m.end());
    } else {
      m_.assign(n, p.real("mass"));
    }

    c0_.assign(n, Vec3::Zero());
    if (p.given("offsets")) {
      const auto o = p.reals("offsets");
      if (o.size() != 3 * n)
        throw alula::Error("'offsets' has " + std::to_string(o.size()) +
                           " values; 3 per node means " + std::to_string(3 * n));
      for (std::size_t i = 0; i < n; ++i)
        c0_[i] = Vec3(o[3 * i], o[3 * i + 1], o[3 * i + 2]);
    }
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = nodes_;
    i.cell_type = ALULA_CELL_NONE;
    // Only the moment rows of a node depend on that node's rotation.
    i.dense = false;
    for (alula_index k = 0; k < static_cast<alula_index>(nodes_.size()); ++k)
      for (alula_index r = 3; r < 6; ++r)
        for (alula_index c = 0; c < 3; ++c) {
          i.pattern_rows.push_back(alula::row_of(k, r));
          i.pattern_cols.push_back(alula::col_of(k, alula::kColTheta + c));
        }
    return i;
  }

  void residual(const alula::Eval& e, std::span<double> f) const {
    const double s = scale(e);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const auto k = static_cast<alula_index>(i);
      const Vec3 W = (m_[i] * s) * g_;
      const Vec3 c = e.nodes[i].R * c0_[i];
      alula::map3(f, alula::row_of(k, 0)) -= W;
      alula::map3(f, alula::row_of(k, 3)) += W.cross(c);
    }
  }

  void jacobian(const alula::Eval& e, double alpha, double /*beta*/,
                const alula::JacobianWriter& jw) const {
    const double s = scale(e);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (m_[i] == 0.0 || c0_[i].isZero(0.0)) continue;
      const auto k = static_cast<alula_index>(i);
      const Vec3 W = (m_[i] * s) * g_;
      const Vec3 c = e.nodes[i].R * c0_[i];
      const Mat3 K = -alpha * alula::so3::skew(W) * alula::so3::skew(c);
      jw.add_block(alula::row_of(k, 3), alula::col_of(k, alula::kColTheta), K);
    }
  }

  alula::Energy energy(const alula::Eval& e) const {
    const double s = scale(e);
    double V = 0.0;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      V -= m_[i] * s * g_.dot(e.nodes[i].x + e.nodes[i].R * c0_[i]);
    return {0.0, V};
  }

 private:
  double scale(const alula::Eval& e) const {
    return host_.drive(drive_, e.t, e.lambda).value;
  }

  alula::Host host_;
  Vec3 g_;
  alula_index drive_;
  std::vector<alula_index> nodes_;
  std::vector<double> m_;
  std::vector<Vec3> c0_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(Gravity, "gravity")
ALULA_PLUGIN("gravity", "1.0.0")
