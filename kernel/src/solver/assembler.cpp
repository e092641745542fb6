#include "alula/kernel/solver/assembler.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "alula/config/format.hpp"
#include "alula/kernel/error.hpp"
#include "alula/kernel/solver/quaternion.hpp"

namespace alula::kernel {
namespace {

// Adds entries into a preallocated dense local Jacobian (no allocation, no checks
// beyond the local range, which the conformance harness tests).
struct LocalWriter {
  Eigen::MatrixXd* J;
  bool out_of_range = false;
  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    auto* w = static_cast<LocalWriter*>(ctx);
    if (r < 0 || c < 0 || r >= w->J->rows() || c >= w->J->cols()) {
      w->out_of_range = w->out_of_range || v != 0.0;
      return;
    }
    (*w->J)(r, c) += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* values, alula_index ld) {
    auto* w = static_cast<LocalWriter*>(ctx);
    if (r0 < 0 || c0 < 0 || r0 + nr > w->J->rows() || c0 + nc > w->J->cols()) {
      for (alula_index j = 0; j < nc; ++j)
        for (alula_index i = 0; i < nr; ++i) add(ctx, r0 + i, c0 + j, values[i + j * ld]);
      return;
    }
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) (*w->J)(r0 + i, c0 + j) += values[i + j * ld];
  }
};

}  // namespace

long concurrent_assembly_work(const Model& m) {
  long work = 0;
  for (const auto& inst : m.instances) {
    const int kind = inst->kind();
    if (kind != ALULA_KIND_CONTRIBUTION && kind != ALULA_KIND_CONSTRAINT) continue;
    if ((inst->type->decl->flags & ALULA_FLAG_CONCURRENT) == 0) continue;
    work += static_cast<long>(inst->n_rows()) * static_cast<long>(inst->n_cols());
  }
  return work;
}

Assembler::Assembler(const Model& m, const DofMap& d, BlockFilter filter)
    : m_(m), dofs_(d) {
  build_blocks(filter);
  build_pattern();
  // Level-0 blocks of concurrent types may be evaluated in parallel: each has its own
  // buffers and instance. A GGL constraint's level-1 block shares the instance of its
  // level-0 block, so it stays serial, as do the types that do not declare the flag.
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const Block& b = blocks_[k];
    const bool concurrent = (b.inst->type->decl->flags & ALULA_FLAG_CONCURRENT) != 0;
    (concurrent && b.level == 0 ? parallel_ : serial_).push_back(k);
  }
  errors_.resize(parallel_.size());
}

namespace {

// Sets the calling thread's OpenMP team size to one for its lifetime (the regions a hook
// opens from this thread then run serially) and restores the previous size.
class OneThreadScope {
 public:
  OneThreadScope() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  OneThreadScope(const OneThreadScope&) = delete;
  OneThreadScope& operator=(const OneThreadScope&) = delete;
  ~OneThreadScope() { omp_set_num_threads(previous_); }

 private:
  int previous_;
};

}  // namespace

template <class Work>
void Assembler::for_each_block(ParallelChoice& choice, Work&& work) {
  const auto n = static_cast<long>(parallel_.size());
  if (n < 2 || omp_get_max_threads() < 2) {
    for (Block& b : blocks_) work(b);
    return;
  }
  const bool parallel = choice.parallel_next();
  const ParallelTimer timer(choice, parallel);
  if (!parallel) {
    // The whole pass on one thread, the plugins' own OpenMP regions included (uvlm's
    // velocity loops inside the coupling's residual): with the team's count left in
    // place they opened a team the clock had not timed. The hover down-stroke at two
    // threads with the other core busy: 42.5 s wall before, 30.8 s after (26.1 s at one
    // thread; uvlm's loops outside the passes, at the aerodynamic steps, still use the
    // team).
    const OneThreadScope one_thread;
    for (Block& b : blocks_) work(b);
    return;
  }
  std::fill(errors_.begin(), errors_.end(), nullptr);
  // Dynamic chunks: the blocks' costs differ by orders of magnitude (a shell against a
  // gravity load).
#pragma omp parallel for schedule(dynamic, 8)
  for (long k = 0; k < n; ++k) {
    try {
      work(blocks_[parallel_[static_cast<std::size_t>(k)]]);
    } catch (...) {
      errors_[static_cast<std::size_t>(k)] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
  for (std::size_t k : serial_) work(blocks_[k]);
}

void Assembler::build_blocks(BlockFilter filter) {
  const bool dyn = dofs_.dynamic();
  for (std::size_t i = 0; i < m_.instances.size(); ++i) {
    const Instance& inst = *m_.instances[i];
    const int kind = inst.kind();
    if (kind != ALULA_KIND_CONTRIBUTION && kind != ALULA_KIND_CONSTRAINT) continue;
    if (filter == BlockFilter::ConstraintsOnly && kind != ALULA_KIND_CONSTRAINT) continue;
    const int levels =
        (kind == ALULA_KIND_CONSTRAINT && dofs_.layout == Layout::DynamicGGL) ? 2 : 1;
    for (int level = 0; level < levels; ++level) {
      Block b;
      b.inst = &inst;
      b.index = i;
      b.level = level;
      b.scale_internal_rows =
          kind == ALULA_KIND_CONSTRAINT && dofs_.layout == Layout::DynamicIndex3;
      b.multiplier_first = level == 0 ? dofs_.first_internal[i] : dofs_.first_mu[i];
      const alula_index nn = inst.info.n_nodes, ni = inst.info.n_internal;
      for (alula_index k = 0; k < nn; ++k) {
        const NodeDofs& nd = dofs_.nodes[static_cast<std::size_t>(inst.info.nodes[k])];
        if (level == 0) {
          for (int c = 0; c < 3; ++c) b.row_target.push_back((dyn ? nd.v : nd.x) + c);
          for (int c = 0; c < 3; ++c) b.row_target.push_back((dyn ? nd.w : nd.rot) + c);
        } else {
          for (int c = 0; c < 3; ++c) b.row_target.push_back(nd.x + c);
          for (int c = 0; c < 4; ++c) b.row_target.push_back(nd.rot + c);
        }
        for (int c = 0; c < 3; ++c) b.col_target.push_back(nd.x + c);
        for (int c = 0; c < (dyn ? 4 : 3); ++c) b.col_target.push_back(nd.rot + c);
        if (dyn) {
          for (int c = 0; c < 3; ++c) b.col_target.push_back(nd.v + c);
          for (int c = 0; c < 3; ++c) b.col_target.push_back(nd.w + c);
        }
      }
      for (alula_index k = 0; k < ni; ++k) {
        b.row_target.push_back(b.multiplier_first + k);
        b.col_target.push_back(b.multiplier_first + k);
      }
      b.in.nodes.resize(static_cast<std::size_t>(nn));
      b.in.q.assign(static_cast<std::size_t>(ni), 0.0);
      b.in.q_dot.assign(static_cast<std::size_t>(ni), 0.0);
      b.f.setZero(inst.n_rows());
      b.f_tr.setZero(static_cast<alula_index>(b.row_target.size()));
      b.J.setZero(inst.n_rows(), inst.n_cols());
      build_mask(b);
      b.J_chain.setZero(inst.n_rows(), static_cast<alula_index>(b.col_target.size()));
      b.J_tr.setZero(static_cast<alula_index>(b.row_target.size()),
                     static_cast<alula_index>(b.col_target.size()));
      blocks_.push_back(std::move(b));
    }
  }
}

// The declared pattern through the same maps as the Jacobian: a local row lands on its
// transformed rows (level 1 spreads a moment row over the four quaternion rows), a local
// column on its chained columns (a rotation column over the four quaternion columns).
void Assembler::build_mask(Block& b) const {
  const alula_instance_info& info = b.inst->info;
  b.mask.clear();
  if (info.n_pattern < 0) return;
  const alula_index nn = info.n_nodes;
  const bool dyn = dofs_.dynamic();
  const auto nr = static_cast<alula_index>(b.row_target.size());
  const auto nc = static_cast<alula_index>(b.col_target.size());
  b.mask.assign(static_cast<std::size_t>(nr * nc), 0);
  const auto rows_of = [&](alula_index r, alula_index out[4]) {
    if (b.level == 0) {
      out[0] = r;
      return 1;
    }
    if (r >= 6 * nn) {
      out[0] = 7 * nn + (r - 6 * nn);
      return 1;
    }
    const alula_index k = r / 6, i = r % 6;
    if (i < 3) {
      out[0] = 7 * k + i;
      return 1;
    }
    for (int q = 0; q < 4; ++q) out[q] = 7 * k + 3 + q;
    return 4;
  };
  const auto cols_of = [&](alula_index c, alula_index out[4]) {
    if (c >= 12 * nn) {
      out[0] = (dyn ? 13 : 6) * nn + (c - 12 * nn);
      return 1;
    }
    const alula_index k = c / 12, j = c % 12;
    if (!dyn) {
      out[0] = 6 * k + j % 6;  // the velocity columns share the static ones
      return 1;
    }
    if (j < 3) {
      out[0] = 13 * k + j;
      return 1;
    }
    if (j < 6) {
      for (int q = 0; q < 4; ++q) out[q] = 13 * k + 3 + q;
      return 4;
    }
    out[0] = 13 * k + 7 + (j - 6);
    return 1;
  };
  const auto set = [&](alula_index r, alula_index c) {
    if (r >= 0 && r < nr && c >= 0 && c < nc)
      b.mask[static_cast<std::size_t>(c * nr + r)] = 1;
  };
  for (alula_index k = 0; k < info.n_pattern; ++k) {
    alula_index rs[4], cs[4];
    const int n_r = rows_of(info.pattern_rows[k], rs);
    const int n_c = cols_of(info.pattern_cols[k], cs);
    for (int i = 0; i < n_r; ++i)
      for (int j = 0; j < n_c; ++j) set(rs[i], cs[j]);
  }
  if (b.level == 1)  // block_jacobian's d(1/2 Xi(q) m)/dq on each node's quaternion
    for (alula_index k = 0; k < nn; ++k)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) set(7 * k + 3 + i, 13 * k + 3 + j);
}

void Assembler::build_pattern() {
  std::vector<std::pair<alula_index, alula_index>> entries;  // (col, row)
  for (const Block& b : blocks_) {
    std::size_t k = 0;
    for (alula_index c : b.col_target)
      for (alula_index r : b.row_target)
        if (b.mask.empty() || b.mask[k++] != 0) entries.emplace_back(c, r);
  }
  if (dofs_.dynamic()) {
    for (const NodeDofs& nd : dofs_.nodes) {
      for (int i = 0; i < 3; ++i) {
        entries.emplace_back(nd.x + i, nd.x + i);
        entries.emplace_back(nd.v + i, nd.x + i);
      }
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) entries.emplace_back(nd.rot + j, nd.rot + i);
        for (int j = 0; j < 3; ++j) entries.emplace_back(nd.w + j, nd.rot + i);
      }
    }
  }
  // Every equation keeps its diagonal, so an unknown nothing acts on shows up as a
  // zero pivot named by describe_dof rather than as a structurally singular matrix.
  for (alula_index i = 0; i < dofs_.n; ++i) entries.emplace_back(i, i);
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());

  col_ptr_.assign(static_cast<std::size_t>(dofs_.n) + 1, 0);
  row_idx_.resize(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) {
    row_idx_[k] = entries[k].second;
    col_ptr_[static_cast<std::size_t>(entries[k].first) + 1]++;
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(dofs_.n); ++c)
    col_ptr_[c + 1] += col_ptr_[c];

  auto slot = [&](alula_index r, alula_index c) {
    const auto first = row_idx_.begin() + col_ptr_[static_cast<std::size_t>(c)];
    const auto last = row_idx_.begin() + col_ptr_[static_cast<std::size_t>(c) + 1];
    const auto it = std::lower_bound(first, last, r);
    return static_cast<alula_index>(it - row_idx_.begin());
  };
  diagonal_.resize(static_cast<std::size_t>(dofs_.n));
  for (alula_index i = 0; i < dofs_.n; ++i)
    diagonal_[static_cast<std::size_t>(i)] = slot(i, i);
  for (Block& b : blocks_) {
    b.slot.resize(b.row_target.size() * b.col_target.size());
    std::size_t k = 0;
    for (alula_index c : b.col_target)
      for (alula_index r : b.row_target) {
        b.slot[k] = b.mask.empty() || b.mask[k] != 0 ? slot(r, c) : -1;
        ++k;
      }
  }
  if (dofs_.dynamic()) {
    node_slots_.resize(dofs_.nodes.size());
    for (std::size_t n = 0; n < dofs_.nodes.size(); ++n) {
      const NodeDofs& nd = dofs_.nodes[n];
      NodeSlots& s = node_slots_[n];
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
          s.xx[i + 3 * j] = slot(nd.x + i, nd.x + j);
          s.xv[i + 3 * j] = slot(nd.x + i, nd.v + j);
        }
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) s.qq[i + 4 * j] = slot(nd.rot + i, nd.rot + j);
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) s.qw[i + 4 * j] = slot(nd.rot + i, nd.w + j);
    }
  }
}

void Assembler::load_inputs(Block& b, const State& s, const EvalContext& ctx) {
  const Instance& inst = *b.inst;
  for (alula_index k = 0; k < inst.info.n_nodes; ++k)
    b.in.nodes[static_cast<std::size_t>(k)] =
        s.nodes[static_cast<std::size_t>(inst.info.nodes[k])];
  if (b.level == 0) {
    const std::size_t ni = b.in.q.size();
    std::copy(s.q_of(inst), s.q_of(inst) + ni, b.in.q.begin());
    std::copy(s.q_dot_of(inst), s.q_dot_of(inst) + ni, b.in.q_dot.begin());
  } else {
    for (std::size_t k = 0; k < b.in.q.size(); ++k) {
      b.in.q[k] = ctx.y[static_cast<std::size_t>(b.multiplier_first) + k];
      b.in.q_dot[k] = 0.0;
    }
  }
}

void Assembler::chain_columns(Block& b, bool velocity_columns) {
  const alula_index nn = b.inst->info.n_nodes, ni = b.inst->info.n_internal;
  if (!dofs_.dynamic()) {
    const alula_index off = velocity_columns ? 6 : 0;
    for (alula_index k = 0; k < nn; ++k)
      b.J_chain.middleCols(6 * k, 6) = b.J.middleCols(12 * k + off, 6);
  } else {
    // (rotation columns are chained to the quaternion in jacobian(), which has q)
    for (alula_index k = 0; k < nn; ++k) {
      b.J_chain.middleCols(13 * k, 3) = b.J.middleCols(12 * k, 3);
      b.J_chain.middleCols(13 * k + 7, 6) = b.J.middleCols(12 * k + 6, 6);
    }
  }
  if (ni > 0) b.J_chain.rightCols(ni) = b.J.rightCols(ni);
}

void Assembler::transform_rows(Block& b, const EvalContext& ctx, bool jacobian) {
  const alula_index nn = b.inst->info.n_nodes, ni = b.inst->info.n_internal;
  const double s = b.scale_internal_rows ? ctx.cj : 1.0;
  if (b.level == 0) {
    if (jacobian) {
      b.J_tr = b.J_chain;
      if (ni > 0 && s != 1.0) b.J_tr.bottomRows(ni) *= s;
    } else {
      b.f_tr = b.f;
      if (ni > 0 && s != 1.0) b.f_tr.tail(ni) *= s;
    }
    return;
  }
  // GGL level 1: forces -> x kinematic rows, moments -> 1/2 Xi(q) -> q kinematic rows.
  for (alula_index k = 0; k < nn; ++k) {
    const NodeDofs& nd = dofs_.nodes[static_cast<std::size_t>(b.inst->info.nodes[k])];
    const Eigen::Vector4d q = Eigen::Map<const Eigen::Vector4d>(ctx.y + nd.rot);
    const Eigen::Matrix<double, 4, 3> half_xi = 0.5 * quat::xi(q);
    if (jacobian) {
      b.J_tr.middleRows(7 * k, 3) = b.J_chain.middleRows(6 * k, 3);
      b.J_tr.middleRows(7 * k + 3, 4) = half_xi * b.J_chain.middleRows(6 * k + 3, 3);
    } else {
      b.f_tr.segment(7 * k, 3) = b.f.segment(6 * k, 3);
      b.f_tr.segment(7 * k + 3, 4) = half_xi * b.f.segment(6 * k + 3, 3);
    }
  }
  if (ni > 0) {
    if (jacobian)
      b.J_tr.bottomRows(ni) = b.J_chain.bottomRows(ni);
    else
      b.f_tr.tail(ni) = b.f.tail(ni);
  }
}

void Assembler::residual(const State& s, const EvalContext& ctx, double* F) {
  const EvaluationScope scope(m_, s);
  ++stats_.residual_evaluations;
  std::fill(F, F + dofs_.n, 0.0);
  const bool dyn = dofs_.dynamic();
  if (dyn) {
    for (const NodeDofs& nd : dofs_.nodes) {
      for (int c = 0; c < 3; ++c) F[nd.x + c] = ctx.yp[nd.x + c] - ctx.y[nd.v + c];
      const Eigen::Vector4d q = Eigen::Map<const Eigen::Vector4d>(ctx.y + nd.rot);
      const Eigen::Vector3d w = Eigen::Map<const Eigen::Vector3d>(ctx.y + nd.w);
      const Eigen::Vector4d r =
          Eigen::Map<const Eigen::Vector4d>(ctx.yp + nd.rot) - 0.5 * quat::xi(q) * w;
      for (int c = 0; c < 4; ++c) F[nd.rot + c] = r[c];
    }
  }
  for_each_block(residual_choice_, [&](Block& b) { block_residual(b, s, ctx); });
  // Serial, in block order: the sums do not depend on the number of threads.
  for (const Block& b : blocks_)
    for (std::size_t r = 0; r < b.row_target.size(); ++r)
      F[b.row_target[r]] += b.f_tr[static_cast<alula_index>(r)];
}

void Assembler::block_residual(Block& b, const State& s, const EvalContext& ctx) {
  load_inputs(b, s, ctx);
  const int level = (b.level == 0 && b.inst->kind() == ALULA_KIND_CONSTRAINT)
                        ? ctx.constraint_level
                        : b.level;
  const alula_eval ev = b.in.eval(s.t, s.lambda, ctx.analysis, level);
  b.f.setZero();
  alula_message msg{};
  check_hook(*b.inst, b.inst->vt().residual(b.inst->self, &ev, b.f.data(), &msg), msg,
             "residual", &s);
  if (!b.f.allFinite())
    throw HookError(ALULA_FATAL, *b.inst, "residual",
                    "residual is not finite (t = " + config::short_number(s.t) +
                        ", lambda = " + config::short_number(s.lambda) + ")",
                    &s);
  transform_rows(b, ctx, false);
}

void Assembler::jacobian(const State& s, const EvalContext& ctx, double alpha,
                         double beta, double* values) {
  const EvaluationScope scope(m_, s);
  ++stats_.jacobian_evaluations;
  std::fill(values, values + nnz(), 0.0);
  const bool dyn = dofs_.dynamic();
  for_each_block(jacobian_choice_,
                 [&](Block& b) { block_jacobian(b, s, ctx, alpha, beta); });
  for (const Block& b : blocks_) scatter(b, values);
  if (dyn) {
    for (std::size_t n = 0; n < dofs_.nodes.size(); ++n) {
      const NodeDofs& nd = dofs_.nodes[n];
      const NodeSlots& s = node_slots_[n];
      for (int i = 0; i < 3; ++i) {
        values[s.xx[i + 3 * i]] += beta;
        values[s.xv[i + 3 * i]] -= alpha;
      }
      const Eigen::Vector4d q = Eigen::Map<const Eigen::Vector4d>(ctx.y + nd.rot);
      const Eigen::Vector3d w = Eigen::Map<const Eigen::Vector3d>(ctx.y + nd.w);
      const Eigen::Matrix4d qq =
          beta * Eigen::Matrix4d::Identity() - alpha * 0.5 * quat::omega_left(w);
      const Eigen::Matrix<double, 4, 3> qw = -alpha * 0.5 * quat::xi(q);
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) values[s.qq[i + 4 * j]] += qq(i, j);
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) values[s.qw[i + 4 * j]] += qw(i, j);
    }
  }
}

void Assembler::block_jacobian(Block& b, const State& s, const EvalContext& ctx,
                               double alpha, double beta) {
  const bool dyn = dofs_.dynamic();
  load_inputs(b, s, ctx);
  // Jacobians are of level 0 (and 1 for GGL's mu block); a static-layout projection
  // of level-1/2 rows uses G = the level-0 gradient, which is their d/du and d/da.
  const alula_eval ev = b.in.eval(s.t, s.lambda, ctx.analysis, b.level);
  call_jacobian(b, ev, alpha, beta, s);
  if (dyn) {
    // Rotation columns: theta_delta = (2/|q|^2) E(q) delta_q.
    for (alula_index k = 0; k < b.inst->info.n_nodes; ++k) {
      const NodeDofs& nd = dofs_.nodes[static_cast<std::size_t>(b.inst->info.nodes[k])];
      const Eigen::Vector4d q = Eigen::Map<const Eigen::Vector4d>(ctx.y + nd.rot);
      b.J_chain.middleCols(13 * k + 3, 4) =
          b.J.middleCols(12 * k + 3, 3) * quat::tangent_of(q);
    }
  }
  chain_columns(b);
  transform_rows(b, ctx, true);
  if (b.level == 1) {
    // d(1/2 Xi(q) m)/dq = 1/2 Omega_L(m), m the reaction moment of mu.
    b.f.setZero();
    alula_message msg2{};
    check_hook(*b.inst, b.inst->vt().residual(b.inst->self, &ev, b.f.data(), &msg2), msg2,
               "residual", &s);
    for (alula_index k = 0; k < b.inst->info.n_nodes; ++k)
      b.J_tr.block(7 * k + 3, 13 * k + 3, 4, 4) +=
          alpha * 0.5 * quat::omega_left(b.f.segment<3>(6 * k + 3));
  }
}

void Assembler::call_jacobian(Block& b, const alula_eval& ev, double alpha, double beta,
                              const State& s) {
  b.J.setZero();
  LocalWriter w{&b.J};
  alula_jacobian_writer jw{&w, &LocalWriter::add, &LocalWriter::add_block};
  alula_message msg{};
  check_hook(*b.inst, b.inst->vt().jacobian(b.inst->self, &ev, alpha, beta, &jw, &msg),
             msg, "jacobian", &s);
  if (w.out_of_range)
    throw HookError(ALULA_FATAL, *b.inst, "jacobian",
                    "Jacobian entry outside its local range", &s);
}

void Assembler::scatter(const Block& b, double* values) const {
  const std::size_t n = b.slot.size();
  const double* src = b.J_tr.data();
  if (b.mask.empty()) {
    for (std::size_t k = 0; k < n; ++k) values[b.slot[k]] += src[k];
    return;
  }
  for (std::size_t k = 0; k < n; ++k)
    if (b.slot[k] >= 0) values[b.slot[k]] += src[k];
}

void Assembler::acceleration_jacobian(const State& s, const EvalContext& ctx,
                                      double* values) {
  if (dofs_.dynamic())
    throw KernelError("internal: acceleration_jacobian needs the static layout");
  const EvaluationScope scope(m_, s);
  ++stats_.jacobian_evaluations;
  std::fill(values, values + nnz(), 0.0);
  for (Block& b : blocks_) {
    load_inputs(b, s, ctx);
    const alula_eval ev = b.in.eval(s.t, s.lambda, ctx.analysis, 0);
    const alula_index ni = b.inst->info.n_internal;
    if (b.inst->kind() == ALULA_KIND_CONSTRAINT) {
      // d(d2g/dt2)/da = G, reactions G^T: both from the level-0 Jacobian.
      call_jacobian(b, ev, 1.0, 0.0, s);
      chain_columns(b, false);
    } else {
      call_jacobian(b, ev, 1.0, 0.0, s);  // d/dq of algebraic internals
      if (b.J2.rows() != b.J.rows() || b.J2.cols() != b.J.cols())
        b.J2.resize(b.J.rows(), b.J.cols());
      b.J2 = b.J;
      call_jacobian(b, ev, 0.0, 1.0, s);  // d/da, d/dq' of differential internals
      chain_columns(b, true);
      const int32_t* cls = b.inst->info.internal_class;
      for (alula_index k = 0; k < ni; ++k) {
        const bool differential = cls != nullptr && cls[k] == ALULA_INTERNAL_DIFFERENTIAL;
        if (!differential)
          b.J_chain.col(b.J_chain.cols() - ni + k) = b.J2.col(b.J.cols() - ni + k);
      }
    }
    b.J_tr = b.J_chain;
    scatter(b, values);
  }
}

std::string Assembler::describe_dof(alula_index i) const {
  static const char* xyz[] = {"x", "y", "z"};
  for (std::size_t n = 0; n < dofs_.nodes.size(); ++n) {
    const NodeDofs& nd = dofs_.nodes[n];
    const std::string node = "node '" + m_.nodes[n].label + "' ";
    if (i >= nd.x && i < nd.x + 3) return node + "position " + xyz[i - nd.x];
    const int nr = dofs_.dynamic() ? 4 : 3;
    if (i >= nd.rot && i < nd.rot + nr)
      return node + (dofs_.dynamic() ? "quaternion " + std::to_string(i - nd.rot)
                                     : std::string("rotation ") + xyz[i - nd.rot]);
    if (dofs_.dynamic() && i >= nd.v && i < nd.v + 3)
      return node + "velocity " + xyz[i - nd.v];
    if (dofs_.dynamic() && i >= nd.w && i < nd.w + 3)
      return node + "angular velocity " + xyz[i - nd.w];
  }
  for (std::size_t k = 0; k < m_.instances.size(); ++k) {
    const Instance& inst = *m_.instances[k];
    const alula_index f = dofs_.first_internal[k], mu = dofs_.first_mu[k];
    const alula_index ni = inst.info.n_internal;
    const char* what =
        inst.kind() == ALULA_KIND_CONSTRAINT ? "multiplier " : "internal unknown ";
    if (f >= 0 && i >= f && i < f + ni)
      return what + std::to_string(i - f) + " of " + inst.describe();
    if (mu >= 0 && i >= mu && i < mu + ni)
      return "velocity multiplier " + std::to_string(i - mu) + " of " + inst.describe();
  }
  return "unknown " + std::to_string(i);
}

}  // namespace alula::kernel
