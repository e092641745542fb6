#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "alula/config/error.hpp"
#include "alula/config/names.hpp"
#include "alula/config/params.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/conformance.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/loader.hpp"
#include "alula/rotation.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace alula::kernel {

std::unique_ptr<Model> conformance_model() {
  auto m = std::make_unique<Model>();
  m->file = "<conformance>";
  // Fixed generic positions and orientations (no symmetry a bug could hide behind).
  for (int i = 0; i < 8; ++i) {
    NodeRecord n;
    n.label = "n" + std::to_string(i);
    n.pointer = "/nodes/" + std::to_string(i);
    n.x0 = Eigen::Vector3d(0.37 * i + 0.11 * (i % 3), 0.23 * ((i * 5) % 7) - 0.4,
                           0.05 * i * i - 0.2 * (i % 2));
    n.R0 = so3::exp(Eigen::Vector3d(0.3 * std::sin(1.0 + i), 0.2 * std::cos(2.0 * i),
                                    0.25 * std::sin(0.5 * i)));
    m->node_ids[n.label] = i;
    m->nodes.push_back(n);
  }
  m->reset_state_to_reference();
  return m;
}

namespace {

struct Report {
  std::ostream& out;
  int passed = 0, failed = 0;
  void line(bool ok, const std::string& type, const std::string& check,
            const std::string& detail) {
    (ok ? passed : failed)++;
    out << (ok ? "PASS  " : "FAIL  ") << type << "  " << check;
    if (!detail.empty()) out << "  " << detail;
    out << "\n";
  }
};

void check_type(const TypeEntry& e, Report& rep) {
  const alula_type_decl& d = *e.decl;
  const std::string type = d.name;
  try {
    config::check_declarations(d.params, d.n_params, type);
    rep.line(true, type, "declarations", std::to_string(d.n_params) + " parameters");
  } catch (const std::exception& ex) {
    rep.line(false, type, "declarations", ex.what());
    return;
  }
  if (d.example_json == nullptr) {
    rep.line(false, type, "example", "the type declares no example parameters");
    return;
  }
  json example;
  try {
    example = json::parse(d.example_json);
  } catch (const std::exception& ex) {
    rep.line(false, type, "example", std::string("example is not JSON: ") + ex.what());
    return;
  }
  auto m = conformance_model();
  try {
    Instance& inst = add_instance(*m, e, example, "/example", "conformance", "example");
    rep.line(true, type, "example parameters validate and create",
             std::to_string(inst.info.n_nodes) + " nodes, " +
                 std::to_string(inst.info.n_internal) + " internal unknowns");
    if (d.kind == ALULA_KIND_CONTRIBUTION || d.kind == ALULA_KIND_CONSTRAINT) {
      const InstanceEvalInput in = gather(inst, *m);
      Eigen::VectorXd f;
      Eigen::MatrixXd J;
      instance_residual(inst, in.eval(0.0, 1.0, ALULA_ANALYSIS_CHECK, 0), f);
      instance_jacobian(inst, in.eval(0.0, 1.0, ALULA_ANALYSIS_CHECK, 0), 1.0, 0.0, J);
      const bool finite = f.allFinite() && J.allFinite();
      rep.line(finite, type, "residual and Jacobian callable at the reference",
               finite ? "finite" : "not finite");
    }
  } catch (const std::exception& ex) {
    rep.line(false, type, "example parameters validate and create", ex.what());
  }
}

}  // namespace

int run_conformance(const std::vector<std::string>& targets, std::ostream& out) {
  Report rep{out};
  Loader loader;
  Registry registry;
  std::vector<const TypeEntry*> todo;
  auto add_plugin_types = [&](const LoadedPlugin& p) {
    registry.add(p);
    for (alula_index i = 0; i < p.manifest->n_types; ++i)
      todo.push_back(registry.find(p.manifest->types[i].name));
  };
  if (targets.empty()) {
    for (const auto& problem : loader.load_search_path())
      rep.line(false, "-", "load", problem);
    for (const auto& p : loader.plugins()) add_plugin_types(*p);
  }
  for (const auto& t : targets) {
    const bool is_file = t.find('/') != std::string::npos ||
                         (t.size() > 3 && t.substr(t.size() - 3) == ".so");
    if (is_file) {
      try {
        const LoadedPlugin& p = loader.load(resolve_plugin(t, fs::current_path()));
        rep.line(true, p.manifest->plugin_name, "manifest",
                 "ABI " + std::to_string(p.manifest->abi_major) + "." +
                     std::to_string(p.manifest->abi_minor) + ", " +
                     std::to_string(p.manifest->n_types) + " types, " + p.path);
        add_plugin_types(p);
      } catch (const std::exception& ex) {
        rep.line(false, t, "manifest", ex.what());
      }
      continue;
    }
    if (registry.find(t) == nullptr) {
      loader.load_search_path();
      for (const auto& p : loader.plugins()) registry.add(*p);
    }
    const TypeEntry* e = registry.find(t);
    if (e == nullptr) {
      rep.line(false, t, "lookup",
               "unknown type; " + config::suggest(t, registry.names(), "type"));
      continue;
    }
    todo.push_back(e);
  }
  for (const TypeEntry* e : todo) check_type(*e, rep);
  out << rep.passed << " passed, " << rep.failed << " failed\n";
  return rep.failed == 0 && rep.passed > 0 ? 0 : 1;
}

}  // namespace alula::kernel
