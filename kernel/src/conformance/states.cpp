#include "states.hpp"

#include <cmath>
#include <numbers>

#include "alula/kernel/conformance.hpp"
#include "alula/rotation.hpp"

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
  return m;
}

namespace conformance {

// xoshiro256** seeded through splitmix64.
Rng::Rng(std::uint64_t seed) {
  for (auto& s : s_) {
    seed += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    s = z ^ (z >> 31);
  }
}

std::uint64_t Rng::next() {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform(double lo, double hi) {
  const double u = static_cast<double>(next() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

Eigen::Vector3d Rng::vector(double h) {
  const double a = uniform(-h, h), b = uniform(-h, h), c = uniform(-h, h);
  return {a, b, c};
}

Eigen::Vector3d Rng::unit() {
  for (;;) {
    const Eigen::Vector3d v = vector(1.0);
    const double n = v.norm();
    if (n > 0.1 && n <= 1.0) return v / n;
  }
}

Probe reference_probe(const Instance& inst) {
  const Model& m = *inst.model;
  Probe p;
  for (alula_index k = 0; k < inst.info.n_nodes; ++k) {
    const NodeRecord& n = m.nodes[static_cast<std::size_t>(inst.info.nodes[k])];
    alula_node_state s{};
    vec(s.x) = n.x0;
    mat(s.R) = n.R0;
    p.nodes.push_back(s);
  }
  p.q.assign(static_cast<std::size_t>(inst.info.n_internal), 0.0);
  p.q_dot.assign(p.q.size(), 0.0);
  return p;
}

Probe random_probe(const Instance& inst, std::uint64_t seed, int index) {
  const Model& m = *inst.model;
  const std::uint64_t base =
      seed * 1000003ull + static_cast<std::uint64_t>(index) * 7919ull;
  Probe p;
  // A continuum element (ALULA_FLAG_CONTINUUM) gets one common rotation beyond pi
  // about its centroid and, per node, relative rotations up to 0.6 rad and position
  // perturbations: curved, stretched and twisted, as in a deformed mesh. Any other
  // type gets independent rotations beyond pi at every node.
  const bool continuum = (inst.flags() & ALULA_FLAG_CONTINUUM) != 0;
  Rng common(base * 131ull + 7717ull);
  const double common_angle = common.uniform(1.1, 1.9) * std::numbers::pi;
  const Eigen::Matrix3d Q = so3::exp(Eigen::Vector3d(common_angle * common.unit()));
  const Eigen::Vector3d shift = common.vector(1.0);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (alula_index k = 0; k < inst.info.n_nodes; ++k)
    centroid += m.nodes[static_cast<std::size_t>(inst.info.nodes[k])].x0;
  if (inst.info.n_nodes > 0) centroid /= static_cast<double>(inst.info.n_nodes);
  for (alula_index k = 0; k < inst.info.n_nodes; ++k) {
    const auto id = static_cast<std::size_t>(inst.info.nodes[k]);
    const NodeRecord& n = m.nodes[id];
    Rng r(base * 131ull + id);
    alula_node_state s{};
    if (continuum) {
      vec(s.x) = centroid + shift + Q * (n.x0 - centroid + r.vector(0.05));
      const double angle = r.uniform(0.1, 0.6);
      mat(s.R) = Q * so3::exp(Eigen::Vector3d(angle * r.unit())) * n.R0;
    } else {
      vec(s.x) = n.x0 + r.vector(0.05);
      const double angle = r.uniform(1.1, 1.9) * std::numbers::pi;
      mat(s.R) = so3::exp(Eigen::Vector3d(angle * r.unit())) * n.R0;
    }
    vec(s.v) = r.vector(1.0);
    vec(s.w) = r.vector(1.0);
    vec(s.a) = r.vector(1.0);
    vec(s.w_dot) = r.vector(1.0);
    p.nodes.push_back(s);
  }
  Rng r(base * 131ull + 977ull);
  const auto ni = static_cast<std::size_t>(inst.info.n_internal);
  p.q.resize(ni);
  p.q_dot.resize(ni);
  for (std::size_t k = 0; k < ni; ++k) {
    const double scale =
        inst.info.internal_scale != nullptr ? inst.info.internal_scale[k] : 1.0;
    p.q[k] = scale * r.uniform(-1.0, 1.0);
    p.q_dot[k] = scale * r.uniform(-1.0, 1.0);
  }
  return p;
}

Probe moved_rigidly(const Probe& p, const Eigen::Matrix3d& Q, const Eigen::Vector3d& c) {
  Probe out = p;
  for (auto& s : out.nodes) {
    vec(s.x) = Q * vec(s.x) + c;
    mat(s.R) = Q * mat(s.R);
    vec(s.v) = Q * vec(s.v);
    vec(s.w) = Q * vec(s.w);
    vec(s.a) = Q * vec(s.a);
    vec(s.w_dot) = Q * vec(s.w_dot);
  }
  return out;
}

Eigen::Matrix3d generic_rotation(double angle) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.43, -0.71, 0.56).normalized();
  return so3::exp(Eigen::Vector3d(angle * n));
}

std::vector<RigidMotion> rigid_motions(std::uint64_t seed) {
  std::vector<RigidMotion> m;
  m.push_back({generic_rotation(2.5), Eigen::Vector3d(0.3, -1.2, 0.7), 2.5});
  Rng r(seed * 104729ull + 17ull);
  for (int k = 1; k < kRandomStates; ++k) {
    const double angle = r.uniform(1.1, 1.9) * std::numbers::pi;
    const Eigen::Vector3d axis = r.unit();
    m.push_back({so3::exp(Eigen::Vector3d(angle * axis)), r.vector(1.0), angle});
  }
  return m;
}

Probe at_rest(Probe p) {
  for (auto& s : p.nodes) {
    vec(s.v).setZero();
    vec(s.w).setZero();
    vec(s.a).setZero();
    vec(s.w_dot).setZero();
  }
  return p;
}

}  // namespace conformance
}  // namespace alula::kernel
