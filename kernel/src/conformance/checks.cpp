#include "checks.hpp"

#include <cstdio>

namespace alula::kernel::conformance {

const std::vector<CheckInfo>& all_checks() {
  static const std::vector<CheckInfo> list = {
      {"declarations", kEveryKind, &check_declarations,
       "the parameter table is well formed (names, types, bounds, defaults) and the "
       "example is a JSON object",
       "a parameter name outside [a-z][a-z0-9_]*, a parameter declared twice, a "
       "default outside its bounds, or an example that is not a JSON object"},
      {"create", kEveryKind, &check_create,
       "the example validates and creates; the instance info is sane (classes, scales, "
       "outputs, pattern, state hooks)",
       "an example that does not fit the declarations, or instance info left "
       "inconsistent (internal_class or internal_scale missing or of another length, a "
       "pattern entry outside the local range, only some of the state hooks)"},
      {"invalid_parameters", kEveryKind, &check_invalid_parameters,
       "variants of the example that must be refused are refused, each with a message "
       "naming the parameter",
       "a physical bound not declared (min, max), or a refusal in create whose message "
       "does not name the parameter"},
      {"jacobian", kEquationKinds, &check_jacobian,
       "J(1, 0) and J(0, 1) against central differences of the residual, per 3x3 block",
       "a missing term, a transposed block or a sign"},
      {"taylor", kEquationKinds, &check_taylor,
       "the Taylor remainder of the residual along random directions falls as eps^2",
       "the Jacobian is of another residual (a term changed in one and not the other), "
       "or rotation columns not taken as the ABI's spatial virtual rotations"},
      {"linearity", kEquationKinds, &check_linearity,
       "J(alpha, beta) = alpha J(1, 0) + beta J(0, 1)",
       "a term written with alpha where beta belongs (or with neither), or a Jacobian "
       "cached without regard to alpha and beta"},
      {"algebraic_rates", kEquationKinds, &check_algebraic_rates,
       "no internal unknown declared algebraic (internal_class NULL or ALGEBRAIC) has a "
       "rate in its equations (dF/dq_dot = 0)",
       "an author who meant a differential unknown (a dashpot deflection with its own "
       "rate equation) left internal_class out: NULL means algebraic"},
      {"rigid_invariance", kEquationKinds, &check_rigid_invariance,
       "the unstressed reference at rest, moved rigidly, gives zero forces "
       "(RIGID_INVARIANT)",
       "a force that depends on absolute position or orientation, or a reference "
       "configuration taken from somewhere other than node_reference"},
      {"objectivity", kEquationKinds, &check_objectivity,
       "node forces and moments rotate with a superposed rigid motion, internal rows "
       "stay (OBJECTIVE)",
       "a direction fixed in the global frame (a force along global x), or internal "
       "equations in global components: then do not declare OBJECTIVE"},
      {"balance", kEquationKinds, &check_balance,
       "node forces and their moments about the origin sum to zero (BALANCED)",
       "a force applied at one node without its reaction at the other, or a moment arm "
       "left out (M + x x F)"},
      {"side_effects", kEquationKinds, &check_side_effects,
       "residual, Jacobian, output, energy and mass are bit-identical on repeated calls "
       "and after calls elsewhere",
       "a cache keyed on the wrong thing, or state changed outside commit"},
      {"save_load", kEquationKinds, &check_save_load,
       "save, commit elsewhere, load and save give the same bytes and the same "
       "evaluations, also in a fresh instance",
       "a member of the state left out of save_state, or not restored by load_state"},
      {"smoke_ida", kEquationKinds, &check_smoke_ida,
       "a short IDA run of the example on lumped bodies from random velocities reaches "
       "its end time with finite states",
       "an index problem (an algebraic unknown its own equation does not determine: a "
       "multiplier written as a contribution), a constraint's level-1 row that is not "
       "the time derivative of its level-0 row, or a hook that refuses the states of "
       "the motion"},
      {"aero_side_effects", kAeroKind, &check_aero_side_effects,
       "the loads and the saved bytes are unchanged by calls that must not change the "
       "model",
       "a cache of the last evaluation that changes later loads, or a counter kept in "
       "the state"},
      {"aero_save_load", kAeroKind, &check_aero_save_load,
       "advance, save, advance, load, save give the same bytes and the same loads, also "
       "in a fresh instance",
       "part of the wake or of the history left out of save_state, or not restored by "
       "load_state"},
      {"aero_translation", kAeroKind, &check_aero_translation,
       "the loads do not change when the points (and their motion) are translated",
       "loads that depend on absolute positions (a term in x instead of in relative "
       "positions)"},
      {"aero_rotation", kAeroKind, &check_aero_rotation,
       "the loads rotate with a rotation of points, velocities and accelerations",
       "a direction fixed in the global frame, or a vector taken in the wrong frame"},
      {"aero_jacobian", kAeroKind, &check_aero_jacobian,
       "aero_jacobian against central differences of the loads in x, v and a (wake "
       "frozen)",
       "a missing term, a sign, or the wake not frozen in the Jacobian"},
      {"next_event", kAeroKind, &check_next_event,
       "event times from t = 0 strictly increase and are a fixed grid",
       "event times accumulated (t + dt) instead of n dt, or computed from the call "
       "history"},
      {"aero_coupling", kAeroKind, &check_aero_coupling,
       "the model carried by aero_coupling: finite, power = -r . (v, w), the coupling's "
       "Jacobian against differences",
       "loads that are not work-conjugate to the point velocities, or an aero_jacobian "
       "inconsistent with the loads"},
      {"mapper_transpose", kMapperKind, &check_mapper_transpose,
       "apply_transpose is the transpose of apply (entries and virtual work)",
       "apply and apply_transpose built from different weights, or f_s not written "
       "everywhere"},
      {"mapper_weights", kMapperKind, &check_mapper_weights,
       "the triplets of mapper_weights equal H",
       "triplets with rows and columns swapped, "
       "or a weight missing"},
      {"mapper_partition_of_unity", kMapperKind, &check_mapper_partition_of_unity,
       "the rows of H sum to one; H^T conserves the total load",
       "weights not normalised, or a row left empty"},
      {"mapper_order", kMapperKind, &check_mapper_order,
       "the declared polynomial degree is in 0..3 and the built one reaches it",
       "a degree declared that the build does not reach (a fallback on a regular "
       "cloud)"},
      {"mapper_polynomials", kMapperKind, &check_mapper_polynomials,
       "every monomial up to the declared degree is reproduced at the aero points",
       "a degree declared higher than the weights reproduce (Shepard weights declared "
       "linear)"},
      {"mapper_rigid_motion", kMapperKind, &check_mapper_rigid_motion,
       "a rigid motion of the support points moves the aero points rigidly",
       "weights that do not reproduce linear fields"},
      {"mapper_moment", kMapperKind, &check_mapper_moment,
       "H^T conserves the total moment of the loads",
       "weights that do not reproduce linear fields"},
      {"mapper_frame_invariance", kMapperKind, &check_mapper_frame_invariance,
       "H built on rigidly moved clouds equals H",
       "a distance that is not Euclidean (a max norm), or axes fixed in the global "
       "frame"},
      {"mapper_convergence", kMapperKind, &check_mapper_convergence,
       "the error of a smooth field falls at least at the rate of the declared degree",
       "a neighbourhood that does not shrink with the mesh, or a degree below the "
       "declared one"},
      {"mapper_degenerate", kMapperKind, &check_mapper_degenerate,
       "duplicated, flat, collinear and far clouds are refused with a message or give "
       "finite weights",
       "a division by a distance or a determinant that can vanish, without a guard"},
  };
  return list;
}

std::string kinds_text(unsigned kinds) {
  if (kinds == kEveryKind) return "every kind";
  std::string s;
  for (int k : {ALULA_KIND_CONTRIBUTION, ALULA_KIND_CONSTRAINT, ALULA_KIND_AERO_MODEL,
                ALULA_KIND_MAPPER})
    if ((kinds & kind_bit(k)) != 0)
      s += (s.empty() ? "" : ", ") + std::string(kind_word(k));
  return s;
}

const char* kind_word(int kind) {
  switch (kind) {
    case ALULA_KIND_CONTRIBUTION:
      return "contribution";
    case ALULA_KIND_CONSTRAINT:
      return "constraint";
    case ALULA_KIND_AERO_MODEL:
      return "aero_model";
    case ALULA_KIND_MAPPER:
      return "mapper";
    default:
      return "unknown";
  }
}

int kind_from_word(const std::string& word) {
  for (int k : {ALULA_KIND_CONTRIBUTION, ALULA_KIND_CONSTRAINT, ALULA_KIND_AERO_MODEL,
                ALULA_KIND_MAPPER})
    if (word == kind_word(k)) return k;
  return 0;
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
