// Building a Model from a config: the kernel's sections, validated in order, each
// error naming the file and JSON pointer and what was expected.
//
//   alula        schema version of the config (1)
//   title        free text
//   plugins      extra plugins, by name or path (the search path is always loaded)
//   constants    name -> number or expression of other constants (any order, no cycles)
//   drives       name -> expression of t, lambda and the constants
//   nodes        [{label, position, orientation, velocity, angular_velocity}]
//   meshes       name -> {type: rectangle | annular_sector | ... | gmsh | line, ...}:
//                nodes <mesh>.<i>.<j> (a line: <mesh>.<i>), quads (a line: none), node
//                sets <mesh>.all and its edges
//   node_sets    name -> [labels] | {where, mesh} | {nearest, mesh} | {union}
//   contributions, constraints, aerodynamics, mappers
//                [{type, label, <parameters of the type>}]; "elements": <mesh> makes
//                one instance per quad (filling "nodes"), "for_each_node": <set> one
//                per node (filling "node"), "along": <set> one per window of k
//                consecutive nodes sharing end nodes (filling "nodes"), the other keys
//                validated once
//   analysis     {type, <parameters of the analysis>}
//   output       {interval, vtu, probes: [{name, node, quantity, component}]}
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "alula/config/source.hpp"
#include "alula/kernel/checkpoint.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"
#include "alula/kernel/sections.hpp"

namespace alula::kernel {

// Loads the config's plugins and the search path into loader and registry.
void load_plugins(const config::Source& src, Loader& loader, Registry& registry);

struct BuiltModel {
  std::unique_ptr<Model> model;
  AnalysisSettings analysis;
  OutputSettings output;
  RunControl control;  // checkpoints, and the one to resume from (`alula run`)
};

// Validates an instance object against its type's declaration and creates it; the
// instance is added to the model. ConfigError (file, pointer) on any problem.
Instance& add_instance(Model& m, const TypeEntry& entry, const nlohmann::json& obj,
                       const std::string& pointer, const std::string& section,
                       const std::string& label);

// The parameter "for_each_node" fills: "node", or else the type's only required node
// parameter (total_joint's "node2"); empty when there is neither.
std::string for_each_node_parameter(const alula_type_decl& d);
// The window length "along" fills a node-list parameter with: its declared length if
// >= 2, 2 for a list of any length (length 0), 0 (refused) for a length of 1.
std::size_t along_window(const alula_param_decl& nodes);

// Validates every section and creates every instance (plugins must be loaded).
BuiltModel build_model(const config::Source& src, const Registry& registry);

}  // namespace alula::kernel
