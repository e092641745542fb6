#include "alula/config/drives.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>

#include <muParser.h>

#include "alula/config/format.hpp"
#include "alula/config/names.hpp"

namespace alula::config {

struct DriveTable::Drive {
  std::string name;  // "" for an inline drive
  std::string text;
  bool uses_t = false;
  bool uses_lambda = false;
  double constant = 0.0;  // the value when neither t nor lambda is used
  // Variables bound into the parser: the Drive never moves (held by unique_ptr).
  // Evaluation holds the lock: concurrent instances may share a drive.
  mutable std::mutex lock;
  mutable double t = 0.0;
  mutable double lambda = 0.0;
  mutable mu::Parser parser;
  // Last evaluation.
  mutable bool cached = false;
  mutable double cached_t = 0.0;
  mutable double cached_lambda = 0.0;
  mutable double cached_out[3] = {0.0, 0.0, 0.0};

  double f(double at_t) const {
    t = at_t;
    return parser.Eval();
  }
};

namespace {

using json = nlohmann::json;

// Ridders' extrapolation of central differences. Steps h_i = h0 / c^i with c the golden
// ratio (no two steps are in a ratio of small integers, so a periodic drive cannot make
// rows agree by aliasing), from h0 = 0.5 down to about 1e-6. Every row gives
//   D1(h) = (f(t+h) - f(t-h)) / 2h,   D2(h) = (f(t+h) - 2 f(t) + f(t-h)) / h^2
// (with the exactly representable one-sided steps), whose errors are series in h^2.
// The steps that are too large for the drive's time scale give small, meaningless
// values that may agree by chance, so the extrapolation starts at the first row of the
// asymptotic range: there successive differences of the raw estimates shrink by c^2
// (c^4 when the leading term vanishes), or are already at the rounding noise, for three
// rows in a row. From there Neville's tableau extrapolates h -> 0 and the entry with the
// smallest error estimate wins; an estimate is never below the rounding noise of its
// row, so tiny steps cannot win by chance either.
constexpr int kRows = 28;
constexpr int kColumns = 8;
constexpr double kRatio = std::numbers::phi;
constexpr double kFirstStep = 0.5;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Successive differences of raw[] at rows i-2, i-1, i look asymptotic.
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

double extrapolate(const double* raw, const double* floor) {
  int start = 0;
  for (int i = 2; i + 2 < kRows; ++i) {
    if (asymptotic(raw, floor, i) && asymptotic(raw, floor, i + 1) &&
        asymptotic(raw, floor, i + 2)) {
      start = i - 2;
      break;
    }
  }
  double previous[kColumns] = {};
  double current[kColumns] = {};
  double best = kNaN;
  double error = std::numeric_limits<double>::infinity();
  for (int i = start; i < kRows; ++i) {
    current[0] = raw[i];
    const int columns = std::min(i - start + 1, kColumns);
    double factor = kRatio * kRatio;
    for (int j = 1; j < columns; ++j) {
      current[j] = (current[j - 1] * factor - previous[j - 1]) / (factor - 1.0);
      factor *= kRatio * kRatio;
      const double e = std::max({std::abs(current[j] - current[j - 1]),
                                 std::abs(current[j] - previous[j - 1]), floor[i]});
      if (e < error) {  // false for NaN
        error = e;
        best = current[j];
      }
    }
    std::copy(current, current + columns, previous);
  }
  return best;
}

std::vector<std::string> known_names(const Constants& constants) {
  std::vector<std::string> names = constants.names();
  names.emplace_back("t");
  names.emplace_back("lambda");
  return names;
}

}  // namespace

DriveTable::DriveTable(const Constants& constants) : constants_(constants) {}
DriveTable::DriveTable(DriveTable&&) noexcept = default;
DriveTable& DriveTable::operator=(DriveTable&&) noexcept = default;
DriveTable::~DriveTable() = default;

alula_index DriveTable::add_named(const std::string& name, const json& definition,
                                  const Where& where) {
  if (!is_identifier(name)) {
    where.fail("drive name " + quote(name) +
               " is not an identifier (a letter or '_', then letters, digits or '_')");
  }
  if (is_reserved_name(name)) {
    where.fail("drive name " + quote(name) +
               " is reserved (the variables t and lambda, or a built-in function)");
  }
  if (constants_.contains(name)) {
    where.fail("drive name " + quote(name) + " is already the name of a constant");
  }
  if (find(name)) where.fail("drive " + quote(name) + " is already defined");
  if (!definition.is_number() && !definition.is_string()) {
    where.fail("expected a number or an expression of t and lambda for drive " +
               quote(name) + ", got " + describe(definition));
  }
  return add(name, definition, where);
}

alula_index DriveTable::add_inline(const json& value, const Where& where) {
  if (value.is_string()) {
    if (const auto id = find(value.get_ref<const std::string&>())) return *id;
  } else if (!value.is_number()) {
    where.fail("expected a number, a drive name or an expression of t and lambda, got " +
               describe(value));
  }
  return add(std::string(), value, where);
}

alula_index DriveTable::add(std::string name, const json& definition,
                            const Where& where) {
  auto drive = std::make_unique<Drive>();
  drive->name = std::move(name);
  if (definition.is_number()) {
    drive->text = dump_json(definition);
    drive->constant = definition.get<double>();
  } else {
    const std::string& text = definition.get_ref<const std::string&>();
    drive->text = text;
    check_expression_text(text, where);
    mu::Parser& p = drive->parser;
    try {
      for (const auto& [constant, value] : constants_.values())
        p.DefineConst(constant, value);
      p.DefineVar("t", &drive->t);
      p.DefineVar("lambda", &drive->lambda);
      p.SetExpr(text);
      for (const auto& [used, ignored] : p.GetUsedVar()) {
        (void)ignored;
        if (used == "t") drive->uses_t = true;
        if (used == "lambda") drive->uses_lambda = true;
      }
      drive->constant = p.Eval();  // parses into bytecode: later Evals do not allocate
    } catch (const mu::ParserError& e) {
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && find(e.GetToken())) {
        where.fail("expression " + quote(text) + " uses drive " + quote(e.GetToken()) +
                   "; a drive may use t, lambda and constants, not other drives");
      }
      throw_expression_error(text, where, e.GetMsg(), e.GetCode(), e.GetToken(),
                             e.GetPos(), known_names(constants_));
    } catch (const std::exception& e) {
      where.fail("cannot evaluate expression " + quote(text) + ": " + e.what());
    }
    if (p.GetNumResults() != 1) {
      where.fail("expression " + quote(text) + " gives " +
                 std::to_string(p.GetNumResults()) +
                 " values separated by commas; expected one");
    }
    if (!drive->uses_t && !drive->uses_lambda && !std::isfinite(drive->constant)) {
      where.fail("expression " + quote(text) + " evaluates to " +
                 format_number(drive->constant) + "; expected a finite number");
    }
  }
  const auto id = static_cast<alula_index>(drives_.size());
  if (!drive->name.empty()) by_name_.emplace(drive->name, id);
  drives_.push_back(std::move(drive));
  return id;
}

const DriveTable::Drive& DriveTable::at(alula_index id) const {
  if (id < 0 || id >= size()) {
    throw ConfigError("drives", "",
                      "no drive with id " + std::to_string(id) + " (there are " +
                          std::to_string(drives_.size()) + ")");
  }
  return *drives_[static_cast<std::size_t>(id)];
}

void DriveTable::eval(alula_index id, double t, double lambda, double out[3]) const {
  const Drive& d = at(id);
  if (!d.uses_t && !d.uses_lambda) {
    out[0] = d.constant;
    out[1] = 0.0;
    out[2] = 0.0;
    return;
  }
  const std::lock_guard<std::mutex> guard(d.lock);
  if (d.cached && d.cached_t == t && d.cached_lambda == lambda) {
    std::copy(d.cached_out, d.cached_out + 3, out);
    return;
  }
  d.lambda = lambda;
  const double f0 = d.f(t);
  out[0] = f0;
  out[1] = 0.0;
  out[2] = 0.0;
  if (d.uses_t) {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double d1[kRows];
    double d2[kRows];
    double floor1[kRows];
    double floor2[kRows];
    double h = kFirstStep;
    for (int i = 0; i < kRows; ++i, h /= kRatio) {
      const double t_plus = t + h;
      const double t_minus = t - h;
      const double h_plus = t_plus - t;  // exactly representable steps
      const double h_minus = t - t_minus;
      d1[i] = d2[i] = kNaN;
      floor1[i] = floor2[i] = 0.0;
      if (h_plus > 0.0 && h_minus > 0.0) {
        const double f_plus = d.f(t_plus);
        const double f_minus = d.f(t_minus);
        d1[i] = (f_plus - f_minus) / (h_plus + h_minus);
        d2[i] = 2.0 * (h_minus * f_plus - (h_plus + h_minus) * f0 + h_plus * f_minus) /
                (h_plus * h_minus * (h_plus + h_minus));
        const double noise =
            eps * std::max({std::abs(f0), std::abs(f_plus), std::abs(f_minus)});
        floor1[i] = 16.0 * noise / h;
        floor2[i] = 64.0 * noise / (h * h);
      }
    }
    out[1] = extrapolate(d1, floor1);
    out[2] = extrapolate(d2, floor2);
  }
  d.cached = true;
  d.cached_t = t;
  d.cached_lambda = lambda;
  std::copy(out, out + 3, d.cached_out);
}

std::optional<alula_index> DriveTable::find(const std::string& name) const {
  const auto it = by_name_.find(name);
  if (it == by_name_.end()) return std::nullopt;
  return it->second;
}

const std::string& DriveTable::name(alula_index id) const {
  return at(id).name;
}
const std::string& DriveTable::text(alula_index id) const {
  return at(id).text;
}
bool DriveTable::depends_on_t(alula_index id) const {
  return at(id).uses_t;
}
bool DriveTable::depends_on_lambda(alula_index id) const {
  return at(id).uses_lambda;
}

std::vector<std::string> DriveTable::names() const {
  std::vector<std::string> out;
  for (const auto& d : drives_) {
    if (!d->name.empty()) out.push_back(d->name);
  }
  return out;
}

}  // namespace alula::config
