#include "checks.hpp"

#include <cstdio>

namespace alula::kernel::conformance {

const std::vector<CheckInfo>& all_checks() {
  static const std::vector<CheckInfo> list = {
      {"declarations", false, &check_declarations},
      {"create", false, &check_create},
      {"invalid_parameters", false, &check_invalid_parameters},
      {"jacobian", true, &check_jacobian},
      {"taylor", true, &check_taylor},
      {"linearity", true, &check_linearity},
      {"rigid_invariance", true, &check_rigid_invariance},
      {"objectivity", true, &check_objectivity},
      {"balance", true, &check_balance},
      {"side_effects", true, &check_side_effects},
      {"save_load", true, &check_save_load},
  };
  return list;
}

const CheckInfo* find_check(const std::string& name) {
  for (const auto& c : all_checks())
    if (name == c.name) return &c;
  return nullptr;
}

std::vector<int> jacobian_levels(const Instance& inst) {
  if (inst.kind() == ALULA_KIND_CONSTRAINT) return {0, 1};
  return {0};
}

std::vector<int> residual_levels(const Instance& inst) {
  if (inst.kind() == ALULA_KIND_CONSTRAINT) return {0, 1, 2};
  return {0};
}

std::string where_text(const Instance& inst, int state, int level) {
  std::string s = " (state " + std::to_string(state);
  if (inst.kind() == ALULA_KIND_CONSTRAINT) s += ", level " + std::to_string(level);
  return s + ")";
}

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace alula::kernel::conformance
