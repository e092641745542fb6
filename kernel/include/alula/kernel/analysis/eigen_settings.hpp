// Settings of the "eigen" analysis (eigen_settings.cpp declares them).
#pragma once

#include <string>

#include "alula/params.hpp"

namespace alula::kernel {

struct EigenSettings {
  enum class About { Reference, Static };
  static constexpr const char* kAboutNames[] = {"reference", "static"};
  // dense: every eigenpair of the reduced problem (models up to kDenseLimit unknowns);
  // sparse: Spectra's shift-invert Lanczos / Arnoldi about `shift`, the `modes`
  // nearest it; auto: dense up to kDenseLimit unknowns, sparse above.
  enum class Method { Dense, Sparse, Auto };
  static constexpr const char* kMethodNames[] = {"dense", "sparse", "auto"};
  static constexpr long kDenseLimit = 6000;

  int modes = 10;  // number of lowest modes reported
  About about = About::Reference;
  int steps = 10;  // about static: load increments of the static solve
  Method method = Method::Auto;
  double shift = 0.0;  // sparse: sigma, in (rad/s)^2; the modes nearest it are found

  static void declare(ParamSpec& p);
  // The same signature as every analysis' settings (the location is for errors of
  // values that do not fit together; these have none).
  static EigenSettings from(const Params& p, const std::string& file,
                            const std::string& pointer);
};

}  // namespace alula::kernel
