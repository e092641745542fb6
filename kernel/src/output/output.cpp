#include "alula/kernel/output.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/work_integrals.hpp"
#include "alula/rotation.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {

void prepare_output_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw KernelError("output directory " + dir.string() +
                      " cannot be created: " + ec.message());
  const fs::path probe = dir / ".alula_write_test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr)
    throw KernelError("output directory " + dir.string() +
                      " cannot be written: " + std::strerror(errno));
  std::fclose(f);
  fs::remove(probe, ec);
}

void write_summary(const fs::path& dir, const nlohmann::json& summary) {
  const fs::path tmp = dir / "summary.json.tmp";
  {
    std::ofstream o(tmp);
    if (!o) throw KernelError("cannot write " + tmp.string());
    o << summary.dump(2) << "\n";
  }
  std::error_code ec;
  fs::rename(tmp, dir / "summary.json", ec);
  if (ec)
    throw KernelError("cannot write " + (dir / "summary.json").string() + ": " +
                      ec.message());
}

std::vector<std::string> probe_columns(const std::vector<Probe>& probes) {
  std::vector<std::string> c;
  for (const auto& p : probes) {
    if (p.component == "all") {
      for (const char* s : {"_x", "_y", "_z"}) c.push_back(p.name + s);
    } else {
      c.push_back(p.name);
    }
  }
  return c;
}

namespace {

// The force (rows 0..2) or moment (rows 3..5) the node transmits to the selected
// instances: the sum of their node rows at the node (alula/abi.h: a row holds what the
// instance subtracts from the node's balance, so the node applies the row to it). At a
// supported node with every contribution selected, the balance of the node makes this
// the reaction of its constraints, read from the elements' forces rather than from the
// multipliers. The moment is referred to the node `about` by M + (x - x_about) x F.
Eigen::Vector3d probe_reaction(const Probe& p, const Model& m) {
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  Eigen::VectorXd f;
  for (std::size_t k : p.instances) {
    const Instance& inst = *m.instances[k];
    const alula_index* nodes = inst.info.nodes;
    for (alula_index n = 0; n < inst.info.n_nodes; ++n) {
      if (nodes[n] != p.node) continue;
      const InstanceEvalInput in = gather(inst, m);
      instance_residual(inst, in.eval(m.time, m.lambda, p.analysis, 0), f);
      F += f.segment<3>(6 * n);
      M += f.segment<3>(6 * n + 3);
      break;
    }
  }
  const auto x_of = [&](alula_index n) {
    return Eigen::Map<const Eigen::Vector3d>(m.state[static_cast<std::size_t>(n)].x);
  };
  Eigen::Vector3d v = F;
  if (p.quantity == "reaction_moment") {
    v = M;
    if (p.about >= 0) v += (x_of(p.node) - x_of(p.about)).cross(F);
  }
  if (p.frame < 0) return v;
  const Eigen::Map<const Eigen::Matrix3d> R(m.state[static_cast<std::size_t>(p.frame)].R);
  return R.transpose() * v;
}

Eigen::Vector3d probe_vector(const Probe& p, const Model& m) {
  if (p.quantity == "reaction_force" || p.quantity == "reaction_moment")
    return probe_reaction(p, m);
  const alula_node_state& s = m.state[static_cast<std::size_t>(p.node)];
  const NodeRecord& n = m.nodes[static_cast<std::size_t>(p.node)];
  const Eigen::Map<const Eigen::Vector3d> x(s.x), v(s.v), w(s.w);
  const Eigen::Map<const Eigen::Matrix3d> R(s.R);
  if (p.quantity == "position") return x;
  if (p.quantity == "displacement") return x - n.x0;
  if (p.quantity == "rotation_vector")
    return so3::log(Eigen::Matrix3d(R * n.R0.transpose()));
  if (p.quantity == "velocity") return v;
  if (p.quantity == "angular_velocity") return w;
  throw KernelError("internal: unknown probe quantity " + p.quantity);
}

}  // namespace

bool is_scalar_quantity(const std::string& q) {
  return q == "kinetic_energy" || q == "potential_energy" || q == "total_energy" ||
         q == "constraint_violation" || q == "time" || q == "power" || q == "work";
}

namespace {

// Kinetic and potential energy of the instances a probe selects.
std::pair<double, double> probe_energies(const Probe& p, const Model& m) {
  double kinetic = 0.0, potential = 0.0;
  const auto add = [&](const Instance& inst) {
    if (inst.vt().energy == nullptr) return;
    const InstanceEvalInput in = gather(inst, m);
    const alula_eval ev = in.eval(m.time, m.lambda, ALULA_ANALYSIS_CHECK, 0);
    double k = 0.0, u = 0.0;
    alula_message msg{};
    if (inst.vt().energy(inst.self, &ev, &k, &u, &msg) != ALULA_OK)
      throw KernelError(inst.describe() + ": energy failed: " + msg.text);
    kinetic += k;
    potential += u;
  };
  for (std::size_t k : p.instances) add(*m.instances[k]);
  return {kinetic, potential};
}

}  // namespace

double probe_scalar(const Probe& p, const Model& m) {
  if (p.quantity == "constraint_violation") {
    double worst = 0.0;
    Eigen::VectorXd f;
    for (const auto& inst : m.instances) {
      if (inst->kind() != ALULA_KIND_CONSTRAINT) continue;
      const InstanceEvalInput in = gather(*inst, m);
      instance_residual(*inst, in.eval(m.time, m.lambda, ALULA_ANALYSIS_CHECK, 0), f);
      worst = std::max(worst, f.tail(inst->info.n_internal).cwiseAbs().maxCoeff());
    }
    return worst;
  }
  if (p.quantity == "time") return m.time;
  if (p.quantity == "power") return probe_power(p, m);
  const auto [kinetic, potential] = probe_energies(p, m);
  if (p.quantity == "kinetic_energy") return kinetic;
  if (p.quantity == "potential_energy") return potential;
  return kinetic + potential;
}

std::vector<double> probe_values(const std::vector<Probe>& probes, const Model& m,
                                 const WorkIntegrals* work) {
  std::vector<double> out;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const Probe& p = probes[k];
    if (p.quantity == "work") {
      out.push_back(p.scale * (work != nullptr ? work->value(k, m) : 0.0));
      continue;
    }
    if (is_scalar_quantity(p.quantity)) {
      out.push_back(p.scale * probe_scalar(p, m));
      continue;
    }
    const Eigen::Vector3d v = p.scale * probe_vector(p, m);
    if (p.component == "all") {
      out.insert(out.end(), {v[0], v[1], v[2]});
    } else if (p.component == "norm") {
      out.push_back(v.norm());
    } else {
      out.push_back(v[p.component[0] - 'x']);
    }
  }
  return out;
}

ProbeWriter::ProbeWriter(const fs::path& file, const std::string& abscissa,
                         const std::vector<Probe>& probes)
    : out_(file), probes_(&probes) {
  if (!out_) throw KernelError("cannot write " + file.string());
  out_ << abscissa;
  for (const auto& c : probe_columns(probes)) out_ << "," << c;
  out_ << "\n";
  out_ << std::setprecision(12);
}

void ProbeWriter::row(double abscissa, const Model& m, const WorkIntegrals* work) {
  out_ << abscissa;
  for (double v : probe_values(*probes_, m, work)) out_ << "," << v;
  out_ << "\n";
  ++rows_;
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream o;
  o << std::hex << std::setw(16) << std::setfill('0') << h;
  return o.str();
}

}  // namespace alula::kernel
