#include "alula/kernel/analysis/dynamic_reports.hpp"

#include <algorithm>

namespace alula::kernel {

nlohmann::json initial_conditions_json(const InitialConditionReport& ic) {
  return {{"position_violation_before", ic.position_violation_before},
          {"position_violation_after", ic.position_violation_after},
          {"velocity_violation_before", ic.velocity_violation_before},
          {"velocity_violation_after", ic.velocity_violation_after},
          {"acceleration_residual", ic.acceleration_residual},
          {"iterations", ic.iterations}};
}

void add_condensed_lu_statistics(const CondensedLU& lu, nlohmann::json& j) {
  j["kinematic_eliminated_unknowns"] = lu.kinematic_eliminated();
  j["kinematic_fallback_nodes"] = lu.kinematic_fallbacks();
  j["condensed_unknowns"] = lu.condensed_unknowns();
  j["groups"] = lu.groups();
  j["factored_unknowns"] = lu.reduced_size();
  j["factored_nonzeros"] = lu.reduced_nonzeros();
  j["full_factorizations"] = lu.full_factorisations();
  j["refactorizations"] = lu.refactorisations();
}

bool rows_need_a_residual(const Model& m) {
  return std::any_of(m.instances.begin(), m.instances.end(),
                     [](const auto& i) { return i->kind() == ALULA_KIND_AERO_MODEL; });
}

}  // namespace alula::kernel
