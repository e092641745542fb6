#include "alula/kernel/sections.hpp"

namespace alula::kernel {

const std::vector<std::string>& instance_reserved_keys() {
  static const std::vector<std::string> keys = {"type", "label", "comment"};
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

const std::vector<AnalysisType>& analysis_types() {
  static const std::vector<AnalysisType> types = [] {
    std::vector<AnalysisType> t;
    {
      AnalysisType a;
      a.name = "check";
      a.doc =
          "Build the model and evaluate every residual and Jacobian once at the "
          "reference state; reports per-instance residual norms.";
      a.spec.real("time", "s", "time of the evaluation").defaults(0.0);
      a.spec.real("lambda", "", "load parameter of the evaluation")
          .defaults(1.0)
          .range(0.0, 1.0);
      t.push_back(std::move(a));
    }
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
    p.json("probes", "probes: [{name, node, quantity, component}]").defaults_json("[]");
    return p;
  }();
  return spec;
}

const ParamSpec& probe_spec() {
  static const ParamSpec spec = [] {
    ParamSpec p;
    p.string("name", "column name in the probe CSV");
    p.node("node", "node to probe");
    p.choice("quantity",
             "position|displacement|rotation_vector|velocity|angular_velocity",
             "what to record (global components)");
    p.choice("component", "x|y|z|norm|all", "which component").defaults("all");
    return p;
  }();
  return spec;
}

}  // namespace alula::kernel
