#include "alula/kernel/sections.hpp"

namespace alula::kernel {

const std::vector<std::string>& instance_reserved_keys() {
  // "elements", "for_each_node" and "along" generate instances over a mesh's quads, the
  // nodes of a node set or windows of its consecutive nodes (builder.cpp); they are
  // never parameters of a type.
  static const std::vector<std::string> keys = {"type",     "label",         "comment",
                                                "elements", "for_each_node", "along"};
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
    {
      AnalysisType a;
      a.name = "static";
      a.doc =
          "Newton with load stepping on lambda from 0 to 1 (equilibrium first solved at "
          "lambda = 0), cut-back on failure; rotations updated multiplicatively.";
      a.spec.integer("steps", "initial number of equal load increments")
          .defaults(10.0)
          .range(1, 1e6);
      a.spec.integer("max_iterations", "Newton iterations per load step")
          .defaults(25.0)
          .range(1, 1000);
      a.spec.integer("max_cutbacks", "halvings of a failed increment before giving up")
          .defaults(10.0)
          .range(0, 60);
      a.spec
          .real(
              "residual_tolerance", "",
              "converged when |F|_inf <= this * max(|dF/dlambda|_inf, |F(lambda=0)|_inf)")
          .defaults(1e-9)
          .positive();
      a.spec
          .real("increment_tolerance", "",
                "and |dx|_inf <= this * model size, |dtheta|_inf <= this, "
                "|dq_k| <= this * (|q_k| + scale_k)")
          .defaults(1e-9)
          .positive();
      a.spec.boolean("predictor", "tangent (Euler) predictor at each new load increment")
          .defaults(true);
      a.spec
          .choice("path", "load|arc_length|displacement",
                  "load: load stepping on lambda; arc_length: Crisfield's cylindrical "
                  "arc length through limit points to lambda = 1; displacement: "
                  "control_node's control_component moved to control_value in 'steps' "
                  "equal increments, lambda solved for")
          .defaults("load");
      a.spec.integer("target_iterations", "arc length: Newton iterations a step aims at")
          .defaults(5.0)
          .range(1, 100);
      a.spec
          .real("max_increment", "",
                "arc length: largest increment as a multiple of the first (which is "
                "the tangent of a load step of 1/steps); 1 keeps the path sampled at "
                "about 'steps' points per unit load")
          .defaults(1000.0)
          .min(1.0);
      a.spec.integer("max_steps", "arc length: step limit")
          .defaults(10000.0)
          .range(1, 1e9);
      a.spec.node("control_node", "displacement control: the controlled node").optional();
      a.spec
          .choice("control_component", "x|y|z", "displacement control: global component")
          .defaults("z");
      a.spec.real("control_value", "m", "displacement control: final displacement")
          .defaults(0.0);
      a.spec
          .boolean("linear",
                   "linear analysis: one solve with the tangent at the reference, "
                   "K(y0) dy = -F(y0, lambda = 1); steps and tolerances are unused")
          .defaults(false);
      a.spec.boolean("log_iterations", "log every Newton iteration's norms at info level")
          .defaults(false);
      t.push_back(std::move(a));
    }
    {
      AnalysisType a;
      a.name = "eigen";
      a.doc =
          "Undamped modes about the reference or a static equilibrium (prestress): "
          "constraints eliminated (null space), internal and massless unknowns "
          "condensed, dense solver (symmetric, or general for a non-symmetric "
          "prestressed stiffness); frequencies to summary.json and eigen.csv.";
      a.spec.integer("modes", "number of lowest modes reported")
          .defaults(10.0)
          .range(1, 1e6);
      a.spec
          .choice("about", "reference|static",
                  "reference: the unloaded reference; static: the equilibrium at "
                  "lambda = 1, found first by load stepping (its path is written to "
                  "<output>/static/)")
          .defaults("reference");
      a.spec.integer("steps", "about static: load increments of the static solve")
          .defaults(10.0)
          .range(1, 1e6);
      t.push_back(std::move(a));
    }
    {
      AnalysisType a;
      a.name = "dynamic";
      a.doc =
          "Time integration with SUNDIALS IDA (variable-order, variable-step BDF) and "
          "KLU; consistent initial conditions computed by the kernel.";
      a.spec.real("t_end", "s", "final time").positive();
      a.spec
          .choice("formulation", "ggl|index3",
                  "constraints: stabilised index 2 (GGL) or direct index 3 (rows scaled "
                  "by cj)")
          .defaults("ggl");
      a.spec.real("rtol", "", "relative tolerance").defaults(1e-6).positive();
      a.spec.real("atol_position", "m", "absolute tolerance of positions")
          .defaults(1e-8)
          .positive();
      a.spec.real("atol_rotation", "", "absolute tolerance of orientations (quaternion)")
          .defaults(1e-8)
          .positive();
      a.spec.real("atol_velocity", "m/s", "absolute tolerance of velocities")
          .defaults(1e-6)
          .positive();
      a.spec
          .real("atol_angular_velocity", "rad/s",
                "absolute tolerance of angular velocities")
          .defaults(1e-6)
          .positive();
      a.spec
          .real("atol_internal", "",
                "absolute tolerance of internal unknowns (times their scale)")
          .defaults(1e-8)
          .positive();
      a.spec.integer("max_order", "cap on the BDF order (above 2 not A-stable)")
          .defaults(2.0)
          .range(1, 5);
      a.spec.integer("max_steps", "step limit").defaults(1e7).range(1, 1e12);
      a.spec.real("initial_step", "s", "first step (0: IDA chooses)")
          .defaults(0.0)
          .min(0.0);
      a.spec.real("max_step", "s", "largest step (0: unlimited)").defaults(0.0).min(0.0);
      a.spec
          .integer("max_newton_iterations",
                   "Newton iterations per step before IDA cuts the step (IDA's maxcor)")
          .defaults(4.0)
          .range(1, 100);
      a.spec
          .real("jacobian_cj_change", "",
                "relative change of IDA's cj that triggers a new Jacobian (IDA's dcj)")
          .defaults(0.25)
          .min(0.0);
      a.spec
          .choice("rates_in_error_test", "all|velocities|none",
                  "ggl: which rates IDA's error test checks besides positions and "
                  "rotations (all: velocities and angular velocities)")
          .defaults("all");
      a.spec
          .integer("jacobian_max_age",
                   "Newton solves a Jacobian serves at most (0: IDA's rule, no bound)")
          .defaults(0.0)
          .range(0, 1e9);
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
    p.real("vtu_interval", "s", "interval of VTU frames (0: every output point)")
        .defaults(0.0)
        .min(0.0);
    p.json("probes", "probes: [{name, node, quantity, component}]").defaults_json("[]");
    return p;
  }();
  return spec;
}

const ParamSpec& probe_spec() {
  static const ParamSpec spec = [] {
    ParamSpec p;
    p.string("name", "column name in the probe CSV");
    p.node("node", "node to probe (node quantities)").optional();
    p.choice("quantity",
             "position|displacement|rotation_vector|velocity|angular_velocity|"
             "kinetic_energy|potential_energy|total_energy|constraint_violation|time|"
             "power|work|reaction_force|reaction_moment",
             "what to record: node quantities in global components; energies summed over "
             "the instances that report them; the largest |g| over all constraints; the "
             "time t; the power of the instances' forces on their nodes and its time "
             "integral since t = 0 (dynamics); the force and moment the node transmits "
             "to the selected instances (the sum of their node rows: at a support, its "
             "reaction, from the contributions rather than the multipliers)");
    p.choice("component", "x|y|z|norm|all", "which component").defaults("all");
    p.string("instances",
             "energy, power, work and reactions: the instance labelled so and those "
             "generated from it ('<label>.<k>'); default every instance (every "
             "contribution for a reaction)")
        .optional();
    p.node("about",
           "reaction_moment: the node whose current position is the reference point of "
           "the moment; default the probed node")
        .optional();
    p.node("frame",
           "reaction_force and reaction_moment: the node whose frame gives the "
           "components; default global axes")
        .optional();
    p.real("scale", "", "factor applied to every column (e.g. 1/L, or f for t*f)")
        .defaults(1.0);
    return p;
  }();
  return spec;
}

}  // namespace alula::kernel
