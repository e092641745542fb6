#include "alula/kernel/analysis/check_settings.hpp"

namespace alula::kernel {

void CheckSettings::declare(ParamSpec& p) {
  const CheckSettings d;
  p.real("time", "s", "time of the evaluation").defaults(d.time);
  p.real("lambda", "", "load parameter of the evaluation")
      .defaults(d.lambda)
      .range(0.0, 1.0);
}

CheckSettings CheckSettings::from(const Params& p, const std::string&,
                                  const std::string&) {
  CheckSettings s;
  s.time = p.real("time");
  s.lambda = p.real("lambda");
  return s;
}

}  // namespace alula::kernel
