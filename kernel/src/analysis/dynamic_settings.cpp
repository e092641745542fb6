#include "alula/kernel/analysis/dynamic_settings.hpp"

#include "alula/config/error.hpp"

namespace alula::kernel {

void DynamicSettings::declare(ParamSpec& p) {
  const DynamicSettings d;
  p.real("t_end", "s", "final time").positive();
  p.choice("integrator", "ida|generalized_alpha",
           "ida: variable-step, variable-order BDF with an error test (rtol, atol_*); "
           "generalized_alpha: fixed steps of \"step\" (shortened to land on output "
           "and event times) with numerical damping of the unresolved modes only "
           "(rho_infinity); rtol and atol_* are then Newton's tolerances")
      .defaults(kIntegratorNames[static_cast<int>(d.integrator)]);
  p.real("step", "s", "generalized_alpha: the time step (required there)")
      .defaults(d.step)
      .min(0.0);
  p.real("rho_infinity", "",
         "generalized_alpha: spectral radius at h omega -> infinity (1: no numerical "
         "damping, the trapezoidal rule; 0: the most)")
      .defaults(d.rho_infinity)
      .range(0.0, 1.0);
  p.real("newton_tolerance", "",
         "generalized_alpha: Newton converges when its rate-corrected correction, "
         "weighed by rtol and atol_*, is below this (IDA's own test uses 0.33)")
      .defaults(d.newton_tolerance)
      .positive();
  p.choice("step_control", "fixed|newton",
           "generalized_alpha: fixed (\"step\", shortened only to land on output and "
           "event times and halved on Newton failures) or newton (each step from the "
           "last one's Newton iterations, towards target_newton_iterations, at most "
           "\"step\")")
      .defaults(kStepControlNames[static_cast<int>(d.step_control)]);
  p.integer(
       "target_newton_iterations",
       "generalized_alpha, step_control newton: the Newton iterations a step aims at")
      .defaults(static_cast<double>(d.target_newton_iterations))
      .range(1, 100);
  p.choice("formulation", "ggl|index3",
           "constraints: stabilised index 2 (GGL) or direct index 3 (rows scaled "
           "by cj)")
      .defaults(kFormulationNames[static_cast<int>(d.formulation)]);
  p.real("rtol", "", "relative tolerance").defaults(d.rtol).positive();
  p.real("atol_position", "m", "absolute tolerance of positions")
      .defaults(d.atol_position)
      .positive();
  p.real("atol_rotation", "rad", "absolute tolerance of orientations (a rotation angle)")
      .defaults(d.atol_rotation)
      .positive();
  p.real("atol_velocity", "m/s", "absolute tolerance of velocities")
      .defaults(d.atol_velocity)
      .positive();
  p.real("atol_angular_velocity", "rad/s", "absolute tolerance of angular velocities")
      .defaults(d.atol_angular_velocity)
      .positive();
  p.real("atol_internal", "",
         "absolute tolerance of internal unknowns (times their scale)")
      .defaults(d.atol_internal)
      .positive();
  p.integer("max_order", "cap on the BDF order (above 2 not A-stable)")
      .defaults(static_cast<double>(d.max_order))
      .range(1, 5);
  p.integer("max_steps", "step limit")
      .defaults(static_cast<double>(d.max_steps))
      .range(1, 1e12);
  p.real("initial_step", "s", "first step (0: IDA chooses)")
      .defaults(d.initial_step)
      .min(0.0);
  p.real("max_step", "s", "largest step (0: unlimited)").defaults(d.max_step).min(0.0);
  p.integer("max_newton_iterations",
            "Newton iterations per step before IDA cuts the step (IDA's maxcor)")
      .defaults(static_cast<double>(d.max_newton_iterations))
      .range(1, 100);
  p.real("jacobian_cj_change", "",
         "relative change of IDA's cj that triggers a new Jacobian (IDA's dcj)")
      .defaults(d.jacobian_cj_change)
      .min(0.0);
  p.choice("rates_in_error_test", "all|velocities|none",
           "ggl: which rates IDA's error test checks besides positions and "
           "rotations (all: velocities and angular velocities)")
      .defaults(kRatesNames[static_cast<int>(d.rates_in_error_test)]);
  p.integer("jacobian_max_age",
            "Newton solves a Jacobian serves at most (0: IDA's rule, no bound)")
      .defaults(static_cast<double>(d.jacobian_max_age))
      .range(0, 1e9);
  p.choice("linear_solver", kLinearSolverChoices, kLinearSolverHelp)
      .defaults(kLinearSolverNames[static_cast<int>(d.linear_solver)]);
}

DynamicSettings DynamicSettings::from(const Params& p, const std::string& file,
                                      const std::string& pointer) {
  DynamicSettings s;
  s.t_end = p.real("t_end");
  s.integrator = static_cast<Integrator>(p.choice_index("integrator"));
  s.step = p.real("step");
  s.rho_infinity = p.real("rho_infinity");
  s.newton_tolerance = p.real("newton_tolerance");
  s.step_control = static_cast<StepControl>(p.choice_index("step_control"));
  s.target_newton_iterations = static_cast<int>(p.integer("target_newton_iterations"));
  if (s.integrator == Integrator::GeneralizedAlpha && !(s.step > 0.0))
    throw config::ConfigError(file, pointer + "/step",
                              "\"integrator\": \"generalized_alpha\" needs a time "
                              "step \"step\" > 0 (s)");
  s.formulation = static_cast<Formulation>(p.choice_index("formulation"));
  s.rtol = p.real("rtol");
  s.atol_position = p.real("atol_position");
  s.atol_rotation = p.real("atol_rotation");
  s.atol_velocity = p.real("atol_velocity");
  s.atol_angular_velocity = p.real("atol_angular_velocity");
  s.atol_internal = p.real("atol_internal");
  s.max_order = static_cast<int>(p.integer("max_order"));
  s.max_steps = static_cast<long>(p.integer("max_steps"));
  s.initial_step = p.real("initial_step");
  s.max_step = p.real("max_step");
  s.max_newton_iterations = static_cast<int>(p.integer("max_newton_iterations"));
  s.jacobian_cj_change = p.real("jacobian_cj_change");
  s.rates_in_error_test =
      static_cast<RatesInErrorTest>(p.choice_index("rates_in_error_test"));
  s.jacobian_max_age = static_cast<long>(p.integer("jacobian_max_age"));
  s.linear_solver = static_cast<LinearSolverChoice>(p.choice_index("linear_solver"));
  return s;
}

}  // namespace alula::kernel
