#include "checks.hpp"

#include <cstdio>

namespace alula::kernel::conformance {

const std::vector<CheckInfo>& all_checks() {
  static const std::vector<CheckInfo> list = {
      {"declarations", kEveryKind, &check_declarations},
      {"create", kEveryKind, &check_create},
      {"invalid_parameters", kEveryKind, &check_invalid_parameters},
      {"jacobian", kEquationKinds, &check_jacobian},
      {"taylor", kEquationKinds, &check_taylor},
      {"linearity", kEquationKinds, &check_linearity},
      {"rigid_invariance", kEquationKinds, &check_rigid_invariance},
      {"objectivity", kEquationKinds, &check_objectivity},
      {"balance", kEquationKinds, &check_balance},
      {"side_effects", kEquationKinds, &check_side_effects},
      {"save_load", kEquationKinds, &check_save_load},
      {"aero_side_effects", kAeroKind, &check_aero_side_effects},
      {"aero_save_load", kAeroKind, &check_aero_save_load},
      {"aero_translation", kAeroKind, &check_aero_translation},
      {"aero_rotation", kAeroKind, &check_aero_rotation},
      {"aero_jacobian", kAeroKind, &check_aero_jacobian},
      {"next_event", kAeroKind, &check_next_event},
      {"aero_coupling", kAeroKind, &check_aero_coupling},
      {"mapper_transpose", kMapperKind, &check_mapper_transpose},
      {"mapper_weights", kMapperKind, &check_mapper_weights},
      {"mapper_partition_of_unity", kMapperKind, &check_mapper_partition_of_unity},
      {"mapper_order", kMapperKind, &check_mapper_order},
      {"mapper_polynomials", kMapperKind, &check_mapper_polynomials},
      {"mapper_rigid_motion", kMapperKind, &check_mapper_rigid_motion},
      {"mapper_moment", kMapperKind, &check_mapper_moment},
      {"mapper_frame_invariance", kMapperKind, &check_mapper_frame_invariance},
      {"mapper_convergence", kMapperKind, &check_mapper_convergence},
      {"mapper_degenerate", kMapperKind, &check_mapper_degenerate},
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
