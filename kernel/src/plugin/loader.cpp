#include "alula/kernel/loader.hpp"

#include "alula/config/error.hpp"
#include "alula/config/params.hpp"
#include "alula/kernel/sections.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "alula/kernel/crash_report.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/log.hpp"
#include "alula/version.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {
namespace {

// Struct sizes of every ABI minor this kernel supports (index = minor). Minor 1
// appended four hooks to the function table and minor 2 one more (mapper_order); they
// changed nothing else.
constexpr alula_struct_sizes sizes_of_minor_0() {
  alula_struct_sizes s = ALULA_STRUCT_SIZES_INIT;
  s.vtable = static_cast<uint32_t>(offsetof(alula_type_vtable, aero_loads_rates));
  return s;
}
constexpr alula_struct_sizes sizes_of_minor_1() {
  alula_struct_sizes s = ALULA_STRUCT_SIZES_INIT;
  s.vtable = static_cast<uint32_t>(offsetof(alula_type_vtable, mapper_order));
  return s;
}
const alula_struct_sizes kSizesByMinor[] = {sizes_of_minor_0(), sizes_of_minor_1(),
                                            ALULA_STRUCT_SIZES_INIT};
static_assert(sizeof(kSizesByMinor) / sizeof(kSizesByMinor[0]) == ALULA_ABI_MINOR + 1,
              "one size table per supported minor");

std::string sizes_text(const alula_struct_sizes& s) {
  std::ostringstream o;
  o << "manifest " << s.manifest << ", type_decl " << s.type_decl << ", param_decl "
    << s.param_decl << ", param_value " << s.param_value << ", vtable " << s.vtable
    << ", host " << s.host << ", eval " << s.eval << ", node_state " << s.node_state
    << ", instance_info " << s.instance_info << ", instance_ref " << s.instance_ref
    << ", jacobian_writer " << s.jacobian_writer << ", output_decl " << s.output_decl
    << ", message " << s.message;
  return o.str();
}

std::vector<std::pair<std::string, std::string>> split_tags(const char* tags) {
  std::vector<std::pair<std::string, std::string>> out;
  if (tags == nullptr) return out;
  std::stringstream ss(tags);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos)
      out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

fs::path exe_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

}  // namespace

alula_type_vtable widened_vtable(const alula_type_vtable& v, uint32_t minor) {
  alula_type_vtable out{};
  std::memcpy(&out, &v, kSizesByMinor[minor].vtable);
  return out;
}

void check_manifest(const alula_manifest& m, const std::string& path, bool declarations,
                    uint32_t kernel_minor) {
  const std::string who = "plugin " + path;
  if (m.abi_major != ALULA_ABI_MAJOR) {
    throw PluginError(who + ": ABI major " + std::to_string(m.abi_major) +
                      ", this kernel has ABI major " + std::to_string(ALULA_ABI_MAJOR) +
                      "; rebuild the plugin against this SDK");
  }
  if (m.abi_minor > kernel_minor) {
    throw PluginError(
        who + ": built for ABI " + std::to_string(m.abi_major) + "." +
        std::to_string(m.abi_minor) + ", this kernel supports up to " +
        std::to_string(ALULA_ABI_MAJOR) + "." + std::to_string(kernel_minor) +
        " (update Alula, or rebuild the plugin against the SDK of this one)");
  }
  if (m.sizeof_real != sizeof(alula_real) || m.sizeof_index != sizeof(alula_index)) {
    throw PluginError(who + ": real/index sizes " + std::to_string(m.sizeof_real) + "/" +
                      std::to_string(m.sizeof_index) + " bytes, kernel " +
                      std::to_string(sizeof(alula_real)) + "/" +
                      std::to_string(sizeof(alula_index)) + " bytes");
  }
  const alula_struct_sizes& want = kSizesByMinor[m.abi_minor];
  if (std::memcmp(&want, &m.sizes, sizeof want) != 0) {
    throw PluginError(who + ": struct sizes differ from ABI " +
                      std::to_string(m.abi_major) + "." + std::to_string(m.abi_minor) +
                      ": plugin {" + sizes_text(m.sizes) + "}, kernel {" +
                      sizes_text(want) + "}");
  }
  if (m.n_types < 0 || (m.n_types > 0 && m.types == nullptr))
    throw PluginError(who + ": manifest has a malformed type list");
  for (alula_index i = 0; i < m.n_types; ++i) {
    const alula_type_decl& t = m.types[i];
    if (t.name == nullptr || t.vtable == nullptr)
      throw PluginError(who + ": type " + std::to_string(i) +
                        " has no name or function table");
    const std::string tn = std::string(who) + ", type '" + t.name + "'";
    if (t.kind < ALULA_KIND_CONTRIBUTION || t.kind > ALULA_KIND_MAPPER)
      throw PluginError(tn + ": unknown kind " + std::to_string(t.kind));
    const alula_type_vtable v = widened_vtable(*t.vtable, m.abi_minor);
    auto need = [&](const void* fn, const char* hook) {
      if (fn == nullptr)
        throw PluginError(tn + ": required hook '" + hook + "' is missing");
    };
    need(reinterpret_cast<const void*>(v.create), "create");
    need(reinterpret_cast<const void*>(v.destroy), "destroy");
    if (t.kind == ALULA_KIND_CONTRIBUTION || t.kind == ALULA_KIND_CONSTRAINT) {
      need(reinterpret_cast<const void*>(v.residual), "residual");
      need(reinterpret_cast<const void*>(v.jacobian), "jacobian");
    } else if (t.kind == ALULA_KIND_AERO_MODEL) {
      need(reinterpret_cast<const void*>(v.aero_n_points), "aero_n_points");
      need(reinterpret_cast<const void*>(v.aero_reference_points),
           "aero_reference_points");
      need(reinterpret_cast<const void*>(v.aero_loads), "aero_loads");
    } else {
      need(reinterpret_cast<const void*>(v.mapper_build), "mapper_build");
      need(reinterpret_cast<const void*>(v.mapper_apply), "mapper_apply");
      need(reinterpret_cast<const void*>(v.mapper_apply_transpose),
           "mapper_apply_transpose");
    }
    if (t.n_params < 0 || (t.n_params > 0 && t.params == nullptr))
      throw PluginError(tn + ": malformed parameter declaration list");
    if (!declarations) continue;
    if (!config::is_declared_name(t.name))
      throw PluginError(tn +
                        ": a type name is of the form [a-z][a-z0-9_]* (it is what a "
                        "config's \"type\" says)");
    try {
      config::check_declarations(t.params, t.n_params, t.name, instance_reserved_keys());
    } catch (const config::ConfigError& e) {
      throw PluginError(tn + ": " + e.message() + " (declaration " + e.pointer() +
                        "; `alula conformance " + path + "` reports every type's)");
    }
  }
}

std::vector<fs::path> plugin_search_path() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("ALULA_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) dirs.emplace_back(d);
  }
  dirs.push_back(plugin_install_dir());
  return dirs;
}

fs::path plugin_install_dir() {
  // bin/alula -> lib/alula/plugins, in the build tree and in the install tree alike.
  return (exe_dir() / ".." / "lib" / "alula" / "plugins").lexically_normal();
}

fs::path resolve_plugin(const std::string& name, const fs::path& base_dir) {
  const bool is_path = name.find('/') != std::string::npos ||
                       (name.size() > 3 && name.substr(name.size() - 3) == ".so");
  if (is_path) {
    fs::path p(name);
    if (p.is_relative()) p = base_dir / p;
    if (!fs::exists(p))
      throw PluginError("plugin file " + p.string() + " does not exist");
    return p;
  }
  std::string searched;
  for (const auto& d : plugin_search_path()) {
    const fs::path p = d / ("libalula_" + name + ".so");
    if (fs::exists(p)) return p;
    searched += (searched.empty() ? "" : ":") + d.lexically_normal().string();
  }
  throw PluginError("plugin '" + name + "' (libalula_" + name +
                    ".so) not found; searched " + searched +
                    " (set ALULA_PLUGIN_PATH or give a path)");
}

const LoadedPlugin& Loader::load(const fs::path& file, int precedence,
                                 const std::string& origin) {
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(file, ec);
  const std::string path = (ec ? file : canon).string();
  for (const auto& p : plugins_)
    if (p->path == path) {
      if (precedence < p->precedence) {
        p->precedence = precedence;
        p->origin = origin;
      }
      return *p;
    }
  if (!fs::exists(path)) throw PluginError("plugin file " + path + " does not exist");

  // dlopen runs the plugin's static constructors, the entry point is its code and the
  // manifest its memory: a crash in any of them is reported naming the file.
  CrashActivity loading("while loading plugin " + path);
  dlerror();
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (h == nullptr) {
    const char* e = dlerror();
    throw PluginError("plugin " + path + ": cannot be loaded: " + (e ? e : "unknown"));
  }
  void* sym = dlsym(h, ALULA_ENTRY_POINT_NAME);
  if (sym == nullptr) {
    throw PluginError("plugin " + path + ": not an Alula plugin (no exported symbol '" +
                      ALULA_ENTRY_POINT_NAME + "')");
  }
  set_crash_activity("while reading the manifest of plugin " + path);
  auto entry = reinterpret_cast<alula_entry_point>(sym);
  const alula_manifest* m = entry();
  if (m == nullptr)
    throw PluginError("plugin " + path + ": entry point returned no manifest");
  check_manifest(*m, path, check_declarations_);

  auto lp = std::make_unique<LoadedPlugin>();
  lp->path = path;
  lp->precedence = precedence;
  lp->origin = origin;
  lp->handle = h;
  lp->manifest = m;
  // The kernel calls every hook through its own copy of each function table, as large
  // as this kernel's minor: the hooks a plugin of an older minor lacks read as NULL.
  lp->types.assign(m->types, m->types + m->n_types);
  for (auto& t : lp->types) {
    lp->vtables.push_back(widened_vtable(*t.vtable, m->abi_minor));
    t.vtable = &lp->vtables.back();
  }
  const auto mine = split_tags(ALULA_TOOLCHAIN_TAGS);
  for (const auto& [k, v] : split_tags(m->toolchain)) {
    for (const auto& [k2, v2] : mine) {
      if (k == k2 && v != v2)
        lp->warnings.push_back("plugin " + path + ": toolchain " + k + "=" + v +
                               ", kernel " + k2 + "=" + v2 + " (reported only)");
    }
  }
  for (const auto& w : lp->warnings) log().warn("{}", w);
  log().debug("loaded plugin {} {} from {}", m->plugin_name ? m->plugin_name : "?",
              m->plugin_version ? m->plugin_version : "?", path);
  plugins_.push_back(std::move(lp));
  return *plugins_.back();
}

std::vector<std::string> Loader::load_search_path() {
  std::vector<std::string> problems;
  const std::vector<fs::path> path = plugin_search_path();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const fs::path& d = path[i];
    const bool install = i + 1 == path.size();
    const int precedence = static_cast<int>(i) + 1;
    const std::string origin = install ? "from the install directory " + d.string()
                                       : "from ALULA_PLUGIN_PATH (" + d.string() + ")";
    std::error_code ec;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("libalula_", 0) == 0 && e.path().extension() == ".so")
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      // The same file name from a place of higher precedence: that one is the plugin.
      const LoadedPlugin* earlier = nullptr;
      for (const auto& p : plugins_)
        if (fs::path(p->path).filename() == f.filename() && p->precedence < precedence &&
            fs::weakly_canonical(f, ec) != fs::path(p->path))
          earlier = p.get();
      if (earlier != nullptr) {
        log().warn("plugin {} ({}) is used; {} ({}) of the same name is not loaded",
                   earlier->path, earlier->origin, f.string(), origin);
        continue;
      }
      try {
        load(f, precedence, origin);
      } catch (const KernelError& e) {
        problems.emplace_back(e.what());
      }
    }
  }
  return problems;
}

}  // namespace alula::kernel
