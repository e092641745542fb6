// Quad meshes ("meshes": structured, and imported from Gmsh), node-set objects ("where",
// "nearest", "union") and instance generation ("elements", "for_each_node"): generated
// geometry, orientation of the quads about the stated normal, generated names, and every
// error path (pointer and the words saying what was expected).
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/kernel/schema_document.hpp"
#include "config_cases.hpp"
#include "model_fixture.hpp"

namespace {

using alula::config::ConfigError;
using alula::kernel::Mesh;
using alula::kernel::Model;
using alula::test::config;
using alula::test::error_of;
using alula::test::expect_error;
using alula::test::ModelFixture;
using alula::test::Sections;
using alula::test::set_labels;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
const std::initializer_list<std::string> kPlugins = {"gravity", "clamp", "nodal_force",
                                                     "total_joint"};

const char* kPlate =
    R"({"plate": {"type": "rectangle", "origin": [1, 2, 3], "size": [0.3, 0.2],
                  "divisions": [3, 2]}})";
// Integer coordinates: distances compare exactly (ties in "nearest").
const char* kSquare =
    R"({"plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [2, 2],
                  "divisions": [2, 2]}})";

const Vector3d& x0(const Model& m, const std::string& label) {
  return m.nodes[static_cast<std::size_t>(m.node_ids.at(label))].x0;
}

// Counter-clockwise about n: the cross product of the diagonals points along n.
void expect_ccw(const Mesh& mesh,
                const std::function<Vector3d(const Vector3d&)>& normal) {
  ASSERT_FALSE(mesh.quads.empty());
  for (std::size_t k = 0; k < mesh.quads.size(); ++k) {
    const auto& q = mesh.quads[k];
    auto p = [&](int c) { return mesh.positions[static_cast<std::size_t>(q[c])]; };
    const Vector3d centroid = (p(0) + p(1) + p(2) + p(3)) / 4.0;
    const double d = (p(2) - p(0)).cross(p(3) - p(1)).dot(normal(centroid));
    EXPECT_GT(d, 0.0) << mesh.name << " quad " << k;
  }
}

// The frame of {"x": x, "y": y}, computed here independently of the kernel.
Eigen::Matrix3d frame(const Vector3d& x, const Vector3d& y) {
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(2) = x.cross(y).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

const char* kAxes = R"({"x": [0, 1, 1], "y": [-1, 0, 0.3]})";
Eigen::Matrix3d rotated() {
  return frame(Vector3d(0, 1, 1), Vector3d(-1, 0, 0.3));
}

}  // namespace

// ------------------------------------------------------------------ rectangle

TEST(Meshes, RectangleNodesAndPositions) {
  ModelFixture f(kPlugins, config({.meshes = kPlate}));
  const Model& m = f.model();
  ASSERT_EQ(m.nodes.size(), 12u);
  const Mesh& mesh = m.meshes.at("plate");
  EXPECT_EQ(mesh.type, "rectangle");
  EXPECT_EQ(mesh.pointer, "/meshes/plate");
  EXPECT_EQ(mesh.quads.size(), 6u);
  ASSERT_EQ(mesh.node_ids.size(), 12u);
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 3; ++i) {
      const std::string label = "plate." + std::to_string(i) + "." + std::to_string(j);
      const auto id = m.node_ids.at(label);
      const auto& n = m.nodes[static_cast<std::size_t>(id)];
      EXPECT_NEAR((n.x0 - Vector3d(1 + 0.1 * i, 2 + 0.1 * j, 3)).norm(), 0.0, 1e-14)
          << label;
      EXPECT_TRUE(n.R0.isIdentity(0.0));
      EXPECT_TRUE(n.v0.isZero(0.0) && n.w0.isZero(0.0));
      EXPECT_EQ(n.pointer, "/meshes/plate");
      EXPECT_EQ(mesh.node_ids[static_cast<std::size_t>(j * 4 + i)], id);  // i fastest
      EXPECT_EQ(mesh.labels[static_cast<std::size_t>(j * 4 + i)], label);
    }
  // The far corner exactly.
  EXPECT_NEAR((x0(m, "plate.3.2") - Vector3d(1.3, 2.2, 3)).norm(), 0.0, 1e-14);
  expect_ccw(mesh, [](const Vector3d&) { return Vector3d::UnitZ(); });
  // Quad (i, j) = j * n1 + i starts at node (i, j).
  EXPECT_EQ(mesh.quads[4][0], 5);  // quad (1, 1) at node (1, 1) = 1 * 4 + 1
}

TEST(Meshes, RectangleAcceptsExpressions) {
  ModelFixture f(
      kPlugins, config({.constants = R"({"L": 0.4, "n": 4})",
                        .meshes = R"({"p": {"type": "rectangle", "origin": [0, "-L/2", 0],
                                      "size": ["L", "L/2"], "divisions": ["n", "n/2"]}})"}));
  const Model& m = f.model();
  EXPECT_EQ(m.nodes.size(), 15u);
  EXPECT_NEAR((x0(m, "p.4.2") - Vector3d(0.4, 0, 0)).norm(), 0.0, 1e-14);
}

TEST(Meshes, RectangleWithRotatedAxes) {
  ModelFixture f(kPlugins, config({.meshes = std::string(R"({"p": {"type": "rectangle",
      "origin": [1, 0, 0], "size": [2, 1], "divisions": [4, 3], "axes": )") +
                                             kAxes + "}}"}));
  const Model& m = f.model();
  const Eigen::Matrix3d R = rotated();
  EXPECT_NEAR((x0(m, "p.4.0") - (Vector3d(1, 0, 0) + 2 * R.col(0))).norm(), 0.0, 1e-14);
  EXPECT_NEAR((x0(m, "p.0.3") - (Vector3d(1, 0, 0) + R.col(1))).norm(), 0.0, 1e-14);
  EXPECT_NEAR((x0(m, "p.4.3") - (Vector3d(1, 0, 0) + 2 * R.col(0) + R.col(1))).norm(),
              0.0, 1e-14);
  const Vector3d n = R.col(2);
  expect_ccw(m.meshes.at("p"), [&](const Vector3d&) { return n; });
}

TEST(Meshes, RectangleEdgeSets) {
  ModelFixture f(kPlugins, config({.meshes = kSquare}));
  const Model& m = f.model();
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "plate.x0"), (V{"plate.0.0", "plate.0.1", "plate.0.2"}));
  EXPECT_EQ(set_labels(m, "plate.x1"), (V{"plate.2.0", "plate.2.1", "plate.2.2"}));
  EXPECT_EQ(set_labels(m, "plate.y0"), (V{"plate.0.0", "plate.1.0", "plate.2.0"}));
  EXPECT_EQ(set_labels(m, "plate.y1"), (V{"plate.0.2", "plate.1.2", "plate.2.2"}));
  EXPECT_EQ(set_labels(m, "plate.x0y0"), (V{"plate.0.0"}));
  EXPECT_EQ(set_labels(m, "plate.x1y0"), (V{"plate.2.0"}));
  EXPECT_EQ(set_labels(m, "plate.x0y1"), (V{"plate.0.2"}));
  EXPECT_EQ(set_labels(m, "plate.x1y1"), (V{"plate.2.2"}));
  EXPECT_EQ(m.node_sets.at("plate.all").size(), 9u);
  EXPECT_EQ(set_labels(m, "plate.all").front(), "plate.0.0");
  EXPECT_EQ(set_labels(m, "plate.all")[1], "plate.1.0");
  EXPECT_EQ(m.meshes.at("plate").node_sets.size(), 9u);
}

// ------------------------------------------------------------------ annular sector

TEST(Meshes, AnnularSectorPositionsAndEdges) {
  ModelFixture f(kPlugins, config({.meshes = R"({"ring": {"type": "annular_sector",
      "centre": [1, 1, 0], "inner_radius": 0.1, "outer_radius": 0.3,
      "angles": [0, "pi/2"], "divisions": [2, 4]}})"}));
  const Model& m = f.model();
  const Mesh& mesh = m.meshes.at("ring");
  ASSERT_EQ(mesh.n_nodes(), 15u);
  EXPECT_EQ(mesh.quads.size(), 8u);
  const Vector3d c(1, 1, 0);
  for (const auto& l : set_labels(m, "ring.inner"))
    EXPECT_NEAR((x0(m, l) - c).norm(), 0.1, 1e-14) << l;
  for (const auto& l : set_labels(m, "ring.outer"))
    EXPECT_NEAR((x0(m, l) - c).norm(), 0.3, 1e-14) << l;
  for (const auto& l : set_labels(m, "ring.start")) EXPECT_EQ(x0(m, l).y(), 1.0) << l;
  for (const auto& l : set_labels(m, "ring.end"))
    EXPECT_NEAR(x0(m, l).x(), 1.0, 1e-14) << l;
  EXPECT_NEAR(
      (x0(m, "ring.1.2") - (c + 0.2 * Vector3d(std::cos(kPi / 4), std::sin(kPi / 4), 0)))
          .norm(),
      0.0, 1e-14);
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "ring.inner"),
            (V{"ring.0.0", "ring.0.1", "ring.0.2", "ring.0.3", "ring.0.4"}));
  EXPECT_EQ(set_labels(m, "ring.outer").back(), "ring.2.4");
  EXPECT_EQ(set_labels(m, "ring.start"), (V{"ring.0.0", "ring.1.0", "ring.2.0"}));
  EXPECT_EQ(set_labels(m, "ring.end"), (V{"ring.0.4", "ring.1.4", "ring.2.4"}));
  expect_ccw(mesh, [](const Vector3d&) { return Vector3d::UnitZ(); });
}

TEST(Meshes, AnnularSectorNormalStaysPlusZ) {
  // Decreasing angles, rotated axes, and a full-circle slit plate from r0 = 0.
  ModelFixture f(kPlugins, config({.meshes = std::string(R"({
      "back": {"type": "annular_sector", "centre": [0, 0, 0], "inner_radius": 0.5,
               "outer_radius": 1, "angles": ["pi", "pi/3"], "divisions": [2, 5]},
      "turned": {"type": "annular_sector", "centre": [0, 0, 1], "inner_radius": 0.5,
                 "outer_radius": 1, "angles": [0, 3], "divisions": [2, 5], "axes": )") +
                                             kAxes + R"(},
      "slit": {"type": "annular_sector", "centre": [0, 0, 0], "inner_radius": 0,
               "outer_radius": 1, "angles": [0, "2*pi"], "divisions": [1, 8]}})"}));
  const Model& m = f.model();
  expect_ccw(m.meshes.at("back"), [](const Vector3d&) { return Vector3d::UnitZ(); });
  const Vector3d n = rotated().col(2);
  expect_ccw(m.meshes.at("turned"), [&](const Vector3d&) { return n; });
  EXPECT_NEAR((x0(m, "turned.2.0") - (Vector3d(0, 0, 1) + rotated().col(0))).norm(), 0.0,
              1e-14);
  expect_ccw(m.meshes.at("slit"), [](const Vector3d&) { return Vector3d::UnitZ(); });
  // A full turn keeps distinct nodes at both ends of the slit.
  EXPECT_EQ(m.meshes.at("slit").n_nodes(), 18u);
  EXPECT_NE(m.node_ids.at("slit.1.0"), m.node_ids.at("slit.1.8"));
  EXPECT_NEAR((x0(m, "slit.1.0") - x0(m, "slit.1.8")).norm(), 0.0, 1e-14);
  EXPECT_NEAR(x0(m, "slit.0.3").norm(), 0.0, 1e-14);
}

// ------------------------------------------------------------------ cylindrical sector

TEST(Meshes, CylindricalSectorPositionsNormalsAndEdges) {
  ModelFixture f(kPlugins, config({.meshes = R"({"tube": {"type": "cylindrical_sector",
      "centre": [0, 0, 1], "radius": 0.5, "length": 2, "angles": [0, "pi"],
      "divisions": [3, 6]}})"}));
  const Model& m = f.model();
  const Mesh& mesh = m.meshes.at("tube");
  ASSERT_EQ(mesh.n_nodes(), 28u);
  EXPECT_EQ(mesh.quads.size(), 18u);
  for (const auto& p : mesh.positions) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.5, 1e-14);
    EXPECT_GE(p.z(), 1.0);
    EXPECT_LE(p.z(), 3.0);
  }
  for (const auto& l : set_labels(m, "tube.z0")) EXPECT_EQ(x0(m, l).z(), 1.0) << l;
  for (const auto& l : set_labels(m, "tube.z1")) EXPECT_EQ(x0(m, l).z(), 3.0) << l;
  EXPECT_NEAR((x0(m, "tube.3.6") - Vector3d(-0.5, 0, 3)).norm(), 0.0, 1e-14);
  EXPECT_EQ(x0(m, "tube.2.0"), Vector3d(0.5, 0, 1 + 2.0 * 2 / 3));
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "tube.start"),
            (V{"tube.0.0", "tube.1.0", "tube.2.0", "tube.3.0"}));
  EXPECT_EQ(set_labels(m, "tube.end"),
            (V{"tube.0.6", "tube.1.6", "tube.2.6", "tube.3.6"}));
  EXPECT_EQ(set_labels(m, "tube.z0").size(), 7u);
  EXPECT_EQ(set_labels(m, "tube.z0")[1], "tube.0.1");
  EXPECT_EQ(set_labels(m, "tube.z1").back(), "tube.3.6");
  // Outward: the radial direction at the quad's centroid.
  expect_ccw(mesh,
             [](const Vector3d& c) { return Vector3d(c.x(), c.y(), 0).normalized(); });
}

TEST(Meshes, CylindricalSectorOutwardWithDecreasingAnglesAndRotatedAxes) {
  ModelFixture f(kPlugins, config({.meshes = std::string(R"({
      "back": {"type": "cylindrical_sector", "centre": [0, 0, 0], "radius": 1,
               "length": 1, "angles": ["2*pi", 0], "divisions": [2, 12]},
      "turned": {"type": "cylindrical_sector", "centre": [1, 2, 3], "radius": 0.2,
                 "length": 0.5, "angles": [-1, 1], "divisions": [2, 4], "axes": )") +
                                             kAxes + "}}"}));
  const Model& m = f.model();
  expect_ccw(m.meshes.at("back"),
             [](const Vector3d& c) { return Vector3d(c.x(), c.y(), 0).normalized(); });
  const Eigen::Matrix3d R = rotated();
  const Vector3d c0(1, 2, 3);
  expect_ccw(m.meshes.at("turned"), [&](const Vector3d& c) {
    const Vector3d d = c - c0;
    return Vector3d(d - d.dot(R.col(2)) * R.col(2)).normalized();  // off the axis ez
  });
  EXPECT_NEAR((x0(m, "turned.2.0") -
               (c0 + 0.5 * R.col(2) +
                0.2 * (std::cos(-1.0) * R.col(0) + std::sin(-1.0) * R.col(1))))
                  .norm(),
              0.0, 1e-14);
}

// ------------------------------------------------------------------ spherical sector

TEST(Meshes, SphericalSectorPositionsNormalsAndEdges) {
  ModelFixture f(kPlugins, config({.meshes = R"({"dome": {"type": "spherical_sector",
      "centre": [0, 0, 1], "radius": 10, "latitudes": [0, "72*deg"],
      "angles": [0, "pi/2"], "divisions": [4, 6]},
      "down": {"type": "spherical_sector", "centre": [0, 0, 0], "radius": 1,
      "latitudes": ["60*deg", "-30*deg"], "angles": [0, 1], "divisions": [3, 2]}})"}));
  const Model& m = f.model();
  const Mesh& mesh = m.meshes.at("dome");
  ASSERT_EQ(mesh.n_nodes(), 35u);
  EXPECT_EQ(mesh.quads.size(), 24u);
  for (const auto& p : mesh.positions)
    EXPECT_NEAR((p - Vector3d(0, 0, 1)).norm(), 10.0, 1e-13);
  for (const auto& l : set_labels(m, "dome.lat0")) EXPECT_EQ(x0(m, l).z(), 1.0) << l;
  const double top = 1.0 + 10.0 * std::sin(72.0 * std::numbers::pi / 180.0);
  for (const auto& l : set_labels(m, "dome.lat1")) EXPECT_NEAR(x0(m, l).z(), top, 1e-13);
  EXPECT_NEAR((x0(m, "dome.0.0") - Vector3d(10, 0, 1)).norm(), 0.0, 1e-14);
  EXPECT_NEAR((x0(m, "dome.0.6") - Vector3d(0, 10, 1)).norm(), 0.0, 1e-13);
  EXPECT_EQ(set_labels(m, "dome.start").size(), 5u);
  EXPECT_EQ(set_labels(m, "dome.end").back(), "dome.4.6");
  // Outward: from the centre, for increasing and for decreasing latitudes.
  expect_ccw(mesh,
             [](const Vector3d& c) { return (c - Vector3d(0, 0, 1)).normalized(); });
  expect_ccw(m.meshes.at("down"), [](const Vector3d& c) { return c.normalized(); });
}

// ------------------------------------------------------------------ node-set objects

TEST(Meshes, WhereSelectsByReferencePosition) {
  ModelFixture f(kPlugins,
                 config({.constants = R"({"b": 0.2})",
                         .nodes = R"([{"label": "far", "position": [1, 2.2, 3]}])",
                         .meshes = kPlate,
                         .node_sets = R"({
      "corner": {"mesh": "plate", "where": "x <= 1.1 + 1e-9 && y <= 2 + b/2 + 1e-9"},
      "top": {"where": "abs(y - 2.2) < 1e-9"}})"}));
  const Model& m = f.model();
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "corner"),
            (V{"plate.0.0", "plate.1.0", "plate.0.1", "plate.1.1"}));
  // Without "mesh": every node of the model, in model order.
  EXPECT_EQ(set_labels(m, "top"),
            (V{"far", "plate.0.2", "plate.1.2", "plate.2.2", "plate.3.2"}));
}

TEST(Meshes, NearestPicksOneNodeFirstOnTies) {
  ModelFixture f(
      kPlugins, config({.nodes = R"([{"label": "n", "position": [1.9, 0.1, 0]}])",
                        .meshes = kSquare,
                        .node_sets = R"({"tie": {"mesh": "plate", "nearest": [0.5, 0, 0]},
                          "in_mesh": {"mesh": "plate", "nearest": [1.9, 0.1, 0]},
                          "any": {"nearest": ["2 - 0.1", 0.1, 0]}})"}));
  const Model& m = f.model();
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "tie"), (V{"plate.0.0"}));
  EXPECT_EQ(set_labels(m, "in_mesh"), (V{"plate.2.0"}));
  EXPECT_EQ(set_labels(m, "any"), (V{"n"}));
}

TEST(Meshes, UnionKeepsOrderDropsDuplicatesAnyOrder) {
  ModelFixture f(kPlugins, config({.meshes = kSquare, .node_sets = R"({
      "a": {"union": ["z", "plate.y0"]},
      "z": {"union": ["plate.x0", "listed"]},
      "listed": ["plate.1.1", "plate.0.0"]})"}));
  const Model& m = f.model();
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "z"), (V{"plate.0.0", "plate.0.1", "plate.0.2", "plate.1.1"}));
  EXPECT_EQ(set_labels(m, "a"), (V{"plate.0.0", "plate.0.1", "plate.0.2", "plate.1.1",
                                   "plate.1.0", "plate.2.0"}));
}

TEST(Meshes, GeneratedSetsServeNodeListParameters) {
  ModelFixture f(kPlugins, config({.meshes = kSquare,
                                   .contributions = R"([{"type": "gravity", "label": "g",
                                       "nodes": "plate.x1", "mass": 1}])"}));
  const auto& info = f.instance("g").info;
  ASSERT_EQ(info.n_nodes, 3);
  EXPECT_EQ(info.nodes[2], f.model().node_ids.at("plate.2.2"));
}

// ------------------------------------------------------------------ instance generation

TEST(Meshes, ElementsMakeOneInstancePerQuad) {
  ModelFixture f(kPlugins, config({.meshes = kPlate, .contributions = R"([
      {"type": "gravity", "label": "w", "elements": "plate", "mass": 0.25},
      {"type": "gravity", "elements": "plate", "mass": 1}])"}));
  const Model& m = f.model();
  const Mesh& mesh = m.meshes.at("plate");
  ASSERT_EQ(m.instances.size(), 12u);
  for (std::size_t k = 0; k < mesh.quads.size(); ++k) {
    const auto& inst = f.instance("w." + std::to_string(k));
    EXPECT_EQ(inst.pointer, "/contributions/0");
    ASSERT_EQ(inst.info.n_nodes, 4);
    const auto ids = mesh.quad_node_ids(k);
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(inst.info.nodes[c], ids[static_cast<std::size_t>(c)]);
  }
  // Quad 0 of a rectangle: (0,0), (1,0), (1,1), (0,1).
  const auto& first = f.instance("w.0").info;
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(first.nodes[0])].label, "plate.0.0");
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(first.nodes[1])].label, "plate.1.0");
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(first.nodes[2])].label, "plate.1.1");
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(first.nodes[3])].label, "plate.0.1");
  // Default labels as for any instance, then the element index.
  EXPECT_NE(m.find_instance("gravity_1.5"), nullptr);
}

TEST(Meshes, ElementsOfALargeMeshAreValidatedOnce) {
  const auto start = std::chrono::steady_clock::now();
  ModelFixture f(kPlugins, config({.meshes = R"({"big": {"type": "rectangle",
      "origin": [0, 0, 0], "size": [1, 1], "divisions": [48, 48]}})",
                                   .contributions = R"J([{"type": "gravity", "label": "w",
      "elements": "big", "mass": "1/2401", "drive": "lambda*(1 + 0*t)"}])J"}));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(f.model().instances.size(), 2304u);
  // One inline drive for all 2304 instances: the object was validated once.
  EXPECT_EQ(f.model().drives->size(), 1);
  EXPECT_LT(seconds, 2.0);
  EXPECT_NE(f.model().find_instance("w.2303"), nullptr);
}

TEST(Meshes, ForEachNodeMakesOneInstancePerNode) {
  ModelFixture f(kPlugins, config({.meshes = kSquare,
                                   .contributions = R"([
      {"type": "nodal_force", "label": "load", "for_each_node": "plate.x1",
       "force": [0, 0, -1]}])",
                                   .constraints = R"([
      {"type": "clamp", "label": "fix", "for_each_node": "plate.x0"}])"}));
  const Model& m = f.model();
  EXPECT_EQ(m.instances.size(), 6u);
  for (int j = 0; j <= 2; ++j) {
    const std::string node = "plate.0." + std::to_string(j);
    const auto& fix = f.instance("fix." + node);
    EXPECT_EQ(fix.pointer, "/constraints/0");
    ASSERT_EQ(fix.info.n_nodes, 1);
    EXPECT_EQ(fix.info.nodes[0], m.node_ids.at(node));
    const std::string loaded = "plate.2." + std::to_string(j);
    EXPECT_EQ(f.instance("load." + loaded).info.nodes[0], m.node_ids.at(loaded));
  }
}

TEST(Meshes, SchemaKnowsMeshesNodeSetObjectsAndGenerators) {
  ModelFixture f(kPlugins, config({}));
  const nlohmann::json s = alula::kernel::config_schema(f.registry);
  const auto& types = s["properties"]["meshes"]["additionalProperties"]["oneOf"];
  ASSERT_EQ(types.size(), 6u);  // rectangle, annular, cylindrical, spherical, gmsh, line
  EXPECT_EQ(types[1]["properties"]["type"]["const"], "annular_sector");
  EXPECT_EQ(types[4]["properties"]["type"]["const"], "gmsh");
  EXPECT_EQ(types[4]["required"], (nlohmann::json{"type", "file"}));
  EXPECT_EQ(s["properties"]["node_sets"]["additionalProperties"]["oneOf"].size(), 4u);
  bool gravity = false, clamp = false;
  for (const auto& t : s["properties"]["contributions"]["items"]["oneOf"])
    if (t["properties"]["type"]["const"] == "gravity")
      gravity = t["properties"].contains("elements") &&
                !t["properties"].contains("for_each_node");
  for (const auto& t : s["properties"]["constraints"]["items"]["oneOf"])
    if (t["properties"]["type"]["const"] == "clamp")
      clamp = t["properties"].contains("for_each_node") && t.contains("allOf");
  EXPECT_TRUE(gravity);
  EXPECT_TRUE(clamp);
}

// ------------------------------------------------------------------ errors: meshes

TEST(MeshErrors, SectionNotAnObject) {
  expect_error(kPlugins, {.meshes = "[]"}, "/meshes", {"expected an object"});
}

TEST(MeshErrors, NameNotAnIdentifier) {
  expect_error(kPlugins, {.meshes = R"({"my.plate": {"type": "rectangle"}})"},
               "/meshes/my.plate", {"not an identifier"});
  expect_error(kPlugins, {.meshes = R"({"my-plate": {"type": "rectangle"}})"},
               "/meshes/my-plate", {"not an identifier"});
}

TEST(MeshErrors, MeshNotAnObject) {
  expect_error(kPlugins, {.meshes = R"({"p": [1]})"}, "/meshes/p",
               {"expected a mesh object"});
}

TEST(MeshErrors, MissingType) {
  expect_error(kPlugins, {.meshes = R"({"p": {"size": [1, 1]}})"}, "/meshes/p",
               {"missing \"type\"", "'rectangle'", "'cylindrical_sector'"});
}

TEST(MeshErrors, TypeNotAString) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": 3}})"}, "/meshes/p/type",
               {"expected a mesh type"});
}

TEST(MeshErrors, UnknownTypeSuggests) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangel"}})"}, "/meshes/p/type",
               {"unknown mesh type 'rectangel'", "did you mean 'rectangle'"});
}

TEST(MeshErrors, UnknownKeySuggests) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisons": [1, 1]}})"},
               "/meshes/p/divisons",
               {"unknown key 'divisons'", "did you mean 'divisions'"});
}

TEST(MeshErrors, MissingRequiredKey) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "divisions": [1, 1]}})"},
               "/meshes/p", {"missing required key 'size'", "2 numbers"});
}

TEST(MeshErrors, DivisionsNotIntegral) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [2.5, 1]}})"},
               "/meshes/p/divisions/0", {"expected an integer >= 1", "2.5"});
}

TEST(MeshErrors, DivisionsZero) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, "0*pi"]}})"},
               "/meshes/p/divisions/1", {"expected an integer >= 1", "got 0"});
}

TEST(MeshErrors, DivisionsWrongShape) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, 2, 3]}})"},
               "/meshes/p/divisions", {"expected an array of 2 integers >= 1"});
}

TEST(MeshErrors, TooManyNodes) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [10000, 10000]}})"},
               "/meshes/p/divisions", {"nodes; at most"});
}

TEST(MeshErrors, SizeNotPositive) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, -1], "divisions": [1, 1]}})"},
               "/meshes/p/size/1", {"expected a length > 0", "-1"});
}

TEST(MeshErrors, SizeWrongShape) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": 1, "divisions": [1, 1]}})"},
               "/meshes/p/size", {"expected an array of 2 numbers"});
}

TEST(MeshErrors, OriginWrongShape) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0],
                "size": [1, 1], "divisions": [1, 1]}})"},
               "/meshes/p/origin", {"expected an array of 3 numbers"});
}

TEST(MeshErrors, UnknownConstantInANumber) {
  expect_error(kPlugins,
               {.constants = R"({"L": 1})",
                .meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": ["LL", 1], "divisions": [1, 1]}})"},
               "/meshes/p/size/0", {"unknown name 'LL'", "did you mean 'L'"});
}

TEST(MeshErrors, AxesParallel) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, 1], "axes": {"x": [1, 0, 0], "y": [2, 0, 0]}}})"},
               "/meshes/p/axes", {"not parallel"});
}

TEST(MeshErrors, AxesUnknownKey) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, 1], "axes": {"x": [1, 0, 0], "yy": [0, 1, 0]}}})"},
               "/meshes/p/axes/yy", {"unknown key 'yy'", "did you mean 'y'"});
}

TEST(MeshErrors, AxesMissingY) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, 1], "axes": {"x": [1, 0, 0]}}})"},
               "/meshes/p/axes", {"missing 'y'"});
}

TEST(MeshErrors, AxesNotAnObject) {
  expect_error(kPlugins, {.meshes = R"({"p": {"type": "rectangle", "origin": [0, 0, 0],
                "size": [1, 1], "divisions": [1, 1], "axes": [1, 0, 0]}})"},
               "/meshes/p/axes", {"expected {\"x\": [3 numbers], \"y\": [3 numbers]}"});
}

const std::string kRing = R"({"r": {"type": "annular_sector", "centre": [0, 0, 0],
    "divisions": [1, 1], )";

TEST(MeshErrors, InnerRadiusNegative) {
  expect_error(kPlugins, {.meshes = kRing + R"("inner_radius": -0.1, "outer_radius": 1,
                "angles": [0, 1]}})"},
               "/meshes/r/inner_radius", {"expected an inner radius >= 0", "-0.1"});
}

TEST(MeshErrors, OuterRadiusNotAboveInner) {
  expect_error(kPlugins, {.meshes = kRing + R"("inner_radius": 1, "outer_radius": 1,
                "angles": [0, 1]}})"},
               "/meshes/r/outer_radius",
               {"expected an outer radius > the inner radius 1"});
}

TEST(MeshErrors, AnglesEqual) {
  expect_error(kPlugins, {.meshes = kRing + R"("inner_radius": 0, "outer_radius": 1,
                "angles": ["pi", "pi"]}})"},
               "/meshes/r/angles", {"the angles must be distinct"});
}

TEST(MeshErrors, AnglesBeyondAFullTurn) {
  expect_error(kPlugins, {.meshes = kRing + R"("inner_radius": 0, "outer_radius": 1,
                "angles": [0, "2.01*pi"]}})"},
               "/meshes/r/angles", {"|th1 - th0| <= 2 pi"});
}

const std::string kTube = R"({"t": {"type": "cylindrical_sector", "centre": [0, 0, 0],
    "divisions": [1, 1], "angles": [0, 1], )";

TEST(MeshErrors, CylinderRadiusNotPositive) {
  expect_error(kPlugins, {.meshes = kTube + R"("radius": 0, "length": 1}})"},
               "/meshes/t/radius", {"expected a radius > 0"});
}

TEST(MeshErrors, CylinderLengthNotPositive) {
  expect_error(kPlugins, {.meshes = kTube + R"("radius": 1, "length": -2}})"},
               "/meshes/t/length", {"expected a length > 0", "-2"});
}

TEST(MeshErrors, CylinderAnglesEqual) {
  expect_error(kPlugins,
               {.meshes = R"({"t": {"type": "cylindrical_sector", "centre": [0, 0, 0],
                "divisions": [1, 1], "angles": [1, 1], "radius": 1, "length": 1}})"},
               "/meshes/t/angles", {"distinct"});
}

TEST(MeshErrors, SphereLatitudeAtAPole) {
  expect_error(kPlugins,
               {.meshes = R"({"s": {"type": "spherical_sector", "centre": [0, 0, 0],
                "radius": 1, "latitudes": [0, "pi/2"], "angles": [0, 1],
                "divisions": [2, 2]}})"},
               "/meshes/s/latitudes/1", {"strictly between -pi/2 and pi/2", "hole"});
}

TEST(MeshErrors, GeneratedLabelCollidesWithANode) {
  expect_error(kPlugins,
               {.nodes = R"([{"label": "n", "position": [0, 0, 0]},
                             {"label": "plate.1.2", "position": [0, 0, 0]}])",
                .meshes = kPlate},
               "/meshes/plate", {"'plate.1.2'", "/nodes/1"});
}

// ------------------------------------------------------------------ errors: node sets

TEST(NodeSetErrors, NameTakenByAGeneratedSet) {
  expect_error(
      kPlugins, {.meshes = kSquare, .node_sets = R"({"plate.x0": ["plate.0.0"]})"},
      "/node_sets/plate.x0", {"already generated by mesh 'plate'", "/meshes/plate"});
}

TEST(NodeSetErrors, NeitherArrayNorObject) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": "plate.x0"})"},
               "/node_sets/s", {"expected an array of node labels or {\"where\""});
}

TEST(NodeSetErrors, UnknownLabel) {
  expect_error(kPlugins,
               {.meshes = kSquare, .node_sets = R"({"s": ["plate.0.0", "plate.9.0"]})"},
               "/node_sets/s/1", {"unknown node 'plate.9.0'"});
}

TEST(NodeSetErrors, UnknownKeySuggests) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"wher": "x > 0"}})"},
               "/node_sets/s/wher", {"unknown key 'wher'", "did you mean 'where'"});
}

TEST(NodeSetErrors, NoSelection) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"mesh": "plate"}})"},
               "/node_sets/s", {"missing the selection", "\"nearest\""});
}

TEST(NodeSetErrors, TwoSelections) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .node_sets = R"({"s": {"where": "1", "nearest": [0, 0, 0]}})"},
      "/node_sets/s", {"give one selection"});
}

TEST(NodeSetErrors, UnionWithMesh) {
  expect_error(kPlugins,
               {.meshes = kSquare,
                .node_sets = R"({"s": {"mesh": "plate", "union": ["plate.x0"]}})"},
               "/node_sets/s/mesh", {"does not apply to a union"});
}

TEST(NodeSetErrors, UnknownMeshSuggests) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .node_sets = R"({"s": {"mesh": "plat", "where": "1"}})"},
      "/node_sets/s/mesh", {"unknown mesh 'plat'", "did you mean 'plate'"});
}

TEST(NodeSetErrors, MeshNotAString) {
  expect_error(kPlugins,
               {.meshes = kSquare, .node_sets = R"({"s": {"mesh": 1, "where": "1"}})"},
               "/node_sets/s/mesh", {"expected a mesh name"});
}

TEST(NodeSetErrors, WhereNotAString) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"where": 1}})"},
               "/node_sets/s/where", {"expected an expression of x, y, z"});
}

TEST(NodeSetErrors, WhereSelectsNothing) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .node_sets = R"({"s": {"mesh": "plate", "where": "x < -1"}})"},
      "/node_sets/s/where", {"no node of mesh 'plate' satisfies", "empty", "tolerance"});
}

TEST(NodeSetErrors, WhereSyntaxError) {
  expect_error(kPlugins,
               {.meshes = kSquare, .node_sets = R"({"s": {"where": "x < (1"}})"},
               "/node_sets/s/where", {"cannot evaluate expression"});
}

TEST(NodeSetErrors, WhereUnknownName) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"where": "w < 1"}})"},
               "/node_sets/s/where", {"unknown name 'w'"});
}

TEST(NodeSetErrors, WhereConstantHidesCoordinate) {
  expect_error(kPlugins,
               {.constants = R"({"y": 1})",
                .meshes = kSquare,
                .node_sets = R"({"s": {"where": "x < 1"}})"},
               "/node_sets/s/where", {"constant 'y' hides the coordinate y"});
}

TEST(NodeSetErrors, WhereNotFinite) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"where": "1/x"}})"},
               "/node_sets/s/where", {"at node 'plate.0.0'", "expected a finite number"});
}

TEST(NodeSetErrors, WhereOverAModelWithoutNodes) {
  expect_error(kPlugins, {.node_sets = R"({"s": {"where": "1"}})"}, "/node_sets/s",
               {"the model has no nodes"});
}

TEST(NodeSetErrors, NearestWrongShape) {
  expect_error(kPlugins,
               {.meshes = kSquare, .node_sets = R"({"s": {"nearest": [0, 0]}})"},
               "/node_sets/s/nearest", {"expected an array of 3 numbers"});
}

TEST(NodeSetErrors, UnionUnknownSetSuggests) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .node_sets = R"({"s": {"union": ["plate.x0", "plate.y"]}})"},
      "/node_sets/s/union/1", {"unknown node set 'plate.y'", "did you mean"});
}

TEST(NodeSetErrors, UnionEmpty) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"s": {"union": []}})"},
               "/node_sets/s/union", {"expected a non-empty array of node set names"});
}

TEST(NodeSetErrors, UnionItemNotAString) {
  expect_error(kPlugins,
               {.meshes = kSquare, .node_sets = R"({"s": {"union": ["plate.x0", 2]}})"},
               "/node_sets/s/union/1", {"expected a node set name"});
}

TEST(NodeSetErrors, UnionCycle) {
  expect_error(kPlugins, {.meshes = kSquare, .node_sets = R"({"a": {"union": ["b"]},
                                                    "b": {"union": ["plate.x0", "a"]}})"},
               "/node_sets/a/union", {"cycle of unions", "'b'"});
}

// ------------------------------------------------------------------ errors: generation

TEST(GenerationErrors, ElementsNotAString) {
  expect_error(
      kPlugins,
      {.meshes = kSquare,
       .contributions = R"([{"type": "gravity", "elements": ["plate"], "mass": 1}])"},
      "/contributions/0/elements", {"expected a mesh name (a string)"});
}

TEST(GenerationErrors, ElementsUnknownMeshSuggests) {
  expect_error(
      kPlugins,
      {.meshes = kSquare,
       .contributions = R"([{"type": "gravity", "elements": "plat", "mass": 1}])"},
      "/contributions/0/elements", {"unknown mesh 'plat'", "did you mean 'plate'"});
}

TEST(GenerationErrors, ElementsTypeWithoutNodes) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .constraints = R"([{"type": "clamp", "elements": "plate"}])"},
      "/constraints/0/elements", {"type 'clamp' has no node-list parameter 'nodes'"});
}

TEST(GenerationErrors, ElementsWithNodesGiven) {
  expect_error(kPlugins, {.meshes = kSquare, .contributions = R"([{"type": "gravity",
                "elements": "plate", "nodes": ["plate.0.0"], "mass": 1}])"},
               "/contributions/0/nodes", {"filled from mesh 'plate' by \"elements\""});
}

TEST(GenerationErrors, ElementsAndForEachNodeTogether) {
  expect_error(kPlugins, {.meshes = kSquare, .contributions = R"([{"type": "gravity",
                "elements": "plate", "for_each_node": "plate.x0", "mass": 1}])"},
               "/contributions/0",
               {"at most one of \"elements\", \"for_each_node\" and \"along\"",
                "got \"elements\" and \"for_each_node\""});
}

TEST(GenerationErrors, SharedParameterNamesItsPointer) {
  expect_error(
      kPlugins,
      {.meshes = kSquare,
       .contributions = R"([{"type": "gravity", "elements": "plate", "mass": -1}])"},
      "/contributions/0/mass", {"out of range", ">= 0"});
  expect_error(kPlugins, {.meshes = kSquare, .contributions = R"([{"type": "gravity",
                "elements": "plate", "mass": 1, "mas": 2}])"},
               "/contributions/0/mas",
               {"unknown parameter 'mas'", "did you mean", "'mass'"});
}

TEST(GenerationErrors, PluginRefusalNamesTheGeneratedInstance) {
  expect_error(kPlugins,
               {.meshes = kSquare, .contributions = R"([{"type": "gravity", "label": "w",
                "elements": "plate", "masses": [1]}])"},
               "/contributions/0", {"'w.0'", "refused its parameters", "'masses'"});
}

TEST(GenerationErrors, GeneratedLabelDuplicatesAnInstance) {
  expect_error(kPlugins, {.meshes = kSquare, .contributions = R"([
                {"type": "gravity", "label": "w.2", "nodes": ["plate.0.0"], "mass": 1},
                {"type": "gravity", "label": "w", "elements": "plate", "mass": 1}])"},
               "/contributions/1/label", {"duplicate label 'w.2'", "/contributions/0"});
}

TEST(GenerationErrors, ForEachNodeNotAString) {
  expect_error(
      kPlugins,
      {.meshes = kSquare, .constraints = R"([{"type": "clamp", "for_each_node": 1}])"},
      "/constraints/0/for_each_node", {"expected a node set name (a string)"});
}

TEST(GenerationErrors, ForEachNodeUnknownSetSuggests) {
  expect_error(kPlugins,
               {.meshes = kSquare,
                .constraints = R"([{"type": "clamp", "for_each_node": "plate.x"}])"},
               "/constraints/0/for_each_node",
               {"unknown node set 'plate.x'", "did you mean", "'plate.x0'"});
}

TEST(GenerationErrors, ForEachNodeGivenANode) {
  expect_error(kPlugins,
               {.meshes = kSquare,
                .constraints = R"([{"type": "clamp", "for_each_node": "plate.0.0"}])"},
               "/constraints/0/for_each_node", {"'plate.0.0' is a node"});
}

TEST(GenerationErrors, ForEachNodeTypeWithoutNode) {
  expect_error(kPlugins, {.meshes = kSquare, .contributions = R"([{"type": "gravity",
                "for_each_node": "plate.x0", "mass": 1}])"},
               "/contributions/0/for_each_node",
               {"type 'gravity' has neither a node parameter 'node'"});
}

// A type without "node" gets its only required node parameter: total_joint's node2.
TEST(Meshes, ForEachNodeFillsTheOnlyRequiredNodeParameter) {
  ModelFixture f(kPlugins, config({.meshes = kSquare, .constraints = R"([{"type":
      "total_joint", "label": "sym", "for_each_node": "plate.x0", "position_axes": "x",
      "rotation_axes": "yz"}])"}));
  const Model& m = f.model();
  for (const auto& l : set_labels(m, "plate.x0")) {
    const auto& inst = f.instance("sym." + l);
    ASSERT_EQ(inst.info.n_nodes, 1);
    EXPECT_EQ(inst.info.nodes[0], m.node_ids.at(l));
  }
}

TEST(GenerationErrors, ForEachNodeWithNodeGiven) {
  expect_error(kPlugins, {.meshes = kSquare, .constraints = R"([{"type": "clamp",
                "for_each_node": "plate.x0", "node": "plate.0.0"}])"},
               "/constraints/0/node",
               {"filled from node set 'plate.x0' by \"for_each_node\""});
}

TEST(GenerationErrors, ForEachNodeEmptySet) {
  expect_error(kPlugins,
               {.meshes = kSquare,
                .node_sets = R"({"none": []})",
                .constraints = R"([{"type": "clamp", "for_each_node": "none"}])"},
               "/constraints/0/for_each_node", {"node set 'none' is empty"});
}

// ------------------------------------------------------------------ gmsh

namespace {

namespace fs = std::filesystem;

// The hand-made Gmsh files of the Sze 3.1 strip, next to the config that uses them.
std::string strip_file(const std::string& version) {
  return std::string(ALULA_SOURCE_DIR) + "/configs/sze2004/strip_16x1_v" + version +
         ".msh";
}

std::string gmsh(const std::string& name, const std::string& file,
                 const std::string& extra = "") {
  return "{\"" + name + R"(": {"type": "gmsh", "file": ")" + file + "\"" + extra + "}}";
}

// Broken and small files, written where each test can name them.
std::string write_msh(const std::string& name, const std::string& text) {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("alula_test_gmsh_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// Format 4.1: a unit square quad on surface 1 (physical "plate"), a physical point
// "hinge" at node 5, which no quad uses, and a point without physical group at node 6.
// Line numbers in the comments: the error tests name them.
const std::string kSmall41 =
    "$MeshFormat\n"          // 1
    "4.1 0 8\n"              // 2
    "$EndMeshFormat\n"       // 3
    "$PhysicalNames\n"       // 4
    "2\n"                    // 5
    "0 7 \"hinge\"\n"        // 6
    "2 1 \"plate\"\n"        // 7
    "$EndPhysicalNames\n"    // 8
    "$Entities\n"            // 9
    "2 0 1 0\n"              // 10
    "10 5 0 0 1 7\n"         // 11
    "11 6 0 0 0\n"           // 12
    "1 0 0 0 1 1 0 1 1 0\n"  // 13
    "$EndEntities\n"         // 14
    "$Nodes\n"               // 15
    "3 6 1 6\n"              // 16
    "0 10 0 1\n"             // 17
    "5\n"                    // 18
    "5 0 0\n"                // 19
    "0 11 0 1\n"             // 20
    "6\n"                    // 21
    "6 0 0\n"                // 22
    "2 1 0 4\n"              // 23
    "1\n2\n3\n4\n"           // 24-27
    "0 0 0\n"                // 28
    "1 0 0\n"                // 29
    "1 1 0\n"                // 30
    "0 1 0\n"                // 31
    "$EndNodes\n"            // 32
    "$Elements\n"            // 33
    "3 3 1 3\n"              // 34
    "0 10 15 1\n"            // 35
    "1 5\n"                  // 36
    "0 11 15 1\n"            // 37
    "2 6\n"                  // 38
    "2 1 3 1\n"              // 39
    "3 1 2 3 4\n"            // 40
    "$EndElements\n";        // 41

// Format 2.2: the same square (physical tag 0: in no group), a line in the unnamed
// physical group 5, and a node 9 that no element uses.
const std::string kSmall22 =
    "$MeshFormat\n"        // 1
    "2.2 0 8\n"            // 2
    "$EndMeshFormat\n"     // 3
    "$Nodes\n"             // 4
    "5\n"                  // 5
    "1 0 0 0\n"            // 6
    "2 1 0 0\n"            // 7
    "3 1 1 0\n"            // 8
    "4 0 1 0\n"            // 9
    "9 2 2 2\n"            // 10
    "$EndNodes\n"          // 11
    "$Elements\n"          // 12
    "2\n"                  // 13
    "1 1 2 5 1 4 1\n"      // 14
    "2 3 2 0 1 1 2 3 4\n"  // 15
    "$EndElements\n";      // 16

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The first n lines.
std::string first_lines(const std::string& text, int n) {
  std::size_t at = 0;
  for (int k = 0; k < n; ++k) at = text.find('\n', at) + 1;
  return text.substr(0, at);
}

void expect_gmsh_error(const std::string& name, const std::string& text,
                       std::initializer_list<std::string> words) {
  const std::string file = write_msh(name, text);
  const ConfigError e = error_of(kPlugins, {.meshes = gmsh("m", file)});
  EXPECT_EQ(e.pointer(), "/meshes/m/file") << e.what();
  for (const auto& w : words)
    EXPECT_NE(e.message().find(w), std::string::npos)
        << "missing '" << w << "' in " << e.what();
}

}  // namespace

class GmshStrip : public ::testing::TestWithParam<std::string> {};

// The hand-made strip is the rectangle of sze31_16x1.json numbered as Gmsh numbers it:
// the same positions (exactly: multiples of 0.625), the same quads (each starting at
// the same corner), counter-clockwise about +z, and the physical groups as node sets.
TEST_P(GmshStrip, IsTheStructuredStripRenumbered) {
  ModelFixture f(kPlugins, config({.meshes = R"({"rect": {"type": "rectangle",
      "origin": [0, 0, 0], "size": [10, 1], "divisions": [16, 1]},
      "strip": {"type": "gmsh", "file": ")" + strip_file(GetParam()) +
                                             "\"}}"}));
  const Model& m = f.model();
  const Mesh& strip = m.meshes.at("strip");
  const Mesh& rect = m.meshes.at("rect");
  EXPECT_EQ(strip.type, "gmsh");
  EXPECT_EQ(strip.pointer, "/meshes/strip");
  ASSERT_EQ(strip.n_nodes(), 34u);
  ASSERT_EQ(strip.quads.size(), 16u);
  // Labels are the Gmsh tags 1..34, in tag order.
  for (std::size_t k = 0; k < 34; ++k)
    EXPECT_EQ(strip.labels[k], "strip." + std::to_string(k + 1));
  // Every node lands on the rectangle node (i, j) of its position.
  for (std::size_t k = 0; k < strip.n_nodes(); ++k) {
    const Vector3d& p = strip.positions[k];
    const auto i = static_cast<int>(std::lround(p.x() / 0.625));
    const auto j = static_cast<int>(std::lround(p.y()));
    const std::string label = "rect." + std::to_string(i) + "." + std::to_string(j);
    EXPECT_NEAR((p - x0(m, label)).norm(), 0.0, 1e-15) << strip.labels[k];
  }
  for (std::size_t q = 0; q < 16; ++q)
    for (std::size_t c = 0; c < 4; ++c)
      EXPECT_NEAR((strip.positions[static_cast<std::size_t>(strip.quads[q][c])] -
                   rect.positions[static_cast<std::size_t>(rect.quads[q][c])])
                      .norm(),
                  0.0, 1e-15)
          << "quad " << q << " corner " << c;
  expect_ccw(strip, [](const Vector3d&) { return Vector3d::UnitZ(); });
  using V = std::vector<std::string>;
  EXPECT_EQ(set_labels(m, "strip.root"), (V{"strip.1", "strip.4"}));  // x = 0
  EXPECT_EQ(set_labels(m, "strip.tip"), (V{"strip.2", "strip.3"}));   // x = 10
  EXPECT_EQ(set_labels(m, "strip.strip").size(), 34u);
  EXPECT_EQ(set_labels(m, "strip.all").size(), 34u);
  EXPECT_EQ(x0(m, "strip.2"), Vector3d(10, 0, 0));
  // .all, then the groups by (dimension, tag): root (1, 1), tip (1, 2), strip (2, 3).
  ASSERT_EQ(strip.node_sets.size(), 4u);
  EXPECT_EQ(strip.node_sets[1].name, "strip.root");
  EXPECT_EQ(strip.node_sets[3].name, "strip.strip");
}

INSTANTIATE_TEST_SUITE_P(Formats, GmshStrip, ::testing::Values("41", "22"));

TEST(Gmsh, FormatsGiveTheSameMesh) {
  ModelFixture a(kPlugins, config({.meshes = gmsh("strip", strip_file("41"))}));
  ModelFixture b(kPlugins, config({.meshes = gmsh("strip", strip_file("22"))}));
  const Mesh& ma = a.model().meshes.at("strip");
  const Mesh& mb = b.model().meshes.at("strip");
  EXPECT_EQ(ma.labels, mb.labels);
  EXPECT_EQ(ma.positions, mb.positions);
  EXPECT_EQ(ma.quads, mb.quads);
  ASSERT_EQ(ma.node_sets.size(), mb.node_sets.size());
  for (std::size_t k = 0; k < ma.node_sets.size(); ++k) {
    EXPECT_EQ(ma.node_sets[k].name, mb.node_sets[k].name);
    EXPECT_EQ(ma.node_sets[k].nodes, mb.node_sets[k].nodes);
  }
}

TEST(Gmsh, ScaleAxesAndOriginPlaceTheFileCoordinates) {
  ModelFixture f(
      kPlugins,
      config({.meshes = gmsh("s", strip_file("41"), std::string(R"(, "scale": "1/10",
      "origin": [1, 2, 3], "axes": )") + kAxes)}));
  const Model& m = f.model();
  const Eigen::Matrix3d R = rotated();
  const Vector3d o(1, 2, 3);
  EXPECT_NEAR((x0(m, "s.1") - o).norm(), 0.0, 1e-14);
  EXPECT_NEAR((x0(m, "s.3") - (o + R.col(0) + 0.1 * R.col(1))).norm(), 0.0, 1e-14);
  EXPECT_NEAR((x0(m, "s.34") - (o + 0.0625 * R.col(0) + 0.1 * R.col(1))).norm(), 0.0,
              1e-14);
  const Vector3d n = R.col(2);
  expect_ccw(m.meshes.at("s"), [&](const Vector3d&) { return n; });
}

TEST(Gmsh, PhysicalPointKeepsItsNodeAndUnusedNodesAreDropped) {
  ModelFixture f(kPlugins,
                 config({.meshes = gmsh("m", write_msh("small.msh", kSmall41))}));
  const Model& m = f.model();
  const Mesh& mesh = m.meshes.at("m");
  using V = std::vector<std::string>;
  EXPECT_EQ(mesh.labels, (V{"m.1", "m.2", "m.3", "m.4", "m.5"}));  // not m.6
  EXPECT_EQ(x0(m, "m.5"), Vector3d(5, 0, 0));
  EXPECT_EQ(set_labels(m, "m.hinge"), (V{"m.5"}));
  EXPECT_EQ(set_labels(m, "m.plate"), (V{"m.1", "m.2", "m.3", "m.4"}));
  EXPECT_EQ(set_labels(m, "m.all").size(), 5u);
  ASSERT_EQ(mesh.quads.size(), 1u);
  EXPECT_EQ(mesh.quads[0], (std::array<alula_index, 4>{0, 1, 2, 3}));
}

TEST(Gmsh, Format22UnnamedGroupAndPhysicalTagZero) {
  ModelFixture f(kPlugins,
                 config({.meshes = gmsh("m", write_msh("small22.msh", kSmall22))}));
  const Model& m = f.model();
  using V = std::vector<std::string>;
  EXPECT_EQ(m.meshes.at("m").labels, (V{"m.1", "m.2", "m.3", "m.4"}));  // not m.9
  // In tag order, whatever the order of the element's nodes (4, 1).
  EXPECT_EQ(set_labels(m, "m.physical_1_5"), (V{"m.1", "m.4"}));
  EXPECT_EQ(m.meshes.at("m").node_sets.size(), 2u);  // .all and the line's group
}

// ------------------------------------------------------------------ errors: gmsh

TEST(GmshErrors, MissingFile) {
  const ConfigError e =
      error_of(kPlugins, {.meshes = gmsh("m", "/nonexistent/alula/none.msh")});
  EXPECT_EQ(e.pointer(), "/meshes/m/file");
  EXPECT_NE(e.message().find("/nonexistent/alula/none.msh: no such file"),
            std::string::npos)
      << e.what();
}

TEST(GmshErrors, TruncatedNodes) {
  expect_gmsh_error("truncated.msh", first_lines(kSmall41, 26),
                    {"truncated.msh:26:", "ends in the $Nodes section (begun at line 15)",
                     "truncated", "no $EndNodes"});
}

TEST(GmshErrors, NodesShorterThanTheirCounts) {
  expect_gmsh_error("short.msh", replaced(kSmall41, "1 1 0\n0 1 0\n", "1 1 0\n"),
                    {"short.msh:31:", "expected the x coordinate of node 4",
                     "got '$EndNodes'", "shorter than its counts declare"});
}

TEST(GmshErrors, TriangleIsRefused) {
  expect_gmsh_error("triangle.msh",
                    replaced(kSmall41, "2 1 3 1\n3 1 2 3 4\n", "2 1 2 1\n3 1 2 3\n"),
                    {"triangle.msh:39:", "element type 2 (3-node triangle)",
                     "only 4-node quadrangles (type 3) are supported as elements",
                     "triangles need a triangle shell, not available"});
  expect_gmsh_error("triangle22.msh",
                    replaced(kSmall22, "2 3 2 0 1 1 2 3 4\n", "2 2 2 0 1 1 2 3\n"),
                    {"triangle22.msh:15:", "element type 2 (3-node triangle)"});
}

TEST(GmshErrors, SecondOrderQuadIsRefused) {
  expect_gmsh_error("quad9.msh", replaced(kSmall41, "2 1 3 1\n", "2 1 10 1\n"),
                    {"quad9.msh:39:", "element type 10 (9-node quadrangle)", "order 1"});
}

TEST(GmshErrors, BinaryIsRefused) {
  expect_gmsh_error("binary.msh", replaced(kSmall41, "4.1 0 8", "4.1 1 8"),
                    {"binary.msh:2:", "binary MSH files are not supported", "ASCII"});
}

TEST(GmshErrors, UnsupportedVersion) {
  expect_gmsh_error(
      "v40.msh", replaced(kSmall41, "4.1 0 8", "4 0 8"),
      {"v40.msh:2:", "MSH format version '4' is not supported", "expected 4.1 or 2.2"});
}

TEST(GmshErrors, NotAGmshFile) {
  expect_gmsh_error("json.msh", "{\"alula\": 1}\n",
                    {"json.msh:1:", "not a Gmsh MSH file", "$MeshFormat"});
}

TEST(GmshErrors, UndefinedNodeTag) {
  expect_gmsh_error("undefined.msh", replaced(kSmall41, "3 1 2 3 4\n", "3 1 2 3 99\n"),
                    {"undefined.msh:40:", "element 3 references node 99",
                     "$Nodes section does not define"});
}

TEST(GmshErrors, NonNumericToken) {
  expect_gmsh_error(
      "word.msh", replaced(kSmall41, "\n1 1 0\n", "\n1 one 0\n"),
      {"word.msh:30:", "expected the y coordinate of node 3 (a number)", "got 'one'"});
  expect_gmsh_error("tag.msh", replaced(kSmall22, "4 0 1 0\n", "4x 0 1 0\n"),
                    {"tag.msh:9:", "expected a node tag (an integer), got '4x'"});
}

TEST(GmshErrors, NodeDefinedTwice) {
  expect_gmsh_error("twice.msh", replaced(kSmall22, "9 2 2 2\n", "3 2 2 2\n"),
                    {"twice.msh:10:", "node 3 is defined twice (first at line 8)"});
}

TEST(GmshErrors, EntityNotDefined) {
  expect_gmsh_error("entity.msh", replaced(kSmall41, "2 1 3 1\n", "2 4 3 1\n"),
                    {"entity.msh:40:", "belongs to entity 4 of dimension 2",
                     "$Entities section does not define"});
}

TEST(GmshErrors, PhysicalNameAllCollides) {
  expect_gmsh_error("all.msh", replaced(kSmall41, "\"plate\"", "\"all\""),
                    {"all.msh:7:", "would be the node set 'm.all'", "every mesh has"});
}

TEST(GmshErrors, NoQuadrangle) {
  expect_gmsh_error(
      "noquad.msh",
      replaced(replaced(kSmall22, "2\n1 1 2", "1\n1 1 2"), "2 3 2 0 1 1 2 3 4\n", ""),
      {"noquad.msh:12:", "no 4-node quadrangle"});
}

TEST(GmshErrors, ScaleNotPositive) {
  expect_error(kPlugins, {.meshes = gmsh("m", strip_file("41"), R"(, "scale": 0)")},
               "/meshes/m/scale", {"expected a scale > 0", "got 0"});
}

TEST(GmshErrors, FileNotAString) {
  expect_error(kPlugins, {.meshes = R"({"m": {"type": "gmsh", "file": 3}})"},
               "/meshes/m/file", {"expected a string for 'file'"});
  expect_error(kPlugins, {.meshes = R"({"m": {"type": "gmsh"}})"}, "/meshes/m",
               {"missing required key 'file'"});
}
