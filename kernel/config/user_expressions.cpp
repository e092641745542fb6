#include "alula/config/user_expressions.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <set>

#include <muParser.h>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"

namespace alula::config {

struct ExpressionTable::Expression {
  std::string text;
  std::vector<std::string> names;
  std::vector<char> used;  // used[k]: the text uses variable k
  bool uses_any = false;
  double constant = 0.0;  // the value when no variable is used
  // Variables bound into the parser: the Expression never moves (held by unique_ptr)
  // and vars is never resized after compile.
  // The parser's variables and the cache are shared: evaluation holds this lock, so
  // concurrent instances may share one expression (the table never moves an entry).
  mutable std::mutex lock;
  mutable std::vector<double> vars;
  mutable mu::Parser parser;
  // Last evaluation.
  mutable bool cached = false;
  mutable bool cached_gradient = false;  // the cache holds the gradient too
  mutable bool cached_ok = false;
  mutable double cached_value = 0.0;
  mutable std::vector<double> cached_vars;
  mutable std::vector<double> cached_grad;
};

namespace {

// Ridders' extrapolation of central differences, the scheme of the drives (drives.cpp)
// for first derivatives of one variable x: steps h_i = h0 / c^i with c the golden ratio
// from h0 = 0.5 * max(1, |x|) down to about 4e-9 h0/0.5 (40 rows, wider than the drives'
// 28 because a variable has no known scale). Every row gives
//   D1(h) = (f(x+h) - f(x-h)) / 2h
// (with the exactly representable one-sided steps), whose error is a series in h^2.
// The extrapolation starts at the first row of the asymptotic range: there successive
// differences of the raw estimates shrink by c^2 (c^4 when the leading term vanishes),
// or are already at the rounding noise, for three rows in a row. From there Neville's
// tableau extrapolates h -> 0 and the entry with the smallest error estimate wins; an
// estimate is never below the rounding noise of its row.
constexpr int kRows = 40;
constexpr int kColumns = 8;
constexpr double kRatio = std::numbers::phi;
constexpr double kFirstStep = 0.5;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool asymptotic(const double* raw, const double* floor, int i) {
  const double older = raw[i - 1] - raw[i - 2];
  const double newer = raw[i] - raw[i - 1];
  const double noise = 2.0 * (floor[i] + floor[i - 1] + floor[i - 2]);
  if (std::abs(older) <= noise && std::abs(newer) <= noise) return true;
  const double ratio = older / newer;  // NaN or inf fail the test
  constexpr double low = 0.8 * kRatio * kRatio;
  constexpr double high = 1.25 * kRatio * kRatio * kRatio * kRatio;
  return ratio >= low && ratio <= high;
}

// The rows of the tableau for df/dx, computed on demand.
struct Rows {
  mu::Parser& parser;
  double& x_bound;  // the variable bound into parser
  double x;
  double f0;
  double raw[kRows];
  double floor[kRows];
  double step[kRows];
  int computed = 0;

  Rows(mu::Parser& p, double& bound, double value)
      : parser(p), x_bound(bound), x(bound), f0(value) {
    double h = kFirstStep * std::max(1.0, std::abs(x));
    for (int i = 0; i < kRows; ++i, h /= kRatio) step[i] = h;
  }

  // Rows 0 .. n-1 are available.
  void compute_to(int n) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    for (; computed < n; ++computed) {
      const int i = computed;
      const double h = step[i];
      const double x_plus = x + h;
      const double x_minus = x - h;
      const double h_plus = x_plus - x;  // exactly representable steps
      const double h_minus = x - x_minus;
      raw[i] = kNaN;
      floor[i] = 0.0;
      if (h_plus > 0.0 && h_minus > 0.0) {
        x_bound = x_plus;
        const double f_plus = parser.Eval();
        x_bound = x_minus;
        const double f_minus = parser.Eval();
        raw[i] = (f_plus - f_minus) / (h_plus + h_minus);
        const double noise =
            eps * std::max({std::abs(f0), std::abs(f_plus), std::abs(f_minus)});
        floor[i] = 16.0 * noise / h;
      }
    }
    x_bound = x;
  }
};

// df/dx where x is a variable bound into parser and f0 the value at the current point.
// The result is that of the full 40-row tableau, but rows are computed only while they
// can still win: a row's error estimate is at least 16 eps |f0| / h, which grows as h
// shrinks, so once that bound reaches the best estimate so far no later row can beat it.
double partial(mu::Parser& parser, double& x_bound, double f0) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  Rows r(parser, x_bound, f0);
  int start = 0;
  for (int i = 2; i + 2 < kRows; ++i) {
    r.compute_to(i + 3);
    if (asymptotic(r.raw, r.floor, i) && asymptotic(r.raw, r.floor, i + 1) &&
        asymptotic(r.raw, r.floor, i + 2)) {
      start = i - 2;
      break;
    }
  }
  double previous[kColumns] = {};
  double current[kColumns] = {};
  double best = kNaN;
  double error = std::numeric_limits<double>::infinity();
  for (int i = start; i < kRows; ++i) {
    r.compute_to(i + 1);
    current[0] = r.raw[i];
    const int columns = std::min(i - start + 1, kColumns);
    double factor = kRatio * kRatio;
    for (int j = 1; j < columns; ++j) {
      current[j] = (current[j - 1] * factor - previous[j - 1]) / (factor - 1.0);
      factor *= kRatio * kRatio;
      const double e = std::max({std::abs(current[j] - current[j - 1]),
                                 std::abs(current[j] - previous[j - 1]), r.floor[i]});
      if (e < error) {  // false for NaN
        error = e;
        best = current[j];
      }
    }
    std::copy(current, current + columns, previous);
    if (i + 1 < kRows && 16.0 * eps * std::abs(f0) / r.step[i + 1] >= error) break;
  }
  return best;
}

bool same_bits(const double* a, const double* b, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k]))
      return false;
  }
  return true;
}

}  // namespace

ExpressionTable::ExpressionTable(const Constants& constants) : constants_(constants) {}
ExpressionTable::ExpressionTable(ExpressionTable&&) noexcept = default;
ExpressionTable& ExpressionTable::operator=(ExpressionTable&&) noexcept = default;
ExpressionTable::~ExpressionTable() = default;

alula_index ExpressionTable::compile(const std::string& text,
                                     const std::vector<std::string>& var_names,
                                     const Where& where) {
  std::set<std::string, std::less<>> seen;
  for (const std::string& name : var_names) {
    if (!is_identifier(name)) {
      where.fail(
          "variable name " + quote(name) +
          " is not an identifier (a letter or '_', then letters, digits or '_', at "
          "most 100 characters)");
    }
    if (name != "t" && name != "lambda" && is_reserved_name(name)) {
      where.fail("variable name " + quote(name) + " is reserved (a built-in function)");
    }
    if (constants_.contains(name)) {
      where.fail("variable name " + quote(name) + " is already the name of a constant (" +
                 format_number(*constants_.find(name)) + ")");
    }
    if (!seen.insert(name).second) {
      where.fail("variable " + quote(name) + " is listed twice");
    }
  }
  check_expression_text(text, where);

  auto e = std::make_unique<Expression>();
  e->text = text;
  e->names = var_names;
  e->used.assign(var_names.size(), 0);
  e->vars.assign(var_names.size(), 0.0);
  e->cached_vars.assign(var_names.size(), 0.0);
  e->cached_grad.assign(var_names.size(), 0.0);
  mu::Parser& p = e->parser;
  try {
    for (const auto& [constant, value] : constants_.values())
      p.DefineConst(constant, value);
    for (std::size_t k = 0; k < var_names.size(); ++k)
      p.DefineVar(var_names[k], &e->vars[k]);
    p.SetExpr(text);
    for (const auto& [used, ignored] : p.GetUsedVar()) {
      (void)ignored;
      for (std::size_t k = 0; k < var_names.size(); ++k) {
        if (var_names[k] == used) e->used[k] = 1;
      }
    }
    e->constant = p.Eval();  // parses into bytecode: later Evals do not allocate
  } catch (const mu::ParserError& error) {
    std::vector<std::string> known = var_names;
    for (const std::string& name : constants_.names()) known.push_back(name);
    throw_expression_error(text, where, error.GetMsg(), error.GetCode(), error.GetToken(),
                           error.GetPos(), known);
  } catch (const std::exception& error) {
    where.fail("cannot evaluate expression " + quote(text) + ": " + error.what());
  }
  if (p.GetNumResults() != 1) {
    where.fail("expression " + quote(text) + " gives " +
               std::to_string(p.GetNumResults()) +
               " values separated by commas; expected one");
  }
  e->uses_any = std::find(e->used.begin(), e->used.end(), 1) != e->used.end();
  if (!e->uses_any && !std::isfinite(e->constant)) {
    where.fail("expression " + quote(text) + " evaluates to " +
               format_number(e->constant) + "; expected a finite number");
  }
  const auto id = static_cast<alula_index>(expressions_.size());
  expressions_.push_back(std::move(e));
  return id;
}

bool ExpressionTable::eval(alula_index id, const double* vars, double* value,
                           double* gradient) const {
  if (id < 0 || id >= size() || value == nullptr) return false;
  const Expression& e = *expressions_[static_cast<std::size_t>(id)];
  const std::size_t n = e.vars.size();
  if (!e.uses_any) {
    *value = e.constant;
    if (gradient != nullptr) std::fill(gradient, gradient + n, 0.0);
    return true;
  }
  const std::lock_guard<std::mutex> guard(e.lock);
  if (e.cached && (gradient == nullptr || e.cached_gradient) &&
      same_bits(vars, e.cached_vars.data(), n)) {
    *value = e.cached_value;
    if (gradient != nullptr)
      std::copy(e.cached_grad.begin(), e.cached_grad.end(), gradient);
    return e.cached_ok;
  }
  e.cached = false;
  bool ok = false;
  try {
    std::copy(vars, vars + n, e.vars.begin());
    const double f0 = e.parser.Eval();
    *value = f0;
    ok = std::isfinite(f0);
    if (gradient != nullptr) {
      for (std::size_t k = 0; k < n; ++k) {
        gradient[k] = e.used[k] ? partial(e.parser, e.vars[k], f0) : 0.0;
        ok = ok && std::isfinite(gradient[k]);
      }
    }
  } catch (...) {  // muparser does not throw from a compiled Eval; be safe anyway
    std::copy(vars, vars + n, e.vars.begin());
    return false;
  }
  std::copy(vars, vars + n, e.cached_vars.begin());
  e.cached_value = *value;
  e.cached_gradient = gradient != nullptr;
  if (gradient != nullptr) std::copy(gradient, gradient + n, e.cached_grad.begin());
  e.cached_ok = ok;
  e.cached = true;
  return ok;
}

const ExpressionTable::Expression& ExpressionTable::at(alula_index id) const {
  if (id < 0 || id >= size()) {
    throw ConfigError("expressions", "",
                      "no user expression with id " + std::to_string(id) +
                          " (there are " + std::to_string(expressions_.size()) + ")");
  }
  return *expressions_[static_cast<std::size_t>(id)];
}

const std::string& ExpressionTable::text(alula_index id) const {
  return at(id).text;
}

const std::vector<std::string>& ExpressionTable::var_names(alula_index id) const {
  return at(id).names;
}

bool ExpressionTable::depends_on(alula_index id, std::size_t var) const {
  const Expression& e = at(id);
  return var < e.used.size() && e.used[var] != 0;
}

}  // namespace alula::config
