// Nodal force: a force and a couple applied at a node (README.md has the derivation).
//
// Dead load (follower = false): F and C are global and fixed; scaled by a drive s,
//     r_F = -s F,        r_M = -s C               (applied loads enter with a minus).
// Follower load (follower = true): F0, C0 are given in the node frame and turn with it,
// F = R F0, C = R C0. With the spatial virtual rotation delta (R F0) = theta x (R F0),
//     d r_F / d theta = s [(R F0) x],    d r_M / d theta = s [(R C0) x]
// (the classic non-symmetric follower stiffness). A dead load has a zero Jacobian.
// Potential energy: none is reported; a constant couple is not conservative on SO(3)
// (the spatial angular-velocity form w . C dt is not closed), and a follower load never.
#include <alula/sdk.hpp>

namespace {

using alula::Mat3;
using alula::Vec3;

class NodalForce {
 public:
  static constexpr const char* doc =
      "Force and couple at a node, global (dead) or in the node frame (follower), "
      "scaled by a drive.";
  // A dead load does not turn with a superposed rotation; a follower load does, so
  // follower instances add ALULA_FLAG_OBJECTIVE in info(). Never rigid-invariant or
  // balanced: it is an external load.
  static constexpr uint32_t flags = 0;
  static constexpr const char* example =
      R"({"node": "n0", "force": [10, -20, 5], "couple": [0, 1.5, -0.5],
          "follower": true, "drive": "lambda"})";

  static void declare(alula::ParamSpec& p) {
    p.node("node", "loaded node");
    p.vec3("force", "N", "force F (global, or node frame if follower)")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("couple", "N m", "couple C (global, or node frame if follower)")
        .defaults({0.0, 0.0, 0.0});
    p.boolean("follower", "force and couple given in the node frame, turning with it")
        .defaults(false);
    p.drive("drive", "scale s(t, lambda) of force and couple").defaults("lambda");
  }

  NodalForce(const alula::Params& p, const alula::Host& host)
      : host_(host),
        node_(p.node("node")),
        F_(p.vec3("force")),
        C_(p.vec3("couple")),
        follower_(p.boolean("follower")),
        drive_(p.drive("drive")) {}

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {node_};
    i.cell_type = ALULA_CELL_VERTEX;
    if (follower_) i.flags = ALULA_FLAG_OBJECTIVE;
    // A dead load has no Jacobian; a follower load only rotation columns.
    i.dense = false;
    if (follower_)
      for (alula_index r = 0; r < 6; ++r)
        for (alula_index c = 0; c < 3; ++c) {
          i.pattern_rows.push_back(r);
          i.pattern_cols.push_back(alula::kColTheta + c);
        }
    i.outputs = {{"force", "N", ALULA_OUTPUT_INSTANCE, 3},
                 {"couple", "N m", ALULA_OUTPUT_INSTANCE, 3}};
    return i;
  }

  void residual(const alula::Eval& e, std::span<double> f) const {
    const Loads l = loads(e);
    alula::map3(f, alula::row_of(0, 0)) -= l.F;
    alula::map3(f, alula::row_of(0, 3)) -= l.C;
  }

  void jacobian(const alula::Eval& e, double alpha, double /*beta*/,
                const alula::JacobianWriter& jw) const {
    if (!follower_) return;
    const Loads l = loads(e);
    const Mat3 KF = alpha * alula::so3::skew(l.F), KC = alpha * alula::so3::skew(l.C);
    jw.add_block(alula::row_of(0, 0), alula::col_of(0, alula::kColTheta), KF);
    jw.add_block(alula::row_of(0, 3), alula::col_of(0, alula::kColTheta), KC);
  }

  // The applied force and couple, global, scaled.
  void output(const alula::Eval& e, std::span<double> out) const {
    const Loads l = loads(e);
    for (int i = 0; i < 3; ++i) {
      out[i] = l.F[i];
      out[3 + i] = l.C[i];
    }
  }

 private:
  struct Loads {
    Vec3 F, C;  // global, scaled by the drive
  };
  Loads loads(const alula::Eval& e) const {
    const double s = host_.drive(drive_, e.t, e.lambda).value;
    if (!follower_) return {s * F_, s * C_};
    const Mat3& R = e.nodes[0].R;
    return {s * (R * F_), s * (R * C_)};
  }

  alula::Host host_;
  alula_index node_;
  Vec3 F_, C_;
  bool follower_;
  alula_index drive_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(NodalForce, "nodal_force")
ALULA_PLUGIN("nodal_force", "1.0.0")
