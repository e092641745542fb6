#include "alula/kernel/analysis/eigen_settings.hpp"

namespace alula::kernel {

void EigenSettings::declare(ParamSpec& p) {
  const EigenSettings d;
  p.integer("modes", "number of lowest modes reported")
      .defaults(static_cast<double>(d.modes))
      .range(1, 1e6);
  p.choice("about", "reference|static",
           "reference: the unloaded reference; static: the equilibrium at "
           "lambda = 1, found first by load stepping (its path is written to "
           "<output>/static/)")
      .defaults(kAboutNames[static_cast<int>(d.about)]);
  p.integer("steps", "about static: load increments of the static solve")
      .defaults(static_cast<double>(d.steps))
      .range(1, 1e6);
  p.choice("method", "dense|sparse|auto",
           "dense: all eigenpairs of the reduced dense problem (up to 6000 "
           "unknowns); sparse: shift-invert (Spectra) on the sparse K and M, the "
           "'modes' eigenvalues nearest 'shift'; auto: dense up to 6000 unknowns, "
           "sparse above")
      .defaults(kMethodNames[static_cast<int>(d.method)]);
  p.real("shift", "1/s^2",
         "sparse: the shift sigma = omega^2 about which the modes are sought (0: the "
         "lowest of a stable model; negative for a model with rigid-body modes, whose "
         "K alone is singular)")
      .defaults(d.shift);
}

EigenSettings EigenSettings::from(const Params& p, const std::string&,
                                  const std::string&) {
  EigenSettings s;
  s.modes = static_cast<int>(p.integer("modes"));
  s.about = static_cast<About>(p.choice_index("about"));
  s.steps = static_cast<int>(p.integer("steps"));
  s.method = static_cast<Method>(p.choice_index("method"));
  s.shift = p.real("shift");
  return s;
}

}  // namespace alula::kernel
