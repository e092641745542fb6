// Probes: what an analysis records at its output points, one CSV column per component.
//
// Each probe quantity is one row of a table of traits (probes.cpp): whether it is a
// node quantity (three components, needs "node") or a scalar, whether it sums over
// instances ("instances"), whether it needs a dynamic analysis, which of "about" and
// "frame" it takes, and the function that evaluates it. The config's probe section,
// its validation messages, the schema's list of quantities and the evaluation all read
// that table; a new quantity is one new row.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "alula/kernel/model.hpp"
#include "alula/params.hpp"

namespace alula::kernel {

class ProbeIntegrals;
struct ProbeKind;

struct Probe {
  std::string name;
  const ProbeKind* kind = nullptr;
  alula_index node = -1;
  std::string component;  // x, y, z, norm, all (scalars: norm)
  double scale = 1.0;     // every column is multiplied by it
  // Instances a summed probe adds up (indices into Model::instances); the builder
  // fills the default (every instance; every contribution for a reaction).
  std::vector<std::size_t> instances;
  // Reaction probes: the node whose position is the moment's reference point (-1: the
  // probed node), the node whose frame gives the components (-1: global), and the
  // analysis the residuals are evaluated for (ALULA_ANALYSIS_*).
  alula_index about = -1;
  alula_index frame = -1;
  int analysis = 0;
  // Output-field probes: the instance (index into Model::instances), where the field
  // starts in the instance's output values, its components, and the one selected by
  // "index" (-1: by "component"). Internal-unknown probes: the instance and the
  // unknown's index in it.
  std::size_t instance = 0;
  std::size_t field_offset = 0;
  int field_components = 0;
  int field_index = -1;
  // Dynamics: the columns are the time integrals of the probe's values since t = 0
  // (probe_integrals.hpp).
  bool integral = false;
  // Columns this probe writes (1, 3 or field_components).
  std::size_t width() const;
  const std::string& quantity() const;
};

// What a probe's evaluation sees: the model, the state of the output point, the time
// integrals (work and integral probes; null: the initial state) and the probe's index.
struct ProbeContext {
  const Model& model;
  const State& state;
  const ProbeIntegrals* work;
  std::size_t index;
};

struct ProbeKind {
  std::string name;
  std::string doc;      // one clause for the declaration's doc
  bool node = false;    // a node quantity: 3 components, needs "node"
  bool summed = false;  // sums over instances ("instances" selects them)
  bool dynamic_only = false;
  bool takes_about = false;
  bool takes_frame = false;
  bool contributions_by_default = false;  // default selection: contributions only
  bool output_field = false;  // an instance's declared output field (values below)
  // One internal unknown of one instance ("instance", "index": Probe::instance and
  // Probe::field_index), its value or its rate.
  bool internal_unknown = false;
  // Node quantities: the vector (before scale and component); scalars: the value.
  Eigen::Vector3d (*vector)(const Probe&, const ProbeContext&) = nullptr;
  double (*scalar)(const Probe&, const ProbeContext&) = nullptr;
  // Output fields: every component of the field.
  std::vector<double> (*values)(const Probe&, const ProbeContext&) = nullptr;
};

// The table, in the order the docs list it.
const std::vector<ProbeKind>& probe_kinds();
const ProbeKind* find_probe_kind(std::string_view name);

// The declaration of one probe object (its "quantity" choices from the table).
const ParamSpec& probe_spec();

// Column names of the probes: "<name>" for one component, "<name>_x" ... for "all".
std::vector<std::string> probe_columns(const std::vector<Probe>& probes);
// The columns of one probe at the state (times its scale), its integral not taken:
// what an integral probe integrates.
std::vector<double> probe_columns_at(const Probe& p, const ProbeContext& c);
// Values of the probes at state s, in column order (each times its scale; the integral
// of that for an integral probe); the host services report s while hooks run.
std::vector<double> probe_values(const std::vector<Probe>& probes, const Model& m,
                                 const State& s, const ProbeIntegrals* work = nullptr);

// Power (W) of the instances a probe selects, at state s.
double probe_power(const Probe& p, const Model& m, const State& s);

}  // namespace alula::kernel
