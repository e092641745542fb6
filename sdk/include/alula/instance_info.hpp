// What an instance tells the kernel about itself after construction: the nodes it
// touches, its internal unknowns, how it is drawn, its output fields, its sparsity.
#pragma once

#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "alula/abi.h"
#include "alula/errors.hpp"

namespace alula {

struct OutputField {
  std::string name;
  std::string unit;
  alula_output_location location = ALULA_OUTPUT_INSTANCE;
  int n_components = 1;
};

struct InstanceInfo {
  std::vector<alula_index> nodes;  // kernel node ids, in local order
  alula_index n_internal = 0;      // own unknowns (or constraint equations)
  // One ALULA_INTERNAL_* per internal unknown. A contribution with internal unknowns
  // must say, for each, whether its rate appears (DIFFERENTIAL: a dashpot deflection,
  // a state of an aerodynamic lag) or not (ALGEBRAIC: EAS parameters); the SDK refuses
  // an empty list there (the C ABI's NULL, all algebraic, is an easy mistake to make
  // silently). A constraint may leave it empty: its unknowns are its multipliers.
  std::vector<int32_t> internal_class;
  std::vector<double> internal_scale;   // empty: 1 (tolerance scale per unknown)
  uint32_t flags = 0;                   // extra ALULA_FLAG_* for this instance
  int32_t cell_type = ALULA_CELL_NONE;  // how VTU output draws it
  std::vector<OutputField> outputs;
  std::vector<OutputField> visual_fields;  // cell fields of visual_mesh()
  bool dense = true;                       // else pattern_rows/cols list the entries
  std::vector<alula_index> pattern_rows, pattern_cols;
};

namespace detail {

// The declarations of internal unknowns the SDK holds an instance to: internal_class
// (required for a contribution with internal unknowns) and internal_scale, when given,
// one per unknown, with known classes and positive finite scales.
inline void check_internal_declarations(const InstanceInfo& i, bool contribution) {
  const auto n = static_cast<std::size_t>(i.n_internal < 0 ? 0 : i.n_internal);
  if (i.n_internal < 0)
    throw Error("info(): n_internal = " + std::to_string(i.n_internal) + " is negative");
  if (contribution && n > 0 && i.internal_class.empty())
    throw Error("info(): " + std::to_string(n) +
                " internal unknowns without internal_class: give each its class, "
                "ALULA_INTERNAL_DIFFERENTIAL (its rate appears in the residual) or "
                "ALULA_INTERNAL_ALGEBRAIC (docs/plugin_guide.md, Internal unknowns)");
  if (!i.internal_class.empty() && i.internal_class.size() != n)
    throw Error("info(): internal_class has " + std::to_string(i.internal_class.size()) +
                " entries for " + std::to_string(n) + " internal unknowns");
  for (std::size_t k = 0; k < i.internal_class.size(); ++k) {
    const int32_t c = i.internal_class[k];
    if (c != ALULA_INTERNAL_DIFFERENTIAL && c != ALULA_INTERNAL_ALGEBRAIC &&
        c != ALULA_INTERNAL_MULTIPLIER)
      throw Error("info(): internal_class[" + std::to_string(k) +
                  "] = " + std::to_string(c) + " is not an ALULA_INTERNAL_* value");
  }
  if (!i.internal_scale.empty() && i.internal_scale.size() != n)
    throw Error("info(): internal_scale has " + std::to_string(i.internal_scale.size()) +
                " entries for " + std::to_string(n) + " internal unknowns");
  for (std::size_t k = 0; k < i.internal_scale.size(); ++k)
    if (!(i.internal_scale[k] > 0.0) || !std::isfinite(i.internal_scale[k]))
      throw Error("info(): internal_scale[" + std::to_string(k) +
                  "] must be positive and finite");
}

// Keeps an InstanceInfo and the C view of it with pointers into it.
class InfoStorage {
 public:
  InfoStorage() = default;
  InfoStorage(const InfoStorage&) = delete;  // the C view points into this object
  InfoStorage& operator=(const InfoStorage&) = delete;
  void set(InstanceInfo info) {
    info_ = std::move(info);
    decls_.clear();
    for (const auto& o : info_.outputs)
      decls_.push_back({o.name.c_str(), o.unit.c_str(), o.location, o.n_components});
    visual_.clear();
    for (const auto& o : info_.visual_fields)
      visual_.push_back({o.name.c_str(), o.unit.c_str(), o.location, o.n_components});
    c_ = alula_instance_info{};
    c_.n_nodes = static_cast<alula_index>(info_.nodes.size());
    c_.nodes = info_.nodes.data();
    c_.n_internal = info_.n_internal;
    c_.internal_class =
        info_.internal_class.empty() ? nullptr : info_.internal_class.data();
    c_.internal_scale =
        info_.internal_scale.empty() ? nullptr : info_.internal_scale.data();
    c_.flags = info_.flags;
    c_.cell_type = info_.cell_type;
    c_.n_outputs = static_cast<alula_index>(decls_.size());
    c_.outputs = decls_.data();
    c_.n_visual_fields = static_cast<alula_index>(visual_.size());
    c_.visual_fields = visual_.data();
    c_.n_pattern = info_.dense ? -1 : static_cast<alula_index>(info_.pattern_rows.size());
    c_.pattern_rows = info_.pattern_rows.data();
    c_.pattern_cols = info_.pattern_cols.data();
  }
  const InstanceInfo& info() const { return info_; }
  const alula_instance_info& c() const { return c_; }

 private:
  InstanceInfo info_;
  std::vector<alula_output_decl> decls_, visual_;
  alula_instance_info c_{};
};

}  // namespace detail
}  // namespace alula
