// Settings of the "check" analysis (check_settings.cpp declares them).
#pragma once

#include "alula/params.hpp"

namespace alula::kernel {

struct CheckSettings {
  double time = 0.0;    // s, time of the evaluation
  double lambda = 1.0;  // load parameter of the evaluation

  static void declare(ParamSpec& p);
  static CheckSettings from(const Params& p);
};

}  // namespace alula::kernel
