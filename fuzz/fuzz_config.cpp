// libFuzzer target over config parsing, `--set` overrides and validation: each input
// goes through what `alula validate` does (fuzz/fuzz_input.hpp says how an input is
// split and what counts as a finding). Built with -DALULA_BUILD_FUZZ=ON (clang) and
// run by .ci/fuzz; docs/testing.md has the CI budget and a longer run.
//
// The plugins come from the search path as for `alula`: ALULA_PLUGIN_PATH, then
// lib/alula/plugins next to bin/ (in the build tree: the in-tree plugins, or their
// copies from ALULA_PREBUILT_PLUGINS).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "alula/kernel/loader.hpp"
#include "alula/kernel/log.hpp"
#include "fuzz_input.hpp"
#include "json_mutator.hpp"

namespace fs = std::filesystem;

namespace {

fs::path& work_dir() {
  static fs::path dir;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  alula::kernel::set_log_level("off");
  // The config's directory: a private temporary one holding the Gmsh files the configs
  // under configs/sze2004 name, so their seeds read real meshes.
  std::string tmpl = (fs::temp_directory_path() / "alula_fuzz_XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) std::abort();
  work_dir() = tmpl;
  std::error_code ec;
  for (const auto& e :
       fs::directory_iterator(fs::path(ALULA_SOURCE_DIR) / "configs" / "sze2004", ec)) {
    if (e.path().extension() == ".msh")
      fs::copy_file(e.path(), work_dir() / e.path().filename(), ec);
  }
  // Load every plugin once before the first input, so what their static initialisers
  // allocate for good is not mistaken for a leak of the first input.
  static alula::kernel::Loader warm;
  warm.load_search_path();
  std::atexit([] {
    std::error_code e;
    fs::remove_all(work_dir(), e);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // ALULA_FUZZ_REPORT=1: one line per input on stderr, the outcome and, for an error,
  // its class and text (to see which inputs end in something else than ConfigError or
  // KernelError, e.g. replaying a corpus: fuzz_config -runs=0 DIR).
  static const bool report = std::getenv("ALULA_FUZZ_REPORT") != nullptr;
  std::string what, kind;
  const auto outcome = alula::fuzz::validate_input(alula::fuzz::split_input(text),
                                                   work_dir(), &what, &kind);
  if (report) {
    const char* names[] = {"valid", "refused", "skipped"};
    std::fprintf(stderr, "fuzz_config: %s %s %s\n", names[static_cast<int>(outcome)],
                 kind.c_str(), what.c_str());
  }
  // -1: libFuzzer does not add an input the harness leaves out to the corpus.
  return outcome == alula::fuzz::Outcome::skipped ? -1 : 0;
}

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size,
                                        std::size_t max_size);

// Half of the mutations structure-aware (fuzz/json_mutator.hpp), half libFuzzer's.
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned seed) {
  if (seed % 2 == 0) {
    const std::size_t n = alula::fuzz::mutate_structure(data, size, max_size, seed / 2);
    if (n > 0) return n;
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
