// Type name -> declaration and the plugin that provides it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "alula/abi.h"
#include "alula/kernel/loader.hpp"

namespace alula::kernel {

struct TypeEntry {
  const alula_type_decl* decl = nullptr;
  const LoadedPlugin* plugin = nullptr;
  std::string name() const { return decl->name; }
};

const char* kind_name(int kind);

class Registry {
 public:
  // Registers every type of a loaded plugin. The same type from two files: the file
  // of higher precedence (LoadedPlugin::precedence: the config's, ALULA_PLUGIN_PATH,
  // the install directory) provides it, with a warning naming both; two files of the
  // same precedence are an error naming both (the same file twice is ignored).
  void add(const LoadedPlugin& plugin);
  const TypeEntry* find(const std::string& name) const;
  std::vector<std::string> names() const;
  const std::map<std::string, TypeEntry>& types() const { return types_; }

 private:
  std::map<std::string, TypeEntry> types_;
};

}  // namespace alula::kernel
