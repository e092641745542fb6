// Parameter declarations (what a type accepts) and the validated values it receives.
//
// A type declares its parameters once, in a static `declare(alula::ParamSpec&)`:
//
//   static void declare(alula::ParamSpec& p) {
//     p.node("node1", "first end");
//     p.real("stiffness", "N/m", "axial stiffness").min(0.0);
//     p.real("damping", "N s/m", "axial damping").defaults(0.0).min(0.0);
//   }
//
// The kernel validates every config object against the declaration (names, types,
// ranges, lengths, choices, node labels) before constructing anything, so a
// constructor only reads values that are already known to be well formed:
//
//   Spring(const alula::Params& p, alula::Host&) : k_(p.real("stiffness")) {}
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "alula/abi.h"
#include "alula/errors.hpp"

namespace alula {

class ParamSpec;

// Fluent setter for the declaration just added.
class ParamBuilder {
 public:
  ParamBuilder(ParamSpec* spec, std::size_t index) : spec_(spec), index_(index) {}
  ParamBuilder& min(double v, bool exclusive = false);
  ParamBuilder& max(double v, bool exclusive = false);
  ParamBuilder& range(double lo, double hi) { return min(lo).max(hi); }
  ParamBuilder& positive() { return min(0.0, true); }
  ParamBuilder& length(alula_index n);
  // The default as JSON text ("0.5", "\"linear\"", "[0,0,1]"); makes the parameter
  // optional.
  ParamBuilder& defaults_json(std::string json);
  ParamBuilder& defaults(double v);
  ParamBuilder& defaults(bool v) { return defaults_json(v ? "true" : "false"); }
  ParamBuilder& defaults(const char* v) { return defaults_json(quote(v)); }
  ParamBuilder& defaults(std::initializer_list<double> v);
  ParamBuilder& optional();  // may be absent without a default (check `given`)

 private:
  static std::string quote(std::string_view s) { return "\"" + std::string(s) + "\""; }
  alula_param_decl& decl();
  ParamSpec* spec_;
  std::size_t index_;
};

class ParamSpec {
 public:
  // Declarations point into strings_: copying would leave them pointing into the
  // original, so a spec is move-only (a deque's move keeps its elements in place).
  ParamSpec() = default;
  ParamSpec(const ParamSpec&) = delete;
  ParamSpec& operator=(const ParamSpec&) = delete;
  ParamSpec(ParamSpec&&) = default;
  ParamSpec& operator=(ParamSpec&&) = default;

  ParamBuilder real(const char* name, const char* unit, const char* doc) {
    return add(name, ALULA_PARAM_REAL, unit, doc);
  }
  ParamBuilder integer(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_INTEGER, "", doc);
  }
  ParamBuilder boolean(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_BOOL, "-", doc);
  }
  ParamBuilder string(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_STRING, "-", doc);
  }
  // choices: "linear|quadratic"
  ParamBuilder choice(const char* name, const char* choices, const char* doc) {
    auto b = add(name, ALULA_PARAM_ENUM, "-", doc);
    decls_[b_index()].choices = keep(choices);
    return b;
  }
  ParamBuilder reals(const char* name, const char* unit, const char* doc,
                     alula_index length = 0) {
    auto b = add(name, ALULA_PARAM_REAL_ARRAY, unit, doc);
    decls_[b_index()].length = length;
    return b;
  }
  ParamBuilder vec3(const char* name, const char* unit, const char* doc) {
    return reals(name, unit, doc, 3);
  }
  ParamBuilder node(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_NODE, "-", doc);
  }
  ParamBuilder nodes(const char* name, const char* doc, alula_index length = 0) {
    auto b = add(name, ALULA_PARAM_NODE_LIST, "-", doc);
    decls_[b_index()].length = length;
    return b;
  }
  ParamBuilder drive(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_DRIVE, "-", doc);
  }
  ParamBuilder instance(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_INSTANCE, "-", doc);
  }
  ParamBuilder json(const char* name, const char* doc) {
    return add(name, ALULA_PARAM_JSON, "-", doc);
  }

  const std::vector<alula_param_decl>& decls() const { return decls_; }

 private:
  friend class ParamBuilder;
  std::size_t b_index() const { return decls_.size() - 1; }
  const char* keep(std::string s) {
    strings_.push_back(std::move(s));
    return strings_.back().c_str();
  }
  ParamBuilder add(const char* name, alula_param_type type, const char* unit,
                   const char* doc) {
    alula_param_decl d{};
    d.name = keep(name);
    d.type = type;
    d.required = 1;
    d.unit = keep(unit);
    d.doc = keep(doc);
    d.default_json = nullptr;
    d.min = -HUGE_VAL;
    d.max = HUGE_VAL;
    d.min_exclusive = 0;
    d.max_exclusive = 0;
    d.length = 0;
    d.choices = nullptr;
    decls_.push_back(d);
    return ParamBuilder(this, decls_.size() - 1);
  }
  std::vector<alula_param_decl> decls_;
  std::deque<std::string> strings_;  // stable storage for the C strings above
};

inline alula_param_decl& ParamBuilder::decl() {
  return spec_->decls_[index_];
}
inline ParamBuilder& ParamBuilder::min(double v, bool exclusive) {
  decl().min = v;
  decl().min_exclusive = exclusive ? 1 : 0;
  return *this;
}
inline ParamBuilder& ParamBuilder::max(double v, bool exclusive) {
  decl().max = v;
  decl().max_exclusive = exclusive ? 1 : 0;
  return *this;
}
inline ParamBuilder& ParamBuilder::length(alula_index n) {
  decl().length = n;
  return *this;
}
inline ParamBuilder& ParamBuilder::defaults_json(std::string json) {
  decl().default_json = spec_->keep(std::move(json));
  decl().required = 0;
  return *this;
}
inline ParamBuilder& ParamBuilder::defaults(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return defaults_json(buf);
}
inline ParamBuilder& ParamBuilder::defaults(std::initializer_list<double> v) {
  std::string s = "[";
  char buf[64];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, "%s%.17g", s.size() > 1 ? "," : "", x);
    s += buf;
  }
  return defaults_json(s + "]");
}
inline ParamBuilder& ParamBuilder::optional() {
  decl().required = 0;
  decl().default_json = nullptr;
  return *this;
}

// The validated values handed to a constructor. Lookup by name; asking for a name the
// type did not declare, or with the wrong accessor, is a programming error (Error).
class Params {
 public:
  Params(const alula_param_value* values, alula_index n) : values_(values, n) {}

  bool given(std::string_view name) const { return get(name, 0).given != 0; }
  bool has(std::string_view name) const {
    const auto& v = get(name, 0);
    return v.given != 0 || v.count > 0 || v.text != nullptr ||
           v.type == ALULA_PARAM_REAL || v.type == ALULA_PARAM_INTEGER ||
           v.type == ALULA_PARAM_BOOL;
  }
  double real(std::string_view name) const { return get(name, ALULA_PARAM_REAL).real; }
  long long integer(std::string_view name) const {
    return get(name, ALULA_PARAM_INTEGER).integer;
  }
  bool boolean(std::string_view name) const {
    return get(name, ALULA_PARAM_BOOL).integer != 0;
  }
  std::string string(std::string_view name) const {
    return text_of(get(name, ALULA_PARAM_STRING));
  }
  std::string choice(std::string_view name) const {
    return text_of(get(name, ALULA_PARAM_ENUM));
  }
  int choice_index(std::string_view name) const {
    return static_cast<int>(get(name, ALULA_PARAM_ENUM).integer);
  }
  std::span<const double> reals(std::string_view name) const {
    const auto& v = get(name, ALULA_PARAM_REAL_ARRAY);
    return {v.reals, static_cast<std::size_t>(v.count)};
  }
  Eigen::Vector3d vec3(std::string_view name) const {
    auto r = reals(name);
    if (r.size() != 3)
      throw Error("parameter '" + std::string(name) + "' is not a 3-vector");
    return {r[0], r[1], r[2]};
  }
  alula_index node(std::string_view name) const {
    return get(name, ALULA_PARAM_NODE).integer;
  }
  std::span<const alula_index> nodes(std::string_view name) const {
    const auto& v = get(name, ALULA_PARAM_NODE_LIST);
    return {v.ids, static_cast<std::size_t>(v.count)};
  }
  alula_index drive(std::string_view name) const {
    return get(name, ALULA_PARAM_DRIVE).integer;
  }
  std::string instance(std::string_view name) const {
    return text_of(get(name, ALULA_PARAM_INSTANCE));
  }
  std::string json(std::string_view name) const {
    return text_of(get(name, ALULA_PARAM_JSON));
  }
  std::span<const alula_param_value> all() const { return values_; }

 private:
  static std::string text_of(const alula_param_value& v) {
    return v.text != nullptr ? std::string(v.text) : std::string();
  }
  const alula_param_value& get(std::string_view name, int type) const {
    for (const auto& v : values_) {
      if (name == v.name) {
        if (type != 0 && v.type != type)
          throw Error("parameter '" + std::string(name) + "' read with the wrong type");
        return v;
      }
    }
    throw Error("parameter '" + std::string(name) + "' is not declared by this type");
  }
  std::span<const alula_param_value> values_;
};

}  // namespace alula
