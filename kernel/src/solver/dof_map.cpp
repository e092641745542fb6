#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

const char* layout_name(Layout l) {
  switch (l) {
    case Layout::Static:
      return "static";
    case Layout::DynamicGGL:
      return "ggl";
    case Layout::DynamicIndex3:
      return "index3";
  }
  return "?";
}

DofMap DofMap::build(const Model& m, Layout layout) {
  DofMap d;
  d.layout = layout;
  auto add = [&](alula_index count, DofKind k, double s = 1.0) {
    const alula_index first = d.n;
    for (alula_index i = 0; i < count; ++i) {
      d.kind.push_back(k);
      d.scale.push_back(s);
    }
    d.n += count;
    return first;
  };
  d.nodes.resize(m.nodes.size());
  for (auto& nd : d.nodes) {
    nd.x = add(3, DofKind::Position);
    if (d.dynamic()) {
      nd.rot = add(4, DofKind::Quaternion);
      nd.v = add(3, DofKind::Velocity);
      nd.w = add(3, DofKind::AngularVelocity);
    } else {
      nd.rot = add(3, DofKind::Rotation);
    }
  }
  d.first_internal.assign(m.instances.size(), -1);
  d.first_mu.assign(m.instances.size(), -1);
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const Instance& inst = *m.instances[i];
    const int kind = inst.kind();
    if (kind != ALULA_KIND_CONTRIBUTION && kind != ALULA_KIND_CONSTRAINT) continue;
    const alula_index ni = inst.info.n_internal;
    if (ni == 0) continue;
    d.first_internal[i] = d.n;
    for (alula_index k = 0; k < ni; ++k) {
      DofKind dk = kind == ALULA_KIND_CONSTRAINT ? DofKind::Multiplier
                                                 : DofKind::InternalAlgebraic;
      if (kind == ALULA_KIND_CONTRIBUTION && inst.info.internal_class != nullptr) {
        const int32_t c = inst.info.internal_class[k];
        dk = c == ALULA_INTERNAL_DIFFERENTIAL ? DofKind::InternalDifferential
             : c == ALULA_INTERNAL_MULTIPLIER ? DofKind::Multiplier
                                              : DofKind::InternalAlgebraic;
      }
      const double s =
          inst.info.internal_scale != nullptr ? inst.info.internal_scale[k] : 1.0;
      add(1, dk, s);
    }
    if (kind == ALULA_KIND_CONSTRAINT && layout == Layout::DynamicGGL)
      d.first_mu[i] = add(ni, DofKind::Multiplier);
  }
  return d;
}

}  // namespace alula::kernel
