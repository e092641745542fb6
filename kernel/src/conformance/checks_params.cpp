// Parameters: well-formed declarations, the example creates an instance with a sane
// self-description, and invalid variants of the example are refused by name.
#include <cmath>
#include <limits>

#include "alula/config/params.hpp"
#include "checks.hpp"
#include "fixture.hpp"

using nlohmann::json;

namespace alula::kernel::conformance {

Outcome check_declarations(const TypeEntry& e, std::uint64_t) {
  const alula_type_decl& d = *e.decl;
  config::check_declarations(d.params, d.n_params, d.name);
  const json ex = example_params(e);
  return Outcome::pass(std::to_string(d.n_params) + " parameters well formed; example " +
                       std::to_string(ex.size()) + " members");
}

Outcome check_create(const TypeEntry& e, std::uint64_t) {
  // Companions only if available: creation does not need them (a coupling finds its
  // peers at its first hook call).
  Fixture f = make_fixture(e, example_params(e));
  const Instance& inst = *f.inst;
  const alula_instance_info& info = inst.info;
  const alula_index nr = inst.n_rows(), nc = inst.n_cols();
  for (alula_index k = 0; k < info.n_internal; ++k) {
    if (info.internal_class != nullptr &&
        (info.internal_class[k] < ALULA_INTERNAL_DIFFERENTIAL ||
         info.internal_class[k] > ALULA_INTERNAL_MULTIPLIER))
      return Outcome::fail("internal unknown " + std::to_string(k) + " has class " +
                           std::to_string(info.internal_class[k]) +
                           " (expected 1, 2 or 3)");
    if (info.internal_scale != nullptr &&
        !(std::isfinite(info.internal_scale[k]) && info.internal_scale[k] > 0.0))
      return Outcome::fail("internal unknown " + std::to_string(k) + " has scale " +
                           exact(info.internal_scale[k]) + " (expected > 0)");
  }
  for (alula_index k = 0; k < info.n_outputs; ++k) {
    const alula_output_decl& o = info.outputs[k];
    if (o.name == nullptr || o.unit == nullptr || o.n_components <= 0 ||
        (o.location != ALULA_OUTPUT_INSTANCE && o.location != ALULA_OUTPUT_NODE))
      return Outcome::fail("output field " + std::to_string(k) +
                           " is malformed (name, unit, location or components)");
  }
  for (alula_index k = 0; k < std::max<alula_index>(info.n_pattern, 0); ++k) {
    const alula_index r = info.pattern_rows[k], c = info.pattern_cols[k];
    if (r < 0 || r >= nr || c < 0 || c >= nc)
      return Outcome::fail("sparsity pattern entry " + std::to_string(k) + " (" +
                           std::to_string(r) + ", " + std::to_string(c) +
                           ") outside the local range " + std::to_string(nr) + " x " +
                           std::to_string(nc));
  }
  const alula_type_vtable& v = inst.vt();
  const bool any_state =
      v.state_size != nullptr || v.save_state != nullptr || v.load_state != nullptr;
  if (any_state && !has_state_hooks(inst))
    return Outcome::fail(
        "state_size, save_state and load_state must be given together or not at all");
  std::string hooks;
  for (auto [fn, name] : {std::pair<const void*, const char*>{
                              reinterpret_cast<const void*>(v.commit), "commit"},
                          {reinterpret_cast<const void*>(v.save_state), "state"},
                          {reinterpret_cast<const void*>(v.output), "output"},
                          {reinterpret_cast<const void*>(v.energy), "energy"},
                          {reinterpret_cast<const void*>(v.mass), "mass"}})
    if (fn != nullptr) hooks += (hooks.empty() ? "" : ", ") + std::string(name);
  return Outcome::pass(
      std::string(kind_name(inst.kind())) + ", " + std::to_string(info.n_nodes) +
      " nodes, " + std::to_string(info.n_internal) + " internal unknowns, flags " +
      flag_names(inst.flags()) + ", optional hooks: " + (hooks.empty() ? "none" : hooks));
}

namespace {

struct Variant {
  std::string param;  // the parameter the refusal must name
  std::string what;   // "removed", "= -1e-300 (below min 0)"
  json params;
};

// A value of a numeric declaration that lies just outside its bound (side -1: below
// min, +1: above max): the next representable number (REAL) or integer.
double just_outside(const alula_param_decl& d, int side) {
  const double b = side < 0 ? d.min : d.max;
  const bool excl = (side < 0 ? d.min_exclusive : d.max_exclusive) != 0;
  if (d.type == ALULA_PARAM_INTEGER)
    return side < 0 ? (excl ? std::floor(b) : std::ceil(b) - 1.0)
                    : (excl ? std::ceil(b) : std::floor(b) + 1.0);
  if (excl) return b;
  return std::nextafter(b, side < 0 ? -HUGE_VAL : HUGE_VAL);
}

// A valid item for a REAL_ARRAY without example or default.
double inside(const alula_param_decl& d) {
  if (std::isfinite(d.min) && std::isfinite(d.max)) return 0.5 * (d.min + d.max);
  if (std::isfinite(d.min)) return d.min + 1.0;
  if (std::isfinite(d.max)) return d.max - 1.0;
  return 0.0;
}

std::vector<Variant> variants(const alula_type_decl& d, const json& example) {
  std::vector<Variant> out;
  auto with = [&](const std::string& name, json value, std::string what) {
    json p = example;
    p[name] = std::move(value);
    out.push_back({name, std::move(what), std::move(p)});
  };
  for (alula_index i = 0; i < d.n_params; ++i) {
    const alula_param_decl& p = d.params[i];
    const std::string name = p.name;
    if (p.required != 0) {
      json v = example;
      v.erase(name);
      out.push_back({name, "removed (required)", std::move(v)});
    }
    const bool numeric = p.type == ALULA_PARAM_REAL || p.type == ALULA_PARAM_INTEGER ||
                         p.type == ALULA_PARAM_REAL_ARRAY;
    for (int side : {-1, 1}) {
      if (!numeric || !std::isfinite(side < 0 ? p.min : p.max)) continue;
      const double x = just_outside(p, side);
      const std::string what = "= " + exact(x) +
                               (side < 0 ? " (below min " : " (above max ") +
                               exact(side < 0 ? p.min : p.max) + ")";
      if (p.type != ALULA_PARAM_REAL_ARRAY) {
        if (p.type == ALULA_PARAM_INTEGER && std::abs(x) < 9e15)
          with(name, static_cast<std::int64_t>(x), what);
        else
          with(name, x, what);
        continue;
      }
      json arr;
      if (example.contains(name) && example[name].is_array() && !example[name].empty())
        arr = example[name];
      else if (p.default_json != nullptr)
        arr = json::parse(p.default_json, nullptr, false);
      if (!arr.is_array() || arr.empty())
        arr = json(std::vector<double>(
            static_cast<std::size_t>(std::max<alula_index>(p.length, 1)), inside(p)));
      arr[0] = x;
      with(name, arr, "item 0 " + what);
    }
    switch (p.type) {
      case ALULA_PARAM_REAL:
      case ALULA_PARAM_INTEGER:
      case ALULA_PARAM_DRIVE:
        with(name, true, "= true (wrong JSON type)");
        break;
      case ALULA_PARAM_REAL_ARRAY:
        with(name, true, "= true (wrong JSON type)");
        if (p.length > 0)
          with(name,
               json(std::vector<double>(static_cast<std::size_t>(p.length + 1),
                                        inside(p))),
               "with " + std::to_string(p.length + 1) + " items (wrong length)");
        break;
      case ALULA_PARAM_BOOL:
        with(name, "yes", "= \"yes\" (wrong JSON type)");
        break;
      case ALULA_PARAM_STRING:
        with(name, 42, "= 42 (wrong JSON type)");
        break;
      case ALULA_PARAM_ENUM:
        with(name, 42, "= 42 (wrong JSON type)");
        with(name, "no_such_choice", "= \"no_such_choice\" (not a choice)");
        break;
      case ALULA_PARAM_NODE:
        with(name, 42, "= 42 (wrong JSON type)");
        with(name, "no_such_node", "= \"no_such_node\" (unknown node)");
        break;
      case ALULA_PARAM_NODE_LIST:
        with(name, 42, "= 42 (wrong JSON type)");
        with(name, json::array({"no_such_node"}), "= [\"no_such_node\"] (unknown node)");
        break;
      case ALULA_PARAM_INSTANCE:
        with(name, 42, "= 42 (wrong JSON type)");
        break;
      default:  // JSON: any value is valid
        break;
    }
  }
  with("no_such_parameter", 1, "given (not declared)");
  return out;
}

}  // namespace

Outcome check_invalid_parameters(const TypeEntry& e, std::uint64_t) {
  const json example = example_params(e);
  const std::vector<Variant> vs = variants(*e.decl, example);
  std::vector<std::string> accepted, unnamed;
  for (const Variant& v : vs) {
    try {
      Fixture f = make_fixture(e, v.params);
      accepted.push_back("'" + v.param + "' " + v.what);
    } catch (const std::exception& ex) {
      const std::string msg = ex.what();
      if (msg.find(v.param) == std::string::npos)
        unnamed.push_back("'" + v.param + "' " + v.what + ": \"" + msg + "\"");
    }
  }
  if (accepted.empty() && unnamed.empty())
    return Outcome::pass(
               std::to_string(vs.size()) + " of " + std::to_string(vs.size()) +
               " invalid variants refused, each naming its parameter (limit: " + "all)")
        .with(0, 0);
  std::string d = std::to_string(accepted.size() + unnamed.size()) + " of " +
                  std::to_string(vs.size()) + " invalid variants not refused by name";
  if (!accepted.empty()) {
    d += "; accepted:";
    for (const auto& a : accepted) d += " " + a + ";";
  }
  if (!unnamed.empty()) {
    d += " refused without naming the parameter:";
    for (const auto& u : unnamed) d += " " + u + ";";
  }
  d.pop_back();
  return Outcome::fail(d).with(static_cast<double>(accepted.size() + unnamed.size()), 0);
}

}  // namespace alula::kernel::conformance
