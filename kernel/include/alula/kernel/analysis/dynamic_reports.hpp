// What both dynamic drivers (IDA's, dynamic_analysis.cpp, and generalized-alpha's,
// alpha_dynamic_analysis.cpp) report alike in summary.json, and what they ask of the
// model alike.
#pragma once

#include <nlohmann/json.hpp>

#include "alula/kernel/model.hpp"
#include "alula/kernel/solver/condensed_lu.hpp"
#include "alula/kernel/solver/initial_conditions.hpp"

namespace alula::kernel {

// summary.json's dynamic.initial_conditions.
nlohmann::json initial_conditions_json(const InitialConditionReport& ic);

// The condensed LU's sizes and factorisation counts (statistics.linear_solver).
void add_condensed_lu_statistics(const CondensedLU& lu, nlohmann::json& j);

// An aerodynamic model reports its most recent loads evaluation in its output fields,
// so with one present a row's residual is evaluated at the row's state first.
bool rows_need_a_residual(const Model& m);

}  // namespace alula::kernel
