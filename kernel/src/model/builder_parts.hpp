// Pieces of the config builder shared by the files of its sections (internal to the
// kernel): builder.cpp dispatches the sections in order; nodes_section.cpp,
// instances_section.cpp, instance_generation.cpp and output/output_section.cpp read
// theirs.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/config/params.hpp"
#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"
#include "alula/kernel/sections.hpp"

namespace alula::kernel::detail {

[[noreturn]] inline void fail(const std::string& file, const std::string& ptr,
                              const std::string& m) {
  throw config::ConfigError(file, ptr, m);
}

// Node labels, node sets and drives as the parameter validator sees them.
class ModelResolver : public config::Resolver {
 public:
  explicit ModelResolver(Model& m) : m_(m) {}
  std::optional<alula_index> node(std::string_view label) const override {
    auto it = m_.node_ids.find(std::string(label));
    if (it == m_.node_ids.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_labels() const override {
    std::vector<std::string> l;
    l.reserve(m_.nodes.size());
    for (const auto& n : m_.nodes) l.push_back(n.label);
    return l;
  }
  std::optional<std::vector<alula_index>> node_set(std::string_view name) const override {
    auto it = m_.node_sets.find(std::string(name));
    if (it == m_.node_sets.end()) return std::nullopt;
    return it->second;
  }
  std::vector<std::string> node_set_names() const override {
    std::vector<std::string> names;
    names.reserve(m_.node_sets.size());
    for (const auto& [name, ids] : m_.node_sets) names.push_back(name);
    return names;
  }
  alula_index drive(const nlohmann::json& value, const std::string& pointer) override {
    if (!m_.drives) m_.drives.emplace(m_.constants);
    return m_.drives->add_inline(value, config::Where{m_.file, pointer});
  }

 private:
  Model& m_;
};

// The member `key` of obj, or a null value.
const nlohmann::json& member_or_null(const nlohmann::json& obj, const char* key);
// The validated value of parameter `name` (an internal error if it was not declared).
const alula_param_value& value_named(const config::ResolvedParams& p, const char* name);

// "nodes" (nodes_section.cpp).
void read_nodes(const nlohmann::json& root, Model& m, ModelResolver& resolver);

// Creates an instance from validated values (pointers valid during the call), adds it
// to the model and checks what it declared (instances_section.cpp).
Instance& create_validated(Model& m, const TypeEntry& entry,
                           const alula_param_value* values, alula_index n_values,
                           const std::string& ptr, const std::string& section,
                           const std::string& label);
// "contributions", "constraints", "aerodynamics", "mappers" (instances_section.cpp).
void read_instances(const nlohmann::json& root, Model& m, const Registry& registry);

// Instance generation (instance_generation.cpp): when obj has one of "elements",
// "for_each_node" and "along", creates the instances it generates and returns true;
// false when it has none (an error when it has more than one).
bool generate_instances(Model& m, const TypeEntry& entry, const nlohmann::json& obj,
                        const std::string& ptr, const std::string& section,
                        const std::string& label);

// "output" and its probes (output/output_section.cpp).
OutputSettings read_output(const nlohmann::json& root, Model& m, ModelResolver& resolver,
                           const std::string& analysis_type);

}  // namespace alula::kernel::detail
