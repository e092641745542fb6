// The conformance harness: the checks every plugin type must pass, ours and third
// parties'. `alula conformance` (the parent) runs each check in its own child process
// (fork and exec of its own binary with the hidden `conformance-child` subcommand), so
// a plugin that crashes or hangs is reported as such. Each check prints one report
// line: PASS/FAIL/SKIP, type, check, the measured figure and its limit (on failure the
// block and DOF, and what such a failure usually means), then "N passed, M failed, K
// skipped"; `--report` writes the same as JSON or JUnit XML for a plugin's own CI.
// docs/conformance.md lists the checks.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"

namespace alula::kernel {

struct ConformanceOptions {
  // The binary that understands `conformance-child` (normally this one).
  std::string child_exe = "/proc/self/exe";
  double timeout_seconds = 60.0;  // per child; ALULA_CONFORMANCE_TIMEOUT overrides
  std::uint64_t seed = 1;         // random states; ALULA_CONFORMANCE_SEED overrides
  // A JSON object merged over the example parameters of every type under test
  // (`--params`), to check a variant (e.g. {"basis": "quadratic"}); empty: none.
  std::string params;
  // `--checks`: the checks to run, by name (conformance_check_names()); empty: all.
  std::vector<std::string> checks;
  // `--kind`: only the types of this kind (ALULA_KIND_*); 0: every kind.
  int kind = 0;
  // `--report FILE`: also write FILE.json (a JSON document) or FILE.xml (JUnit XML).
  std::string report;
};

// Every check's name, in the order they run.
std::vector<std::string> conformance_check_names();
// "" if name is a check, else "unknown check 'name'; the checks are ..." (`--checks`).
std::string unknown_conformance_check(const std::string& name);
// "" if the file name ends in .json or .xml, else why not (`--report`).
std::string unknown_conformance_report(const std::string& file);
// `alula conformance --list-checks`: one line per check, what it verifies and the
// kinds it runs on.
void list_conformance_checks(std::ostream& out);
// The words `--kind` takes (contribution, constraint, aero_model, mapper) and the kind
// each names; 0 for another word.
std::vector<std::string> conformance_kind_words();
int conformance_kind(const std::string& word);
// `alula conformance`: run_conformance on stdout; an error (a bad environment variable,
// an unwritable report file) is logged and gives status 1.
int command_conformance(const std::vector<std::string>& targets,
                        const ConformanceOptions& options);

// Targets: plugin files (.so or a path) or type names; none = every plugin on the
// search path. Returns 0 if nothing failed and something passed.
int run_conformance(const std::vector<std::string>& targets, std::ostream& out);
int run_conformance(const std::vector<std::string>& targets,
                    const ConformanceOptions& options, std::ostream& out);

// What the parent hands a child (the hidden subcommand's options).
struct ConformanceChildArgs {
  std::string plugin;  // file
  bool list = false;   // report the manifest and "TYPE <name> <kind>" lines
  std::string type;    // else: run check on type
  std::string check;
  std::uint64_t seed = 1;
  std::string params;  // ConformanceOptions::params
  int report_fd = 1;   // where the report lines go
};
// Returns 0 for PASS/SKIP, 1 for FAIL.
int run_conformance_child(const ConformanceChildArgs& args);

// A model of nodes "n0".."n7" at fixed, distinct, generic positions and orientations,
// the reference the example parameters of every type refer to.
std::unique_ptr<Model> conformance_model();

}  // namespace alula::kernel
