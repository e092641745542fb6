#include "aero_calls.hpp"

#include <cmath>
#include <string>

#include "alula/kernel/error.hpp"
#include "alula/kernel/evaluate.hpp"
#include "alula/rotation.hpp"
#include "fixture.hpp"
#include "states.hpp"

namespace alula::kernel::conformance {
namespace {

// Every aero hook runs inside a Binding at its time, so the host's time service reports
// it (a model has no nodes: the probe carries only t).
Probe time_probe(double t) {
  Probe p;
  p.t = t;
  return p;
}

// Writes into a dense matrix; an entry outside it is remembered and reported.
struct Sink {
  Eigen::MatrixXd* m;
  bool outside = false;
  alula_index row = 0, col = 0;
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    auto* s = static_cast<Sink*>(ctx);
    if (r < 0 || c < 0 || r >= s->m->rows() || c >= s->m->cols()) {
      if (!s->outside) {
        s->row = r;
        s->col = c;
      }
      s->outside = true;
      return;
    }
    (*s->m)(r, c) += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* v, alula_index ld) {
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) add(ctx, r0 + i, c0 + j, v[j * ld + i]);
  }
  alula_jacobian_writer writer() { return {this, &add, &add_block}; }
  void check(const Instance& inst, const char* hook) const {
    if (outside)
      throw HookError(ALULA_FATAL, inst, hook,
                      std::string(hook) + " wrote entry (" + std::to_string(row) + ", " +
                          std::to_string(col) + ") outside its " +
                          std::to_string(m->rows()) + " x " + std::to_string(m->cols()) +
                          " range");
  }
};

}  // namespace

alula_index n_points(Instance& model) {
  alula_message msg{};
  alula_index n = 0;
  check_status(model, model.vt().aero_n_points(model.self, &n, &msg), msg,
               "aero_n_points");
  if (n <= 0)
    throw HookError(ALULA_FATAL, model, "aero_n_points",
                    "aero_n_points returned " + std::to_string(n));
  return n;
}

Eigen::VectorXd reference_points(Instance& model) {
  Eigen::VectorXd x(3 * n_points(model));
  alula_message msg{};
  check_status(model, model.vt().aero_reference_points(model.self, x.data(), &msg), msg,
               "aero_reference_points");
  return x;
}

Eigen::VectorXd loads(Instance& model, const PointState& s) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(s.x.size());
  alula_message msg{};
  const Binding b(model, time_probe(s.t));
  if (model.vt().aero_loads_rates != nullptr)
    check_status(model,
                 model.vt().aero_loads_rates(model.self, s.t, s.x.data(), s.v.data(),
                                             s.a.data(), f.data(), &msg),
                 msg, "aero_loads_rates");
  else
    check_status(
        model,
        model.vt().aero_loads(model.self, s.t, s.x.data(), s.v.data(), f.data(), &msg),
        msg, "aero_loads");
  return f;
}

bool has_aero_jacobian(const Instance& model) {
  return model.vt().aero_jacobian != nullptr;
}

Eigen::MatrixXd aero_jacobian(Instance& model, const PointState& s, double alpha,
                              double beta) {
  const Eigen::Index n3 = s.x.size();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n3, 2 * n3);
  Sink sink{&J};
  const alula_jacobian_writer w = sink.writer();
  alula_message msg{};
  const Binding b(model, time_probe(s.t));
  check_status(model,
               model.vt().aero_jacobian(model.self, s.t, s.x.data(), s.v.data(),
                                        s.a.data(), alpha, beta, &w, &msg),
               msg, "aero_jacobian");
  sink.check(model, "aero_jacobian");
  return J;
}

void advance(Instance& model, const PointState& s) {
  if (model.vt().aero_advance == nullptr) return;
  alula_message msg{};
  const Binding b(model, time_probe(s.t));
  check_status(model,
               model.vt().aero_advance(model.self, s.t, s.x.data(), s.v.data(), &msg),
               msg, "aero_advance");
}

bool has_next_event(const Instance& inst) {
  return inst.vt().next_event != nullptr;
}

double next_event(Instance& inst, double t) {
  double te = HUGE_VAL;
  alula_message msg{};
  const Binding b(inst, time_probe(t));
  check_status(inst, inst.vt().next_event(inst.self, t, &te, &msg), msg, "next_event");
  return te;
}

PointMotion::PointMotion(const Eigen::VectorXd& x0, std::uint64_t seed) : x0_(x0) {
  Rng rng(seed ^ 0xAE50ull);
  const Eigen::Index n = x0.size() / 3;
  u_.resize(x0.size());
  for (Eigen::Index p = 0; p < n; ++p) u_.segment<3>(3 * p) = rng.vector(1.0);
  V_ = rng.vector(1.0);
  W_ = 0.3 * rng.unit();
  centre_ = Eigen::Vector3d::Zero();
  for (Eigen::Index p = 0; p < n; ++p) centre_ += x0.segment<3>(3 * p) / double(n);
}

PointState PointMotion::at(double t) const {
  PointState s;
  s.t = t;
  const Eigen::Index n = x0_.size() / 3;
  s.x.resize(x0_.size());
  s.v.resize(x0_.size());
  s.a.resize(x0_.size());
  // Rigid part: r(t) = exp(t [W]) (x0 - centre) + centre + V t, so v = W x (r - centre)
  // + V and a = W x (W x (r - centre)); plus 0.02 sin(3 t) u per point.
  const Eigen::Matrix3d E = so3::exp(t * W_);
  for (Eigen::Index p = 0; p < n; ++p) {
    const Eigen::Vector3d d = E * (x0_.segment<3>(3 * p) - centre_);
    const Eigen::Vector3d u = u_.segment<3>(3 * p);
    const Eigen::Vector3d x = centre_ + d + V_ * t + 0.02 * std::sin(3.0 * t) * u;
    const Eigen::Vector3d v = W_.cross(d) + V_ + 0.06 * std::cos(3.0 * t) * u;
    const Eigen::Vector3d a = W_.cross(W_.cross(d)) - 0.18 * std::sin(3.0 * t) * u;
    s.x.segment<3>(3 * p) = Q_ * x + c_;
    s.v.segment<3>(3 * p) = Q_ * v;
    s.a.segment<3>(3 * p) = Q_ * a;
  }
  return s;
}

PointMotion PointMotion::moved(const Eigen::Matrix3d& Q, const Eigen::Vector3d& c) const {
  PointMotion m = *this;
  m.Q_ = Q * Q_;
  m.c_ = Q * c_ + c;
  return m;
}

double advance_events(Instance& model, const PointMotion& m, double t0, int n) {
  double t = t0;
  for (int k = 0; k < n; ++k) {
    double te = has_next_event(model) ? next_event(model, t) : t + 0.05;
    if (!std::isfinite(te)) te = t + 0.05;  // no events: a step of the same size
    t = te;
    advance(model, m.at(t));
  }
  return t;
}

void mapper_build(Instance& mapper, const Eigen::VectorXd& x_s,
                  const Eigen::VectorXd& x_a) {
  alula_message msg{};
  check_status(mapper,
               mapper.vt().mapper_build(mapper.self, x_s.size() / 3, x_s.data(),
                                        x_a.size() / 3, x_a.data(), &msg),
               msg, "mapper_build");
}

Eigen::VectorXd mapper_apply(Instance& mapper, const Eigen::VectorXd& x_s,
                             Eigen::Index n_a) {
  Eigen::VectorXd x_a = Eigen::VectorXd::Zero(3 * n_a);
  alula_message msg{};
  check_status(mapper,
               mapper.vt().mapper_apply(mapper.self, x_s.data(), x_a.data(), &msg), msg,
               "mapper_apply");
  return x_a;
}

Eigen::VectorXd mapper_apply_transpose(Instance& mapper, const Eigen::VectorXd& f_a,
                                       Eigen::Index n_s) {
  // Filled with NaN: a mapper that adds into f_s instead of writing it shows up.
  Eigen::VectorXd f_s = Eigen::VectorXd::Constant(3 * n_s, std::nan(""));
  alula_message msg{};
  check_status(
      mapper,
      mapper.vt().mapper_apply_transpose(mapper.self, f_a.data(), f_s.data(), &msg), msg,
      "mapper_apply_transpose");
  return f_s;
}

MapperOrder mapper_order(Instance& mapper) {
  MapperOrder o;
  if (mapper.vt().mapper_order == nullptr) return o;
  int32_t declared = 0, built = -1;
  alula_message msg{};
  check_status(mapper, mapper.vt().mapper_order(mapper.self, &declared, &built, &msg),
               msg, "mapper_order");
  o.has = true;
  o.declared = declared;
  o.built = built;
  return o;
}

Eigen::MatrixXd mapper_weights(Instance& mapper, Eigen::Index n_a, Eigen::Index n_s) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_a, n_s);
  Sink sink{&H};
  const alula_jacobian_writer w = sink.writer();
  alula_message msg{};
  check_status(mapper, mapper.vt().mapper_weights(mapper.self, &w, &msg), msg,
               "mapper_weights");
  sink.check(mapper, "mapper_weights");
  return H;
}

}  // namespace alula::kernel::conformance
