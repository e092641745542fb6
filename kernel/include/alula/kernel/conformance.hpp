// The conformance harness: the checks every plugin type must pass, ours and third
// parties'. Each check prints one report line: PASS/FAIL, type, check, the measured
// figure and its limit (or the reason).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"

namespace alula::kernel {

// Targets: plugin files (.so or a path) or type names; none = every plugin on the
// search path. Returns 0 if every check passed.
int run_conformance(const std::vector<std::string>& targets, std::ostream& out);

// A model of nodes "n0".."n7" at fixed, distinct, generic positions and orientations,
// the reference the example parameters of every type refer to.
std::unique_ptr<Model> conformance_model();

}  // namespace alula::kernel
