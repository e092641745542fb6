// The interface mapping lives in the material frame of the wing: H is built once, on the
// reference, and applied to the current support points. On the seed's wing
// (configs/mav_wing/structure_drag.json: the 12 x 6 shell mesh of the Mylar film, built
// at the top of the stroke) with a non-matching 6 x 16 vortex lattice on its planform,
// and the support points aero_coupling lays out (each film node and x +- l n, l half
// the node spacing), the whole +-40 deg stroke, the wing turned rigidly about the flap
// hinge, must carry the lattice to its reference turned by the same rotation: exactly
// (round-off) for the mappers of degree >= 1, and not for `nearest` (degree 0: the
// lattice points jump to the support points, then turn with them; the error is the
// distance to the nearest support point, not zero).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../../plugins/aero_coupling/support_points.hpp"
#include "model_fixture.hpp"

namespace {

// The wing's numbers, as configs/mav_wing/structure_drag.json states them.
constexpr double kA = 40.0 * M_PI / 180.0;  // stroke amplitude, built at +A
constexpr double kR = 0.0381, kS = 0.12344, kC = 0.0762, kR1 = 0.00406;

std::string wing_config() {
  std::ifstream in(std::string(ALULA_SOURCE_DIR) +
                   "/configs/mav_wing/structure_drag.json");
  nlohmann::json j = nlohmann::json::parse(in);
  // The lattice on the film's planform: local x chordwise downstream (global -y), local
  // y spanwise along the wing's x axis (cos A, 0, sin A), root leading edge at the
  // film's root. uvlm surfaces take plain numbers: the rotation vector in numbers.
  Eigen::Matrix3d F;
  F.col(0) = Eigen::Vector3d(0.0, -1.0, 0.0);
  F.col(1) = Eigen::Vector3d(std::cos(kA), 0.0, std::sin(kA));
  F.col(2) = F.col(0).cross(F.col(1));
  const Eigen::AngleAxisd aa(F);
  const Eigen::Vector3d rv = aa.angle() * aa.axis();
  j["aerodynamics"] = nlohmann::json::array(
      {{{"type", "uvlm"},
        {"label", "air"},
        {"surfaces",
         {{{"type", "rectangle"},
           {"chord", kC},
           {"span", kS - kR1},
           {"nc", 6},
           {"ns", 16},
           {"centered", false},
           {"origin", {(kR + kR1) * std::cos(kA), 0.0, (kR + kR1) * std::sin(kA)}},
           {"rotation", {rv.x(), rv.y(), rv.z()}}}}},
        {"dt", 0.001}}});
  j["mappers"] = nlohmann::json::array({{{"type", "mls_rbf"}, {"label", "mls"}},
                                        {{"type", "rbf_global"}, {"label", "rbf"}},
                                        {{"type", "nearest"}, {"label", "nearest"}}});
  return j.dump();
}

struct Clouds {
  std::vector<alula::Vec3> x0;  // film nodes, reference
  std::vector<alula::Mat3> R0;
  std::vector<alula::Vec3> offsets;
  Eigen::VectorXd x_a0;
};

// aero_coupling's support points ("normal" layout, automatic length) at the nodes
// turned rigidly by Q about the hinge (through the origin).
Eigen::VectorXd support_points(const Clouds& c, const Eigen::Matrix3d& Q) {
  Eigen::VectorXd s(3 * c.x0.size() * c.offsets.size());
  Eigen::Index k = 0;
  for (std::size_t n = 0; n < c.x0.size(); ++n)
    for (const alula::Vec3& o : c.offsets) {
      s.segment<3>(3 * k++) = Q * (c.x0[n] + c.R0[n] * o);
    }
  return s;
}

// The largest distance between corresponding points (rotation invariant).
double largest_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double d = 0.0;
  for (Eigen::Index p = 0; p < a.size() / 3; ++p)
    d = std::max(d, (a.segment<3>(3 * p) - b.segment<3>(3 * p)).norm());
  return d;
}

Eigen::VectorXd apply(alula::kernel::Instance& m, const Eigen::VectorXd& x_s,
                      Eigen::Index n_a) {
  Eigen::VectorXd x_a(3 * n_a);
  alula_message msg{};
  EXPECT_EQ(m.vt().mapper_apply(m.self, x_s.data(), x_a.data(), &msg), ALULA_OK)
      << msg.text;
  return x_a;
}

TEST(WingMapping, StrokeOfPlusMinus40DegMapsExactly) {
  alula::test::ModelFixture fx(
      {"shell4", "beam3", "clamp", "revolute_hinge", "rotational_spring", "drag_load",
       "rigid_body", "uvlm", "mls_rbf", "rbf_global", "nearest"},
      wing_config());
  Clouds c;
  for (const auto& n : fx.model().nodes)
    if (n.label.rfind("wing.", 0) == 0) {
      c.x0.push_back(n.x0);
      c.R0.push_back(n.R0);
    }
  ASSERT_EQ(c.x0.size(), 13u * 7u);  // the 12 x 6 film mesh
  c.offsets =
      aero_coupling::body_offsets(false, 0.5 * aero_coupling::median_spacing(c.x0));
  alula::kernel::Instance& air = fx.instance("air");
  alula_index n_a = 0;
  alula_message msg{};
  ASSERT_EQ(air.vt().aero_n_points(air.self, &n_a, &msg), ALULA_OK);
  ASSERT_EQ(n_a, 7 * 17);
  c.x_a0.resize(3 * n_a);
  ASSERT_EQ(air.vt().aero_reference_points(air.self, c.x_a0.data(), &msg), ALULA_OK);

  const Eigen::VectorXd s0 = support_points(c, Eigen::Matrix3d::Identity());
  const double span = kS;
  for (const char* label : {"mls", "rbf", "nearest"}) {
    SCOPED_TRACE(label);
    alula::kernel::Instance& m = fx.instance(label);
    ASSERT_EQ(
        m.vt().mapper_build(m.self, s0.size() / 3, s0.data(), n_a, c.x_a0.data(), &msg),
        ALULA_OK)
        << msg.text;
    int32_t declared = -1, built = -1;
    ASSERT_EQ(m.vt().mapper_order(m.self, &declared, &built, &msg), ALULA_OK);
    EXPECT_EQ(built, declared) << "no row may fall back on the wing";
    // The reference: the lattice where it is (degree >= 1 reproduces linear fields,
    // the coordinates among them).
    const double at_rest = largest_distance(apply(m, s0, n_a), c.x_a0) / span;
    // The stroke: beta(t) = A (1 - cos 2 pi f t) about +y turns the wing from +40 deg
    // down to -40 deg; every 10 deg of it.
    double worst = 0.0;
    for (int k = 0; k <= 8; ++k) {
      const double beta = k * 10.0 * M_PI / 180.0;
      const Eigen::Matrix3d Q =
          Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitY()).toRotationMatrix();
      const Eigen::VectorXd x_a = apply(m, support_points(c, Q), n_a);
      Eigen::VectorXd want(c.x_a0.size());
      for (Eigen::Index p = 0; p < n_a; ++p)
        want.segment<3>(3 * p) = Q * c.x_a0.segment<3>(3 * p);
      worst = std::max(worst, largest_distance(x_a, want) / span);
    }
    std::printf(
        "%-8s degree %d: lattice at rest within %.1e of the span, over the stroke "
        "within %.1e\n",
        label, declared, at_rest, worst);
    if (declared >= 1) {
      // Round-off of weights from small dense solves: 1e-12 of the span (0.12 pm).
      EXPECT_LT(at_rest, 1e-12);
      EXPECT_LT(worst, 1e-12);
    } else {
      // Degree 0 snaps each lattice point to one support point: off by up to half the
      // node spacing (the film's 10 x 12.7 mm cells: about 5 % of the span), rigidly.
      EXPECT_GT(at_rest, 1e-3);
      EXPECT_NEAR(worst, at_rest, 1e-12);
    }
  }
}

}  // namespace
