// The model: nodes, meshes, node sets, drives, and the plugin instances built from a
// config.
// It owns every instance and destroys them (in reverse order of creation) before the
// plugins that made them could ever go away (plugins are never unloaded).
#pragma once

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "alula/abi.h"
#include "alula/config/drives.hpp"
#include "alula/config/expressions.hpp"
#include "alula/config/user_expressions.hpp"
#include "alula/kernel/mesh.hpp"
#include "alula/kernel/registry.hpp"
#include "alula/kernel/state.hpp"

namespace alula::kernel {

class Model;

struct NodeRecord {
  std::string label;
  std::string pointer;  // where in the config it was declared
  Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d w0 = Eigen::Vector3d::Zero();
};

// One plugin instance: the plugin's handle, what it declared, and the host services
// table handed to it (ctx points back here).
struct Instance {
  std::string label;
  std::string section;  // "contributions", "constraints", "aerodynamics", "mappers"
  std::string pointer;  // JSON pointer of its config object
  const TypeEntry* type = nullptr;
  void* self = nullptr;
  alula_instance_info info{};
  alula_host host{};
  Model* model = nullptr;
  // Where its internal unknowns (multipliers of a constraint) start in State::q.
  std::size_t q_first = 0;
  // The values its internal unknowns start from (the config's "initial_internal";
  // empty: zero).
  std::vector<double> q0;

  int kind() const { return type->decl->kind; }
  uint32_t flags() const { return type->decl->flags | info.flags; }
  const alula_type_vtable& vt() const { return *type->decl->vtable; }
  std::string type_name() const { return type->decl->name; }
  // "contribution 'spring1' (type spring, plugin /path/libalula_core.so)"
  std::string describe() const;
  alula_index n_rows() const { return 6 * info.n_nodes + info.n_internal; }
  alula_index n_cols() const { return 12 * info.n_nodes + info.n_internal; }
};

class Model {
 public:
  Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  ~Model();

  std::string file;  // config file the model came from
  std::vector<NodeRecord> nodes;
  std::unordered_map<std::string, alula_index> node_ids;
  std::map<std::string, std::vector<alula_index>> node_sets;
  // The "meshes" section by name; each mesh's nodes are ordinary entries of `nodes`
  // (Mesh::node_ids) and its node sets entries of `node_sets`.
  std::map<std::string, Mesh> meshes;
  config::Constants constants;
  std::optional<config::DriveTable> drives;  // made once the constants are known
  std::optional<config::ExpressionTable> expressions;  // plugins' user expressions
  std::vector<std::unique_ptr<Instance>> instances;
  std::unordered_map<std::string, Instance*> by_label;

  // Internal unknowns of all instances (the length of State::q).
  std::size_t n_internal_total = 0;

  // The reference state: t = 0, lambda = 0, nodes at (x0, R0, v0, w0) with zero
  // accelerations, every internal unknown and rate 0.
  State reference_state() const;
  // The state the host services report while a hook runs (EvaluationScope), or null
  // outside any evaluation.
  const State* bound_state() const { return bound_; }
  Instance* find_instance(const std::string& label) const;
  // Diagonal of the bounding box of the reference node positions (1 if degenerate): the
  // length scale of position tolerances.
  double reference_size() const;

 private:
  friend class EvaluationScope;
  mutable const State* bound_ = nullptr;
};

// Fills the host-services table of an instance (ctx = the instance).
void install_host_services(Instance& inst);

}  // namespace alula::kernel
