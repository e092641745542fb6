// The parameter validator: a JSON parameter object checked against a plugin's
// alula_param_decl array and turned into the alula_param_value array create() takes.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "alula/abi.h"
#include "alula/config/expressions.hpp"

namespace alula::config {

// What the validator asks the kernel: nodes by label, node sets, drives.
struct Resolver {
  virtual ~Resolver();
  virtual std::optional<alula_index> node(std::string_view label) const = 0;
  virtual std::vector<std::string> node_labels() const = 0;  // for suggestions
  virtual std::optional<std::vector<alula_index>> node_set(
      std::string_view name) const = 0;
  // A DRIVE parameter's value (number, drive name or expression) -> drive id; errors are
  // ConfigErrors at pointer (e.g. from DriveTable::add_inline).
  virtual alula_index drive(const nlohmann::json& value, const std::string& pointer) = 0;
  // Node-set names, for suggestions; optional (default: none).
  virtual std::vector<std::string> node_set_names() const;
};

// The keys a parameter object may hold besides the parameters: "type" and "label".
const std::vector<std::string>& default_reserved_keys();

// The validated values, one per declaration in declaration order, each pointing only
// into this object's own storage. Copies and moves keep every pointer valid (they point
// into the copy). Fields not meaningful for a type are 0, "" or NULL (reals, ids).
// An optional parameter left out without a default has given = 0 and zero contents
// (integer -1 for NODE and DRIVE).
class ResolvedParams {
 public:
  ResolvedParams() = default;
  ResolvedParams(const ResolvedParams& other);
  ResolvedParams& operator=(const ResolvedParams& other);
  ResolvedParams(ResolvedParams&& other) noexcept;
  ResolvedParams& operator=(ResolvedParams&& other) noexcept;
  ~ResolvedParams() = default;

  const std::vector<alula_param_value>& values() const { return values_; }
  const alula_param_value* data() const { return values_.data(); }
  alula_index size() const { return static_cast<alula_index>(values_.size()); }
  const alula_param_value* find(std::string_view name) const;  // NULL if not declared

  struct Slot {  // storage behind one alula_param_value
    std::string name;
    std::string text;
    std::vector<alula_real> reals;
    std::vector<alula_index> ids;
  };
  // Used by validate_params: appends a value; its pointers are set from slot.
  void append(alula_param_value value, Slot slot);

 private:
  void rebind();

  std::vector<Slot> slots_;
  std::vector<alula_param_value> values_;
};

// Validates a parameter object against its declarations. file and pointer place the
// object for messages; keys in reserved_keys are skipped. Every problem is a ConfigError
// whose pointer is the offending member (or the object, for a missing parameter).
ResolvedParams validate_params(
    const alula_param_decl* decls, alula_index n, const nlohmann::json& object,
    const std::string& file, const std::string& pointer, const Constants& constants,
    Resolver& resolver,
    const std::vector<std::string>& reserved_keys = default_reserved_keys());

// The grammar of declared names (parameters, types, plugins): [a-z][a-z0-9_]*.
bool is_declared_name(std::string_view name);

// Checks a plugin's declaration array: names [a-z][a-z0-9_]*, unique, not reserved;
// known types; required and the exclusive flags 0 or 1; ENUM choices present, non-empty
// and unique; min <= max (no NaN); length >= 0; defaults that parse and, for the types
// that need no resolver, are valid values. ConfigError file is "type '<type_name>'",
// pointer "/params/<index>".
void check_declarations(
    const alula_param_decl* decls, alula_index n, const std::string& type_name,
    const std::vector<std::string>& reserved_keys = default_reserved_keys());

// "number", "integer", "boolean", "string", "enum", "array of numbers", "node label",
// "node list", "drive", "instance label", "JSON value"; "unknown" otherwise.
const char* param_type_name(int32_t type);

// ENUM choices split at '|'.
std::vector<std::string> split_choices(const char* choices);

}  // namespace alula::config
