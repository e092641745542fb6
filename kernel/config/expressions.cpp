#include "alula/config/expressions.hpp"

#include <cmath>
#include <exception>
#include <numbers>
#include <set>

#include <muParser.h>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"

namespace alula::config {
namespace {

using json = nlohmann::json;

constexpr std::size_t kMaxExpressionLength = 4000;
constexpr std::size_t kMaxIdentifierLength = 100;

constexpr std::string_view kReserved[] = {
    "t",     "lambda", "_pi",  "_e",   "sin",   "cos",   "tan",   "asin", "acos",  "atan",
    "atan2", "sinh",   "cosh", "tanh", "asinh", "acosh", "atanh", "log2", "log10", "log",
    "ln",    "exp",    "sqrt", "sign", "rint",  "abs",   "sum",   "avg",  "min",   "max"};

bool is_identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
         c == '_';
}

}  // namespace

bool is_reserved_name(std::string_view name) {
  for (std::string_view r : kReserved) {
    if (r == name) return true;
  }
  return false;
}

bool is_identifier(std::string_view name) {
  if (name.empty() || name.size() > kMaxIdentifierLength) return false;
  if (name.front() >= '0' && name.front() <= '9') return false;
  for (char c : name) {
    if (!is_identifier_char(c)) return false;
  }
  return true;
}

void check_expression_text(std::string_view text, const Where& where) {
  if (text.size() > kMaxExpressionLength) {
    where.fail("expression of " + std::to_string(text.size()) +
               " characters is too long (at most " +
               std::to_string(kMaxExpressionLength) + ")");
  }
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] != '=') continue;
    const char before = k > 0 ? text[k - 1] : '\0';
    const char after = k + 1 < text.size() ? text[k + 1] : '\0';
    const bool comparison =
        before == '<' || before == '>' || before == '!' || before == '=' || after == '=';
    if (!comparison) {
      where.fail("assignment ('=' at position " + std::to_string(k) +
                 ") is not allowed in expression " + quote(text) +
                 "; use '==' to compare");
    }
  }
}

void throw_expression_error(std::string_view text, const Where& where,
                            const std::string& mu_message, int mu_code,
                            const std::string& mu_token, int mu_position,
                            const std::vector<std::string>& known_names) {
  if (mu_code == mu::ecUNASSIGNABLE_TOKEN && is_identifier(mu_token)) {
    where.fail("unknown name " + quote(mu_token) + " in expression " + quote(text) +
               "; " + suggest(mu_token, known_names, "constant"));
  }
  std::string message = "cannot evaluate expression " + quote(text) + ": " + mu_message;
  if (mu_position >= 0 && mu_message.find("position") == std::string::npos) {
    message += " (at position " + std::to_string(mu_position) + ")";
  }
  where.fail(std::move(message));
}

Constants::Constants() {
  values_.emplace("pi", std::numbers::pi);
  values_.emplace("deg", std::numbers::pi / 180.0);
  values_.emplace("e", std::numbers::e);
}

Constants::Constants(const Constants& other) : values_(other.values_) {}

Constants& Constants::operator=(const Constants& other) {
  if (this != &other) {
    values_ = other.values_;
    parser_.reset();
  }
  return *this;
}

Constants::Constants(Constants&&) noexcept = default;
Constants& Constants::operator=(Constants&&) noexcept = default;
Constants::~Constants() = default;

mu::Parser& Constants::parser() const {
  if (!parser_) {
    auto p = std::make_unique<mu::Parser>();
    for (const auto& [name, value] : values_) p->DefineConst(name, value);
    parser_ = std::move(p);
  }
  return *parser_;
}

void Constants::define(const std::string& name, double value, const Where& where) {
  if (!is_identifier(name)) {
    where.fail("constant name " + quote(name) +
               " is not an identifier (a letter or '_', then letters, digits or '_', at "
               "most 100 characters)");
  }
  if (is_reserved_name(name)) {
    where.fail("constant name " + quote(name) +
               " is reserved (the drive variables t and lambda, or a built-in function)");
  }
  if (values_.contains(name)) {
    where.fail("constant " + quote(name) + " is already defined (" +
               format_number(values_.find(name)->second) + ")");
  }
  if (!std::isfinite(value)) {
    where.fail("constant " + quote(name) + " must be finite, got " +
               format_number(value));
  }
  values_.emplace(name, value);
  if (parser_) {
    try {
      parser_->DefineConst(name, value);
    } catch (const std::exception&) {
      parser_.reset();  // rebuilt on next use
    }
  }
}

void Constants::define_all(const json& object, const Where& where) {
  if (!object.is_object()) {
    where.fail("expected an object of constants {\"name\": number or expression}, got " +
               describe(object));
  }
  std::set<std::string> pending;
  for (const auto& [name, value] : object.items()) {
    const Where at = where.child(name);
    if (value.is_number()) {
      define(name, value.get<double>(), at);
    } else if (value.is_string()) {
      // checked like define() now, so that errors point at the name first
      if (!is_identifier(name) || is_reserved_name(name) || values_.contains(name)) {
        define(name, 0.0, at);  // throws the right message
      }
      pending.insert(name);
    } else {
      at.fail("expected a number or an expression for constant " + quote(name) +
              ", got " + describe(value));
    }
  }
  while (!pending.empty()) {
    bool progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      const std::string& name = *it;
      const Where at = where.child(name);
      const std::string& text = object.at(name).get_ref<const std::string&>();
      check_expression_text(text, at);
      bool ready = true;
      try {
        mu::Parser& p = parser();
        p.SetExpr(text);
        for (const auto& [used, ignored] : p.GetUsedVar()) {
          (void)ignored;
          if (pending.contains(used)) ready = false;
        }
      } catch (const mu::ParserError&) {
        ready = true;  // evaluate() reports it
      }
      if (!ready) {
        ++it;
        continue;
      }
      define(name, evaluate(text, at), at);
      it = pending.erase(it);
      progress = true;
    }
    if (!progress) {
      const std::string& name = *pending.begin();
      std::string others;
      for (const std::string& other : pending) {
        if (other == name) continue;
        others += (others.empty() ? "" : ", ") + quote(other);
      }
      where.child(name).fail("constant " + quote(name) +
                             " depends on itself through a cycle of constants" +
                             (others.empty() ? std::string() : " (with " + others + ")"));
    }
  }
}

bool Constants::contains(std::string_view name) const {
  return values_.find(name) != values_.end();
}

std::optional<double> Constants::find(std::string_view name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> Constants::names() const {
  std::vector<std::string> out;
  out.reserve(values_.size());
  for (const auto& entry : values_) out.push_back(entry.first);
  return out;
}

double Constants::evaluate(std::string_view text, const Where& where) const {
  check_expression_text(text, where);
  double value = 0.0;
  int results = 0;
  try {
    mu::Parser& p = parser();
    p.SetExpr(std::string(text));
    value = p.Eval();
    results = p.GetNumResults();
  } catch (const mu::ParserError& e) {
    throw_expression_error(text, where, e.GetMsg(), e.GetCode(), e.GetToken(), e.GetPos(),
                           names());
  } catch (const std::exception& e) {
    where.fail("cannot evaluate expression " + quote(text) + ": " + e.what());
  }
  if (results != 1) {
    where.fail("expression " + quote(text) + " gives " + std::to_string(results) +
               " values separated by commas; expected one");
  }
  if (!std::isfinite(value)) {
    where.fail("expression " + quote(text) + " evaluates to " + format_number(value) +
               "; expected a finite number");
  }
  return value;
}

double Constants::number(const json& value, const Where& where) const {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) return evaluate(value.get_ref<const std::string&>(), where);
  where.fail("expected a number or an expression of constants, got " + describe(value));
}

}  // namespace alula::config
