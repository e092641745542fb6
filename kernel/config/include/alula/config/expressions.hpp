// Named constants and constant expressions: a number in a config may be written as a
// string such as "E*h^3/12" (muparser syntax, only constants and built-in functions).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "alula/config/error.hpp"

namespace mu {
class Parser;
}

namespace alula::config {

// Names that can never be constants or drives: the drive variables and muparser's
// built-in functions.
bool is_reserved_name(std::string_view name);
// [A-Za-z_][A-Za-z0-9_]*, at most 100 characters (muparser's identifier limit).
bool is_identifier(std::string_view name);

// Prepares muparser text for evaluation: refuses assignments (=, +=, ...) and
// expressions of more than 4000 characters with a ConfigError at where.
void check_expression_text(std::string_view text, const Where& where);

// Converts a muparser failure into a ConfigError at where: an unknown name lists the
// known names closest to it (from known_names), other errors give muparser's message
// and position.
[[noreturn]] void throw_expression_error(std::string_view text, const Where& where,
                                         const std::string& mu_message, int mu_code,
                                         const std::string& mu_token, int mu_position,
                                         const std::vector<std::string>& known_names);

// A set of named constants, name -> double. Built in: pi, deg = pi/180, e.
// Not thread-safe: evaluate() reuses one cached parser.
class Constants {
 public:
  Constants();
  Constants(const Constants& other);
  Constants& operator=(const Constants& other);
  Constants(Constants&&) noexcept;
  Constants& operator=(Constants&&) noexcept;
  ~Constants();

  // Defines one constant. The name must be an identifier, not reserved, not already
  // defined; the value finite. Errors are ConfigErrors at where.
  void define(const std::string& name, double value, const Where& where);

  // Defines every member of a JSON object {"name": number or expression, ...}; an
  // expression may use constants defined in the same object in any order (cycles and
  // unknown names are errors at the member's pointer).
  void define_all(const nlohmann::json& object, const Where& where);

  bool contains(std::string_view name) const;
  std::optional<double> find(std::string_view name) const;
  const std::map<std::string, double, std::less<>>& values() const { return values_; }
  std::vector<std::string> names() const;  // sorted

  // Value of a muparser expression of these constants; it must be finite.
  double evaluate(std::string_view text, const Where& where) const;

  // A JSON number (not a bool), or a string holding an expression (see evaluate).
  double number(const nlohmann::json& value, const Where& where) const;

 private:
  mu::Parser& parser() const;

  std::map<std::string, double, std::less<>> values_;
  mutable std::unique_ptr<mu::Parser> parser_;  // rebuilt when values_ changes
};

}  // namespace alula::config
