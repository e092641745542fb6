// Declarations of the kernel's own config sections, in the same form as a plugin's
// parameters, so the same validator checks them and the same generator documents them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "alula/params.hpp"

namespace alula::kernel {

// Keys of an instance object that are not parameters of its type.
const std::vector<std::string>& instance_reserved_keys();

const ParamSpec& node_section_spec();
// JSON Schema of the "meshes" section, from the mesh type table (mesh.cpp).
nlohmann::json meshes_section_schema();
// Analysis types the kernel knows, each with its parameter declaration.
struct AnalysisType {
  std::string name, doc;
  ParamSpec spec;
};
const std::vector<AnalysisType>& analysis_types();
const ParamSpec& output_section_spec();
const ParamSpec& probe_spec();

struct Probe {
  std::string name;
  alula_index node = 0;
  std::string quantity;   // position, displacement, rotation_vector, velocity, ...
  std::string component;  // x, y, z, norm
  double scale = 1.0;     // every column is multiplied by it
  // Instances an energy, power, work or reaction probe sums over (indices into
  // Model::instances); the builder fills the default (every instance; every
  // contribution for a reaction).
  std::vector<std::size_t> instances;
  // Reaction probes: the node whose position is the moment's reference point (-1: the
  // probed node), the node whose frame gives the components (-1: global), and the
  // analysis the residuals are evaluated for (ALULA_ANALYSIS_*).
  alula_index about = -1;
  alula_index frame = -1;
  int analysis = 0;
};

struct AnalysisSettings {
  std::string type = "check";
  nlohmann::json params;  // validated values, by name
};

struct OutputSettings {
  double interval = 0.0;
  bool vtu = true;
  double vtu_interval = 0.0;  // 0: every output point
  std::vector<Probe> probes;
};

}  // namespace alula::kernel
