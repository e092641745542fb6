// Settings of the "dynamic" analysis (dynamic_settings.cpp declares them; the defaults
// below are the declared defaults). docs/solvers.md says why each default is what it
// is (the BDF order cap of 2: orders above 2 are not A-stable).
#pragma once

#include <cmath>
#include <limits>

#include <string>

#include "alula/kernel/solver/linear_solver_choice.hpp"
#include "alula/params.hpp"

namespace alula::kernel {

struct DynamicSettings {
  // IDA's variable-step BDF, or fixed steps of generalized-alpha (generalized_alpha.hpp).
  enum class Integrator { Ida, GeneralizedAlpha };
  static constexpr const char* kIntegratorNames[] = {"ida", "generalized_alpha"};
  // generalized_alpha: the step fixed (shortened only to land and on failures), or
  // controlled by Newton's iteration count.
  enum class StepControl { Fixed, Newton };
  static constexpr const char* kStepControlNames[] = {"fixed", "newton"};
  enum class Formulation { GGL, Index3 };
  static constexpr const char* kFormulationNames[] = {"ggl", "index3"};
  // Which rates IDA's error test checks besides positions and rotations (GGL).
  enum class RatesInErrorTest { All, Velocities, None };
  static constexpr const char* kRatesNames[] = {"all", "velocities", "none"};

  double t_end = std::numeric_limits<double>::quiet_NaN();  // s, required
  Integrator integrator = Integrator::Ida;
  double step = 0.0;               // s, generalized_alpha: the step (required there)
  double rho_infinity = 0.8;       // generalized_alpha: spectral radius at h omega -> inf
  double newton_tolerance = 0.33;  // generalized_alpha: Newton's test, in tolerances
  StepControl step_control = StepControl::Fixed;  // generalized_alpha
  int target_newton_iterations = 5;  // generalized_alpha, step_control newton
  Formulation formulation = Formulation::GGL;
  double rtol = 1e-6;
  double atol_position = 1e-8;          // m
  double atol_rotation = 1e-8;          // rad, in the tangent space (error_test.hpp)
  double atol_velocity = 1e-6;          // m/s
  double atol_angular_velocity = 1e-6;  // rad/s
  double atol_internal = 1e-8;          // times each internal unknown's scale
  int max_order = 2;                    // BDF order cap
  long max_steps = 10000000;
  double initial_step = 0.0;  // s, 0: IDA chooses
  double max_step = 0.0;      // s, 0: unlimited
  int max_newton_iterations = 4;
  double jacobian_cj_change = 0.25;
  RatesInErrorTest rates_in_error_test = RatesInErrorTest::All;
  long jacobian_max_age = 0;  // 0: IDA's rule

  LinearSolverChoice linear_solver = LinearSolverChoice::Condensed;

  static void declare(ParamSpec& p);
  // The same signature as every analysis' settings (the location is for errors of
  // values that do not fit together; these have none).
  static DynamicSettings from(const Params& p, const std::string& file,
                              const std::string& pointer);
};

}  // namespace alula::kernel
