// Settings of the "static" analysis (static_settings.cpp declares them; the defaults
// below are the declared defaults).
#pragma once

#include <string>

#include "alula/kernel/solver/linear_solver_choice.hpp"
#include "alula/params.hpp"

namespace alula::kernel {

struct StaticSettings {
  enum class Path { Load, ArcLength, Displacement };
  static constexpr const char* kPathNames[] = {"load", "arc_length", "displacement"};

  int steps = 10;           // initial number of equal load increments
  int max_iterations = 25;  // Newton iterations per load step
  int max_cutbacks = 10;    // halvings of a failed increment before giving up
  double residual_tolerance = 1e-9;
  double increment_tolerance = 1e-9;
  bool predictor = true;  // tangent (Euler) predictor at each new load increment
  Path path = Path::Load;
  int target_iterations = 5;      // arc length: Newton iterations a step aims at
  double max_increment = 1000.0;  // arc length: largest increment / the first
  long max_steps = 10000;         // arc length: step limit
  alula_index control_node = -1;  // displacement control: the node (-1: none)
  int control_component = 2;      // displacement control: 0 x, 1 y, 2 z
  double control_value = 0.0;     // m, displacement control: final displacement
  bool linear = false;            // one solve with the tangent at the reference
  bool log_iterations = false;

  const char* path_name() const { return kPathNames[static_cast<int>(path)]; }

  LinearSolverChoice linear_solver = LinearSolverChoice::Condensed;

  static void declare(ParamSpec& p);
  // ConfigError at `pointer` of `file` when the values do not fit together.
  static StaticSettings from(const Params& p, const std::string& file,
                             const std::string& pointer);
};

}  // namespace alula::kernel
