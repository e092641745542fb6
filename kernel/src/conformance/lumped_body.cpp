#include "lumped_body.hpp"

#include <cmath>
#include <cstdio>

#include "alula/abi.h"

namespace alula::kernel::conformance {
namespace {

struct Body {
  alula_index node = 0;
  double m = 1.0, j = 1.0;
  Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
  BodyTrack track;
};

alula_status create(const alula_host* host, const alula_param_value* params,
                    alula_index n, void** self, alula_instance_info* info,
                    alula_message* msg) {
  if (n != 3) {
    std::snprintf(msg->text, sizeof msg->text, "expected 3 parameters, got %lld",
                  static_cast<long long>(n));
    return ALULA_FATAL;
  }
  auto* b = new Body;
  b->node = params[0].integer;
  b->m = params[1].real;
  b->j = params[2].real;
  double R0[9];
  if (host->node_reference(host->ctx, b->node, b->x0.data(), R0) != ALULA_OK) {
    std::snprintf(msg->text, sizeof msg->text, "node %lld has no reference",
                  static_cast<long long>(b->node));
    delete b;
    return ALULA_FATAL;
  }
  *info = alula_instance_info{};
  info->n_nodes = 1;
  info->nodes = &b->node;
  info->n_pattern = -1;
  *self = b;
  return ALULA_OK;
}

void destroy(void* self) {
  delete static_cast<Body*>(self);
}

alula_status residual(void* self, const alula_eval* ev, alula_real* f, alula_message*) {
  const Body& b = *static_cast<Body*>(self);
  const alula_node_state& s = ev->nodes[0];
  for (int c = 0; c < 3; ++c) {
    f[c] += b.m * s.a[c];
    f[3 + c] += b.j * s.w_dot[c];
  }
  return ALULA_OK;
}

alula_status jacobian(void* self, const alula_eval*, alula_real, alula_real beta,
                      const alula_jacobian_writer* jw, alula_message*) {
  const Body& b = *static_cast<Body*>(self);
  for (int c = 0; c < 3; ++c) {
    jw->add(jw->ctx, c, 6 + c, beta * b.m);
    jw->add(jw->ctx, 3 + c, 9 + c, beta * b.j);
  }
  return ALULA_OK;
}

alula_status commit(void* self, const alula_eval* ev, alula_message*) {
  Body& b = *static_cast<Body*>(self);
  const alula_node_state& s = ev->nodes[0];
  const Eigen::Map<const Eigen::Vector3d> x(s.x), v(s.v);
  bool finite = std::isfinite(ev->t);
  for (const double* p : {s.x, s.R, s.v, s.w, s.a, s.w_dot})
    for (int k = 0; k < (p == s.R ? 9 : 3); ++k) finite = finite && std::isfinite(p[k]);
  BodyTrack& t = b.track;
  ++t.commits;
  t.t = ev->t;
  t.finite = t.finite && finite;
  if (finite) {
    t.max_displacement = std::max(t.max_displacement, (x - b.x0).norm());
    t.max_speed = std::max(t.max_speed, v.norm());
  }
  return ALULA_OK;
}

alula_param_decl param(const char* name, int32_t type, const char* unit, const char* doc,
                       double min, int32_t min_exclusive) {
  alula_param_decl d{};
  d.name = name;
  d.type = type;
  d.required = 1;
  d.unit = unit;
  d.doc = doc;
  d.min = min;
  d.max = HUGE_VAL;
  d.min_exclusive = min_exclusive;
  return d;
}

struct BodyType {
  alula_param_decl params[3];
  alula_type_vtable vtable{};
  alula_type_decl decl{};
  alula_manifest manifest{};
  LoadedPlugin plugin;
  TypeEntry entry;
  BodyType() {
    params[0] = param("node", ALULA_PARAM_NODE, "-", "node carrying the body", 0.0, 0);
    params[0].min = -HUGE_VAL;
    params[1] = param("mass", ALULA_PARAM_REAL, "kg", "mass m", 0.0, 1);
    params[2] = param("inertia", ALULA_PARAM_REAL, "kg m^2", "isotropic rotary inertia j",
                      0.0, 1);
    vtable.create = &create;
    vtable.destroy = &destroy;
    vtable.residual = &residual;
    vtable.jacobian = &jacobian;
    vtable.commit = &commit;
    decl.name = "conformance_lumped_body";
    decl.kind = ALULA_KIND_CONTRIBUTION;
    decl.flags = 0;
    decl.doc =
        "The conformance harness's lumped body: mass and isotropic rotary inertia at a "
        "node (smoke_ida).";
    decl.n_params = 3;
    decl.params = params;
    decl.vtable = &vtable;
    manifest.abi_major = ALULA_ABI_MAJOR;
    manifest.abi_minor = ALULA_ABI_MINOR;
    manifest.plugin_name = "conformance harness";
    manifest.plugin_version = "-";
    manifest.n_types = 1;
    manifest.types = &decl;
    plugin.path = "<conformance harness>";
    plugin.manifest = &manifest;
    plugin.types.push_back(decl);
    entry.decl = &decl;
    entry.plugin = &plugin;
  }
};

}  // namespace

const TypeEntry& lumped_body_type() {
  static const BodyType t;
  return t.entry;
}

const BodyTrack* body_track(const Instance& inst) {
  if (inst.type != &lumped_body_type()) return nullptr;
  return &static_cast<const Body*>(inst.self)->track;
}

}  // namespace alula::kernel::conformance
