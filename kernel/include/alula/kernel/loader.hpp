// Finding and loading plugin shared objects, and checking their manifests.
//
// dlopen(RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE): every symbol resolves at load time,
// nothing leaks into the global namespace, and a plugin is never unloaded, so no
// function pointer or static of it can dangle while anything of it lives.
#pragma once

#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "alula/abi.h"

namespace alula::kernel {

struct LoadedPlugin {
  std::string path;  // canonical file that was loaded
  // Where it was found, which decides between two files of the same type: 0 named by
  // the config, 1.. the ALULA_PLUGIN_PATH directories in order, then the install
  // directory (the lowest precedence). origin says it in words for messages.
  int precedence = 0;
  std::string origin;
  void* handle = nullptr;
  const alula_manifest* manifest = nullptr;
  // The manifest's type declarations, each pointing at its function table widened to
  // this kernel's minor (vtables). The kernel uses these, never manifest->types.
  std::vector<alula_type_decl> types;
  std::deque<alula_type_vtable> vtables;
  std::vector<std::string> warnings;  // toolchain differences (reported, not refused)
};

// A plugin's function table read as this kernel's: the first sizes[minor].vtable bytes
// copied, the hooks appended by later minors NULL.
alula_type_vtable widened_vtable(const alula_type_vtable& v, uint32_t minor);

// Checks a manifest against this kernel; throws PluginError naming both sides. With
// declarations, also every type's name and parameter declarations (the grammar
// [a-z][a-z0-9_]*, no parameter declared twice or named as a config key of the
// kernel's: the conformance check `declarations`), so no command uses a type the
// harness would refuse.
// kernel_minor: the minor this kernel implements (a test checks the rule of a kernel of
// an older minor: a plugin of a newer minor is refused).
void check_manifest(const alula_manifest& m, const std::string& path,
                    bool declarations = true, uint32_t kernel_minor = ALULA_ABI_MINOR);

// The directories searched for plugins named without a path, in order:
// ALULA_PLUGIN_PATH (colon-separated), then <exe>/../lib/alula/plugins (the same
// relative place in the build tree and in the install tree).
std::vector<std::filesystem::path> plugin_search_path();
// The last of them: where `cmake --install` and alula_add_plugin put plugins.
std::filesystem::path plugin_install_dir();

// "core" -> libalula_core.so on the search path; a name with '/' or ending in ".so"
// is a path (relative to base_dir if relative).
std::filesystem::path resolve_plugin(const std::string& name_or_path,
                                     const std::filesystem::path& base_dir);

class Loader {
 public:
  // The conformance harness loads a plugin without the declaration checks, to report
  // them per type as its `declarations` check.
  void check_declarations(bool on) { check_declarations_ = on; }
  // Loads (once per canonical path) and checks the manifest; precedence and origin as
  // in LoadedPlugin (a file loaded again keeps the higher precedence of the two).
  const LoadedPlugin& load(const std::filesystem::path& file, int precedence = 0,
                           const std::string& origin = "named by the config");
  // Every libalula_*.so in the search path; failures of these are returned as
  // messages, not thrown (a broken file there must not stop unrelated runs). A file
  // whose name a plugin already loaded has (one the config names, or one earlier on the
  // path) is not loaded: the earlier one wins, and a warning names both.
  std::vector<std::string> load_search_path();
  const std::vector<std::unique_ptr<LoadedPlugin>>& plugins() const { return plugins_; }

 private:
  std::vector<std::unique_ptr<LoadedPlugin>> plugins_;
  bool check_declarations_ = true;
};

}  // namespace alula::kernel
