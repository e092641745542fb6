// Declarations of the kernel's own config sections, in the same form as a plugin's
// parameters, so the same validator checks them and the same generator documents them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <variant>

#include "alula/kernel/analysis/check_settings.hpp"
#include "alula/kernel/analysis/dynamic_settings.hpp"
#include "alula/kernel/analysis/eigen_settings.hpp"
#include "alula/kernel/analysis/static_settings.hpp"
#include "alula/kernel/probes.hpp"
#include "alula/params.hpp"

namespace alula::kernel {

// Keys of an instance object that are not parameters of its type.
const std::vector<std::string>& instance_reserved_keys();

const ParamSpec& node_section_spec();
// JSON Schema of the "meshes" section, from the mesh type table (mesh.cpp).
nlohmann::json meshes_section_schema();
// Analysis types the kernel knows, each with its parameter declaration (declared in
// kernel/src/analysis/<type>_settings.cpp) and the typed settings filled once from the
// validated values.
struct AnalysisSettings {
  std::string type = "check";
  std::variant<CheckSettings, StaticSettings, EigenSettings, DynamicSettings> settings;
  template <class T>
  const T& get() const {
    return std::get<T>(settings);
  }
};
struct AnalysisType {
  std::string name, doc;
  ParamSpec spec;
  // The typed settings from values validated against spec (ConfigError at
  // file/pointer when they do not fit together).
  AnalysisSettings (*fill)(const Params& values, const std::string& file,
                           const std::string& pointer) = nullptr;
};
const std::vector<AnalysisType>& analysis_types();
const ParamSpec& output_section_spec();

struct OutputSettings {
  double interval = 0.0;
  bool vtu = true;
  double vtu_interval = 0.0;  // 0: every output point
  std::vector<Probe> probes;
};

}  // namespace alula::kernel
