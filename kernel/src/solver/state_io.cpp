#include "alula/kernel/solver/state_io.hpp"

#include "alula/kernel/evaluate.hpp"
#include "alula/kernel/solver/quaternion.hpp"
#include "alula/rotation.hpp"

namespace alula::kernel {
namespace {

// fn(instance, k, global index) for every internal unknown the layout numbers.
template <class Fn>
void for_each_internal(const DofMap& d, const Model& m, Fn&& fn) {
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const alula_index f = d.first_internal[i];
    if (f < 0) continue;
    const Instance& inst = *m.instances[i];
    for (alula_index k = 0; k < inst.info.n_internal; ++k)
      fn(inst, static_cast<std::size_t>(k), f + k);
  }
}

}  // namespace

void apply_static_increment(const DofMap& d, const Model& m, const double* delta,
                            double scale, State& s) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& ns = s.nodes[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) ns.x[c] += scale * delta[nd.x + c];
    const Eigen::Vector3d th = scale * Eigen::Map<const Eigen::Vector3d>(delta + nd.rot);
    Eigen::Map<Eigen::Matrix3d> R(ns.R);
    R = (so3::exp(th) * R).eval();
  }
  for_each_internal(d, m, [&](const Instance& inst, std::size_t k, alula_index g) {
    s.q_of(inst)[k] += scale * delta[g];
  });
}

void apply_acceleration_increment(const DofMap& d, const Model& m, const double* delta,
                                  State& s) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& ns = s.nodes[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) {
      ns.a[c] += delta[nd.x + c];
      ns.w_dot[c] += delta[nd.rot + c];
    }
  }
  for_each_internal(d, m, [&](const Instance& inst, std::size_t k, alula_index g) {
    const int32_t* cls = inst.info.internal_class;
    const bool differential = inst.kind() == ALULA_KIND_CONTRIBUTION && cls != nullptr &&
                              cls[k] == ALULA_INTERNAL_DIFFERENTIAL;
    (differential ? s.q_dot_of(inst) : s.q_of(inst))[k] += delta[g];
  });
}

void apply_velocity_increment(const DofMap& d, const double* delta, State& s) {
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& ns = s.nodes[n];
    const NodeDofs& nd = d.nodes[n];
    for (int c = 0; c < 3; ++c) {
      ns.v[c] += delta[nd.x + c];
      ns.w[c] += delta[nd.rot + c];
    }
  }
}

void load_dynamic(const DofMap& d, const Model& m, double t, const double* y,
                  const double* yp, State& s) {
  s.t = t;
  s.lambda = 1.0;
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    alula_node_state& ns = s.nodes[n];
    const NodeDofs& nd = d.nodes[n];
    Eigen::Map<Eigen::Matrix3d>(ns.R) =
        quat::rotation(Eigen::Map<const Eigen::Vector4d>(y + nd.rot));
    for (int c = 0; c < 3; ++c) {
      ns.x[c] = y[nd.x + c];
      ns.v[c] = y[nd.v + c];
      ns.w[c] = y[nd.w + c];
      ns.a[c] = yp[nd.v + c];
      ns.w_dot[c] = yp[nd.w + c];
    }
  }
  for_each_internal(d, m, [&](const Instance& inst, std::size_t k, alula_index g) {
    s.q_of(inst)[k] = y[g];
    s.q_dot_of(inst)[k] = yp[g];
  });
}

void store_dynamic(const DofMap& d, const Model& m, const State& s,
                   const std::vector<Eigen::Vector4d>& quats, double* y, double* yp) {
  std::fill(y, y + d.n, 0.0);
  std::fill(yp, yp + d.n, 0.0);
  for (std::size_t n = 0; n < d.nodes.size(); ++n) {
    const alula_node_state& ns = s.nodes[n];
    const NodeDofs& nd = d.nodes[n];
    const Eigen::Vector4d& q = quats[n];
    const Eigen::Vector3d w(ns.w[0], ns.w[1], ns.w[2]);
    const Eigen::Vector4d q_dot = 0.5 * quat::xi(q) * w;
    for (int c = 0; c < 3; ++c) {
      y[nd.x + c] = ns.x[c];
      yp[nd.x + c] = ns.v[c];
      y[nd.v + c] = ns.v[c];
      yp[nd.v + c] = ns.a[c];
      y[nd.w + c] = ns.w[c];
      yp[nd.w + c] = ns.w_dot[c];
    }
    for (int c = 0; c < 4; ++c) {
      y[nd.rot + c] = q[c];
      yp[nd.rot + c] = q_dot[c];
    }
  }
  for_each_internal(d, m, [&](const Instance& inst, std::size_t k, alula_index g) {
    y[g] = s.q_of(inst)[k];
    yp[g] = s.q_dot_of(inst)[k];
  });
}

void commit_instances(const Model& m, const State& s, int analysis) {
  const EvaluationScope scope(m, s);
  for (const auto& inst : m.instances) {
    if (inst->vt().commit == nullptr) continue;
    const InstanceEvalInput in = gather(*inst, s);
    const alula_eval ev = in.eval(s.t, s.lambda, analysis, 0);
    alula_message msg{};
    const alula_status st = inst->vt().commit(inst->self, &ev, &msg);
    if (st != ALULA_OK)
      throw HookError(st, *inst, "commit", std::string("commit failed: ") + msg.text, &s);
  }
}

}  // namespace alula::kernel
