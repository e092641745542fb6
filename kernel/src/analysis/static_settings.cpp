#include "alula/kernel/analysis/static_settings.hpp"

#include "alula/config/error.hpp"

namespace alula::kernel {

void StaticSettings::declare(ParamSpec& p) {
  const StaticSettings d;
  p.integer("steps", "initial number of equal load increments")
      .defaults(static_cast<double>(d.steps))
      .range(1, 1e6);
  p.integer("max_iterations", "Newton iterations per load step")
      .defaults(static_cast<double>(d.max_iterations))
      .range(1, 1000);
  p.integer("max_cutbacks", "halvings of a failed increment before giving up")
      .defaults(static_cast<double>(d.max_cutbacks))
      .range(0, 60);
  p.real("residual_tolerance", "",
         "converged when |F|_inf <= this * max(|dF/dlambda|_inf, |F(lambda=0)|_inf)")
      .defaults(d.residual_tolerance)
      .positive();
  p.real("increment_tolerance", "",
         "and |dx|_inf <= this * model size, |dtheta|_inf <= this, "
         "|dq_k| <= this * (|q_k| + scale_k)")
      .defaults(d.increment_tolerance)
      .positive();
  p.boolean("predictor", "tangent (Euler) predictor at each new load increment")
      .defaults(d.predictor);
  p.choice("path", "load|arc_length|displacement",
           "load: load stepping on lambda; arc_length: Crisfield's cylindrical "
           "arc length through limit points to lambda = 1; displacement: "
           "control_node's control_component moved to control_value in 'steps' "
           "equal increments, lambda solved for")
      .defaults(d.path_name());
  p.integer("target_iterations", "arc length: Newton iterations a step aims at")
      .defaults(static_cast<double>(d.target_iterations))
      .range(1, 100);
  p.real("max_increment", "",
         "arc length: largest increment as a multiple of the first (which is "
         "the tangent of a load step of 1/steps); 1 keeps the path sampled at "
         "about 'steps' points per unit load")
      .defaults(d.max_increment)
      .min(1.0);
  p.integer("max_steps", "arc length: step limit")
      .defaults(static_cast<double>(d.max_steps))
      .range(1, 1e9);
  p.node("control_node", "displacement control: the controlled node").optional();
  p.choice("control_component", "x|y|z", "displacement control: global component")
      .defaults(d.control_component == 0   ? "x"
                : d.control_component == 1 ? "y"
                                           : "z");
  p.real("control_value", "m", "displacement control: final displacement")
      .defaults(d.control_value);
  p.boolean("linear",
            "linear analysis: one solve with the tangent at the reference, "
            "K(y0) dy = -F(y0, lambda = 1); steps and tolerances are unused")
      .defaults(d.linear);
  p.boolean("log_iterations", "log every Newton iteration's norms at info level")
      .defaults(d.log_iterations);
  p.choice("linear_solver", kLinearSolverChoices, kLinearSolverHelp)
      .defaults(kLinearSolverNames[static_cast<int>(d.linear_solver)]);
}

StaticSettings StaticSettings::from(const Params& p, const std::string& file,
                                    const std::string& pointer) {
  StaticSettings s;
  s.steps = static_cast<int>(p.integer("steps"));
  s.max_iterations = static_cast<int>(p.integer("max_iterations"));
  s.max_cutbacks = static_cast<int>(p.integer("max_cutbacks"));
  s.residual_tolerance = p.real("residual_tolerance");
  s.increment_tolerance = p.real("increment_tolerance");
  s.predictor = p.boolean("predictor");
  s.path = static_cast<Path>(p.choice_index("path"));
  s.target_iterations = static_cast<int>(p.integer("target_iterations"));
  s.max_increment = p.real("max_increment");
  s.max_steps = static_cast<long>(p.integer("max_steps"));
  if (p.given("control_node")) s.control_node = p.node("control_node");
  s.control_component = p.choice_index("control_component");
  s.control_value = p.real("control_value");
  s.linear = p.boolean("linear");
  s.log_iterations = p.boolean("log_iterations");
  if (s.path == Path::Displacement &&
      (!p.given("control_node") || !p.given("control_value")))
    throw config::ConfigError(
        file, pointer,
        "\"path\": \"displacement\" needs \"control_node\" and \"control_value\" "
        "(and optionally \"control_component\", default z)");
  s.linear_solver = static_cast<LinearSolverChoice>(p.choice_index("linear_solver"));
  return s;
}

}  // namespace alula::kernel
