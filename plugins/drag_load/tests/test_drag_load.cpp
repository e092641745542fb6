// drag_load: forces by hand for both laws, tributary areas of a unit square, a
// trapezoid and a triangle by hand, the drive, the exact (AD) Jacobian against central
// differences and by hand, a finite (zero) Jacobian at v = 0, the outputs, the flags,
// the refusals, generation over a mesh, and a free mass decelerating in a dynamic run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/kernel/analysis.hpp"
#include "model_fixture.hpp"

#include "plugin_checks.hpp"

namespace {

// p, q: free nodes; s0..s3 the unit square; t0..t3 a trapezoid in the x-z plane (bottom
// 2 m, top 1 m, height 1 m); r0..r2 a right triangle of area 1 m^2; u on the line of
// s0 and s1.
const char* kNodes = R"([
    {"label": "p", "position": [1, 2, 3]}, {"label": "q", "position": [-1, 0, 2]},
    {"label": "s0", "position": [0, 0, 0]}, {"label": "s1", "position": [1, 0, 0]},
    {"label": "s2", "position": [1, 1, 0]}, {"label": "s3", "position": [0, 1, 0]},
    {"label": "t0", "position": [0, 5, 0]}, {"label": "t1", "position": [2, 5, 0]},
    {"label": "t2", "position": [1.5, 5, 1]}, {"label": "t3", "position": [0.5, 5, 1]},
    {"label": "r0", "position": [0, 0, 7]}, {"label": "r1", "position": [1, 0, 7]},
    {"label": "r2", "position": [0, 2, 7]}, {"label": "u", "position": [3, 0, 0]}])";

std::string config(const std::string& contributions) {
  return R"({"alula": 1, "nodes": )" + std::string(kNodes) + R"(, "contributions": )" +
         contributions + R"(, "analysis": {"type": "check"}})";
}

const char* kInstances = R"([
    {"type": "drag_load", "label": "lin", "nodes": ["p", "q"], "law": "linear",
     "coefficient": 2},
    {"type": "drag_load", "label": "quad", "nodes": ["p", "q"], "coefficient": 2},
    {"type": "drag_load", "label": "timed", "nodes": ["p"], "law": "linear",
     "coefficient": 2, "drive": "3*t"},
    {"type": "drag_load", "label": "square", "nodes": ["s0", "s1", "s2", "s3"],
     "distribution": "area", "coefficient": 1},
    {"type": "drag_load", "label": "trapezoid", "nodes": ["t0", "t1", "t2", "t3"],
     "distribution": "area", "coefficient": 1, "law": "linear"},
    {"type": "drag_load", "label": "triangle", "nodes": ["r0", "r1", "r2"],
     "distribution": "area", "coefficient": 3}])";

ModelFixture fixture() {
  return ModelFixture({"drag_load"}, config(kInstances));
}

// p at v = (3, 0, 4) m/s (|v| = 5), q at v = (0, -1, 0) m/s.
InstanceEvalInput moving(ModelFixture& f, const std::string& label) {
  InstanceEvalInput in = f.input(label);
  v_of(in.nodes[0]) = Vector3d(3, 0, 4);
  if (in.nodes.size() > 1) v_of(in.nodes[1]) = Vector3d(0, -1, 0);
  return in;
}

std::vector<double> outputs(ModelFixture& f, const std::string& label,
                            const InstanceEvalInput& in, std::size_t n) {
  alula::kernel::Instance& inst = f.instance(label);
  const alula_eval ev = in.eval(0.0, 1.0, ALULA_ANALYSIS_DYNAMIC, 0);
  std::vector<double> out(n, 0.0);
  alula_message msg{};
  EXPECT_EQ(inst.vt().output(inst.self, &ev, out.data(), &msg), ALULA_OK) << msg.text;
  return out;
}

// The coefficient each node gets (the node output after force and power).
std::vector<double> coefficients(ModelFixture& f, const std::string& label) {
  const InstanceEvalInput in = f.input(label);
  const std::size_t n = in.nodes.size();
  const std::vector<double> out = outputs(f, label, in, 4 + n);
  return {out.begin() + 4, out.end()};
}

std::string refusal(const std::string& instance) {
  try {
    ModelFixture f({"drag_load"}, config("[" + instance + "]"));
  } catch (const alula::config::ConfigError& e) {
    return std::string(e.pointer()) + ": " + e.message();
  }
  return "no error";
}

}  // namespace

// Node rows are the resistance +c g(v) (the applied force is minus the row), no
// moments: linear 2 v, quadratic 2 |v| v. Values are small integers, exact in double
// up to the one rounding of sqrt(25) = 5 (exact): tolerance 1e-14.
TEST(DragLoad, ForcesByHand) {
  ModelFixture f = fixture();
  const VectorXd lin = f.residual("lin", moving(f, "lin"));
  const VectorXd quad = f.residual("quad", moving(f, "quad"));
  const double lin_expected[12] = {6, 0, 8, 0, 0, 0, 0, -2, 0, 0, 0, 0};
  const double quad_expected[12] = {30, 0, 40, 0, 0, 0, 0, -2, 0, 0, 0, 0};
  ASSERT_EQ(lin.size(), 12);
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(lin[i], lin_expected[i], 1e-14) << "row " << i;
    EXPECT_NEAR(quad[i], quad_expected[i], 1e-14) << "row " << i;
  }
  // At rest: no force.
  EXPECT_EQ(f.residual("quad", f.input("quad")).cwiseAbs().maxCoeff(), 0.0);
}

// The drive scales the coefficient: "3*t" at t = 0.5 s is 1.5, so 1.5 * 2 * (3, 0, 4).
TEST(DragLoad, DriveScalesTheCoefficient) {
  ModelFixture f = fixture();
  const VectorXd r = f.residual("timed", moving(f, "timed"), 0.5);
  EXPECT_NEAR(r[0], 9.0, 1e-14);
  EXPECT_NEAR(r[2], 12.0, 1e-14);
  EXPECT_EQ(f.residual("timed", moving(f, "timed"), 0.0).cwiseAbs().maxCoeff(), 0.0);
}

// Tributary areas int N_a dA. Unit square: 1/4 each. Trapezoid (corners 0, 1 at the
// 2 m base, 2, 3 at the 1 m top): with det J = (3 - eta)/8 (x-z plane, x_xi = w/2,
// w = (3 - eta)/2, z_eta = 1/2), int N_0 dA = 1/16 int (1 - eta)(3 - eta) d eta = 5/12
// = int N_1 dA and int N_2 dA = 1/16 int (1 + eta)(3 - eta) d eta = 1/3 = int N_3 dA;
// they add up to the area 1.5 m^2 (A/4 = 0.375 would be wrong). Triangle: A/3 = 1/3 m^2
// each, times c = 3. 2 x 2 Gauss is exact here, so only rounding: 1e-14.
TEST(DragLoad, TributaryAreas) {
  ModelFixture f = fixture();
  const std::vector<double> square = coefficients(f, "square");
  const std::vector<double> trapezoid = coefficients(f, "trapezoid");
  const std::vector<double> triangle = coefficients(f, "triangle");
  ASSERT_EQ(square.size(), 4u);
  ASSERT_EQ(trapezoid.size(), 4u);
  ASSERT_EQ(triangle.size(), 3u);
  const double expected[4] = {5.0 / 12.0, 5.0 / 12.0, 1.0 / 3.0, 1.0 / 3.0};
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_NEAR(square[a], 0.25, 1e-14) << a;
    EXPECT_NEAR(trapezoid[a], expected[a], 1e-14) << a;
  }
  for (std::size_t a = 0; a < 3; ++a) EXPECT_NEAR(triangle[a], 1.0, 1e-14) << a;

  // The trapezoid's forces use them: node 0 at v = (3, 0, 4), linear: 5/12 v.
  const VectorXd r = f.residual("trapezoid", moving(f, "trapezoid"));
  EXPECT_NEAR(r[0], 1.25, 1e-14);
  EXPECT_NEAR(r[2], 5.0 / 3.0, 1e-14);
}

// The AD Jacobian against central differences at a generic moving state (both laws,
// several nodes), and by hand for the quadratic law: dF/dv = c (|v| I + v v^T / |v|),
// c = 2, v = (3, 0, 4): (0,0) 2 (5 + 9/5) = 13.6, (0,2) 2 (12/5) = 4.8,
// (1,1) 2 * 5 = 10. No dependence on positions, rotations or rates.
TEST(DragLoad, JacobianIsExact) {
  ModelFixture f = fixture();
  for (const char* label : {"lin", "quad", "square", "trapezoid", "triangle"}) {
    SCOPED_TRACE(label);
    InstanceEvalInput in = f.input(label);
    for (std::size_t n = 0; n < in.nodes.size(); ++n)
      v_of(in.nodes[n]) = Vector3d(0.4 + 0.3 * static_cast<double>(n), -1.1,
                                   0.6 * static_cast<double>(n));
    expect_jacobian_matches(f, label, in);
  }
  const MatrixXd J = f.jacobian("quad", moving(f, "quad"), 1.0, 0.0);
  EXPECT_NEAR(J(0, 6), 13.6, 1e-13);
  EXPECT_NEAR(J(0, 8), 4.8, 1e-13);
  EXPECT_NEAR(J(2, 6), 4.8, 1e-13);
  EXPECT_NEAR(J(1, 7), 10.0, 1e-13);
  EXPECT_NEAR(J(2, 8), 2.0 * (5.0 + 16.0 / 5.0), 1e-13);
  EXPECT_EQ(J.leftCols(6).cwiseAbs().maxCoeff(), 0.0);  // positions, rotations
  EXPECT_EQ(f.jacobian("quad", moving(f, "quad"), 0.0, 1.0).cwiseAbs().maxCoeff(), 0.0);
  // The linear law: c I on the velocity columns.
  const MatrixXd L = f.jacobian("lin", moving(f, "lin"), 1.0, 0.0);
  EXPECT_EQ(L(0, 6), 2.0);
  EXPECT_EQ(L(0, 7), 0.0);
  EXPECT_EQ(L(9, 21), 0.0);  // q's moment rows are empty
}

// v = 0: |v| v is C1 with a zero derivative there; the Jacobian is finite and exactly
// zero (no 0 * inf = NaN from the norm), and so are the rows.
TEST(DragLoad, FiniteJacobianAtRest) {
  ModelFixture f = fixture();
  for (const char* label : {"quad", "square", "triangle"}) {
    SCOPED_TRACE(label);
    const InstanceEvalInput in = f.input(label);  // at rest
    const MatrixXd J = f.jacobian(label, in, 1.0, 0.5);
    EXPECT_TRUE(J.allFinite());
    EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
  }
  // One node at rest, one moving: only the moving node's block is non-zero.
  InstanceEvalInput in = f.input("quad");
  v_of(in.nodes[1]) = Vector3d(0, -1, 0);
  const MatrixXd J = f.jacobian("quad", in, 1.0, 0.0);
  EXPECT_TRUE(J.allFinite());
  EXPECT_EQ(J.block(0, 6, 3, 3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(J(7, 19), 2.0 * 2.0, 1e-14);  // 2 (|v| + v_y^2/|v|) = 4
  EXPECT_NEAR(J(6, 18), 2.0, 1e-14);        // 2 |v|
}

// Total force, dissipated power -sum F . v: linear 2 (3,0,4) + 2 (0,-1,0) on the
// resistance side, so F = -(6, -2, 8) N and P = 2 (25 + 1) = 52 W; the quadratic law
// gives F = -(30, -2, 40) N, P = 2 (125 + 1) = 252 W.
TEST(DragLoad, OutputsForceAndPower) {
  ModelFixture f = fixture();
  const std::vector<double> lin = outputs(f, "lin", moving(f, "lin"), 6);
  const std::vector<double> quad = outputs(f, "quad", moving(f, "quad"), 6);
  const double lin_expected[6] = {-6, 2, -8, 52, 2, 2};
  const double quad_expected[6] = {-30, 2, -40, 252, 2, 2};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(lin[static_cast<std::size_t>(i)], lin_expected[i], 1e-13) << i;
    EXPECT_NEAR(quad[static_cast<std::size_t>(i)], quad_expected[i], 1e-13) << i;
  }
}

// Objective under a superposed rotation of the whole state (forces turn with v), not
// balanced (an external load), not declared rigid-invariant (a translating body feels
// a drag).
TEST(DragLoad, Flags) {
  ModelFixture f = fixture();
  const uint32_t flags = f.instance("quad").flags();
  EXPECT_TRUE(flags & ALULA_FLAG_OBJECTIVE);
  EXPECT_FALSE(flags & ALULA_FLAG_BALANCED);
  EXPECT_FALSE(flags & ALULA_FLAG_RIGID_INVARIANT);
  for (const char* label : {"quad", "trapezoid"}) {
    InstanceEvalInput in = moving(f, label);
    expect_objective(f, label, in);
  }
  // Forces do not sum to zero.
  const VectorXd r = f.residual("quad", moving(f, "quad"));
  EXPECT_GT(std::abs(r[0] + r[6]), 1.0);
}

TEST(DragLoad, Refusals) {
  EXPECT_NE(refusal(R"({"type": "drag_load", "nodes": ["p", "q"], "coefficient": 1,
                        "distribution": "area"})")
                .find("refused its parameters: distribution 'area' needs the 4 corners "
                      "of a quad (or the 3 of a triangle), got 2 nodes"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"type": "drag_load", "nodes": ["s0", "s1", "s1", "s3"],
                        "coefficient": 1})")
                .find("node 1 and node 2 of 'nodes' are the same node"),
            std::string::npos);
  // Corners on one line: no area.
  const std::string line = refusal(R"({"type": "drag_load", "nodes": ["s0", "s1", "u"],
                                      "coefficient": 1, "distribution": "area"})");
  EXPECT_NE(line.find("span no area (a degenerate triangle)"), std::string::npos) << line;
  const std::string negative =
      refusal(R"({"type": "drag_load", "nodes": ["p"], "coefficient": -1})");
  EXPECT_NE(negative.find("/contributions/0/coefficient: value -1"), std::string::npos)
      << negative;
  const std::string law =
      refusal(R"({"type": "drag_load", "nodes": ["p"], "coefficient": 1,
                  "law": "cubic"})");
  EXPECT_NE(law.find("/contributions/0/law: unknown choice 'cubic'"), std::string::npos)
      << law;
  const std::string empty =
      refusal(R"({"type": "drag_load", "nodes": [], "coefficient": 1})");
  EXPECT_NE(empty.find("/contributions/0"), std::string::npos) << empty;
  EXPECT_NE(empty.find("at least one node"), std::string::npos) << empty;
}

// On a mesh: "elements" with distribution "area" gives each node the sum of its
// tributary areas over the quads; a 2 x 1 rectangle of 1 m squares loads the two middle
// nodes with 1/2 m^2, the corners with 1/4.
TEST(DragLoad, OverMeshElementsAndAlong) {
  ModelFixture f({"drag_load"}, R"({"alula": 1,
    "meshes": {"skin": {"type": "rectangle", "origin": [0, 0, 0], "size": [2, 1],
                        "divisions": [2, 1]},
               "spar": {"type": "line", "origin": [0, 0, 0], "end": [0, 2, 0],
                        "divisions": 4}},
    "contributions": [
      {"type": "drag_load", "label": "air", "elements": "skin",
       "distribution": "area", "coefficient": 0.735},
      {"type": "drag_load", "label": "cable", "along": "spar.all", "law": "linear",
       "coefficient": 0.1}],
    "analysis": {"type": "check"}})");
  EXPECT_EQ(f.model().instances.size(), 2u + 4u);
  const std::vector<double> c0 = coefficients(f, "air.0");
  for (double c : c0) EXPECT_NEAR(c, 0.735 * 0.25, 1e-15);
  EXPECT_EQ(f.instance("cable.3").info.n_nodes, 2);
}

// In a dynamic run a free 2 kg point mass launched at v0 = (1.5, 0, -0.5) m/s slows
// along its initial direction: linear drag m v' = -c v gives v = v0 exp(-c t / m);
// quadratic m v' = -c |v| v gives |v| = |v0| / (1 + c |v0| t / m). The drag's work is
// the lost kinetic energy. This checks the sign convention end to end.
TEST(DragLoad, FreeMassDeceleratesAsSolved) {
  for (const char* law : {"linear", "quadratic"}) {
    SCOPED_TRACE(law);
    ModelFixture f({"drag_load", "rigid_body"}, std::string(R"({"alula": 1,
      "nodes": [{"label": "p", "position": [0, 0, 0], "velocity": [1.5, 0, -0.5]}],
      "contributions": [
        {"type": "rigid_body", "node": "p", "mass": 2, "inertia": [0.1, 0.1, 0.1]},
        {"type": "drag_load", "label": "air", "nodes": ["p"], "coefficient": 0.8,
         "law": ")") + law + R"("}],
      "analysis": {"type": "dynamic", "t_end": 2, "rtol": 1e-8, "atol_velocity": 1e-9,
                   "atol_position": 1e-9},
      "output": {"vtu": false, "probes": [
        {"name": "v", "node": "p", "quantity": "velocity"},
        {"name": "work", "quantity": "work", "instances": "air"},
        {"name": "kinetic", "quantity": "kinetic_energy"}]}})");
    const auto dir =
        std::filesystem::temp_directory_path() /
        ("alula_drag_load_" + std::string(law) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const alula::kernel::AnalysisResult r = alula::kernel::run_analysis(f.built, dir);
    ASSERT_TRUE(r.ok) << r.reason;
    const double m = 2.0, c = 0.8, t = 2.0;
    const Vector3d v0(1.5, 0, -0.5);
    const double speed0 = v0.norm();
    const double ratio = std::string(law) == "linear" ? std::exp(-c * t / m)
                                                      : 1.0 / (1.0 + c * speed0 * t / m);
    const Vector3d v = ratio * v0;
    const auto& p = r.final_probes;
    const double lost = 0.5 * m * (speed0 * speed0 - v.squaredNorm());
    // Global error of IDA's BDF (order <= 2) at rtol 1e-8, atol 1e-9: measured 2e-6
    // relative on the velocity, 8e-7 on the work, twice the velocity's on the kinetic
    // energy; the bounds leave a factor 5 and still catch a wrong coefficient or sign,
    // which are O(1) changes.
    EXPECT_NEAR(p.at("v_x").get<double>(), v.x(), 1e-5 * std::abs(v.x())) << p.dump();
    EXPECT_NEAR(p.at("v_y").get<double>(), 0.0, 1e-12) << p.dump();
    EXPECT_NEAR(p.at("v_z").get<double>(), v.z(), 1e-5 * std::abs(v.z())) << p.dump();
    EXPECT_NEAR(p.at("work").get<double>(), -lost, 5e-6 * lost) << p.dump();
    const double kinetic = 0.5 * m * v.squaredNorm();
    EXPECT_NEAR(p.at("kinetic").get<double>(), kinetic, 2e-5 * kinetic) << p.dump();
    std::filesystem::remove_all(dir);
  }
}
