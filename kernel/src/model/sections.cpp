#include "alula/kernel/sections.hpp"

namespace alula::kernel {

const std::vector<std::string>& instance_reserved_keys() {
  // "elements", "for_each_node" and "along" generate instances over a mesh's quads, the
  // nodes of a node set or windows of its consecutive nodes (builder.cpp); they are
  // never parameters of a type.
  // "initial_internal" gives the instance's internal unknowns their values at the
  // start (instances_section.cpp).
  static const std::vector<std::string> keys = {
      "type",          "label", "comment",         "elements",
      "for_each_node", "along", "initial_internal"};
  return keys;
}

const ParamSpec& node_section_spec() {
  static const ParamSpec spec = [] {
    ParamSpec p;
    p.string("label", "unique node label");
    p.vec3("position", "m", "initial position, global");
    p.json("orientation",
           "initial orientation: {\"rotation_vector\": [..]} | {\"axis\": [..], "
           "\"angle\": a}"
           " | {\"x\": [..], \"y\": [..]} (x axis and a vector in the x-y plane)")
        .optional();
    p.vec3("velocity", "m/s", "initial velocity, global").defaults({0.0, 0.0, 0.0});
    p.vec3("angular_velocity", "rad/s", "initial angular velocity, global")
        .defaults({0.0, 0.0, 0.0});
    return p;
  }();
  return spec;
}

namespace {

template <class Settings>
AnalysisType analysis_type(const char* name, const char* doc) {
  AnalysisType a;
  a.name = name;
  a.doc = doc;
  Settings::declare(a.spec);
  a.fill = [](const Params& v, const std::string& file,
              const std::string& pointer) -> AnalysisSettings {
    AnalysisSettings s;
    s.settings = Settings::from(v, file, pointer);
    return s;
  };
  return a;
}

}  // namespace

const std::vector<AnalysisType>& analysis_types() {
  static const std::vector<AnalysisType> types = [] {
    std::vector<AnalysisType> t;
    t.push_back(analysis_type<CheckSettings>(
        "check",
        "Build the model and evaluate every residual and Jacobian once at the "
        "reference state; reports per-instance residual norms."));
    t.push_back(analysis_type<StaticSettings>(
        "static",
        "Newton with load stepping on lambda from 0 to 1 (equilibrium first solved at "
        "lambda = 0), cut-back on failure; rotations updated multiplicatively."));
    t.push_back(analysis_type<EigenSettings>(
        "eigen",
        "Undamped modes about the reference or a static equilibrium (prestress): "
        "constraints eliminated (null space), internal and massless unknowns "
        "condensed, dense solver (symmetric, or general for a non-symmetric "
        "prestressed stiffness); frequencies to summary.json and eigen.csv."));
    t.push_back(analysis_type<DynamicSettings>(
        "dynamic",
        "Time integration with SUNDIALS IDA (variable-order, variable-step BDF) and "
        "KLU; consistent initial conditions computed by the kernel."));
    return t;
  }();
  return types;
}

const ParamSpec& output_section_spec() {
  static const ParamSpec spec = [] {
    ParamSpec p;
    p.real("interval", "s",
           "output interval (time or load parameter); 0 writes every step")
        .defaults(0.0)
        .min(0.0);
    p.boolean("vtu", "write VTU/PVD files for ParaView").defaults(true);
    p.real("vtu_interval", "s", "interval of VTU frames (0: every output point)")
        .defaults(0.0)
        .min(0.0);
    p.json("probes", "probes: [{name, node, quantity, component}]").defaults_json("[]");
    return p;
  }();
  return spec;
}

}  // namespace alula::kernel
