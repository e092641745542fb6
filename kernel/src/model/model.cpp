#include "alula/kernel/model.hpp"

#include <algorithm>

#include <cstdio>
#include <cstring>

#include "alula/kernel/error.hpp"

#include "alula/kernel/log.hpp"

namespace alula::kernel {

std::string Instance::describe() const {
  std::string k = kind_name(kind());
  return k + " '" + label + "' (type " + type_name() + ", plugin " + type->plugin->path +
         ")";
}

Model::~Model() {
  for (auto it = instances.rbegin(); it != instances.rend(); ++it) {
    Instance& inst = **it;
    if (inst.self != nullptr) inst.vt().destroy(inst.self);
    inst.self = nullptr;
  }
}

State Model::reference_state() const {
  State st;
  st.nodes.assign(nodes.size(), alula_node_state{});
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const NodeRecord& n = nodes[i];
    alula_node_state& s = st.nodes[i];
    Eigen::Map<Eigen::Vector3d>(s.x) = n.x0;
    Eigen::Map<Eigen::Matrix3d>(s.R) = n.R0;
    Eigen::Map<Eigen::Vector3d>(s.v) = n.v0;
    Eigen::Map<Eigen::Vector3d>(s.w) = n.w0;
  }
  st.q.assign(n_internal_total, 0.0);
  st.q_dot.assign(n_internal_total, 0.0);
  for (const auto& inst : instances)
    std::copy(inst->q0.begin(), inst->q0.end(), st.q_of(*inst));
  return st;
}

double* State::q_of(const Instance& inst) {
  return q.data() + inst.q_first;
}
const double* State::q_of(const Instance& inst) const {
  return q.data() + inst.q_first;
}
double* State::q_dot_of(const Instance& inst) {
  return q_dot.data() + inst.q_first;
}
const double* State::q_dot_of(const Instance& inst) const {
  return q_dot.data() + inst.q_first;
}

EvaluationScope::EvaluationScope(const Model& m, const State& s)
    : m_(m), previous_(m.bound_) {
  m_.bound_ = &s;
}
EvaluationScope::~EvaluationScope() {
  m_.bound_ = previous_;
}

double Model::reference_size() const {
  if (nodes.empty()) return 1.0;
  Eigen::Vector3d lo = nodes[0].x0, hi = lo;
  for (const auto& n : nodes) {
    lo = lo.cwiseMin(n.x0);
    hi = hi.cwiseMax(n.x0);
  }
  const double d = (hi - lo).norm();
  return d > 0.0 ? d : 1.0;
}

Instance* Model::find_instance(const std::string& label) const {
  auto it = by_label.find(label);
  return it == by_label.end() ? nullptr : it->second;
}

namespace {

Instance& self_of(void* ctx) {
  return *static_cast<Instance*>(ctx);
}

void host_log(void* ctx, int32_t level, const char* message) {
  const Instance& i = self_of(ctx);
  const char* m = message != nullptr ? message : "";
  switch (level) {
    case ALULA_LOG_TRACE:
      log().trace("{}: {}", i.label, m);
      break;
    case ALULA_LOG_DEBUG:
      log().debug("{}: {}", i.label, m);
      break;
    case ALULA_LOG_INFO:
      log().info("{}: {}", i.label, m);
      break;
    case ALULA_LOG_WARN:
      log().warn("{}: {}", i.label, m);
      break;
    default:
      log().error("{}: {}", i.label, m);
      break;
  }
}

// Outside an evaluation (e.g. in create) the host reports the reference.
alula_status host_node_state(void* ctx, alula_index node, alula_node_state* out) {
  const Model& m = *self_of(ctx).model;
  if (node < 0 || static_cast<std::size_t>(node) >= m.nodes.size() || out == nullptr)
    return ALULA_FATAL;
  const std::size_t n = static_cast<std::size_t>(node);
  if (const State* s = m.bound_state(); s != nullptr && n < s->nodes.size()) {
    *out = s->nodes[n];
    return ALULA_OK;
  }
  const NodeRecord& r = m.nodes[n];
  *out = alula_node_state{};
  Eigen::Map<Eigen::Vector3d>(out->x) = r.x0;
  Eigen::Map<Eigen::Matrix3d>(out->R) = r.R0;
  Eigen::Map<Eigen::Vector3d>(out->v) = r.v0;
  Eigen::Map<Eigen::Vector3d>(out->w) = r.w0;
  return ALULA_OK;
}

alula_status host_node_reference(void* ctx, alula_index node, alula_real x0[3],
                                 alula_real R0[9]) {
  const Model& m = *self_of(ctx).model;
  if (node < 0 || static_cast<std::size_t>(node) >= m.nodes.size()) return ALULA_FATAL;
  const NodeRecord& n = m.nodes[static_cast<std::size_t>(node)];
  if (x0 != nullptr) Eigen::Map<Eigen::Vector3d>{x0} = n.x0;
  if (R0 != nullptr) Eigen::Map<Eigen::Matrix3d>{R0} = n.R0;
  return ALULA_OK;
}

alula_real host_time(void* ctx) {
  const State* s = self_of(ctx).model->bound_state();
  return s != nullptr ? s->t : 0.0;
}
alula_real host_lambda(void* ctx) {
  const State* s = self_of(ctx).model->bound_state();
  return s != nullptr ? s->lambda : 0.0;
}

alula_status host_drive(void* ctx, alula_index drive, alula_real t, alula_real lambda,
                        alula_real out[3]) {
  const Model& m = *self_of(ctx).model;
  if (!m.drives || drive < 0 || drive >= m.drives->size() || out == nullptr)
    return ALULA_FATAL;
  m.drives->eval(drive, t, lambda, out);
  return ALULA_OK;
}

alula_status host_find(void* ctx, const char* label, int32_t kind,
                       alula_instance_ref* out) {
  const Model& m = *self_of(ctx).model;
  if (label == nullptr || out == nullptr) return ALULA_FATAL;
  const Instance* i = m.find_instance(label);
  if (i == nullptr || i->self == nullptr || (kind != 0 && i->kind() != kind))
    return ALULA_FATAL;
  out->self = i->self;
  out->vtable = &i->vt();
  out->info = &i->info;
  out->kind = i->kind();
  out->type_name = i->type->decl->name;
  return ALULA_OK;
}

const char* host_label(void* ctx) {
  return self_of(ctx).label.c_str();
}

alula_status host_expression_compile(void* ctx, const char* text, alula_index n_vars,
                                     const char* const* var_names, alula_index* id,
                                     alula_message* msg) {
  Instance& i = self_of(ctx);
  Model& m = *i.model;
  try {
    if (text == nullptr || id == nullptr || n_vars < 0 ||
        (n_vars > 0 && var_names == nullptr))
      throw KernelError("expression_compile called with malformed arguments");
    if (!m.expressions) m.expressions.emplace(m.constants);
    std::vector<std::string> vars;
    for (alula_index k = 0; k < n_vars; ++k) vars.emplace_back(var_names[k]);
    *id = m.expressions->compile(text, vars, config::Where{m.file, i.pointer});
    return ALULA_OK;
  } catch (const std::exception& e) {
    if (msg != nullptr) std::snprintf(msg->text, ALULA_MESSAGE_CAPACITY, "%s", e.what());
    return ALULA_FATAL;
  }
}

alula_status host_expression_eval(void* ctx, alula_index id, const alula_real* vars,
                                  alula_real* value, alula_real* gradient) {
  const Model& m = *self_of(ctx).model;
  if (!m.expressions) return ALULA_FATAL;
  return m.expressions->eval(id, vars, value, gradient) ? ALULA_OK : ALULA_RECOVERABLE;
}

}  // namespace

void install_host_services(Instance& inst) {
  inst.host.ctx = &inst;
  inst.host.log = &host_log;
  inst.host.node_state = &host_node_state;
  inst.host.node_reference = &host_node_reference;
  inst.host.time = &host_time;
  inst.host.load_parameter = &host_lambda;
  inst.host.drive = &host_drive;
  inst.host.find_instance = &host_find;
  inst.host.instance_label = &host_label;
  inst.host.expression_compile = &host_expression_compile;
  inst.host.expression_eval = &host_expression_eval;
}

}  // namespace alula::kernel
