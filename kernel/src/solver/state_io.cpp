#include "alula/kernel/solver/state_io.hpp"

#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/rotation.hpp"

namespace alula::kernel {
namespace {

template <class Fn>
void for_each_internal(const DofMap& d, Model& m, Fn&& fn) {
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const alula_index f = d.first_internal[i];
    if (f < 0) continue;
    Instance& inst = *m.instances[i];
    for (alula_index k = 0; k < inst.info.n_internal; ++k)
      fn(inst, static_cast<std::size_t>(k), f + k);
  }
}

}  // namespace

void apply_static_increment(const DofMap& d, const double* delta, double scale,
                            Model& m) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& s = m.state[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) s.x[c] += scale * delta[nd.x + c];
    const Eigen::Vector3d th = scale * Eigen::Map<const Eigen::Vector3d>(delta + nd.rot);
    Eigen::Map<Eigen::Matrix3d> R(s.R);
    R = (so3::exp(th) * R).eval();
  }
  for_each_internal(d, m, [&](Instance& inst, std::size_t k, alula_index g) {
    inst.q[k] += scale * delta[g];
  });
}

void apply_acceleration_increment(const DofMap& d, const double* delta, Model& m) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& s = m.state[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) {
      s.a[c] += delta[nd.x + c];
      s.w_dot[c] += delta[nd.rot + c];
    }
  }
  for_each_internal(d, m, [&](Instance& inst, std::size_t k, alula_index g) {
    const int32_t* cls = inst.info.internal_class;
    const bool differential = inst.kind() == ALULA_KIND_CONTRIBUTION && cls != nullptr &&
                              cls[k] == ALULA_INTERNAL_DIFFERENTIAL;
    (differential ? inst.q_dot[k] : inst.q[k]) += delta[g];
  });
}

void apply_velocity_increment(const DofMap& d, const double* delta, Model& m) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& s = m.state[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) {
      s.v[c] += delta[nd.x + c];
      s.w[c] += delta[nd.rot + c];
    }
  }
}

void load_dynamic(const DofMap& d, const double* y, const double* yp, Model& m) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& s = m.state[n];
    const NodeDofs& nd = d.nodes[n];
    Eigen::Map<Eigen::Matrix3d>(s.R) =
        quat::rotation(Eigen::Map<const Eigen::Vector4d>(y + nd.rot));
    for (int c = 0; c < 3; ++c) {
      s.x[c] = y[nd.x + c];
      s.v[c] = y[nd.v + c];
      s.w[c] = y[nd.w + c];
      s.a[c] = yp[nd.v + c];
      s.w_dot[c] = yp[nd.w + c];
    }
  }
  for_each_internal(d, m, [&](Instance& inst, std::size_t k, alula_index g) {
    inst.q[k] = y[g];
    inst.q_dot[k] = yp[g];
  });
}

void store_dynamic(const DofMap& d, const Model& m,
                   const std::vector<Eigen::Vector4d>& quats, double* y, double* yp) {
  std::fill(y, y + d.n, 0.0);
  std::fill(yp, yp + d.n, 0.0);
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    const alula_node_state& s = m.state[n];
    const NodeDofs& nd = d.nodes[n];
    const Eigen::Vector4d& q = quats[n];
    const Eigen::Vector3d w(s.w[0], s.w[1], s.w[2]);
    const Eigen::Vector4d q_dot = 0.5 * quat::xi(q) * w;
    for (int c = 0; c < 3; ++c) {
      y[nd.x + c] = s.x[c];
      yp[nd.x + c] = s.v[c];
      y[nd.v + c] = s.v[c];
      yp[nd.v + c] = s.a[c];
      y[nd.w + c] = s.w[c];
      yp[nd.w + c] = s.w_dot[c];
    }
    for (int c = 0; c < 4; ++c) {
      y[nd.rot + c] = q[c];
      yp[nd.rot + c] = q_dot[c];
    }
  }
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const alula_index f = d.first_internal[i];
    if (f < 0) continue;
    const Instance& inst = *m.instances[i];
    for (alula_index k = 0; k < inst.info.n_internal; ++k) {
      y[f + k] = inst.q[static_cast<std::size_t>(k)];
      yp[f + k] = inst.q_dot[static_cast<std::size_t>(k)];
    }
  }
}

void commit_instances(Model& m, double t, double lambda, int analysis) {
  for (const auto& inst : m.instances) {
    if (inst->vt().commit == nullptr) continue;
    const InstanceEvalInput in = gather(*inst, m);
    const alula_eval ev = in.eval(t, lambda, analysis, 0);
    alula_message msg{};
    const alula_status s = inst->vt().commit(inst->self, &ev, &msg);
    if (s != ALULA_OK)
      throw HookError(s, inst->describe() + ": commit failed: " + msg.text);
  }
}

}  // namespace alula::kernel
