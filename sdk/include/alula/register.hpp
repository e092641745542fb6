// Registration: turns ordinary C++ classes into the plain-C manifest of alula/abi.h.
//
//   class Spring {
//    public:
//     static constexpr const char* doc = "Linear spring-damper between two nodes.";
//     static constexpr uint32_t flags = ALULA_FLAG_BALANCED;        // optional
//     static constexpr const char* example = R"({"node1":"n0","node2":"n1",...})";
//     static void declare(alula::ParamSpec& p);
//     Spring(const alula::Params& p, const alula::Host& host);      // may throw
//     alula::InstanceInfo info() const;
//     void residual(const alula::Eval& e, std::span<double> f) const;
//     void jacobian(const alula::Eval& e, double alpha, double beta,
//                   const alula::JacobianWriter& jw) const;
//   };
//   ALULA_REGISTER_CONTRIBUTION(Spring, "spring")
//   ALULA_PLUGIN("core", "1.0.0")        // once per shared object
//
// Optional members, detected at compile time (absent -> NULL in the function table):
//   void commit(const Eval&);                              // accepted step
//   std::size_t state_size() const; void save(std::span<std::byte>) const;
//   void load(std::span<const std::byte>);                 // checkpoints
//   void output(const Eval&, std::span<double>) const;     // declared output fields
//   Energy energy(const Eval&) const;  MassProperties mass(const Eval&) const;
//   VisualSizes visual_size() const; void visual_mesh(VisualMesh&) const;  // own
//   geometry
// Instead of residual + jacobian a contribution or constraint may write only
//   template <class E, class S> void residual_t(const E& e, S* f) const;
// (E is alula::ad::EvalAD<S>; read the time as alula::ad::time_of(e) so that explicit
// time dependence reaches a constraint's level-1/2 rows)
// and the SDK evaluates it in double for the residual and with dual numbers for an
// exact Jacobian (alula/ad_jacobian.hpp).
// Aerodynamic models implement
//   std::size_t n_points() const; void reference_points(std::span<double>) const;
//   and one of
//   void loads(double t, std::span<const double> x, std::span<const double> v,
//              std::span<double> f) const;                       (ABI 1.0: aero_loads)
//   void loads(double t, std::span<const double> x, std::span<const double> v,
//              std::span<const double> a, std::span<double> f) const;
//                                   (ABI 1.1: aero_loads_rates, and aero_loads with a =
//                                   0)
//   and optionally  void advance(t, x, v);  and (ABI 1.1)
//   void jacobian(double t, x, v, a, double alpha, double beta,
//                 const JacobianWriter&) const;                  (aero_jacobian)
// Any kind may name event times (ABI 1.1):
//   double next_event(double t) const;  void event(const Eval&);
// mappers implement
//   void build(std::span<const double> x_s, std::span<const double> x_a);
//   std::size_t n_support() const; std::size_t n_target() const;
//   void apply(x_s, x_a) const; void apply_transpose(f_a, f_s) const;
//   and optionally  void weights(const JacobianWriter&) const;  and (ABI 1.2)
//   int order() const;        the polynomial degree it declares (reproduces exactly)
//   int built_order() const;  the lowest degree any row of the built H reaches, -1
//                             before build (if absent: order() once built).
// Every entry point runs inside detail::guard: exceptions become status codes.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "alula/abi.h"
#include "alula/ad_jacobian.hpp"
#include "alula/errors.hpp"
#include "alula/host.hpp"
#include "alula/instance_info.hpp"
#include "alula/jacobian.hpp"
#include "alula/node.hpp"
#include "alula/params.hpp"
#include "alula/version.hpp"

namespace alula {

using Eval = EvalT<double>;

struct Energy {
  double kinetic = 0.0;
  double potential = 0.0;
};

// Geometry an instance draws itself (visual_size / visual_mesh).
struct VisualSizes {
  alula_index points = 0, cells = 0, connectivity = 0;
};
struct VisualMesh {
  std::span<double> points;             // 3 per point, global
  std::span<alula_index> offsets;       // end of each cell in connectivity
  std::span<alula_index> connectivity;  // point indices
  std::span<int32_t> cell_types;        // ALULA_CELL_* / VTK types
  std::span<double> cell_values;        // visual fields, concatenated per field
};

struct MassProperties {
  double mass = 0.0;
  Vec3 first_moment = Vec3::Zero();  // m x_c about the global origin
  Mat3 inertia = Mat3::Zero();       // about the global origin
};

namespace detail {

// ----------------------------------------------------------- hook detection

template <class T>
concept HasResidual = requires(const T& t, const Eval& e, std::span<double> f) {
  t.residual(e, f);
};
template <class T>
concept HasJacobian = requires(const T& t, const Eval& e, const JacobianWriter& jw) {
  t.jacobian(e, 1.0, 0.0, jw);
};
template <class T>
concept HasTemplatedResidual = requires(const T& t, const Eval& e, double* f) {
  t.residual_t(e, f);
};
template <class T>
concept HasCommit = requires(T& t, const Eval& e) {
  t.commit(e);
};
template <class T>
concept HasState = requires(T& t, std::span<std::byte> b, std::span<const std::byte> c) {
  { t.state_size() } -> std::convertible_to<std::size_t>;
  t.save(b);
  t.load(c);
};
template <class T>
concept HasOutput = requires(const T& t, const Eval& e, std::span<double> v) {
  t.output(e, v);
};
template <class T>
concept HasEnergy = requires(const T& t, const Eval& e) {
  { t.energy(e) } -> std::convertible_to<Energy>;
};
template <class T>
concept HasMass = requires(const T& t, const Eval& e) {
  { t.mass(e) } -> std::convertible_to<MassProperties>;
};
template <class T>
concept HasInfo = requires(const T& t) {
  { t.info() } -> std::convertible_to<InstanceInfo>;
};
template <class T>
concept HasAdvance = requires(T& t, std::span<const double> x) {
  t.advance(0.0, x, x);
};
template <class T>
concept HasLoads = requires(const T& t, std::span<const double> x, std::span<double> f) {
  t.loads(0.0, x, x, f);
};
template <class T>
concept HasLoadsRates = requires(const T& t, std::span<const double> x,
                                 std::span<double> f) {
  t.loads(0.0, x, x, x, f);
};
template <class T>
concept HasAeroJacobian = requires(const T& t, std::span<const double> x,
                                   const JacobianWriter& jw) {
  t.jacobian(0.0, x, x, x, 1.0, 0.0, jw);
};
template <class T>
concept HasNextEvent = requires(const T& t) {
  { t.next_event(0.0) } -> std::convertible_to<double>;
};
template <class T>
concept HasEvent = requires(T& t, const Eval& e) {
  t.event(e);
};
template <class T>
concept HasWeights = requires(const T& t, const JacobianWriter& jw) {
  t.weights(jw);
};
template <class T>
concept HasOrder = requires(const T& t) {
  { t.order() } -> std::convertible_to<int>;
};
template <class T>
concept HasBuiltOrder = requires(const T& t) {
  { t.built_order() } -> std::convertible_to<int>;
};
template <class T>
concept HasVisual = requires(const T& t, VisualMesh& m) {
  { t.visual_size() } -> std::convertible_to<VisualSizes>;
  t.visual_mesh(m);
};
template <class T>
concept HasFlags = requires {
  T::flags;
};
template <class T>
concept HasConcurrent = requires {
  { T::concurrent } -> std::convertible_to<bool>;
};
template <class T>
concept HasExample = requires {
  T::example;
};
template <class T>
concept HasAdChunk = requires {
  T::ad_chunk;
};

template <class T>
constexpr int ad_chunk() {
  if constexpr (HasAdChunk<T>)
    return T::ad_chunk;
  else
    return 12;
}

// ------------------------------------------------------- per-instance holder

template <class T>
struct Holder {
  Host host;
  std::optional<T> obj;
  InfoStorage info;
  std::vector<Node> nodes;  // double view of the nodes, sized once
  std::optional<ad::Workspace<ad_chunk<T>()>> ad;
  std::size_t n_rows = 0;

  Eval view(const alula_eval* ev) {
    const std::size_t nn = static_cast<std::size_t>(ev->n_nodes);
    if (nn != nodes.size())
      throw Error("kernel passed " + std::to_string(nn) + " nodes, instance has " +
                  std::to_string(nodes.size()));
    for (std::size_t i = 0; i < nn; ++i) nodes[i] = to_node(ev->nodes[i]);
    Eval e;
    e.t = ev->t;
    e.lambda = ev->lambda;
    e.analysis = ev->analysis;
    e.level = ev->level;
    e.nodes = std::span<const Node>(nodes.data(), nn);
    const std::size_t ni = static_cast<std::size_t>(ev->n_internal);
    e.q = std::span<const double>(ev->q, ev->q != nullptr ? ni : 0);
    e.q_dot = std::span<const double>(ev->q_dot, ev->q_dot != nullptr ? ni : 0);
    return e;
  }
};

template <class T>
Holder<T>* holder(void* self) {
  return static_cast<Holder<T>*>(self);
}

// ------------------------------------------------------------ C entry points

// Throws for a non-OK status from the AD helpers (they report only sizes mismatches;
// exceptions of the residual itself pass through unchanged).
inline void ad_check(alula_status s, const char* what) {
  if (s == ALULA_RECOVERABLE)
    throw Recoverable(std::string(what) + ": recoverable failure");
  if (s != ALULA_OK)
    throw Error(std::string(what) + ": the evaluation does not fit the instance's sizes");
}

template <class T, int Kind>
struct Adapter {
  static alula_status create(const alula_host* host, const alula_param_value* params,
                             alula_index n_params, void** self, alula_instance_info* info,
                             alula_message* msg) {
    *self = nullptr;
    auto h = std::make_unique<Holder<T>>();
    const alula_status s = guard(msg, [&] {
      h->host = Host(host);
      h->obj.emplace(Params(params, n_params), h->host);
      if constexpr (HasInfo<T>) h->info.set(h->obj->info());
      check_internal_declarations(h->info.info(), Kind == ALULA_KIND_CONTRIBUTION);
      const auto& c = h->info.c();
      h->nodes.resize(static_cast<std::size_t>(c.n_nodes));
      h->n_rows = static_cast<std::size_t>(6 * c.n_nodes + c.n_internal);
      if constexpr (HasTemplatedResidual<T>) h->ad.emplace(c.n_nodes, c.n_internal);
    });
    if (s != ALULA_OK) return s;
    *info = h->info.c();
    *self = h.release();
    return ALULA_OK;
  }

  static void destroy(void* self) noexcept { delete holder<T>(self); }

  static alula_status residual(void* self, const alula_eval* ev, alula_real* f,
                               alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      [[maybe_unused]] const Eval e = h->view(ev);
      if constexpr (HasResidual<T>) {
        h->obj->residual(e, std::span<double>(f, h->n_rows));
      } else {
        auto fn = [&](const auto& es, auto* out) { h->obj->residual_t(es, out); };
        if constexpr (Kind == ALULA_KIND_CONSTRAINT)
          ad_check(ad::constraint_residual(*h->ad, *ev, fn, f), "residual");
        else
          ad_check(ad::evaluate(*h->ad, *ev, fn, f), "residual");
      }
    });
  }

  static alula_status jacobian(void* self, const alula_eval* ev, alula_real alpha,
                               alula_real beta, const alula_jacobian_writer* jw,
                               alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      [[maybe_unused]] const Eval e = h->view(ev);
      if constexpr (HasJacobian<T>) {
        h->obj->jacobian(e, alpha, beta, JacobianWriter(jw));
      } else {
        auto fn = [&](const auto& es, auto* out) { h->obj->residual_t(es, out); };
        if constexpr (Kind == ALULA_KIND_CONSTRAINT)
          ad_check(ad::constraint_jacobian(*h->ad, *ev, alpha, beta, *jw, fn),
                   "jacobian");
        else
          ad_check(ad::jacobian(*h->ad, *ev, alpha, beta, *jw, fn), "jacobian");
      }
    });
  }

  static alula_status commit(void* self, const alula_eval* ev, alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      h->obj->commit(h->view(ev));
    });
  }

  static alula_status state_size(void* self, alula_index* n, alula_message* msg) {
    return guard(
        msg, [&] { *n = static_cast<alula_index>(holder<T>(self)->obj->state_size()); });
  }
  static alula_status save_state(void* self, void* buf, alula_index n,
                                 alula_message* msg) {
    return guard(msg, [&] {
      auto& o = *holder<T>(self)->obj;
      if (static_cast<std::size_t>(n) != o.state_size())
        throw Error("save_state: buffer of " + std::to_string(n) +
                    " bytes, state needs " + std::to_string(o.state_size()));
      o.save(std::span<std::byte>(static_cast<std::byte*>(buf),
                                  static_cast<std::size_t>(n)));
    });
  }
  static alula_status load_state(void* self, const void* buf, alula_index n,
                                 alula_message* msg) {
    return guard(msg, [&] {
      auto& o = *holder<T>(self)->obj;
      if (static_cast<std::size_t>(n) != o.state_size())
        throw Error("load_state: buffer of " + std::to_string(n) +
                    " bytes, state needs " + std::to_string(o.state_size()));
      o.load(std::span<const std::byte>(static_cast<const std::byte*>(buf),
                                        static_cast<std::size_t>(n)));
    });
  }

  static alula_status output(void* self, const alula_eval* ev, alula_real* values,
                             alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      std::size_t n = 0;
      for (const auto& o : h->info.info().outputs)
        n += static_cast<std::size_t>(o.n_components) *
             (o.location == ALULA_OUTPUT_NODE ? h->nodes.size() : 1);
      h->obj->output(h->view(ev), std::span<double>(values, n));
    });
  }

  static alula_status energy(void* self, const alula_eval* ev, alula_real* kinetic,
                             alula_real* potential, alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      const Energy en = h->obj->energy(h->view(ev));
      *kinetic = en.kinetic;
      *potential = en.potential;
    });
  }

  static alula_status mass(void* self, const alula_eval* ev, alula_real* m,
                           alula_real first[3], alula_real inertia[9],
                           alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      const MassProperties mp = h->obj->mass(h->view(ev));
      *m = mp.mass;
      Eigen::Map<Vec3>{first} = mp.first_moment;
      Eigen::Map<Mat3>{inertia} = mp.inertia;
    });
  }

  // aerodynamic model
  static alula_status aero_n_points(void* self, alula_index* n, alula_message* msg) {
    return guard(
        msg, [&] { *n = static_cast<alula_index>(holder<T>(self)->obj->n_points()); });
  }
  static std::size_t points(void* self) { return holder<T>(self)->obj->n_points(); }
  static alula_status aero_reference_points(void* self, alula_real* xyz,
                                            alula_message* msg) {
    return guard(msg, [&] {
      holder<T>(self)->obj->reference_points(std::span<double>(xyz, 3 * points(self)));
    });
  }
  static alula_status aero_loads(void* self, alula_real t, const alula_real* x,
                                 const alula_real* v, alula_real* f, alula_message* msg) {
    return guard(msg, [&] {
      const std::size_t n = 3 * points(self);
      if constexpr (HasLoads<T>) {
        holder<T>(self)->obj->loads(t, std::span<const double>(x, n),
                                    std::span<const double>(v, n),
                                    std::span<double>(f, n));
      } else {
        const std::vector<double> zero(n, 0.0);
        holder<T>(self)->obj->loads(
            t, std::span<const double>(x, n), std::span<const double>(v, n),
            std::span<const double>(zero), std::span<double>(f, n));
      }
    });
  }
  static alula_status aero_loads_rates(void* self, alula_real t, const alula_real* x,
                                       const alula_real* v, const alula_real* a,
                                       alula_real* f, alula_message* msg) {
    return guard(msg, [&] {
      const std::size_t n = 3 * points(self);
      holder<T>(self)->obj->loads(t, std::span<const double>(x, n),
                                  std::span<const double>(v, n),
                                  std::span<const double>(a, n), std::span<double>(f, n));
    });
  }
  static alula_status aero_jacobian(void* self, alula_real t, const alula_real* x,
                                    const alula_real* v, const alula_real* a,
                                    alula_real alpha, alula_real beta,
                                    const alula_jacobian_writer* jw, alula_message* msg) {
    return guard(msg, [&] {
      const std::size_t n = 3 * points(self);
      holder<T>(self)->obj->jacobian(
          t, std::span<const double>(x, n), std::span<const double>(v, n),
          std::span<const double>(a, n), alpha, beta, JacobianWriter(jw));
    });
  }
  static alula_status aero_advance(void* self, alula_real t, const alula_real* x,
                                   const alula_real* v, alula_message* msg) {
    return guard(msg, [&] {
      const std::size_t n = 3 * points(self);
      holder<T>(self)->obj->advance(t, std::span<const double>(x, n),
                                    std::span<const double>(v, n));
    });
  }

  // mapper (its sizes come from n_support() and n_target() after build)
  static alula_status mapper_build(void* self, alula_index n_s, const alula_real* x_s,
                                   alula_index n_a, const alula_real* x_a,
                                   alula_message* msg) {
    return guard(msg, [&] {
      holder<T>(self)->obj->build(
          std::span<const double>(x_s, 3 * static_cast<std::size_t>(n_s)),
          std::span<const double>(x_a, 3 * static_cast<std::size_t>(n_a)));
    });
  }
  static alula_status mapper_apply(void* self, const alula_real* x_s, alula_real* x_a,
                                   alula_message* msg) {
    return guard(msg, [&] {
      auto& o = *holder<T>(self)->obj;
      o.apply(std::span<const double>(x_s, 3 * o.n_support()),
              std::span<double>(x_a, 3 * o.n_target()));
    });
  }
  static alula_status mapper_apply_transpose(void* self, const alula_real* f_a,
                                             alula_real* f_s, alula_message* msg) {
    return guard(msg, [&] {
      auto& o = *holder<T>(self)->obj;
      o.apply_transpose(std::span<const double>(f_a, 3 * o.n_target()),
                        std::span<double>(f_s, 3 * o.n_support()));
    });
  }
  static alula_status mapper_weights(void* self, const alula_jacobian_writer* jw,
                                     alula_message* msg) {
    return guard(msg, [&] { holder<T>(self)->obj->weights(JacobianWriter(jw)); });
  }

  static alula_status mapper_order(void* self, int32_t* declared, int32_t* built,
                                   alula_message* msg) {
    return guard(msg, [&] {
      const auto& o = *holder<T>(self)->obj;
      *declared = static_cast<int32_t>(o.order());
      if constexpr (HasBuiltOrder<T>)
        *built = static_cast<int32_t>(o.built_order());
      else
        *built = o.n_support() > 0 ? *declared : -1;
    });
  }

  // events
  static alula_status next_event(void* self, alula_real t, alula_real* t_event,
                                 alula_message* msg) {
    return guard(msg, [&] { *t_event = holder<T>(self)->obj->next_event(t); });
  }
  static alula_status event(void* self, const alula_eval* ev, alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      h->obj->event(h->view(ev));
    });
  }

  static alula_status visual_size(void* self, const alula_eval*, alula_index* np,
                                  alula_index* nc, alula_index* nconn,
                                  alula_message* msg) {
    return guard(msg, [&] {
      const VisualSizes s = holder<T>(self)->obj->visual_size();
      *np = s.points;
      *nc = s.cells;
      *nconn = s.connectivity;
    });
  }
  static alula_status visual_mesh(void* self, const alula_eval*, alula_real* points,
                                  alula_index* offsets, alula_index* conn, int32_t* types,
                                  alula_real* values, alula_message* msg) {
    return guard(msg, [&] {
      auto* h = holder<T>(self);
      const VisualSizes s = h->obj->visual_size();
      std::size_t nv = 0;
      for (const auto& f : h->info.info().visual_fields)
        nv += static_cast<std::size_t>(f.n_components);
      const auto cells = static_cast<std::size_t>(s.cells);
      VisualMesh m{{points, static_cast<std::size_t>(3 * s.points)},
                   {offsets, cells},
                   {conn, static_cast<std::size_t>(s.connectivity)},
                   {types, cells},
                   {values, nv * cells}};
      h->obj->visual_mesh(m);
    });
  }

  static alula_type_vtable vtable() {
    constexpr int kind = Kind;
    alula_type_vtable v{};
    v.create = &create;
    v.destroy = &destroy;
    if constexpr (kind == ALULA_KIND_CONTRIBUTION || kind == ALULA_KIND_CONSTRAINT) {
      if constexpr (HasResidual<T> || HasTemplatedResidual<T>) v.residual = &residual;
      if constexpr (HasJacobian<T> || HasTemplatedResidual<T>) v.jacobian = &jacobian;
    }
    if constexpr (HasCommit<T>) v.commit = &commit;
    if constexpr (HasState<T>) {
      v.state_size = &state_size;
      v.save_state = &save_state;
      v.load_state = &load_state;
    }
    if constexpr (HasOutput<T>) v.output = &output;
    if constexpr (HasEnergy<T>) v.energy = &energy;
    if constexpr (HasMass<T>) v.mass = &mass;
    if constexpr (HasNextEvent<T>) v.next_event = &next_event;
    if constexpr (HasEvent<T>) v.event = &event;
    if constexpr (HasVisual<T>) {
      v.visual_size = &visual_size;
      v.visual_mesh = &visual_mesh;
    }
    if constexpr (kind == ALULA_KIND_AERO_MODEL) {
      if constexpr (requires(const T& t) { t.n_points(); }) {
        v.aero_n_points = &aero_n_points;
        v.aero_reference_points = &aero_reference_points;
        v.aero_loads = &aero_loads;
        if constexpr (HasLoadsRates<T>) v.aero_loads_rates = &aero_loads_rates;
        if constexpr (HasAeroJacobian<T>) v.aero_jacobian = &aero_jacobian;
        if constexpr (HasAdvance<T>) v.aero_advance = &aero_advance;
      }
    }
    if constexpr (kind == ALULA_KIND_MAPPER) {
      if constexpr (requires(const T& t) { t.n_support(); }) {
        v.mapper_build = &mapper_build;
        v.mapper_apply = &mapper_apply;
        v.mapper_apply_transpose = &mapper_apply_transpose;
        if constexpr (HasWeights<T>) v.mapper_weights = &mapper_weights;
        if constexpr (HasOrder<T>) v.mapper_order = &mapper_order;
      }
    }
    return v;
  }
};

// --------------------------------------------------------- the type registry

struct TypeRecord {
  std::string name, doc, example;
  ParamSpec spec;
  alula_type_vtable vtable{};
  alula_type_decl decl{};
};

// One registry per shared object: hidden visibility keeps this static local to it.
inline std::deque<TypeRecord>& type_records() {
  static std::deque<TypeRecord> records;
  return records;
}

template <class T, int Kind>
void register_type(const char* name) {
  constexpr int kind = Kind;
  auto& r = type_records().emplace_back();
  r.name = name;
  r.doc = T::doc;
  if constexpr (HasExample<T>) r.example = T::example;
  T::declare(r.spec);
  r.vtable = Adapter<T, Kind>::vtable();
  r.decl.name = r.name.c_str();
  r.decl.kind = kind;
  if constexpr (HasFlags<T>)
    r.decl.flags = T::flags;
  else
    r.decl.flags = 0;
  // The SDK's hooks are const member functions of the instance, so distinct instances
  // share no mutable state: concurrent unless the type says `concurrent = false`
  // (e.g. it keeps a static cache).
  if constexpr (HasConcurrent<T>) {
    if (T::concurrent) r.decl.flags |= ALULA_FLAG_CONCURRENT;
  } else {
    r.decl.flags |= ALULA_FLAG_CONCURRENT;
  }
  r.decl.doc = r.doc.c_str();
  r.decl.n_params = static_cast<alula_index>(r.spec.decls().size());
  r.decl.params = r.spec.decls().data();
  r.decl.example_json = r.example.empty() ? nullptr : r.example.c_str();
  r.decl.vtable = &r.vtable;
}

template <class T, int Kind>
struct Registrar {
  explicit Registrar(const char* name) { register_type<T, Kind>(name); }
};

inline const alula_manifest* make_manifest(const char* plugin_name,
                                           const char* plugin_version) {
  static std::vector<alula_type_decl> decls;
  static alula_manifest m{};
  decls.clear();
  for (const auto& r : type_records()) decls.push_back(r.decl);
  m.abi_major = ALULA_ABI_MAJOR;
  m.abi_minor = ALULA_ABI_MINOR;
  m.sizes = ALULA_STRUCT_SIZES_INIT;
  m.sizeof_real = sizeof(alula_real);
  m.sizeof_index = sizeof(alula_index);
  m.sdk_version = ALULA_SDK_VERSION;
  m.toolchain = ALULA_TOOLCHAIN_TAGS;
  m.plugin_name = plugin_name;
  m.plugin_version = plugin_version;
  m.n_types = static_cast<alula_index>(decls.size());
  m.types = decls.data();
  return &m;
}

}  // namespace detail
}  // namespace alula

#define ALULA_DETAIL_CAT2(a, b) a##b
#define ALULA_DETAIL_CAT(a, b) ALULA_DETAIL_CAT2(a, b)

#define ALULA_DETAIL_REGISTER(Class, name, kind)                         \
  static const ::alula::detail::Registrar<Class, kind> ALULA_DETAIL_CAT( \
      alula_registrar_, __COUNTER__)(name);

#define ALULA_REGISTER_CONTRIBUTION(Class, name) \
  ALULA_DETAIL_REGISTER(Class, name, ALULA_KIND_CONTRIBUTION)
#define ALULA_REGISTER_CONSTRAINT(Class, name) \
  ALULA_DETAIL_REGISTER(Class, name, ALULA_KIND_CONSTRAINT)
#define ALULA_REGISTER_AERO_MODEL(Class, name) \
  ALULA_DETAIL_REGISTER(Class, name, ALULA_KIND_AERO_MODEL)
#define ALULA_REGISTER_MAPPER(Class, name) \
  ALULA_DETAIL_REGISTER(Class, name, ALULA_KIND_MAPPER)

// Once per shared object: the exported entry point returning the manifest.
#define ALULA_PLUGIN(name, version)                                                 \
  extern "C" __attribute__((visibility("default"))) const alula_manifest*           \
  alula_plugin_manifest(void) {                                                     \
    static const alula_manifest* m = ::alula::detail::make_manifest(name, version); \
    return m;                                                                       \
  }
