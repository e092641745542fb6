// Settings of the "eigen" analysis (eigen_settings.cpp declares them).
#pragma once

#include <string>

#include "alula/params.hpp"

namespace alula::kernel {

struct EigenSettings {
  enum class About { Reference, Static };
  static constexpr const char* kAboutNames[] = {"reference", "static"};

  int modes = 10;  // number of lowest modes reported
  About about = About::Reference;
  int steps = 10;  // about static: load increments of the static solve

  static void declare(ParamSpec& p);
  // The same signature as every analysis' settings (the location is for errors of
  // values that do not fit together; these have none).
  static EigenSettings from(const Params& p, const std::string& file,
                            const std::string& pointer);
};

}  // namespace alula::kernel
