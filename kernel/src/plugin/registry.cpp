#include "alula/kernel/registry.hpp"

#include "alula/kernel/error.hpp"
#include "alula/kernel/log.hpp"

namespace alula::kernel {

const char* kind_name(int kind) {
  switch (kind) {
    case ALULA_KIND_CONTRIBUTION:
      return "contribution";
    case ALULA_KIND_CONSTRAINT:
      return "constraint";
    case ALULA_KIND_AERO_MODEL:
      return "aerodynamic model";
    case ALULA_KIND_MAPPER:
      return "interface mapper";
    default:
      return "unknown kind";
  }
}

void Registry::add(const LoadedPlugin& plugin) {
  for (const alula_type_decl& d : plugin.types) {
    auto it = types_.find(d.name);
    if (it == types_.end()) {
      types_.emplace(d.name, TypeEntry{&d, &plugin});
      continue;
    }
    const LoadedPlugin& other = *it->second.plugin;
    if (&other == &plugin) continue;
    // Two places of the same precedence (two files the config names, two files in one
    // directory): nothing says which is meant.
    if (other.precedence == plugin.precedence)
      throw PluginError(
          "type '" + std::string(d.name) + "' is provided by both " + other.path +
          " and " + plugin.path + " (" + plugin.origin +
          "): remove one, or name the one meant in the config's \"plugins\"");
    // The config's, then ALULA_PLUGIN_PATH in order, then the install directory: a
    // fresh build overrides a stale installed plugin of the same type.
    const bool replace = plugin.precedence < other.precedence;
    const LoadedPlugin& used = replace ? plugin : other;
    const LoadedPlugin& unused = replace ? other : plugin;
    log().warn("type '{}': {} ({}) is used, not {} ({})", d.name, used.path, used.origin,
               unused.path, unused.origin);
    if (replace) it->second = TypeEntry{&d, &plugin};
  }
}

const TypeEntry* Registry::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : types_) n.push_back(k);
  return n;
}

}  // namespace alula::kernel
