#include "alula/kernel/registry.hpp"

#include "alula/kernel/error.hpp"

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
    if (it != types_.end()) {
      if (it->second.plugin == &plugin) continue;
      throw PluginError("type '" + std::string(d.name) + "' is provided by both " +
                        it->second.plugin->path + " and " + plugin.path);
    }
    types_.emplace(d.name, TypeEntry{&d, &plugin});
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
