// One instance of the type under test on the conformance model, made from the type's
// example parameters, and its hooks called at a Probe. A hook is called inside a
// Binding: the probe's node states placed in a State of the model (the other nodes at
// the reference) and bound, so the host's node_state, time and load_parameter report
// the state the instance is evaluated at.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/kernel/registry.hpp"
#include "states.hpp"

namespace alula::kernel::conformance {

// The plugins of companion instances (an aero_coupling's model and mapper), loaded from
// the search path in a registry of their own and kept alive with the fixture.
struct Companions;

// A companion a fixture needs is not on the search path: the check is a SKIP, with this
// message as the reason.
class CompanionUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Fixture {
  std::shared_ptr<Companions> companions;  // declared first: destroyed after the model
  std::unique_ptr<Model> model;
  Instance* inst = nullptr;
  Instance* aero_model = nullptr;  // a coupling fixture's aerodynamic model
};

// The example parameter object of a type; KernelError if it has none or it is not a
// JSON object. For the type under test, merged with the override (below).
nlohmann::json example_params(const TypeEntry& e);

// `alula conformance --params JSON`: the object merged (RFC 7386 merge patch) over the
// example of the type under test, so a variant of its parameters is checked. The
// child sets it before its check; KernelError if the text is not a JSON object.
nlohmann::json parse_params_override(const std::string& text);
void set_params_override(const std::string& type_name, const nlohmann::json& patch);

// A fresh conformance model with one instance ("example") made from params; any
// refusal propagates (config::ConfigError from validation or create). Companions (see
// below) are added when they are on the search path.
Fixture make_fixture(const TypeEntry& e, const nlohmann::json& params);
// From the example; a missing companion throws CompanionUnavailable (the check SKIPs).
Fixture make_fixture(const TypeEntry& e);

// A contribution declaring INSTANCE parameters `model` and `mapper` (aero_coupling's
// interface) gets companions under the labels its parameters give: an aerodynamic
// model (linear_aero from the test plugins, else uvlm, from the search path) and a
// rigid_attachment mapper; make_fixture adds them before the instance.
bool needs_coupling_companions(const TypeEntry& e);
// aero_coupling (from the search path) on nodes n0, n1, n2 with a rigid_attachment
// mapper, carrying an instance of the aerodynamic model type under test made from its
// example: inst is the coupling, aero_model the model.
Fixture make_coupling_fixture(const TypeEntry& aero_model_type);

bool has_equations(const Instance& inst);  // contribution or constraint
bool has_state_hooks(const Instance& inst);
std::string flag_names(uint32_t flags);  // "RIGID_INVARIANT|BALANCED", "none"

// The evaluation of inst at p, and the state the host services report meanwhile.
class Binding {
 public:
  Binding(const Instance& inst, const Probe& p);
  const alula_eval& eval() const { return ev_; }

 private:
  State state_;
  alula_eval ev_{};
  EvaluationScope scope_;
};

Eigen::VectorXd residual(Instance& inst, const Probe& p);
Eigen::MatrixXd jacobian(Instance& inst, const Probe& p, double alpha, double beta);

// The optional hooks; each throws HookError naming the hook on a non-OK status.
std::vector<double> output(Instance& inst, const Probe& p);  // declared fields
std::vector<double> energy(Instance& inst, const Probe& p);  // kinetic, potential
std::vector<double> mass(Instance& inst, const Probe& p);    // 1 + 3 + 9 values
void commit(Instance& inst, const Probe& p);
std::vector<std::byte> save(Instance& inst);
void load(Instance& inst, const std::vector<std::byte>& bytes);

// Throws HookError "<instance>: <hook> returned fatal: <message>" unless s is OK.
void check_status(const Instance& inst, alula_status s, const alula_message& msg,
                  const char* hook);

// Local row and column names: "node 1 force y", "node 0 rotation x", "internal 2".
// rate: the column of d/dy' (velocity columns are accelerations there).
std::string row_name(const Instance& inst, alula_index r);
std::string col_name(const Instance& inst, alula_index c, bool rate);
// The 3-row / 3-column block an entry lies in: "node 1 moment", "node 0 rotation",
// "internal" (all internal rows, or all internal columns, form one block).
std::string row_block(const Instance& inst, alula_index r);
std::string col_block(const Instance& inst, alula_index c, bool rate);
int row_block_index(const Instance& inst, alula_index r);
int col_block_index(const Instance& inst, alula_index c);

}  // namespace alula::kernel::conformance
