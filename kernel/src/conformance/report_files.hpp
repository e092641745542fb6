// The report files of `alula conformance --report FILE`, for a plugin author's own CI:
// FILE.json (one JSON document) or FILE.xml (JUnit XML: one testsuite per type, one
// testcase per check), chosen by the extension. docs/conformance.md shows both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "report.hpp"

namespace alula::kernel::conformance {

struct TypeReport {
  std::string name;
  int kind = 0;
  std::vector<CheckResult> checks;
};

struct PluginReport {
  std::string file;          // the plugin file as resolved
  std::string name;          // the manifest's plugin name ("" if unreadable)
  std::string abi, version;  // "1.2", "1.0.0" ("" if unreadable)
  CheckResult manifest;
  std::vector<TypeReport> types;
};

struct RunReport {
  std::vector<PluginReport> plugins;
  std::vector<CheckResult> lookups;  // type names not found on the search path
  Tally tally;
  std::uint64_t seed = 1;
  std::string params;  // --params, "" if none
  double seconds = 0.0;
};

// The file kinds `--report` takes: ".json" or ".xml"; "" for any other name.
std::string report_format(const std::string& path);

std::string report_json(const RunReport& r);
std::string report_junit(const RunReport& r);
// Writes the report in the format of its extension, atomically (KernelError naming the
// file on failure).
void write_report(const std::string& path, const RunReport& r);

}  // namespace alula::kernel::conformance
