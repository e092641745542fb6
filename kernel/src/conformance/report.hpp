// Report lines of the conformance harness: one per check,
//   "PASS  <type>  <check>  <measured figure> (limit <limit>)"
//   "FAIL  <type>  <check>  <measured figure> > <limit> at <block>, <DOF> ..."
//   "SKIP  <type>  <check>  <reason>"
// written by the child that ran the check and read back by the parent.
#pragma once

#include <cmath>
#include <optional>
#include <string>

namespace alula::kernel::conformance {

enum class Status { Pass, Fail, Skip };

struct CheckResult {
  Status status = Status::Fail;
  std::string subject;  // a type name, or a plugin file for the manifest check
  std::string check;    // "jacobian", "objectivity", ...
  std::string detail;   // the measured figure and its limit, or the reason
  // The measured figure and its limit as numbers (NaN: the check has none, or it did
  // not get that far), for the report files.
  double measured = NAN, limit = NAN;
  double seconds = 0.0;  // wall time of the child that ran it (parent side)
};

// What a check function returns; the caller adds subject and check name.
struct Outcome {
  Status status = Status::Fail;
  std::string detail;
  double measured = NAN, limit = NAN;
  static Outcome pass(std::string d) { return {Status::Pass, std::move(d)}; }
  static Outcome fail(std::string d) { return {Status::Fail, std::move(d)}; }
  static Outcome skip(std::string d) { return {Status::Skip, std::move(d)}; }
  // The same outcome with its figure and limit attached.
  Outcome with(double m, double l) const {
    Outcome o = *this;
    o.measured = m;
    o.limit = l;
    return o;
  }
};

const char* status_word(Status s);  // "PASS", "FAIL", "SKIP"

// One line, without the newline; line breaks inside the detail become spaces.
std::string format_line(const CheckResult& r);
// The inverse of format_line; nullopt for anything else.
std::optional<CheckResult> parse_line(const std::string& line);
// The line that carries a result's figure and limit from the child to the parent,
// "FIGURE <measured> <limit>" (%.17g; "nan" when absent), and its reader (false if the
// line is not one).
std::string figure_line(const CheckResult& r);
bool parse_figure_line(const std::string& line, CheckResult& r);

// A figure with two significant digits: "3.1e-10", "0", "inf".
std::string sci(double v);
// An order-one figure with three significant digits: "4", "2.01", "60".
std::string num(double v);

struct Tally {
  int passed = 0, failed = 0, skipped = 0;
  void add(Status s);
  std::string summary() const;  // "N passed, M failed, K skipped"
};

}  // namespace alula::kernel::conformance
