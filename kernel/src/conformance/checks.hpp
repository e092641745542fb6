// The conformance checks. Each runs in its own child process on a fresh instance made
// from the type's example parameters, and returns PASS / FAIL / SKIP with the measured
// figure and its limit (docs/conformance.md says what each measures and why the limit).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"
#include "report.hpp"
#include "states.hpp"

namespace alula::kernel::conformance {

using CheckFn = Outcome (*)(const TypeEntry& e, std::uint64_t seed);

// The kinds a check applies to, as a mask of kind_bit(kind).
inline constexpr unsigned kind_bit(int kind) {
  return 1u << static_cast<unsigned>(kind);
}
inline constexpr unsigned kEveryKind = ~0u;
inline constexpr unsigned kEquationKinds =
    kind_bit(ALULA_KIND_CONTRIBUTION) | kind_bit(ALULA_KIND_CONSTRAINT);
inline constexpr unsigned kAeroKind = kind_bit(ALULA_KIND_AERO_MODEL);
inline constexpr unsigned kMapperKind = kind_bit(ALULA_KIND_MAPPER);

struct CheckInfo {
  const char* name;
  unsigned kinds;  // kind_bit mask of the kinds it runs on
  CheckFn fn;
  const char* summary;  // one line: what it verifies (`--list-checks`)
  const char* hint;     // what a failure usually means (appended to a FAIL line)
};

// In the order the parent runs them; declarations and create come first (the others
// are not run when one of those fails).
const std::vector<CheckInfo>& all_checks();
const CheckInfo* find_check(const std::string& name);
// "every kind", "contribution, constraint", ...
std::string kinds_text(unsigned kinds);
// The kind a `--kind` word names (contribution, constraint, aero_model, mapper); 0 if
// none.
int kind_from_word(const std::string& word);
const char* kind_word(int kind);

// What a crash or a timeout of a child usually means (the parent's FAIL lines).
inline constexpr const char* kCrashHint =
    "a null or dangling pointer, or an index outside an array, in the plugin";
inline constexpr const char* kHookErrorHint =
    "a hook that refuses a valid state (conformance states turn nodes beyond pi and "
    "move them up to 5 cm) or throws";
inline constexpr const char* kTimeoutHint =
    "a hook that never returns (an endless loop), or a check slower than the timeout "
    "(ALULA_CONFORMANCE_TIMEOUT)";

// Limits (see docs/conformance.md).
inline constexpr double kJacobianLimit = 1e-6;    // relative, central differences
inline constexpr double kTaylorLimit = 3.0;       // remainder ratio per halving of eps
inline constexpr double kLinearityLimit = 1e-12;  // relative
inline constexpr double kRigidLimit = 1e-10;      // relative to a stressed state
inline constexpr double kObjectivityLimit = 1e-10;
inline constexpr double kBalanceLimit = 1e-10;

// Constraint levels the Jacobian exists at (0, 1), and those the residual has (0..2);
// a contribution has level 0 only.
std::vector<int> jacobian_levels(const Instance& inst);
std::vector<int> residual_levels(const Instance& inst);
// " (state 2, level 1)" / " (state 2)" for contributions.
std::string where_text(const Instance& inst, int state, int level);
// "%.17g", for values that must match bit for bit.
std::string exact(double v);

Outcome check_declarations(const TypeEntry& e, std::uint64_t seed);
Outcome check_create(const TypeEntry& e, std::uint64_t seed);
Outcome check_invalid_parameters(const TypeEntry& e, std::uint64_t seed);
Outcome check_jacobian(const TypeEntry& e, std::uint64_t seed);
Outcome check_taylor(const TypeEntry& e, std::uint64_t seed);
Outcome check_linearity(const TypeEntry& e, std::uint64_t seed);
Outcome check_rigid_invariance(const TypeEntry& e, std::uint64_t seed);
Outcome check_objectivity(const TypeEntry& e, std::uint64_t seed);
Outcome check_balance(const TypeEntry& e, std::uint64_t seed);
Outcome check_side_effects(const TypeEntry& e, std::uint64_t seed);
Outcome check_save_load(const TypeEntry& e, std::uint64_t seed);
// An internal unknown declared algebraic whose equations depend on its rate
// (checks_jacobian.cpp); the limit is finite_diff.hpp's kBlockFloor.
Outcome check_algebraic_rates(const TypeEntry& e, std::uint64_t seed);

// smoke_ida (checks_smoke.cpp): the example instance with a lumped body of the harness
// at every node, from random velocities, through the kernel's IDA analysis.
inline constexpr double kSmokeMass = 1.0;          // kg per node
inline constexpr double kSmokeInertia = 0.01;      // kg m^2 per node (isotropic)
inline constexpr double kSmokeSpeed = 0.1;         // m/s, each component at most
inline constexpr double kSmokeAngularSpeed = 0.5;  // rad/s, each component at most
inline constexpr double kSmokeEnd = 0.1;           // s
inline constexpr long kSmokeMaxSteps = 20000;
Outcome check_smoke_ida(const TypeEntry& e, std::uint64_t seed);

// Aerodynamic models (checks_aero.cpp).
inline constexpr double kAeroInvarianceLimit = 1e-10;  // relative, translation, rotation
Outcome check_aero_side_effects(const TypeEntry& e, std::uint64_t seed);
Outcome check_aero_save_load(const TypeEntry& e, std::uint64_t seed);
Outcome check_aero_translation(const TypeEntry& e, std::uint64_t seed);
Outcome check_aero_rotation(const TypeEntry& e, std::uint64_t seed);
Outcome check_aero_jacobian(const TypeEntry& e, std::uint64_t seed);
Outcome check_next_event(const TypeEntry& e, std::uint64_t seed);
Outcome check_aero_coupling(const TypeEntry& e, std::uint64_t seed);

// Mappers (checks_mapper.cpp: exactness on the standard clouds of mapper_clouds.hpp;
// checks_mapper_quality.cpp: convergence and degenerate clouds).
inline constexpr double kMapperLimit = 1e-12;  // relative
Outcome check_mapper_transpose(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_weights(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_partition_of_unity(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_order(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_polynomials(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_rigid_motion(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_moment(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_frame_invariance(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_convergence(const TypeEntry& e, std::uint64_t seed);
Outcome check_mapper_degenerate(const TypeEntry& e, std::uint64_t seed);

}  // namespace alula::kernel::conformance
