// aero_coupling with the analytic test model linear_aero (tests/plugins/linear_aero.cpp)
// and the rigid_attachment mapper: the residual by hand on a rotated, moving node with a
// triad, a finite rigid motion carrying the points exactly, the virtual-work identity,
// the Jacobian against central differences, the outputs, the events forwarded to the
// model, the refusals, and two dynamic runs (a free body slowed by linear drag against
// the analytic exponentials; the wake advanced at t0 and at every dt).
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "alula/kernel/analysis.hpp"
#include "model_fixture.hpp"
#include "plugin_checks.hpp"

namespace {

const char* kPlugins[] = {"aero_coupling", "rigid_attachment", "test_linear_aero",
                          "rigid_body"};

ModelFixture make(const std::string& config) {
  return ModelFixture({kPlugins[0], kPlugins[1], kPlugins[2], kPlugins[3]}, config);
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  if (p == std::string::npos) throw std::runtime_error("no '" + from + "' in the config");
  return s.replace(p, from.size(), to);
}

// The outputs of an aerodynamic model (it has no nodes: an evaluation without any).
std::vector<double> model_outputs(alula::kernel::Instance& model, double t) {
  std::vector<double> out(5, 0.0);
  alula_eval ev{};
  ev.t = t;
  ev.lambda = 1.0;
  ev.analysis = ALULA_ANALYSIS_DYNAMIC;
  alula_message msg{};
  EXPECT_EQ(model.vt().output(model.self, &ev, out.data(), &msg), ALULA_OK) << msg.text;
  return out;
}

// A carries two points of aero1 (reference orientation 0.6 rad about (1, 1, 0)); A, B, C
// carry one point each of aero3 (velocity loads) and of pos3 (-k x loads: the loads
// reveal the positions the model is given).
const char* kConfig = R"({"alula": 1,
  "nodes": [
    {"label": "A", "position": [0.3, -0.2, 0.1],
     "orientation": {"axis": [1, 1, 0], "angle": 0.6}},
    {"label": "B", "position": [1.4, 0.5, -0.3]},
    {"label": "C", "position": [-0.8, 0.9, 0.6]}],
  "aerodynamics": [
    {"type": "linear_aero", "label": "aero1", "damping": 0.8, "added_mass": 0.3,
     "free_stream": [1.5, -0.4, 0.2],
     "points": [0.45, -0.15, 0.08, 0.2, 0.0, 0.17]},
    {"type": "linear_aero", "label": "aero3", "damping": 0.7, "added_mass": 0.25,
     "free_stream": [0.5, 0, 0],
     "points": [0.35, -0.1, 0.0, 1.5, 0.4, -0.2, -0.7, 1.0, 0.65]},
    {"type": "linear_aero_not_invariant", "label": "pos3", "damping": 0,
     "stiffness": 2.0,
     "points": [0.35, -0.1, 0.0, 1.5, 0.4, -0.2, -0.7, 1.0, 0.65]}],
  "mappers": [
    {"type": "rigid_attachment", "label": "map1"},
    {"type": "rigid_attachment", "label": "map3"},
    {"type": "rigid_attachment", "label": "mapp"}],
  "contributions": [
    {"type": "aero_coupling", "label": "one", "model": "aero1", "mapper": "map1",
     "nodes": ["A"], "offset_length": 0.2, "load_scale": "2*t"},
    {"type": "aero_coupling", "label": "three", "model": "aero3", "mapper": "map3",
     "nodes": ["A", "B", "C"]},
    {"type": "aero_coupling", "label": "where", "model": "pos3", "mapper": "mapp",
     "nodes": ["A", "B", "C"], "offset_length": 0.05}],
  "analysis": {"type": "check"}})";

Matrix3d R0_of_A() {
  return rot(0.6 * Vector3d(1, 1, 0).normalized());
}

// Generic rotated, moving states of the instance's nodes (rotations beyond 1 rad).
InstanceEvalInput moving(ModelFixture& f, const std::string& label) {
  InstanceEvalInput in = f.input(label);
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    alula_node_state& s = in.nodes[n];
    const double k = 1.0 + static_cast<double>(n);
    x_of(s) += Vector3d(0.1 * k, -0.05, 0.2 / k);
    R_of(s) = rot(Vector3d(1.1, -0.4 * k, 0.7)) * R_of(s);
    v_of(s) = Vector3d(0.8, -0.3 * k, 0.5);
    w_of(s) = Vector3d(-1.2, 0.6, 0.9 / k);
    a_of(s) = Vector3d(0.4 * k, 1.1, -0.7);
    wd_of(s) = Vector3d(2.0, -0.5 * k, 0.3);
  }
  return in;
}

// linear_aero's load on a point at (v_p, a_p), scaled by lambda.
Vector3d linear_load(const Vector3d& v, const Vector3d& a, double c, double ma,
                     const Vector3d& U, double lambda) {
  return lambda * (-c * (v - U) - ma * a);
}

// (a) On one node with a triad, rotated and moving, at t = 0.75 (load_scale 2 t = 1.5):
// each point rides at x_p = x + d_p, d_p = R R0^T (x_p0 - x0), with v_p = v + w x d_p,
// a_p = a + w_dot x d_p + w x (w x d_p), so the node rows are F = -sum f_p and
// M = -sum d_p x f_p (H's rows reproduce affine functions: sum_k H_pk d_k = d_p).
TEST(AeroCoupling, ResidualByHandOnARotatedMovingNode) {
  ModelFixture f = make(kConfig);
  const InstanceEvalInput in = moving(f, "one");
  const double t = 0.75, lambda = 1.5;
  alula_node_state s = in.nodes[0];
  const Vector3d x0(0.3, -0.2, 0.1);
  const Matrix3d R = R_of(s) * R0_of_A().transpose();
  const Vector3d pts[2] = {{0.45, -0.15, 0.08}, {0.2, 0.0, 0.17}};
  Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
  for (const Vector3d& p0 : pts) {
    const Vector3d d = R * (p0 - x0);
    const Vector3d vp = v_of(s) + w_of(s).cross(d);
    const Vector3d ap = a_of(s) + wd_of(s).cross(d) + w_of(s).cross(w_of(s).cross(d));
    const Vector3d fp = linear_load(vp, ap, 0.8, 0.3, Vector3d(1.5, -0.4, 0.2), lambda);
    F -= fp;
    M -= d.cross(fp);
  }
  const VectorXd r = f.residual("one", in, t);
  ASSERT_EQ(r.size(), 6);
  // O(1) loads from O(1) terms: a few ulps of round-off; 1e-13 absolute.
  EXPECT_LT((r.head<3>() - F).cwiseAbs().maxCoeff(), 1e-13) << r.transpose();
  EXPECT_LT((r.tail<3>() - M).cwiseAbs().maxCoeff(), 1e-13) << r.transpose();
  EXPECT_GT(F.norm(), 0.5);  // not a vacuous comparison
  EXPECT_GT(M.norm(), 0.05);
}

// (b) A finite rigid motion of the three nodes (1 rad about a skew axis and a
// translation, the same for all): the model pos3 returns -k x_p, one point per node, so
// node n's force row is k x_p(n), which must be Q x_p0 + c exactly (round-off).
TEST(AeroCoupling, FiniteRigidMotionCarriesThePointsExactly) {
  ModelFixture f = make(kConfig);
  InstanceEvalInput in = f.input("where");
  const Matrix3d Q = rot(1.0 * Vector3d(1, -2, 0.5).normalized());
  const Vector3d c(0.7, -1.3, 2.1);
  for (auto& s : in.nodes) {
    x_of(s) = Q * x_of(s) + c;
    R_of(s) = Q * R_of(s);
  }
  const VectorXd r = f.residual("where", in);
  const Vector3d p0[3] = {{0.35, -0.1, 0.0}, {1.5, 0.4, -0.2}, {-0.7, 1.0, 0.65}};
  for (int n = 0; n < 3; ++n) {
    const Vector3d expected = Q * p0[n] + c;
    // r_F = -f = +k x_p with k = 2; coordinates O(1), weights O(10) (points within a
    // few offset lengths of 0.05 m of their node): round-off ~1e-14; 1e-12.
    EXPECT_LT((r.segment<3>(6 * n) / 2.0 - expected).cwiseAbs().maxCoeff(), 1e-12) << n;
  }
}

// (c) Equal virtual work: the power the model's loads deliver at the points it is given,
// sum_p f_p . v_p (computed here from the point velocities by hand), equals the
// coupling's node power output sum_n F_n . v_n + M_n . w_n and minus the residual's
// r . (v, w).
TEST(AeroCoupling, VirtualWorkOfPointLoadsEqualsNodePower) {
  ModelFixture f = make(kConfig);
  const InstanceEvalInput in = moving(f, "three");
  const Vector3d X0[3] = {{0.3, -0.2, 0.1}, {1.4, 0.5, -0.3}, {-0.8, 0.9, 0.6}};
  const Matrix3d R0[3] = {R0_of_A(), Matrix3d::Identity(), Matrix3d::Identity()};
  const Vector3d p0[3] = {{0.35, -0.1, 0.0}, {1.5, 0.4, -0.2}, {-0.7, 1.0, 0.65}};
  double P = 0.0;
  for (int n = 0; n < 3; ++n) {
    alula_node_state s = in.nodes[static_cast<std::size_t>(n)];
    const Vector3d d = R_of(s) * R0[n].transpose() * (p0[n] - X0[n]);
    const Vector3d vp = v_of(s) + w_of(s).cross(d);
    const Vector3d ap = a_of(s) + wd_of(s).cross(d) + w_of(s).cross(w_of(s).cross(d));
    P += linear_load(vp, ap, 0.7, 0.25, Vector3d(0.5, 0, 0), 1.0).dot(vp);
  }
  const std::vector<double> out = [&] {
    std::vector<double> v(7, 0.0);
    alula::kernel::Instance& inst = f.instance("three");
    const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
    alula_message msg{};
    EXPECT_EQ(inst.vt().output(inst.self, &ev, v.data(), &msg), ALULA_OK) << msg.text;
    return v;
  }();
  const VectorXd r = f.residual("three", in);
  double minus_rv = 0.0;
  for (std::size_t n = 0; n < 3; ++n) {
    alula_node_state s = in.nodes[n];
    minus_rv -= r.segment<3>(static_cast<Eigen::Index>(6 * n)).dot(v_of(s)) +
                r.segment<3>(static_cast<Eigen::Index>(6 * n + 3)).dot(w_of(s));
  }
  // Sums of O(1) products: 1e-13.
  EXPECT_NEAR(out[6], P, 1e-13 * (1.0 + std::abs(P)));
  EXPECT_NEAR(minus_rv, P, 1e-13 * (1.0 + std::abs(P)));
  EXPECT_GT(std::abs(P), 0.1);
  // The resultant about the origin: force = -sum of force rows, moment = -sum of
  // (moment rows + x_n x force rows).
  Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
  for (std::size_t n = 0; n < 3; ++n) {
    alula_node_state s = in.nodes[n];
    const Vector3d Fn = -r.segment<3>(static_cast<Eigen::Index>(6 * n));
    F += Fn;
    M += -r.segment<3>(static_cast<Eigen::Index>(6 * n + 3)) + x_of(s).cross(Fn);
  }
  EXPECT_LT((Vector3d(out[0], out[1], out[2]) - F).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((Vector3d(out[3], out[4], out[5]) - M).cwiseAbs().maxCoeff(), 1e-13);
}

// The chained Jacobian: linear_aero's is exact, and every kinematic term of the offsets
// is chained (README.md, "Jacobian"), so it matches central differences to the
// tolerance of plugin_checks.hpp (1e-7 of the largest entry) on rotated moving nodes,
// for one node and for three (coupled through H).
TEST(AeroCoupling, JacobianMatchesCentralDifferences) {
  ModelFixture f = make(kConfig);
  {
    SCOPED_TRACE("one node");
    expect_jacobian_matches(f, "one", moving(f, "one"), 1e-7, 0.75);
  }
  {
    SCOPED_TRACE("three nodes");
    expect_jacobian_matches(f, "three", moving(f, "three"));
  }
  {
    SCOPED_TRACE("position loads");
    expect_jacobian_matches(f, "where", moving(f, "where"));
  }
}

// Events: next_event forwards the model's (linear_aero: n dt, dt = 0.1 by default);
// event advances the model at the carried points: its mean point velocity then equals
// the mean of v + w x d_p over the points, which enters every later load as -h v_mean.
TEST(AeroCoupling, EventsAreForwardedToTheModel) {
  ModelFixture f = make(kConfig);
  alula::kernel::Instance& inst = f.instance("three");
  alula_message msg{};
  double te = 0.0;
  ASSERT_EQ(inst.vt().next_event(inst.self, 0.25, &te, &msg), ALULA_OK) << msg.text;
  EXPECT_DOUBLE_EQ(te, 0.30000000000000004);  // 3 * 0.1 in binary
  ASSERT_EQ(inst.vt().next_event(inst.self, 0.0, &te, &msg), ALULA_OK);
  EXPECT_DOUBLE_EQ(te, 0.1);
  const InstanceEvalInput in = moving(f, "three");
  const alula_eval ev = in.eval(0.3, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  ASSERT_EQ(inst.vt().event(inst.self, &ev, &msg), ALULA_OK) << msg.text;
  const std::vector<double> out = model_outputs(f.instance("aero3"), 0.3);
  EXPECT_EQ(out[0], 1.0);  // one advance
  EXPECT_EQ(out[1], 0.3);  // at the event's time
  const Vector3d X0[3] = {{0.3, -0.2, 0.1}, {1.4, 0.5, -0.3}, {-0.8, 0.9, 0.6}};
  const Matrix3d R0[3] = {R0_of_A(), Matrix3d::Identity(), Matrix3d::Identity()};
  const Vector3d p0[3] = {{0.35, -0.1, 0.0}, {1.5, 0.4, -0.2}, {-0.7, 1.0, 0.65}};
  Vector3d mean = Vector3d::Zero();
  for (int n = 0; n < 3; ++n) {
    alula_node_state s = in.nodes[static_cast<std::size_t>(n)];
    mean +=
        (v_of(s) + w_of(s).cross(R_of(s) * R0[n].transpose() * (p0[n] - X0[n]))) / 3.0;
  }
  EXPECT_LT((Vector3d(out[2], out[3], out[4]) - mean).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(AeroCoupling, RefusesWrongPeersAndLayouts) {
  // The mapper label names an aerodynamic model: the first hook says which.
  const std::string bad =
      replace_once(kConfig, R"("mapper": "map1")", R"("mapper": "aero3")");
  ModelFixture f = make(bad);
  alula::kernel::Instance& inst = f.instance("one");
  const InstanceEvalInput in = f.input("one");
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  std::vector<double> r(6, 0.0);
  alula_message msg{};
  EXPECT_EQ(inst.vt().residual(inst.self, &ev, r.data(), &msg), ALULA_FATAL);
  EXPECT_NE(std::string(msg.text).find("'aero3'"), std::string::npos) << msg.text;
  // The "normal" layout gives rigid_attachment 3 support points per node: refused by
  // the mapper at its build, with its reason.
  const std::string normal =
      replace_once(kConfig, R"("nodes": ["A"], "offset_length": 0.2)",
                   R"("offsets": "normal", "nodes": ["A"], "offset_length": 0.2)");
  ModelFixture g = make(normal);
  alula::kernel::Instance& gi = g.instance("one");
  const InstanceEvalInput gin = g.input("one");
  const alula_eval gev = gin.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  EXPECT_EQ(gi.vt().residual(gi.self, &gev, r.data(), &msg), ALULA_FATAL);
  EXPECT_NE(std::string(msg.text).find("not whole groups"), std::string::npos)
      << msg.text;
}

// Two identical linear_aero models (with a history term, so the order of advance and
// load evaluation shows) on node A, one carried by a strong coupling, one by a loose one.
const char* kSchemes = R"({"alula": 1,
  "nodes": [
    {"label": "A", "position": [0.3, -0.2, 0.1],
     "orientation": {"axis": [1, 1, 0], "angle": 0.6}}],
  "aerodynamics": [
    {"type": "linear_aero", "label": "as", "damping": 0.8, "added_mass": 0.3,
     "history": 0.9, "free_stream": [1.5, -0.4, 0.2],
     "points": [0.45, -0.15, 0.08, 0.2, 0.0, 0.17, 0.1, -0.3, 0.05]},
    {"type": "linear_aero", "label": "al", "damping": 0.8, "added_mass": 0.3,
     "history": 0.9, "free_stream": [1.5, -0.4, 0.2],
     "points": [0.45, -0.15, 0.08, 0.2, 0.0, 0.17, 0.1, -0.3, 0.05]}],
  "mappers": [
    {"type": "rigid_attachment", "label": "ms"},
    {"type": "rigid_attachment", "label": "ml"}],
  "contributions": [
    {"type": "aero_coupling", "label": "strong", "model": "as", "mapper": "ms",
     "nodes": ["A"], "offset_length": 0.2, "load_scale": "2*t"},
    {"type": "aero_coupling", "label": "loose", "model": "al", "mapper": "ml",
     "nodes": ["A"], "offset_length": 0.2, "load_scale": "2*t", "scheme": "loose"}],
  "analysis": {"type": "check"}})";

void fire_event(alula::kernel::Instance& inst, const InstanceEvalInput& in, double t) {
  const alula_eval ev = in.eval(t, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula_message msg{};
  ASSERT_EQ(inst.vt().event(inst.self, &ev, &msg), ALULA_OK) << msg.text;
}

// Another generic state of A (different x, R, v, w, a, w_dot from `moving`).
InstanceEvalInput moved_again(ModelFixture& f, const std::string& label) {
  InstanceEvalInput in = moving(f, label);
  alula_node_state& s = in.nodes[0];
  x_of(s) += Vector3d(-0.4, 0.3, 0.25);
  R_of(s) = rot(Vector3d(-0.3, 0.8, 0.2)) * R_of(s);
  v_of(s) = Vector3d(-1.1, 0.2, 0.9);
  w_of(s) = Vector3d(0.4, -1.5, 0.3);
  a_of(s) = Vector3d(2.0, -0.6, 0.1);
  wd_of(s) = Vector3d(-0.8, 0.3, 1.7);
  return in;
}

// scheme loose: after an event at the state e (t = 0.75), the residual at e equals the
// strong scheme's at e with the same model history (the loads are those of the accepted
// state after the advance), and it does not change when the node state (and t) changes
// within the step. Before any event the lagged loads are zero.
TEST(AeroCoupling, LooseResidualIsTheStrongOneAtTheEventAndHeld) {
  ModelFixture f = make(kSchemes);
  const InstanceEvalInput at = moving(f, "loose"), other = moved_again(f, "loose");
  EXPECT_EQ(f.residual("loose", at, 0.75).cwiseAbs().maxCoeff(), 0.0) << "before t0";
  fire_event(f.instance("strong"), at, 0.75);
  fire_event(f.instance("loose"), at, 0.75);
  const VectorXd rs = f.residual("strong", at, 0.75);
  const VectorXd rl = f.residual("loose", at, 0.75);
  // The same arithmetic in another order (stored, then subtracted): round-off of O(1)
  // loads, 1e-13.
  EXPECT_LT((rl - rs).cwiseAbs().maxCoeff(), 1e-13) << rl.transpose() << "\n"
                                                    << rs.transpose();
  EXPECT_GT(rs.head<3>().norm(), 0.5);  // not a vacuous comparison
  // Within the step: another state and time give the same residual, bit for bit, while
  // the strong one moves by O(1).
  const VectorXd rl2 = f.residual("loose", other, 0.8);
  EXPECT_EQ((rl2 - rl).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((f.residual("strong", other, 0.8) - rs).cwiseAbs().maxCoeff(), 0.1);
  // Its Jacobian is exactly zero (central differences of a constant residual).
  const MatrixXd J = f.jacobian("loose", other, 1.0, 3.0, 0.8);
  EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
  // Outputs: the held loads, their resultant about the origin and power at the row's
  // state.
  std::vector<double> out(7, 0.0);
  alula::kernel::Instance& li = f.instance("loose");
  const alula_eval ev = other.eval(0.8, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  alula_message msg{};
  ASSERT_EQ(li.vt().output(li.self, &ev, out.data(), &msg), ALULA_OK) << msg.text;
  alula_node_state s = other.nodes[0];
  const Vector3d F = -rl.head<3>(), M = -rl.tail<3>();
  EXPECT_LT((Vector3d(out[0], out[1], out[2]) - F).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT(
      (Vector3d(out[3], out[4], out[5]) - (M + x_of(s).cross(F))).cwiseAbs().maxCoeff(),
      1e-13);
  EXPECT_NEAR(out[6], F.dot(v_of(s)) + M.dot(w_of(s)), 1e-13);
}

// The lagged loads are the loose coupling's saved state: a checkpoint taken after one
// event and loaded after another restores the first event's residual exactly.
TEST(AeroCoupling, LooseLoadsAreRestoredFromACheckpoint) {
  ModelFixture f = make(kSchemes);
  alula::kernel::Instance& li = f.instance("loose");
  const InstanceEvalInput at = moving(f, "loose"), other = moved_again(f, "loose");
  fire_event(li, at, 0.75);
  const VectorXd r1 = f.residual("loose", at, 0.75);
  alula_message msg{};
  alula_index n = 0;
  ASSERT_EQ(li.vt().state_size(li.self, &n, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(n, static_cast<alula_index>(6 * sizeof(double)));
  std::vector<unsigned char> buf(static_cast<std::size_t>(n));
  ASSERT_EQ(li.vt().save_state(li.self, buf.data(), n, &msg), ALULA_OK) << msg.text;
  fire_event(li, other, 0.8);
  const VectorXd r2 = f.residual("loose", at, 0.8);
  EXPECT_GT((r2 - r1).cwiseAbs().maxCoeff(), 0.1);  // the second event changed them
  ASSERT_EQ(li.vt().load_state(li.self, buf.data(), n, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ((f.residual("loose", other, 0.8) - r1).cwiseAbs().maxCoeff(), 0.0);
  // The strong scheme keeps no state.
  alula::kernel::Instance& si = f.instance("strong");
  ASSERT_EQ(si.vt().state_size(si.self, &n, &msg), ALULA_OK) << msg.text;
  EXPECT_EQ(n, 0);
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::filesystem::path kData =
    std::filesystem::path(ALULA_SOURCE_DIR) / "plugins/aero_coupling/tests/data";

// (d) A free rigid body (m = 2 kg, isotropic J = 0.05 kg m^2) carrying six points at
// +-r e_i (r = 0.1 m) of linear_aero (c = 0.4 N s/m per point, no free stream, no added
// mass, no history), launched at v0 and w0: the points' loads sum to -6 c v (sum d = 0)
// and their moment to -c sum d x (w x d) = -4 c r^2 w (for this symmetric set), so
//     v = v0 exp(-6 c t / m),   w = w0 exp(-4 c r^2 t / J),
// and the drag's work is the lost kinetic energy.
TEST(AeroCoupling, FreeBodyDeceleratesUnderLinearDrag) {
  ModelFixture f = make(read_file(kData / "free_body_drag.json"));
  const auto dir = std::filesystem::temp_directory_path() /
                   ("alula_aero_coupling_drag_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const alula::kernel::AnalysisResult r = alula::kernel::run_analysis(f.built, dir);
  ASSERT_TRUE(r.ok) << r.reason;
  const double m = 2.0, J = 0.05, c = 0.4, rr = 0.1, t = 1.5;
  const Vector3d v0(1.2, -0.4, 0.3), w0(0.5, 2.0, -1.0);
  const Vector3d v = std::exp(-6.0 * c * t / m) * v0;
  const Vector3d w = std::exp(-4.0 * c * rr * rr * t / J) * w0;
  const auto& p = r.final_probes;
  // IDA at rtol 1e-9 (output every 0.05 s): measured 1.9e-7 m/s on v (1.4e-7 of |v0|)
  // and 6e-9 rad/s on w at t = 1.5 s; 1e-6 of the initial value leaves a margin of 7
  // and still catches a wrong coefficient, arm or sign (O(1) changes of the decay).
  for (int k = 0; k < 3; ++k) {
    const char* xyz[] = {"x", "y", "z"};
    EXPECT_NEAR(p.at(std::string("v_") + xyz[k]).get<double>(), v[k], 1e-6 * v0.norm())
        << p.dump();
    EXPECT_NEAR(p.at(std::string("w_") + xyz[k]).get<double>(), w[k], 1e-6 * w0.norm())
        << p.dump();
  }
  const double lost = 0.5 * m * (v0.squaredNorm() - v.squaredNorm()) +
                      0.5 * J * (w0.squaredNorm() - w.squaredNorm());
  EXPECT_NEAR(p.at("work").get<double>(), -lost, 1e-5 * lost) << p.dump();
  std::filesystem::remove_all(dir);
}

// (e) In a dynamic run the kernel calls the coupling's event once at t0 and at every
// event time the model names (linear_aero dt = 0.05 over t_end = 0.5: t0 and 10 more),
// and the coupling advances the model each time: 11 advances, the last at t_end.
TEST(AeroCoupling, ModelAdvancesAtStartAndEveryDt) {
  const std::string cfg = replace_once(read_file(kData / "free_body_drag.json"),
                                       R"("t_end": 1.5)", R"("t_end": 0.5)");
  ModelFixture f = make(cfg);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("alula_aero_coupling_events_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const alula::kernel::AnalysisResult r = alula::kernel::run_analysis(f.built, dir);
  ASSERT_TRUE(r.ok) << r.reason;
  const std::vector<double> out = model_outputs(f.instance("aero"), 0.5);
  EXPECT_EQ(out[0], 11.0) << "advances";
  EXPECT_NEAR(out[1], 0.5, 1e-12) << "time of the last advance";
  std::filesystem::remove_all(dir);
}

}  // namespace
