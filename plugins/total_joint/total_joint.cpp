// total_joint: selected components of the relative position and rotation of two frames,
// each held at zero or at a drive. Node 1 may be the ground.
//
// Frames. The joint frame of side 1 is A with origin p1, that of side 2 is B with
// origin p2 (columns a_i, b_i, global):
//     side 1 a node:   A = R1 Q1,  p1 = x1 + r1,  r1 = R1 o1   (Q1, o1 in node-1 frame)
//     side 1 ground:   A = Q1,     p1 = position1             (global)
//     side 2:          B = R2 Q2,  p2 = x2 + r2,  r2 = R2 o2   (Q2, o2 in node-2 frame)
// Defaults. Q1 = I; o2 = 0 (the joint point is node 2, the component a total joint
// usually locks); the ground origin position1 = node 2's joint point at the reference;
// with a node 1, o1 puts p1 on that point too, o1 = R1_0^T (x2_0 + R2_0 o2 - x1_0); Q2
// makes B = A at the reference, Q2 = R2_0^T A_0. So with zero drives the reference
// satisfies every equation (a drive is a displacement from it), unless position1 is
// given off the joint point.
//
// Equations, for each selected position axis i (position_axes, in x, y, z order) and
// then each selected rotation axis j (rotation_axes):
//     g = a_i . (p2 - p1) - d_i(t)                 (d_i: drive position_<i>, m)
//     g = phi_j - r_j(t),  phi = log(A^T B)        (r_j: drive rotation_<j>, rad)
// phi is the rotation from A to B in A's components, the principal logarithm
// (|phi| <= pi): B = A exp(phi). A state is consistent when the selected components
// match their drives; the free components of phi must stay below a half turn (a
// free rotation through pi flips the sign of the gradients of the locked ones: use a
// revolute_hinge for a large free rotation about one axis).
//
// Constraint gradient (spatial virtual rotations theta_n, delta a = theta1 x a,
// delta r_n = theta_n x r_n):
//     position i:  dg = a_i . (dx2 - dx1) + (r2 x a_i) . theta2
//                       + (a_i x (p2 - x1)) . theta1
//     rotations:   dphi = Gamma^{-1}(phi) A^T (theta2 - theta1)
// (a virtual rotation turns A^T B into exp(A^T (theta2 - theta1)) A^T B; then
// alula/rotation.hpp's Gamma). Reactions, node rows += G^T lambda, with
// F = sum_i lambda_i a_i over the position equations and
// M = A Gamma^{-T}(phi) lambda_r, lambda_r the rotation multipliers in A's axes (zero
// for free axes):
//     node 2: force += F,  moment += r2 x F + M
//     node 1: force -= F,  moment -= (p2 - x1) x F + M      (absent for the ground)
// The joint applies -F at p2 and -M to node 2 (and +F at p2, +M to node 1): at a
// consistent state (Gamma = I when phi = 0, e.g. all rotations locked at zero) the
// multipliers are the components in A of the force and moment that node 2 applies to
// side 1 (N, N m).
#include <algorithm>
#include <alula/sdk.hpp>
#include <array>
#include <string>
#include <vector>

namespace {

using alula::Mat3;
using alula::Mat3T;
using alula::Vec3;
using alula::Vec3T;

constexpr const char* kAxes = "xyz|xy|xz|yz|x|y|z|none";
constexpr const char* kPositionDrive[3] = {"position_x", "position_y", "position_z"};
constexpr const char* kRotationDrive[3] = {"rotation_x", "rotation_y", "rotation_z"};

// The axes (0, 1, 2) named in a choice of kAxes, ascending.
std::vector<int> axes_of(const std::string& choice) {
  std::vector<int> axes;
  for (int i = 0; i < 3; ++i)
    if (choice.find(static_cast<char>('x' + i)) != std::string::npos) axes.push_back(i);
  return axes;
}

class TotalJoint {
 public:
  static constexpr const char* doc =
      "Total joint: between node 1 (or the ground) and node 2, holds the selected "
      "components of the position of node 2's joint point in node 1's joint frame A "
      "(position_axes) and of the rotation vector log(A^T B) from A to node 2's joint "
      "frame B (rotation_axes) at zero or at drives (position_x.., rotation_x..). "
      "Multipliers: the force and moment components in A that node 2 applies to side "
      "1.";
  // A flapping clamp: the root node turns about the ground y axis by beta(t) = 17 deg
  // (1 - cos(2 pi 5 t)), zero at t = 0, where the reference is consistent.
  static constexpr const char* example =
      R"J({"node2": "n4", "position1": [1.59, 0.98, 0.8],
          "rotation_y": "17*deg*(1-cos(2*pi*5*t))"})J";

  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node (default: the ground)").optional();
    p.node("node2", "second node");
    p.vec3("offset1", "m",
           "origin of frame A from node 1, node-1 frame (default: node 2's joint point "
           "at the reference); only with node1")
        .optional();
    p.vec3("position1", "m",
           "origin of frame A, global (default: node 2's joint point at the reference); "
           "only without node1")
        .optional();
    p.vec3("orientation1", "rad",
           "frame A as a rotation vector Q1 = exp(orientation1), in the node-1 frame "
           "(global without node1)")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("offset2", "m", "joint point from node 2, node-2 frame")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("orientation2", "rad",
           "frame B as a rotation vector in the node-2 frame (default: B = A at the "
           "reference)")
        .optional();
    p.choice("position_axes", kAxes, "axes of A along which the position is held")
        .defaults("xyz");
    p.choice("rotation_axes", kAxes, "components of log(A^T B) that are held")
        .defaults("xyz");
    for (const char* name : kPositionDrive)
      p.drive(name, "prescribed position component in A, m (default 0)").defaults(0.0);
    for (const char* name : kRotationDrive)
      p.drive(name, "prescribed rotation-vector component in A, rad (default 0)")
          .defaults(0.0);
  }

  TotalJoint(const alula::Params& p, const alula::Host& host)
      : host_(host),
        has1_(p.given("node1")),
        n1_(has1_ ? p.node("node1") : -1),
        n2_(p.node("node2")),
        Q1_(alula::so3::exp(p.vec3("orientation1"))),
        o2_(p.vec3("offset2")),
        position_axes_(axes_of(p.choice("position_axes"))),
        rotation_axes_(axes_of(p.choice("rotation_axes"))) {
    if (has1_ && n1_ == n2_) throw alula::Error("node1 and node2 must differ");
    if (has1_ && p.given("position1"))
      throw alula::Error("position1 places a ground frame: with node1 give offset1");
    if (!has1_ && p.given("offset1"))
      throw alula::Error(
          "offset1 is relative to node1, which is not given (ground): "
          "give position1");
    if (position_axes_.empty() && rotation_axes_.empty())
      throw alula::Error(
          "position_axes and rotation_axes are both \"none\": no equation");
    for (int i = 0; i < 3; ++i) {
      const auto check = [&](const char* name, const std::vector<int>& axes,
                             const char* which) {
        const bool used = std::find(axes.begin(), axes.end(), i) != axes.end();
        if (!used && p.given(name))
          throw alula::Error(std::string(name) + " is given but " + which +
                             " does not hold " + static_cast<char>('x' + i));
      };
      check(kPositionDrive[i], position_axes_, "position_axes");
      check(kRotationDrive[i], rotation_axes_, "rotation_axes");
      position_drive_[i] = p.drive(kPositionDrive[i]);
      rotation_drive_[i] = p.drive(kRotationDrive[i]);
    }

    Vec3 x1 = Vec3::Zero(), x2;
    Mat3 R1 = Mat3::Identity(), R2;
    host.reference(n2_, x2, R2);
    if (has1_) {
      host.reference(n1_, x1, R1);
      o1_ = p.given("offset1") ? Vec3(p.vec3("offset1"))
                               : Vec3(R1.transpose() * (x2 + R2 * o2_ - x1));
    } else {
      position1_ = p.given("position1") ? Vec3(p.vec3("position1")) : Vec3(x2 + R2 * o2_);
    }
    Q2_ = p.given("orientation2") ? alula::so3::exp(p.vec3("orientation2"))
                                  : Mat3(R2.transpose() * R1 * Q1_);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    if (has1_)
      i.nodes = {n1_, n2_};
    else
      i.nodes = {n2_};
    i.n_internal =
        static_cast<alula_index>(position_axes_.size() + rotation_axes_.size());
    i.cell_type = has1_ ? ALULA_CELL_LINE : ALULA_CELL_VERTEX;
    // Between two nodes the reactions are F at p2 and M on node 2, -F at p2 and -M on
    // node 1 (see the top): they balance at every state, consistent or not.
    if (has1_) i.flags = ALULA_FLAG_BALANCED;
    return i;
  }

  template <class E, class S>
  void residual_t(const E& e, S* f) const {
    const auto t = alula::ad::time_of(e);
    const auto drive = [&](alula_index id) {
      const alula::DriveValue d = host_.drive(id, alula::ad::value(t), e.lambda);
      return alula::ad::drive_value(t, d.value, d.rate, d.second_rate);
    };
    const int nn = has1_ ? 2 : 1;
    const auto& n2 = e.nodes[static_cast<std::size_t>(nn - 1)];
    Mat3T<S> A;
    Vec3T<S> p1;
    if (has1_) {
      const auto& n1 = e.nodes[0];
      A = n1.R * Q1_;
      p1 = n1.x + n1.R * o1_;
    } else {
      A = Q1_.cast<S>();
      p1 = position1_.cast<S>();
    }
    const Vec3T<S> r2 = n2.R * o2_;
    const Vec3T<S> p2 = n2.x + r2;
    const Vec3T<S> d = p2 - p1;

    S* g = f + 6 * nn;
    std::size_t k = 0;
    Vec3T<S> F = Vec3T<S>::Zero();
    for (int i : position_axes_) {
      g[k] = A.col(i).dot(d) - drive(position_drive_[i]);
      F += e.q[k] * A.col(i);
      ++k;
    }
    Vec3T<S> M = Vec3T<S>::Zero();
    if (!rotation_axes_.empty()) {
      const Mat3T<S> B = n2.R * Q2_;
      const Mat3T<S> AtB = A.transpose() * B;
      const Vec3T<S> phi = alula::so3::log(AtB);
      Vec3T<S> lambda_r = Vec3T<S>::Zero();
      for (int j : rotation_axes_) {
        g[k] = phi[j] - drive(rotation_drive_[j]);
        lambda_r[j] = e.q[k];
        ++k;
      }
      M = A * (alula::so3::tangent_inverse(phi).transpose() * lambda_r);
    }

    const Vec3T<S> m2 = r2.cross(F) + M;
    S* f2 = f + 6 * (nn - 1);
    for (int i = 0; i < 3; ++i) {
      f2[i] += F[i];
      f2[3 + i] += m2[i];
    }
    if (has1_) {
      const Vec3T<S> m1 = (p2 - e.nodes[0].x).cross(F) + M;
      for (int i = 0; i < 3; ++i) {
        f[i] -= F[i];
        f[3 + i] -= m1[i];
      }
    }
  }

 private:
  alula::Host host_;
  bool has1_;
  alula_index n1_, n2_;
  Mat3 Q1_, Q2_;
  Vec3 o1_ = Vec3::Zero(), o2_, position1_ = Vec3::Zero();
  std::vector<int> position_axes_, rotation_axes_;
  std::array<alula_index, 3> position_drive_{}, rotation_drive_{};
};

}  // namespace

ALULA_REGISTER_CONSTRAINT(TotalJoint, "total_joint")
ALULA_PLUGIN("total_joint", "1.0.0")
