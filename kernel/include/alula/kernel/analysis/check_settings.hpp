// Settings of the "check" analysis (check_settings.cpp declares them).
#pragma once

#include <string>

#include "alula/params.hpp"

namespace alula::kernel {

struct CheckSettings {
  double time = 0.0;    // s, time of the evaluation
  double lambda = 1.0;  // load parameter of the evaluation

  static void declare(ParamSpec& p);
  // The same signature as every analysis' settings (the location is for errors of
  // values that do not fit together; these have none).
  static CheckSettings from(const Params& p, const std::string& file,
                            const std::string& pointer);
};

}  // namespace alula::kernel
