#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace alula::kernel::conformance {

const char* status_word(Status s) {
  switch (s) {
    case Status::Pass:
      return "PASS";
    case Status::Skip:
      return "SKIP";
    default:
      return "FAIL";
  }
}

std::string format_line(const CheckResult& r) {
  std::string line =
      std::string(status_word(r.status)) + "  " + r.subject + "  " + r.check;
  if (!r.detail.empty()) line += "  " + r.detail;
  for (char& c : line)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return line;
}

std::optional<CheckResult> parse_line(const std::string& line) {
  CheckResult r;
  const std::string word = line.substr(0, 4);
  if (word == "PASS")
    r.status = Status::Pass;
  else if (word == "FAIL")
    r.status = Status::Fail;
  else if (word == "SKIP")
    r.status = Status::Skip;
  else
    return std::nullopt;
  if (line.compare(4, 2, "  ") != 0) return std::nullopt;
  const std::size_t s0 = 6;
  const std::size_t s1 = line.find("  ", s0);
  if (s1 == std::string::npos || s1 == s0) return std::nullopt;
  r.subject = line.substr(s0, s1 - s0);
  const std::size_t c0 = s1 + 2;
  const std::size_t c1 = line.find("  ", c0);
  r.check = line.substr(c0, c1 == std::string::npos ? std::string::npos : c1 - c0);
  if (r.check.empty()) return std::nullopt;
  if (c1 != std::string::npos) r.detail = line.substr(c1 + 2);
  return r;
}

std::string figure_line(const CheckResult& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "FIGURE %.17g %.17g", r.measured, r.limit);
  return buf;
}

bool parse_figure_line(const std::string& line, CheckResult& r) {
  if (line.rfind("FIGURE ", 0) != 0) return false;
  const char* p = line.c_str() + 7;
  char* end = nullptr;
  const double m = std::strtod(p, &end);
  if (end == p) return false;
  const char* q = end;
  const double l = std::strtod(q, &end);
  if (end == q) return false;
  r.measured = m;
  r.limit = l;
  return true;
}

std::string sci(double v) {
  if (v == 0.0) return "0";
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void Tally::add(Status s) {
  (s == Status::Pass ? passed : s == Status::Skip ? skipped : failed)++;
}

std::string Tally::summary() const {
  return std::to_string(passed) + " passed, " + std::to_string(failed) + " failed, " +
         std::to_string(skipped) + " skipped";
}

}  // namespace alula::kernel::conformance
