// User expressions: functions of named variables that plugins compile through the
// host (alula_host::expression_compile / expression_eval) for user-defined laws, e.g.
// the torque "k*theta + c*theta_dot + 0.3*theta^3" of {"theta", "theta_dot"}, written
// in muparser syntax with the config's constants.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "alula/abi.h"
#include "alula/config/error.hpp"
#include "alula/config/expressions.hpp"

namespace alula::config {

// Ids are 0, 1, 2, ... in order of compilation. eval is thread-safe (one lock per entry) and
// does not allocate.
// Movable (ids and evaluation survive a move), not copyable.
class ExpressionTable {
 public:
  // The constants are copied: later definitions do not reach this table.
  explicit ExpressionTable(const Constants& constants);
  ExpressionTable(ExpressionTable&&) noexcept;
  ExpressionTable& operator=(ExpressionTable&&) noexcept;
  ExpressionTable(const ExpressionTable&) = delete;
  ExpressionTable& operator=(const ExpressionTable&) = delete;
  ~ExpressionTable();

  // Compiles text as an expression of var_names (in this order) and the constants.
  // Every variable name must be an identifier, listed once, not a constant and not
  // reserved (a built-in function); t and lambda are allowed. Errors are ConfigErrors
  // at where: a syntax error with muparser's message and position, an unknown name with
  // the closest variables or constants, an expression of no variable that is not finite.
  alula_index compile(const std::string& text, const std::vector<std::string>& var_names,
                      const Where& where);

  // value = f(vars) and, unless gradient is null, gradient[k] = df/dvars[k] for every
  // variable (vars and gradient have var_names.size() entries). The value is muparser's;
  // a partial derivative is exactly 0 for a variable the text does not use, otherwise it
  // comes from Ridders' extrapolation of central differences (steps from
  // 0.5 * max(1, |x|) down by the golden ratio, 2 evaluations per step, at most 80 and
  // typically 10-30 per used variable): about 1e-10 relative or better on smooth
  // expressions. The last evaluation is cached.
  // False if the id is unknown or value is null (nothing is written), or if the value
  // or a requested derivative is not finite (the outputs are written anyway).
  bool eval(alula_index id, const double* vars, double* value, double* gradient) const;

  alula_index size() const { return static_cast<alula_index>(expressions_.size()); }
  // Accessors; an unknown id is a ConfigError.
  const std::string& text(alula_index id) const;
  const std::vector<std::string>& var_names(alula_index id) const;
  bool depends_on(alula_index id, std::size_t var) const;  // false past the last var

 private:
  struct Expression;
  const Expression& at(alula_index id) const;

  Constants constants_;
  std::vector<std::unique_ptr<Expression>> expressions_;
};

}  // namespace alula::config
