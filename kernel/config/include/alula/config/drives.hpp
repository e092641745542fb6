// Drives: functions of time t and of the static load parameter lambda, written as
// muparser expressions of t, lambda and the named constants, e.g.
// "17*deg*(1-cos(2*pi*5*t))". The kernel evaluates value, d/dt and d2/dt2.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alula/abi.h"
#include "alula/config/error.hpp"
#include "alula/config/expressions.hpp"

namespace alula::config {

// Ids are 0, 1, 2, ... in order of addition. eval is thread-safe (one lock per entry) and
// does not allocate.
// Movable (ids and evaluation survive a move), not copyable.
class DriveTable {
 public:
  // The constants are copied: later definitions do not reach this table.
  explicit DriveTable(const Constants& constants);
  DriveTable(DriveTable&&) noexcept;
  DriveTable& operator=(DriveTable&&) noexcept;
  DriveTable(const DriveTable&) = delete;
  DriveTable& operator=(const DriveTable&) = delete;
  ~DriveTable();

  // A named drive, e.g. from a config's "drives" object: definition is a number or an
  // expression string. The name must be an identifier, not a constant, not reserved,
  // not taken. Errors are ConfigErrors at where.
  alula_index add_named(const std::string& name, const nlohmann::json& definition,
                        const Where& where);

  // A drive written in place of a DRIVE parameter: a number (constant drive), the name
  // of a named drive (its id is returned), or an expression.
  alula_index add_inline(const nlohmann::json& value, const Where& where);

  // out[0] = value, out[1] = d/dt, out[2] = d2/dt2 at (t, lambda). The derivatives are
  // exactly 0 for an expression that does not use t; otherwise they come from Ridders'
  // extrapolation of central differences, 57 evaluations of the expression (a few
  // microseconds): on smooth drives up to kHz frequencies about 1e-10 relative for d/dt
  // and 1e-8 for d2/dt2 at moderate t, degrading like eps * omega * |t| for large t.
  // The last (t, lambda) is cached. Unknown id: ConfigError.
  void eval(alula_index id, double t, double lambda, double out[3]) const;

  alula_index size() const { return static_cast<alula_index>(drives_.size()); }
  std::optional<alula_index> find(const std::string& name) const;
  const std::string& name(alula_index id) const;  // "" for an inline drive
  const std::string& text(alula_index id) const;  // expression text or number as JSON
  bool depends_on_t(alula_index id) const;
  bool depends_on_lambda(alula_index id) const;
  std::vector<std::string> names() const;  // named drives, in order of addition

 private:
  struct Drive;
  alula_index add(std::string name, const nlohmann::json& definition, const Where& where);
  const Drive& at(alula_index id) const;

  Constants constants_;
  std::vector<std::unique_ptr<Drive>> drives_;
  std::map<std::string, alula_index, std::less<>> by_name_;
};

}  // namespace alula::config
