// Hostile test plugin: a static constructor that calls abort(), so dlopen itself dies
// of SIGABRT before the loader sees a manifest. `alula run`, `validate` and `plugins`
// must name this file as they die (test_cli_hostile). Otherwise a valid plugin (no
// types), in a directory of its own.
#include <alula/sdk.hpp>
#include <cstdlib>

namespace {

__attribute__((constructor)) void abort_on_load() {
  std::abort();
}

}  // namespace

ALULA_PLUGIN("test_hostile_abort_on_load", "0.0.1")
