#include "alula/config/params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "alula/config/drives.hpp"
#include "alula/config/error.hpp"
#include "alula/config/format.hpp"
#include "alula/config/names.hpp"

namespace alula::config {
namespace {

using json = nlohmann::json;

std::string text_of(const char* p) {
  return p != nullptr ? std::string(p) : std::string();
}

std::string unit_suffix(const alula_param_decl& d) {
  const std::string unit = text_of(d.unit);
  if (unit == "-") return {};
  if (unit.empty()) return " (dimensionless)";
  return " (" + unit + ")";
}

bool numeric_type(int32_t type) {
  return type == ALULA_PARAM_REAL || type == ALULA_PARAM_INTEGER ||
         type == ALULA_PARAM_REAL_ARRAY;
}

std::string choices_text(const std::vector<std::string>& choices) {
  std::string out;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    if (k > 0) out += k + 1 == choices.size() ? " or " : ", ";
    out += quote(choices[k]);
  }
  return out;
}

// "a number (N/m)", "one of 'a', 'b' or 'c'", ...: what a declaration expects.
std::string expected(const alula_param_decl& d) {
  switch (d.type) {
    case ALULA_PARAM_REAL:
      return "a number" + unit_suffix(d);
    case ALULA_PARAM_INTEGER:
      return "an integer" + unit_suffix(d);
    case ALULA_PARAM_BOOL:
      return "true or false";
    case ALULA_PARAM_STRING:
      return "a string";
    case ALULA_PARAM_ENUM:
      return "one of " + choices_text(split_choices(d.choices));
    case ALULA_PARAM_REAL_ARRAY:
      return (d.length > 0 ? "an array of " + std::to_string(d.length) + " numbers"
                           : std::string("an array of numbers")) +
             unit_suffix(d);
    case ALULA_PARAM_NODE:
      return "a node label (a string)";
    case ALULA_PARAM_NODE_LIST:
      return d.length > 0 ? "an array of " + std::to_string(d.length) +
                                " node labels or a node-set name"
                          : std::string("an array of node labels or a node-set name");
    case ALULA_PARAM_DRIVE:
      return "a number, a drive name or an expression of t and lambda";
    case ALULA_PARAM_INSTANCE:
      return "an instance label (a string)";
    case ALULA_PARAM_JSON:
      return "any JSON value";
    default:
      return "a value of unknown type " + std::to_string(d.type);
  }
}

[[noreturn]] void mistyped(const alula_param_decl& d, const json& value,
                           const Where& at) {
  at.fail("expected " + expected(d) + " for " + quote(text_of(d.name)) + ", got " +
          describe(value));
}

std::string bounds_text(const alula_param_decl& d) {
  std::string out;
  if (std::isfinite(d.min)) {
    out += (d.min_exclusive != 0 ? "> " : ">= ") + format_number(d.min) +
           (d.min_exclusive != 0 ? " (exclusive)" : " (inclusive)");
  }
  if (std::isfinite(d.max)) {
    if (!out.empty()) out += " and ";
    out += (d.max_exclusive != 0 ? "< " : "<= ") + format_number(d.max) +
           (d.max_exclusive != 0 ? " (exclusive)" : " (inclusive)");
  }
  return out;
}

void check_range(const alula_param_decl& d, double value, const Where& at,
                 const std::string& what) {
  const bool low = d.min_exclusive != 0 ? value > d.min : value >= d.min;
  const bool high = d.max_exclusive != 0 ? value < d.max : value <= d.max;
  if (low && high) return;
  std::string unit = text_of(d.unit);
  unit = unit.empty() || unit == "-" ? std::string() : " " + unit;
  at.fail("value " + format_number(value) + unit + " for " + what +
          " is out of range: expected " + bounds_text(d));
}

double real_value(const alula_param_decl& d, const json& value, const Where& at,
                  const Constants& constants, const std::string& what) {
  if (!value.is_number() && !value.is_string()) {
    at.fail("expected " + std::string("a number") + unit_suffix(d) + " for " + what +
            ", got " + describe(value));
  }
  const double x = constants.number(value, at);
  check_range(d, x, at, what);
  return x;
}

int64_t integer_value(const alula_param_decl& d, const json& value, const Where& at,
                      const Constants& constants) {
  const std::string name = quote(text_of(d.name));
  int64_t result = 0;
  if (value.is_number_integer() && !value.is_number_unsigned()) {
    result = value.get<int64_t>();
  } else if (value.is_number_unsigned()) {
    const auto u = value.get<uint64_t>();
    if (u > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      at.fail("value " + dump_json(value) + " for " + name +
              " is too large for an integer");
    }
    result = static_cast<int64_t>(u);
  } else if (value.is_number_float() || value.is_string()) {
    const double x = constants.number(value, at);
    // 2^63 is exactly representable; every double in [-2^63, 2^63) fits int64.
    if (std::floor(x) != x || x < -9223372036854775808.0 || x >= 9223372036854775808.0) {
      at.fail(
          "expected an integer" + unit_suffix(d) + " for " + name + ", got " +
          (value.is_string() ? quote(value.get_ref<const std::string&>()) + " = " : "") +
          format_number(x));
    }
    result = static_cast<int64_t>(x);
  } else {
    mistyped(d, value, at);
  }
  check_range(d, static_cast<double>(result), at, name);
  return result;
}

// Converts one value; resolver may be NULL (declaration check: NODE, NODE_LIST and DRIVE
// are then only type-checked).
void convert(const alula_param_decl& d, const json& value, const Where& at,
             const Constants& constants, Resolver* resolver, alula_param_value& out,
             ResolvedParams::Slot& slot) {
  const std::string name = quote(text_of(d.name));
  switch (d.type) {
    case ALULA_PARAM_REAL:
      out.real = real_value(d, value, at, constants, name);
      break;
    case ALULA_PARAM_INTEGER:
      out.integer = integer_value(d, value, at, constants);
      out.real = static_cast<alula_real>(out.integer);
      break;
    case ALULA_PARAM_BOOL:
      if (!value.is_boolean()) mistyped(d, value, at);
      out.integer = value.get<bool>() ? 1 : 0;
      out.real = static_cast<alula_real>(out.integer);
      break;
    case ALULA_PARAM_STRING:
      if (!value.is_string()) mistyped(d, value, at);
      slot.text = value.get<std::string>();
      break;
    case ALULA_PARAM_ENUM: {
      if (!value.is_string()) mistyped(d, value, at);
      const std::vector<std::string> choices = split_choices(d.choices);
      const std::string& given = value.get_ref<const std::string&>();
      const auto it = std::find(choices.begin(), choices.end(), given);
      if (it == choices.end()) {
        at.fail("unknown choice " + quote(given) + " for " + name + "; " +
                suggest(given, choices, "choice"));
      }
      out.integer = it - choices.begin();
      slot.text = given;
      break;
    }
    case ALULA_PARAM_REAL_ARRAY: {
      if (!value.is_array()) mistyped(d, value, at);
      if (d.length > 0 && value.size() != static_cast<std::size_t>(d.length)) {
        at.fail("expected " + expected(d) + " for " + name + ", got " +
                std::to_string(value.size()) +
                (value.size() == 1 ? " number" : " numbers"));
      }
      for (std::size_t k = 0; k < value.size(); ++k) {
        slot.reals.push_back(real_value(d, value[k], at.child(k), constants,
                                        "item " + std::to_string(k) + " of " + name));
      }
      break;
    }
    case ALULA_PARAM_NODE: {
      if (!value.is_string()) mistyped(d, value, at);
      const std::string& label = value.get_ref<const std::string&>();
      slot.text = label;
      if (resolver == nullptr) break;
      const auto id = resolver->node(label);
      if (!id) {
        at.fail("unknown node " + quote(label) + " for " + name + "; " +
                suggest(label, resolver->node_labels(), "node"));
      }
      out.integer = *id;
      break;
    }
    case ALULA_PARAM_NODE_LIST: {
      if (value.is_string()) {
        const std::string& set = value.get_ref<const std::string&>();
        slot.text = set;
        if (resolver == nullptr) break;
        auto ids = resolver->node_set(set);
        if (!ids) {
          if (resolver->node(set)) {
            at.fail("unknown node set " + quote(set) + " for " + name + "; " +
                    quote(set) + " is a node: write [" + dump_json(value) +
                    "] for a list of one node");
          }
          at.fail("unknown node set " + quote(set) + " for " + name + "; " +
                  suggest(set, resolver->node_set_names(), "node set"));
        }
        slot.ids = std::move(*ids);
      } else if (value.is_array()) {
        for (std::size_t k = 0; k < value.size(); ++k) {
          const json& item = value[k];
          const Where item_at = at.child(k);
          if (!item.is_string()) {
            item_at.fail("expected a node label (a string) for item " +
                         std::to_string(k) + " of " + name + ", got " + describe(item));
          }
          if (resolver == nullptr) continue;
          const std::string& label = item.get_ref<const std::string&>();
          const auto id = resolver->node(label);
          if (!id) {
            item_at.fail("unknown node " + quote(label) + " in " + name + "; " +
                         suggest(label, resolver->node_labels(), "node"));
          }
          slot.ids.push_back(*id);
        }
      } else {
        mistyped(d, value, at);
      }
      if (resolver != nullptr && d.length > 0 &&
          slot.ids.size() != static_cast<std::size_t>(d.length)) {
        at.fail("expected " + std::to_string(d.length) + " nodes for " + name + ", got " +
                std::to_string(slot.ids.size()));
      }
      break;
    }
    case ALULA_PARAM_DRIVE:
      if (!value.is_number() && !value.is_string()) mistyped(d, value, at);
      slot.text = value.is_string() ? value.get<std::string>() : dump_json(value);
      if (value.is_number()) out.real = value.get<double>();
      if (resolver != nullptr) out.integer = resolver->drive(value, at.pointer);
      break;
    case ALULA_PARAM_INSTANCE:
      if (!value.is_string() || value.get_ref<const std::string&>().empty()) {
        mistyped(d, value, at);
      }
      slot.text = value.get<std::string>();
      break;
    case ALULA_PARAM_JSON:
      slot.text = dump_json(value);
      break;
    default:
      at.fail("the plugin declares parameter " + name + " with unknown type " +
              std::to_string(d.type));
  }
}

alula_param_value blank(const alula_param_decl& d) {
  alula_param_value v{};
  v.type = d.type;
  v.given = 0;
  if (d.type == ALULA_PARAM_NODE || d.type == ALULA_PARAM_DRIVE) v.integer = -1;
  return v;
}

std::string describe_decl(const alula_param_decl& d) {
  std::string out = expected(d);
  const std::string doc = text_of(d.doc);
  if (!doc.empty()) out += ": " + doc;
  return out;
}

bool is_param_name(std::string_view name) {
  if (name.empty() || name.front() < 'a' || name.front() > 'z') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

}  // namespace

bool is_declared_name(std::string_view name) {
  return is_param_name(name);
}

Resolver::~Resolver() = default;
std::vector<std::string> Resolver::node_set_names() const {
  return {};
}

const std::vector<std::string>& default_reserved_keys() {
  static const std::vector<std::string> keys = {"type", "label"};
  return keys;
}

const char* param_type_name(int32_t type) {
  switch (type) {
    case ALULA_PARAM_REAL:
      return "number";
    case ALULA_PARAM_INTEGER:
      return "integer";
    case ALULA_PARAM_BOOL:
      return "boolean";
    case ALULA_PARAM_STRING:
      return "string";
    case ALULA_PARAM_ENUM:
      return "enum";
    case ALULA_PARAM_REAL_ARRAY:
      return "array of numbers";
    case ALULA_PARAM_NODE:
      return "node label";
    case ALULA_PARAM_NODE_LIST:
      return "node list";
    case ALULA_PARAM_DRIVE:
      return "drive";
    case ALULA_PARAM_INSTANCE:
      return "instance label";
    case ALULA_PARAM_JSON:
      return "JSON value";
    default:
      return "unknown";
  }
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (choices == nullptr) return out;
  std::string_view rest(choices);
  for (;;) {
    const auto bar = rest.find('|');
    out.emplace_back(rest.substr(0, bar));
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return out;
}

// ---------------------------------------------------------------- ResolvedParams

ResolvedParams::ResolvedParams(const ResolvedParams& other)
    : slots_(other.slots_), values_(other.values_) {
  rebind();
}

ResolvedParams& ResolvedParams::operator=(const ResolvedParams& other) {
  if (this != &other) {
    slots_ = other.slots_;
    values_ = other.values_;
    rebind();
  }
  return *this;
}

ResolvedParams::ResolvedParams(ResolvedParams&& other) noexcept
    : slots_(std::move(other.slots_)), values_(std::move(other.values_)) {
  rebind();
  other.slots_.clear();
  other.values_.clear();
}

ResolvedParams& ResolvedParams::operator=(ResolvedParams&& other) noexcept {
  if (this != &other) {
    slots_ = std::move(other.slots_);
    values_ = std::move(other.values_);
    rebind();
    other.slots_.clear();
    other.values_.clear();
  }
  return *this;
}

void ResolvedParams::append(alula_param_value value, Slot slot) {
  if (value.type == ALULA_PARAM_REAL_ARRAY) {
    value.count = static_cast<alula_index>(slot.reals.size());
  } else if (value.type == ALULA_PARAM_NODE_LIST) {
    value.count = static_cast<alula_index>(slot.ids.size());
  } else {
    value.count = 0;
  }
  slots_.push_back(std::move(slot));
  values_.push_back(value);
  rebind();
}

void ResolvedParams::rebind() {
  for (std::size_t k = 0; k < slots_.size() && k < values_.size(); ++k) {
    const Slot& s = slots_[k];
    alula_param_value& v = values_[k];
    v.name = s.name.c_str();
    v.text = s.text.c_str();
    v.reals = s.reals.empty() ? nullptr : s.reals.data();
    v.ids = s.ids.empty() ? nullptr : s.ids.data();
  }
}

const alula_param_value* ResolvedParams::find(std::string_view name) const {
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k].name == name) return &values_[k];
  }
  return nullptr;
}

// ---------------------------------------------------------------- validation

ResolvedParams validate_params(const alula_param_decl* decls, alula_index n,
                               const json& object, const std::string& file,
                               const std::string& pointer, const Constants& constants,
                               Resolver& resolver,
                               const std::vector<std::string>& reserved_keys) {
  const Where where{file, pointer};
  if (n < 0 || (n > 0 && decls == nullptr)) {
    where.fail("the plugin declares an invalid parameter array (" + std::to_string(n) +
               " parameters)");
  }
  if (!object.is_object()) {
    where.fail("expected a JSON object of parameters, got " + describe(object));
  }
  const auto count = static_cast<std::size_t>(n);
  std::vector<std::string> names;
  names.reserve(count);
  for (std::size_t k = 0; k < count; ++k) names.push_back(text_of(decls[k].name));

  for (const auto& [key, value] : object.items()) {
    (void)value;
    if (std::find(reserved_keys.begin(), reserved_keys.end(), key) !=
        reserved_keys.end()) {
      continue;
    }
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      where.child(key).fail("unknown parameter " + quote(key) + "; " +
                            suggest(key, names, "parameter"));
    }
  }

  ResolvedParams result;
  for (std::size_t k = 0; k < count; ++k) {
    const alula_param_decl& d = decls[k];
    const std::string& name = names[k];
    alula_param_value v = blank(d);
    ResolvedParams::Slot slot;
    slot.name = name;
    const auto it = object.find(name);
    if (it != object.end()) {
      v.given = 1;
      convert(d, *it, where.child(name), constants, &resolver, v, slot);
    } else if (d.required != 0) {
      where.fail("missing required parameter " + quote(name) + " (" + describe_decl(d) +
                 ")");
    } else if (d.default_json != nullptr) {
      const json value = json::parse(d.default_json, nullptr, false);
      if (value.is_discarded()) {
        where.fail("plugin declares a malformed default for parameter " + quote(name) +
                   ": " + quote(d.default_json) + " is not JSON");
      }
      try {
        convert(d, value, where.child(name), constants, &resolver, v, slot);
      } catch (const ConfigError& e) {
        where.fail("plugin declares an invalid default " + quote(d.default_json) +
                   " for parameter " + quote(name) + ": " + e.message());
      }
    }
    result.append(v, std::move(slot));
  }
  return result;
}

void check_declarations(const alula_param_decl* decls, alula_index n,
                        const std::string& type_name,
                        const std::vector<std::string>& reserved_keys) {
  const std::string file = "type " + quote(type_name);
  if (n < 0 || (n > 0 && decls == nullptr)) {
    throw ConfigError(file, "/params",
                      "invalid parameter array: " + std::to_string(n) + " parameters" +
                          (decls == nullptr ? " at NULL" : ""));
  }
  std::set<std::string> seen;
  const Constants constants;
  for (alula_index k = 0; k < n; ++k) {
    const alula_param_decl& d = decls[k];
    const Where at{file, "/params/" + std::to_string(k)};
    if (d.name == nullptr) at.fail("parameter name is NULL");
    const std::string name = d.name;
    const std::string called = "parameter " + quote(name);
    if (!is_param_name(name))
      at.fail(called + ": name is not of the form [a-z][a-z0-9_]*");
    if (std::find(reserved_keys.begin(), reserved_keys.end(), name) !=
        reserved_keys.end()) {
      at.fail(called + ": name is reserved for the config (" +
              choices_text(reserved_keys) + ")");
    }
    if (!seen.insert(name).second) at.fail(called + " is declared twice");
    if (d.type < ALULA_PARAM_REAL || d.type > ALULA_PARAM_JSON) {
      at.fail(called + " has unknown type " + std::to_string(d.type));
    }
    if ((d.required != 0 && d.required != 1) ||
        (d.min_exclusive != 0 && d.min_exclusive != 1) ||
        (d.max_exclusive != 0 && d.max_exclusive != 1)) {
      at.fail(called + ": required, min_exclusive and max_exclusive must be 0 or 1");
    }
    if (d.doc != nullptr &&
        std::string_view(d.doc).find('\n') != std::string_view::npos) {
      at.fail(called + ": doc must be one line");
    }
    if (d.type == ALULA_PARAM_ENUM) {
      if (d.choices == nullptr || *d.choices == '\0')
        at.fail(called + ": enum without choices");
      std::set<std::string> unique;
      for (const std::string& choice : split_choices(d.choices)) {
        if (choice.empty()) at.fail(called + ": empty choice in " + quote(d.choices));
        if (!unique.insert(choice).second) {
          at.fail(called + ": choice " + quote(choice) + " is listed twice");
        }
      }
    }
    if (numeric_type(d.type)) {
      if (std::isnan(d.min) || std::isnan(d.max)) at.fail(called + ": min or max is NaN");
      if (d.min > d.max) {
        at.fail(called + ": min " + format_number(d.min) + " is greater than max " +
                format_number(d.max));
      }
      if (d.min == d.max && (d.min_exclusive != 0 || d.max_exclusive != 0)) {
        at.fail(called + ": the range is empty (min = max with an exclusive bound)");
      }
    }
    if (d.length < 0) at.fail(called + ": negative length " + std::to_string(d.length));
    if (d.required == 0 && d.default_json != nullptr) {
      const json value = json::parse(d.default_json, nullptr, false);
      if (value.is_discarded()) {
        at.fail(called + ": plugin declares a malformed default " +
                quote(d.default_json));
      }
      alula_param_value v = blank(d);
      ResolvedParams::Slot slot;
      try {
        convert(d, value, at, constants, nullptr, v, slot);
        if (d.type == ALULA_PARAM_DRIVE) DriveTable(constants).add_inline(value, at);
      } catch (const ConfigError& e) {
        at.fail(called + ": invalid default " + quote(d.default_json) + ": " +
                e.message());
      }
    }
  }
}

}  // namespace alula::config
