#include "fixture.hpp"

#include <filesystem>
#include <optional>

#include "alula/kernel/builder.hpp"
#include "alula/kernel/conformance.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/kernel/registry.hpp"

namespace alula::kernel::conformance {

namespace {
struct ParamsOverride {
  std::string type;
  nlohmann::json patch;
};
ParamsOverride& params_override() {
  static ParamsOverride o;
  return o;
}
}  // namespace

nlohmann::json parse_params_override(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& ex) {
    throw KernelError("--params '" + text + "' is not JSON: " + ex.what());
  }
  if (!j.is_object())
    throw KernelError("--params '" + text + "': expected a JSON object of parameters");
  return j;
}

void set_params_override(const std::string& type_name, const nlohmann::json& patch) {
  params_override() = {type_name, patch};
}

nlohmann::json example_params(const TypeEntry& e) {
  const alula_type_decl& d = *e.decl;
  if (d.example_json == nullptr)
    throw KernelError("the type declares no example parameters");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(d.example_json);
  } catch (const std::exception& ex) {
    throw KernelError(std::string("the example parameters are not JSON: ") + ex.what());
  }
  if (!j.is_object())
    throw KernelError("the example parameters are not a JSON object: " +
                      std::string(d.example_json));
  const ParamsOverride& o = params_override();
  if (!o.type.empty() && o.type == d.name) j.merge_patch(o.patch);
  return j;
}

struct Companions {
  Loader loader;
  Registry registry;
};

namespace {

// A companion type from a plugin file on the search path (libalula_<plugin>.so).
const TypeEntry* companion_type(Companions& c, const std::string& plugin,
                                const std::string& type) {
  try {
    c.registry.add(
        c.loader.load(resolve_plugin(plugin, std::filesystem::current_path())));
  } catch (const KernelError&) {
    return nullptr;
  }
  return c.registry.find(type);
}

const TypeEntry& required_companion(Companions& c, const std::string& plugin,
                                    const std::string& type, const std::string& why) {
  const TypeEntry* t = companion_type(c, plugin, type);
  if (t == nullptr)
    throw CompanionUnavailable("companion type '" + type + "' (libalula_" + plugin +
                               ".so) not on the plugin search path; " + why);
  return *t;
}

// The label a parameter gives, if it is a string.
std::optional<std::string> label_param(const nlohmann::json& params, const char* name) {
  const auto it = params.find(name);
  if (it == params.end() || !it->is_string()) return std::nullopt;
  return it->get<std::string>();
}

Instance& add_companion(Fixture& f, const TypeEntry& t, const std::string& label,
                        const char* section) {
  return add_instance(*f.model, t, example_params(t), "/companions/" + label, section,
                      label);
}

}  // namespace

bool needs_coupling_companions(const TypeEntry& e) {
  const alula_type_decl& d = *e.decl;
  if (d.kind != ALULA_KIND_CONTRIBUTION) return false;
  bool model = false, mapper = false;
  for (alula_index i = 0; i < d.n_params; ++i) {
    if (d.params[i].type != ALULA_PARAM_INSTANCE) continue;
    model = model || std::string(d.params[i].name) == "model";
    mapper = mapper || std::string(d.params[i].name) == "mapper";
  }
  return model && mapper;
}

namespace {

Fixture make_fixture(const TypeEntry& e, const nlohmann::json& params, bool required) {
  Fixture f;
  f.model = conformance_model();
  if (needs_coupling_companions(e)) {
    f.companions = std::make_shared<Companions>();
    const TypeEntry* aero =
        companion_type(*f.companions, "test_linear_aero", "linear_aero");
    if (aero == nullptr) aero = companion_type(*f.companions, "uvlm", "uvlm");
    const TypeEntry* map =
        companion_type(*f.companions, "rigid_attachment", "rigid_attachment");
    const auto model_label = label_param(params, "model");
    const auto mapper_label = label_param(params, "mapper");
    if (required && aero == nullptr)
      throw CompanionUnavailable(
          "no aerodynamic model to couple: neither linear_aero "
          "(libalula_test_linear_aero.so, "
          "the test plugins) nor uvlm is on the plugin search path (ALULA_PLUGIN_PATH)");
    if (required && map == nullptr)
      throw CompanionUnavailable(
          "the coupling's mapper rigid_attachment (libalula_rigid_attachment.so) is not "
          "on "
          "the plugin search path");
    // Without a companion, or with a variant whose label is invalid (the validator
    // refuses it), the instance is made alone.
    if (aero != nullptr && map != nullptr && model_label && mapper_label) {
      f.aero_model = &add_companion(f, *aero, *model_label, "aerodynamics");
      add_companion(f, *map, *mapper_label, "mappers");
    }
  }
  f.inst = &add_instance(*f.model, e, params, "/example", "conformance", "example");
  return f;
}

}  // namespace

Fixture make_fixture(const TypeEntry& e, const nlohmann::json& params) {
  return make_fixture(e, params, false);
}

Fixture make_fixture(const TypeEntry& e) {
  return make_fixture(e, example_params(e), true);
}

Fixture make_coupling_fixture(const TypeEntry& aero_model_type) {
  Fixture f;
  f.model = conformance_model();
  f.companions = std::make_shared<Companions>();
  const std::string why = "the aero_coupling check carries the model on nodes with it";
  const TypeEntry& coupling =
      required_companion(*f.companions, "aero_coupling", "aero_coupling", why);
  const TypeEntry& map =
      required_companion(*f.companions, "rigid_attachment", "rigid_attachment", why);
  f.aero_model = &add_instance(*f.model, aero_model_type, example_params(aero_model_type),
                               "/example", "aerodynamics", "example");
  add_companion(f, map, "map", "mappers");
  const nlohmann::json params = {{"model", "example"},
                                 {"mapper", "map"},
                                 {"nodes", {"n0", "n1", "n2"}},
                                 {"offsets", "triad"}};
  f.inst =
      &add_instance(*f.model, coupling, params, "/coupling", "contributions", "coupling");
  return f;
}

bool has_equations(const Instance& inst) {
  return inst.kind() == ALULA_KIND_CONTRIBUTION || inst.kind() == ALULA_KIND_CONSTRAINT;
}

bool has_state_hooks(const Instance& inst) {
  const alula_type_vtable& v = inst.vt();
  return v.state_size != nullptr && v.save_state != nullptr && v.load_state != nullptr;
}

std::string flag_names(uint32_t flags) {
  std::string s;
  auto add = [&](uint32_t f, const char* name) {
    if ((flags & f) == 0) return;
    if (!s.empty()) s += "|";
    s += name;
  };
  add(ALULA_FLAG_APPROXIMATE_JACOBIAN, "APPROXIMATE_JACOBIAN");
  add(ALULA_FLAG_RIGID_INVARIANT, "RIGID_INVARIANT");
  add(ALULA_FLAG_OBJECTIVE, "OBJECTIVE");
  add(ALULA_FLAG_BALANCED, "BALANCED");
  add(ALULA_FLAG_CONTINUUM, "CONTINUUM");
  add(ALULA_FLAG_CONCURRENT, "CONCURRENT");
  return s.empty() ? "none" : s;
}

namespace {

State state_at(const Instance& inst, const Probe& p) {
  State s = inst.model->reference_state();
  for (alula_index k = 0; k < inst.info.n_nodes; ++k)
    s.nodes[static_cast<std::size_t>(inst.info.nodes[k])] =
        p.nodes[static_cast<std::size_t>(k)];
  const auto ni = static_cast<std::size_t>(inst.info.n_internal);
  for (std::size_t k = 0; k < ni && k < p.q.size(); ++k) {
    s.q_of(inst)[k] = p.q[k];
    s.q_dot_of(inst)[k] = k < p.q_dot.size() ? p.q_dot[k] : 0.0;
  }
  s.t = p.t;
  s.lambda = 1.0;
  return s;
}

}  // namespace

Binding::Binding(const Instance& inst, const Probe& p)
    : state_(state_at(inst, p)), scope_(*inst.model, state_) {
  ev_.t = p.t;
  ev_.lambda = 1.0;
  ev_.analysis = ALULA_ANALYSIS_DYNAMIC;
  ev_.level = inst.kind() == ALULA_KIND_CONSTRAINT ? p.level : 0;
  ev_.n_nodes = static_cast<alula_index>(p.nodes.size());
  ev_.nodes = p.nodes.data();
  ev_.n_internal = static_cast<alula_index>(p.q.size());
  ev_.q = p.q.empty() ? nullptr : p.q.data();
  ev_.q_dot = p.q_dot.empty() ? nullptr : p.q_dot.data();
}

Eigen::VectorXd residual(Instance& inst, const Probe& p) {
  Eigen::VectorXd f;
  const Binding b(inst, p);
  instance_residual(inst, b.eval(), f);
  return f;
}

Eigen::MatrixXd jacobian(Instance& inst, const Probe& p, double alpha, double beta) {
  Eigen::MatrixXd J;
  const Binding b(inst, p);
  instance_jacobian(inst, b.eval(), alpha, beta, J);
  return J;
}

void check_status(const Instance& inst, alula_status s, const alula_message& msg,
                  const char* hook) {
  check_hook(inst, s, msg, hook);
}

std::vector<double> output(Instance& inst, const Probe& p) {
  if (inst.vt().output == nullptr) return {};
  std::size_t n = 0;
  for (alula_index k = 0; k < inst.info.n_outputs; ++k) {
    const alula_output_decl& o = inst.info.outputs[k];
    n += static_cast<std::size_t>(o.n_components) *
         (o.location == ALULA_OUTPUT_NODE ? static_cast<std::size_t>(inst.info.n_nodes)
                                          : 1u);
  }
  std::vector<double> v(n, 0.0);
  alula_message msg{};
  const Binding b(inst, p);
  const alula_eval& e = b.eval();
  check_status(inst, inst.vt().output(inst.self, &e, v.data(), &msg), msg, "output");
  return v;
}

std::vector<double> energy(Instance& inst, const Probe& p) {
  if (inst.vt().energy == nullptr) return {};
  std::vector<double> v(2, 0.0);
  alula_message msg{};
  const Binding b(inst, p);
  const alula_eval& e = b.eval();
  check_status(inst, inst.vt().energy(inst.self, &e, &v[0], &v[1], &msg), msg, "energy");
  return v;
}

std::vector<double> mass(Instance& inst, const Probe& p) {
  if (inst.vt().mass == nullptr) return {};
  std::vector<double> v(13, 0.0);
  alula_message msg{};
  const Binding b(inst, p);
  const alula_eval& e = b.eval();
  check_status(inst, inst.vt().mass(inst.self, &e, &v[0], &v[1], &v[4], &msg), msg,
               "mass");
  return v;
}

void commit(Instance& inst, const Probe& p) {
  if (inst.vt().commit == nullptr) return;
  alula_message msg{};
  const Binding b(inst, p);
  const alula_eval& e = b.eval();
  check_status(inst, inst.vt().commit(inst.self, &e, &msg), msg, "commit");
}

std::vector<std::byte> save(Instance& inst) {
  alula_message msg{};
  alula_index n = 0;
  check_status(inst, inst.vt().state_size(inst.self, &n, &msg), msg, "state_size");
  if (n < 0)
    throw HookError(ALULA_FATAL, inst, "state_size",
                    "state_size returned " + std::to_string(n) + " bytes");
  std::vector<std::byte> b(static_cast<std::size_t>(n));
  check_status(inst, inst.vt().save_state(inst.self, b.data(), n, &msg), msg,
               "save_state");
  return b;
}

void load(Instance& inst, const std::vector<std::byte>& bytes) {
  alula_message msg{};
  check_status(inst,
               inst.vt().load_state(inst.self, bytes.data(),
                                    static_cast<alula_index>(bytes.size()), &msg),
               msg, "load_state");
}

namespace {
const char* const kXyz[] = {"x", "y", "z"};
const char* const kRowKinds[] = {"force", "moment"};
const char* const kColKinds[] = {"position", "rotation", "velocity", "angular velocity"};
const char* const kRateKinds[] = {"position", "rotation", "acceleration",
                                  "angular acceleration"};
}  // namespace

std::string row_block(const Instance& inst, alula_index r) {
  if (r >= 6 * inst.info.n_nodes) return "internal";
  return "node " + std::to_string(r / 6) + " " + kRowKinds[(r % 6) / 3];
}

std::string row_name(const Instance& inst, alula_index r) {
  if (r >= 6 * inst.info.n_nodes)
    return "internal " + std::to_string(r - 6 * inst.info.n_nodes);
  return row_block(inst, r) + " " + kXyz[r % 3];
}

std::string col_block(const Instance& inst, alula_index c, bool rate) {
  if (c >= 12 * inst.info.n_nodes) return rate ? "internal q_dot" : "internal q";
  return "node " + std::to_string(c / 12) + " " +
         (rate ? kRateKinds : kColKinds)[(c % 12) / 3];
}

std::string col_name(const Instance& inst, alula_index c, bool rate) {
  if (c >= 12 * inst.info.n_nodes)
    return std::string(rate ? "q_dot " : "q ") +
           std::to_string(c - 12 * inst.info.n_nodes);
  return col_block(inst, c, rate) + " " + kXyz[c % 3];
}

int row_block_index(const Instance& inst, alula_index r) {
  return static_cast<int>(std::min<alula_index>(r, 6 * inst.info.n_nodes) / 3);
}

int col_block_index(const Instance& inst, alula_index c) {
  return static_cast<int>(std::min<alula_index>(c, 12 * inst.info.n_nodes) / 3);
}

}  // namespace alula::kernel::conformance
