// Line meshes ("type": "line") and the reserved instance key "along": generated node
// positions and names, node sets, windows of consecutive nodes sharing end nodes on
// 5- and 7-node sets for 3-node and 2-node types (fixed length, and a list of any
// length, which takes windows of 2), on every kind of node set, and every error path
// (pointer and the words saying what was expected).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <initializer_list>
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

// test_node_chain: test_chain2 / test_chain3 take exactly 2 / 3 nodes in "nodes";
// gravity takes a node list of any length.
const std::initializer_list<std::string> kPlugins = {"test_node_chain", "gravity",
                                                     "clamp"};

// A spar of 6 segments (7 nodes) from (0.1, -0.2, 0.3) to (0.1 + 0.6, -0.2 + 1.2, 0.3),
// and a plate whose edge y0 has 5 nodes.
const char* kMeshes = R"({
  "spar": {"type": "line", "origin": [0.1, -0.2, 0.3], "end": ["0.1 + 0.6", 1.0, 0.3],
           "divisions": "2*3"},
  "plate": {"type": "rectangle", "origin": [0, 0, 0], "size": [4, 1],
            "divisions": [4, 1]}})";

// The node labels an instance received, in order.
std::vector<std::string> nodes_of(ModelFixture& f, const std::string& label) {
  const auto& inst = f.instance(label);
  std::vector<std::string> labels;
  for (alula_index k = 0; k < inst.info.n_nodes; ++k)
    labels.push_back(f.model().nodes[static_cast<std::size_t>(inst.info.nodes[k])].label);
  return labels;
}

using Labels = std::vector<std::string>;

}  // namespace

// ------------------------------------------------------------------ line meshes

TEST(LineMesh, NodesNamesAndPositions) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes}));
  const Model& m = f.model();
  const Mesh& spar = m.meshes.at("spar");
  EXPECT_EQ(spar.type, "line");
  EXPECT_EQ(spar.pointer, "/meshes/spar");
  EXPECT_TRUE(spar.quads.empty());
  ASSERT_EQ(spar.n_nodes(), 7u);
  const Vector3d origin(0.1, -0.2, 0.3), end(0.7, 1.0, 0.3);
  for (int i = 0; i <= 6; ++i) {
    const std::string label = "spar." + std::to_string(i);
    EXPECT_EQ(spar.labels[static_cast<std::size_t>(i)], label);
    const auto& n = m.nodes[static_cast<std::size_t>(m.node_ids.at(label))];
    // Equal spacing: origin + i/6 (end - origin); each coordinate is one lerp, within
    // a few ulps of values of order 1.
    EXPECT_NEAR((n.x0 - (origin + (i / 6.0) * (end - origin))).norm(), 0.0, 1e-15)
        << label;
    EXPECT_EQ(n.pointer, "/meshes/spar");
    EXPECT_TRUE(n.R0.isIdentity(0.0));
  }
  // Both ends exactly on the given points (0.1 + 0.6 evaluated as written).
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(m.node_ids.at("spar.0"))].x0, origin);
  EXPECT_EQ(m.nodes[static_cast<std::size_t>(m.node_ids.at("spar.6"))].x0,
            Vector3d(0.1 + 0.6, 1.0, 0.3));
}

TEST(LineMesh, NodeSets) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes}));
  const Model& m = f.model();
  EXPECT_EQ(set_labels(m, "spar.all"), (Labels{"spar.0", "spar.1", "spar.2", "spar.3",
                                               "spar.4", "spar.5", "spar.6"}));
  EXPECT_EQ(set_labels(m, "spar.start"), Labels{"spar.0"});
  EXPECT_EQ(set_labels(m, "spar.end"), Labels{"spar.6"});
  EXPECT_EQ(m.node_sets.count("spar.x0"), 0u);
}

TEST(LineMesh, OneDivisionHasTwoNodes) {
  ModelFixture f(kPlugins, config({.meshes = R"({"bar": {"type": "line",
      "origin": [0, 0, 0], "end": [0, 0, -2], "divisions": 1}})"}));
  EXPECT_EQ(set_labels(f.model(), "bar.all"), (Labels{"bar.0", "bar.1"}));
  EXPECT_EQ(f.model().nodes[1].x0, Vector3d(0, 0, -2));
}

TEST(LineMesh, InTheSchema) {
  ModelFixture f(kPlugins, config({}));
  const nlohmann::json s = alula::kernel::config_schema(f.registry);
  const auto& types = s["properties"]["meshes"]["additionalProperties"]["oneOf"];
  ASSERT_EQ(types.size(), 6u);
  const auto& line = types[5];
  EXPECT_EQ(line["properties"]["type"]["const"], "line");
  EXPECT_EQ(line["required"], (nlohmann::json{"type", "origin", "end", "divisions"}));
  EXPECT_FALSE(line["properties"].contains("axes"));
  EXPECT_EQ(line["additionalProperties"], false);
}

TEST(LineMeshErrors, EndEqualToOrigin) {
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [1, 2, 3],
                "end": [1, 2, "1 + 2"], "divisions": 2}})"},
               "/meshes/spar/end", {"the end must differ from the origin", "[1, 2, 3]"});
}

TEST(LineMeshErrors, Divisions) {
  for (const char* bad : {"0", "2.5", "-1", "\"1/2\"", "1e8"})
    expect_error(kPlugins,
                 {.meshes = std::string(R"({"spar": {"type": "line", "origin": [0, 0, 0],
                  "end": [1, 0, 0], "divisions": )") +
                            bad + "}}"},
                 "/meshes/spar/divisions", {"expected an integer >= 1 for 'divisions'"});
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [0, 0, 0],
                "end": [1, 0, 0], "divisions": [2, 1]}})"},
               "/meshes/spar/divisions", {"expected one integer >= 1", "array"});
}

TEST(LineMeshErrors, KeysAsForEveryType) {
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [0, 0, 0],
                "end": [1, 0, 0], "divisons": 2}})"},
               "/meshes/spar/divisons",
               {"unknown key 'divisons' for a line mesh", "did you mean 'divisions'"});
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [0, 0, 0],
                "divisions": 2}})"},
               "/meshes/spar",
               {"missing required key 'end' of a line mesh", "3 numbers"});
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [0, 0, 0],
                "end": [1, 0, 0], "divisions": 2, "axes": {"x": [1, 0, 0],
                "y": [0, 1, 0]}}})"},
               "/meshes/spar/axes", {"a line mesh takes no 'axes'", "end - origin"});
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "lin"}})"}, "/meshes/spar/type",
               {"unknown mesh type 'lin'", "did you mean 'line'"});
  expect_error(kPlugins, {.meshes = R"({"spar": {"type": "line", "origin": [0, 0, "L"],
                "end": [1, 0, 0], "divisions": 2}})"},
               "/meshes/spar/origin/2", {"unknown name 'L'"});
  expect_error(kPlugins,
               {.nodes = R"([{"label": "spar.1", "position": [0, 0, 0]}])",
                .meshes = R"({"spar": {"type": "line", "origin": [0, 0, 0],
                "end": [1, 0, 0], "divisions": 2}})"},
               "/meshes/spar",
               {"generates the node label 'spar.1'", "the node at /nodes/0"});
}

TEST(LineMeshErrors, ElementsOnALine) {
  expect_error(
      kPlugins,
      {.meshes = kMeshes, .contributions = R"([{"type": "gravity", "elements": "spar",
                                      "mass": 1}])"},
      "/contributions/0/elements",
      {"mesh 'spar' is a line: it has no quads", "use \"along\": \"spar.all\""});
}

// ------------------------------------------------------------------ along

// 7 nodes, windows of 3 sharing end nodes: (0,1,2), (2,3,4), (4,5,6).
TEST(Along, ThreeNodeWindowsOnSevenNodes) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes, .contributions = R"([
      {"type": "test_chain3", "label": "beam", "along": "spar.all", "weight": 2}])"}));
  ASSERT_EQ(f.model().instances.size(), 3u);
  EXPECT_EQ(nodes_of(f, "beam.0"), (Labels{"spar.0", "spar.1", "spar.2"}));
  EXPECT_EQ(nodes_of(f, "beam.1"), (Labels{"spar.2", "spar.3", "spar.4"}));
  EXPECT_EQ(nodes_of(f, "beam.2"), (Labels{"spar.4", "spar.5", "spar.6"}));
  EXPECT_EQ(f.instance("beam.2").pointer, "/contributions/0");
}

// 5 nodes (a generated edge of a rectangle): (a,b,c), (c,d,e).
TEST(Along, ThreeNodeWindowsOnFiveNodes) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes, .contributions = R"([
      {"type": "test_chain3", "along": "plate.y0"}])"}));
  EXPECT_EQ(f.model().instances.size(), 2u);
  EXPECT_EQ(nodes_of(f, "test_chain3_0.0"),
            (Labels{"plate.0.0", "plate.1.0", "plate.2.0"}));
  EXPECT_EQ(nodes_of(f, "test_chain3_0.1"),
            (Labels{"plate.2.0", "plate.3.0", "plate.4.0"}));
}

// A fixed length of 2 and a list of any length (gravity) both take windows of 2.
TEST(Along, TwoNodeWindowsOnFiveAndSevenNodes) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes, .contributions = R"([
      {"type": "test_chain2", "label": "link", "along": "spar.all"},
      {"type": "gravity", "label": "w", "along": "plate.y0", "mass": 0.5}])"}));
  ASSERT_EQ(f.model().instances.size(), 6u + 4u);
  for (int w = 0; w < 6; ++w)
    EXPECT_EQ(nodes_of(f, "link." + std::to_string(w)),
              (Labels{"spar." + std::to_string(w), "spar." + std::to_string(w + 1)}));
  for (int w = 0; w < 4; ++w)
    EXPECT_EQ(nodes_of(f, "w." + std::to_string(w)),
              (Labels{"plate." + std::to_string(w) + ".0",
                      "plate." + std::to_string(w + 1) + ".0"}));
}

// Any node set: a label list (in its order, not node order), a "where" set (node
// order), a union, a line mesh's set.
TEST(Along, AnyNodeSet) {
  ModelFixture f(kPlugins, config({.meshes = kMeshes,
                                   .node_sets = R"({
      "list": ["plate.4.1", "plate.3.1", "plate.2.1"],
      "top": {"where": "abs(y - 1) < 1e-9", "mesh": "plate"},
      "both": {"union": ["spar.all", "plate.x1"]}})",
                                   .contributions = R"([
      {"type": "test_chain3", "label": "l", "along": "list"},
      {"type": "test_chain3", "label": "t", "along": "top"},
      {"type": "test_chain3", "label": "u", "along": "both"}])"}));
  EXPECT_EQ(nodes_of(f, "l.0"), (Labels{"plate.4.1", "plate.3.1", "plate.2.1"}));
  EXPECT_EQ(nodes_of(f, "t.0"), (Labels{"plate.0.1", "plate.1.1", "plate.2.1"}));
  EXPECT_EQ(nodes_of(f, "t.1"), (Labels{"plate.2.1", "plate.3.1", "plate.4.1"}));
  // 7 spar nodes then plate.4.0, plate.4.1: 9 = 1 + 4 * 2.
  EXPECT_EQ(nodes_of(f, "u.3"), (Labels{"spar.6", "plate.4.0", "plate.4.1"}));
  EXPECT_EQ(f.model().find_instance("u.4"), nullptr);
}

TEST(Along, InTheSchema) {
  ModelFixture f(kPlugins, config({}));
  const nlohmann::json s = alula::kernel::config_schema(f.registry);
  bool chain3 = false, gravity = false, clamp_has_along = true;
  for (const auto& t : s["properties"]["contributions"]["items"]["oneOf"]) {
    if (t["properties"]["type"]["const"] == "test_chain3") {
      // 3 nodes: "along" but not "elements"; nodes required -> exactly one of the two.
      chain3 = t["properties"].contains("along") &&
               !t["properties"].contains("elements") &&
               t["allOf"] == nlohmann::json::parse(
                                 R"([{"oneOf": [{"required": ["nodes"]},
                                                {"required": ["along"]}]}])");
    }
    if (t["properties"]["type"]["const"] == "gravity")
      gravity = t["properties"].contains("along") &&
                t["properties"].contains("elements") &&
                t["allOf"] == nlohmann::json::parse(
                                  R"([{"oneOf": [{"required": ["nodes"]},
                                                 {"required": ["elements"]},
                                                 {"required": ["along"]}]},
                                      {"not": {"required": ["elements", "along"]}}])");
  }
  for (const auto& t : s["properties"]["constraints"]["items"]["oneOf"])
    if (t["properties"]["type"]["const"] == "clamp")
      clamp_has_along = t["properties"].contains("along");
  EXPECT_TRUE(chain3);
  EXPECT_TRUE(gravity);
  EXPECT_FALSE(clamp_has_along);
}

// ------------------------------------------------------------------ along: errors

TEST(AlongErrors, WrongSetSize) {
  // 4 nodes for windows of 3: 3, 5, 7, ... admissible.
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .node_sets = R"({"four": ["spar.0", "spar.1", "spar.2", "spar.3"]})",
                .contributions = R"([{"type": "test_chain3", "along": "four"}])"},
               "/contributions/0/along",
               {"node set 'four' has 4 nodes", "windows of 3 nodes (type 'test_chain3')",
                "1 + w * 2 nodes", "3, 5, 7, ...", "nearest: 3 or 5"});
  // Fewer nodes than one window.
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .contributions = R"([{"type": "test_chain3", "along": "spar.end"}])"},
               "/contributions/0/along",
               {"node set 'spar.end' has 1 node,", "nearest: 3)"});
  // Windows of 2 take any size >= 2.
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .contributions = R"([{"type": "test_chain2", "along": "spar.start"}])"},
               "/contributions/0/along", {"has 1 node,", "2, 3, 4, ..."});
}

TEST(AlongErrors, UnknownSet) {
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .contributions = R"([{"type": "test_chain3", "along": "spar.al"}])"},
               "/contributions/0/along",
               {"unknown node set 'spar.al'", "did you mean 'spar.all'"});
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .contributions = R"([{"type": "test_chain3", "along": "spar"}])"},
               "/contributions/0/along", {"'spar' is a mesh", "\"spar.all\""});
  expect_error(kPlugins,
               {.meshes = kMeshes,
                .contributions = R"([{"type": "test_chain3", "along": "spar.2"}])"},
               "/contributions/0/along", {"'spar.2' is a node"});
  expect_error(
      kPlugins,
      {.meshes = kMeshes, .contributions = R"([{"type": "test_chain3", "along": 3}])"},
      "/contributions/0/along", {"expected a node set name (a string)"});
}

TEST(AlongErrors, NodesGivenWithAlong) {
  expect_error(kPlugins, {.meshes = kMeshes, .contributions = R"([{"type": "test_chain3",
                "along": "spar.all", "nodes": ["spar.0", "spar.1", "spar.2"]}])"},
               "/contributions/0/nodes",
               {"'nodes' is filled from node set 'spar.all' by \"along\"", "remove it"});
}

TEST(AlongErrors, TwoGeneratingKeys) {
  expect_error(kPlugins, {.meshes = kMeshes, .contributions = R"([{"type": "gravity",
                "elements": "plate", "along": "plate.y0", "mass": 1}])"},
               "/contributions/0",
               {"at most one of \"elements\", \"for_each_node\" and \"along\"",
                "got \"elements\" and \"along\""});
  expect_error(kPlugins, {.meshes = kMeshes, .constraints = R"([{"type": "clamp",
                "for_each_node": "spar.all", "along": "spar.all"}])"},
               "/constraints/0", {"got \"for_each_node\" and \"along\""});
}

TEST(AlongErrors, TypeWithoutNodes) {
  expect_error(
      kPlugins,
      {.meshes = kMeshes, .constraints = R"([{"type": "clamp", "along": "spar.all"}])"},
      "/constraints/0/along",
      {"type 'clamp' has no node-list parameter 'nodes' for \"along\""});
}

TEST(AlongErrors, SharedParameterNamesItsPointer) {
  expect_error(kPlugins, {.meshes = kMeshes, .contributions = R"([{"type": "test_chain3",
                "along": "spar.all", "weigth": 1}])"},
               "/contributions/0/weigth",
               {"unknown parameter 'weigth'", "did you mean 'weight'"});
}
