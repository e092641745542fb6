// Exact Jacobians (and time derivatives) of a residual written once, templated over its
// scalar.
//
// A contribution writes its residual as a callable
//     f(const alula::EvalT<S>& e, S* out)      (or: [&](const auto& e, auto* out))
// for S = double and S = alula::ad::Dual<...>: it assigns or adds the n_rows =
// 6 nn + ni entries of its residual into out, which the SDK has zeroed. It may return
// void or an alula_status (anything but ALULA_OK stops the helper, which returns it).
// The helpers below then give
//   evaluate        the double residual (the residual hook), added into the kernel's f;
//   jacobian        every column of alpha dF/dy + beta dF/dy' in the local numbering of
//                   alula/abi.h, written through the jacobian writer;
//   time_derivatives  dF/dt and d2F/dt2 along the node motion (constraints' levels);
//   constraint_residual / constraint_jacobian  the hooks of a constraint at ev.level.
//
// How the columns are formed. Columns are processed N at a time; column j of a chunk is
// direction j of a Dual<N>, seeded as
//   12n+0..2  position          x     += alpha e_k
//   12n+3..5  rotation          R     += alpha [e_k x] R   (spatial virtual rotation)
//   12n+6..8  velocity          v     += alpha e_k,  a     += beta e_k
//   12n+9..11 angular velocity  w     += alpha e_k,  w_dot += beta e_k
//   12nn+k    internal          q_k   += alpha,      q_dot_k += beta
// so one evaluation yields alpha dF/dy + beta dF/dy' directly, whatever alpha, beta.
// Seeding R to first order off SO(3) is exact for first derivatives: only the tangent
// direction [e_k x] R enters.
//
// Time. alula::EvalT<S>::t is a double, so a residual that depends on time explicitly
// cannot see the time direction through it. Every helper passes an EvalAD<S> (an
// EvalT<S> with `S time`); a callable that takes `const auto& e` and reads the time as
// time_of(e) gets it as a dual where that matters (time_derivatives, constraint levels
// 1 and 2) and as the constant e.t otherwise. A callable that takes
// `const alula::EvalT<S>&` still works but its explicit time dependence is then
// invisible to time_derivatives. Drives: ask the host for (value, d/dt, d2/dt2) at
// value(time_of(e)) and turn them into a scalar with drive_value().
//
// Workspace<N> owns every buffer, allocated once in its constructor; no helper allocates.
// A workspace is scratch memory: one per instance and thread. Every call reloads it
// from the alula_eval (values and zero gradients), so a callable that throws midway
// leaves nothing stale behind.
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

#include "alula/abi.h"
#include "alula/autodiff.hpp"
#include "alula/node.hpp"
#include "alula/rotation.hpp"

namespace alula::ad {

// EvalT<S> with the time as a scalar of the evaluation type (see "Time" above).
template <class S>
struct EvalAD : EvalT<S> {
  S time = S(0.0);
};

template <class S>
S time_of(const EvalT<S>& e) {
  return S(e.t);
}
template <class S>
S time_of(const EvalAD<S>& e) {
  return e.time;
}

// A drive d(t) known by its value f0 and derivatives f1, f2 at value(t), as a scalar of
// t's type: exact in the value and the first two time derivatives, which is all a
// constraint's levels 0..2 need (the truncated third derivative never reaches them).
inline double drive_value(double, double f0, double, double) {
  return f0;
}
template <int N, class T>
Dual<N, T> drive_value(const Dual<N, T>& t, double f0, double f1, double f2) {
  // f(t0 + dt) = f(t0) + f'(t0) dt with both f and f' themselves expanded about the
  // inner value: the recursion drops the (unknown) third derivative.
  return Dual<N, T>(drive_value(t.val, f0, f1, f2),
                    t.grad * drive_value(t.val, f1, f2, 0.0));
}

namespace detail {

// The evaluation data of one scalar type.
template <class S>
struct Buffers {
  std::vector<NodeT<S>> nodes;
  std::vector<S> q, q_dot, out;
  void allocate(std::size_t nn, std::size_t ni) {
    nodes.resize(nn);
    q.resize(ni);
    q_dot.resize(ni);
    out.resize(6 * nn + ni);
  }
  void zero_out() { std::fill(out.begin(), out.end(), S(0.0)); }
};

// Values from the boundary, zero derivatives.
template <class S>
void load(Buffers<S>& b, const alula_eval& ev) {
  for (std::size_t n = 0; n < b.nodes.size(); ++n) {
    const alula_node_state& s = ev.nodes[n];
    NodeT<S>& o = b.nodes[n];
    for (int i = 0; i < 3; ++i) {
      o.x[i] = S(s.x[i]);
      o.v[i] = S(s.v[i]);
      o.w[i] = S(s.w[i]);
      o.a[i] = S(s.a[i]);
      o.w_dot[i] = S(s.w_dot[i]);
      for (int j = 0; j < 3; ++j) o.R(i, j) = S(s.R[i + 3 * j]);  // column-major
    }
  }
  for (std::size_t k = 0; k < b.q.size(); ++k) {
    b.q[k] = S(ev.q ? ev.q[k] : 0.0);
    b.q_dot[k] = S(ev.q_dot ? ev.q_dot[k] : 0.0);
  }
}

template <class S>
EvalAD<S> make_eval(const Buffers<S>& b, const alula_eval& ev, const S& time) {
  EvalAD<S> e;
  e.t = ev.t;
  e.lambda = ev.lambda;
  e.analysis = ev.analysis;
  e.level = ev.level;
  e.nodes = std::span<const NodeT<S>>(b.nodes.data(), b.nodes.size());
  e.q = std::span<const S>(b.q.data(), b.q.size());
  e.q_dot = std::span<const S>(b.q_dot.data(), b.q_dot.size());
  e.time = time;
  return e;
}

template <class S>
Dual<1, S> dual1(const S& v, const S& d) {
  Dual<1, S> r(v);
  r.grad[0] = d;
  return r;
}

// Attach the time direction of the motion to a state: x' = v, R' = [w x] R, v' = a,
// w' = w_dot, q' = q_dot, and zero for the rates' own rates (a' = w_dot' = q_dot' = 0:
// the kernel knows no jerk). First derivatives of every row are therefore exact; the
// second derivative (lifting twice) is exact for rows that depend on x, R, q and t
// only, which is what a holonomic constraint's g is.
template <class S>
void lift(const Buffers<S>& in, Buffers<Dual<1, S>>& out) {
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const NodeT<S>& a = in.nodes[n];
    NodeT<Dual<1, S>>& o = out.nodes[n];
    const Mat3T<S> R_dot = so3::skew(a.w) * a.R;
    for (int i = 0; i < 3; ++i) {
      o.x[i] = dual1(a.x[i], a.v[i]);
      o.v[i] = dual1(a.v[i], a.a[i]);
      o.w[i] = dual1(a.w[i], a.w_dot[i]);
      o.a[i] = dual1(a.a[i], S(0.0));
      o.w_dot[i] = dual1(a.w_dot[i], S(0.0));
      for (int j = 0; j < 3; ++j) o.R(i, j) = dual1(a.R(i, j), R_dot(i, j));
    }
  }
  for (std::size_t k = 0; k < in.q.size(); ++k) {
    out.q[k] = dual1(in.q[k], in.q_dot[k]);
    out.q_dot[k] = dual1(in.q_dot[k], S(0.0));
  }
}

// Set (or clear, with alpha = beta = 0) the seed of local column `col` in direction j.
template <int N>
void seed(Buffers<Dual<N>>& b, alula_index col, int j, double alpha, double beta) {
  const auto nn = static_cast<alula_index>(b.nodes.size());
  if (col >= 12 * nn) {
    const auto k = static_cast<std::size_t>(col - 12 * nn);
    b.q[k].grad[j] = alpha;
    b.q_dot[k].grad[j] = beta;
    return;
  }
  NodeT<Dual<N>>& nd = b.nodes[static_cast<std::size_t>(col / 12)];
  const int c = static_cast<int>(col % 12), k = c % 3;
  switch (c / 3) {
    case 0:
      nd.x[k].grad[j] = alpha;
      break;
    case 1:
      // d R = alpha [e_k x] R: column m of R becomes alpha e_k x R.col(m).
      for (int m = 0; m < 3; ++m) {
        const Vec3 r(nd.R(0, m).val, nd.R(1, m).val, nd.R(2, m).val);
        const Vec3 d = alpha * Vec3::Unit(k).cross(r);
        for (int i = 0; i < 3; ++i) nd.R(i, m).grad[j] = d[i];
      }
      break;
    case 2:
      nd.v[k].grad[j] = alpha;
      nd.a[k].grad[j] = beta;
      break;
    default:
      nd.w[k].grad[j] = alpha;
      nd.w_dot[k].grad[j] = beta;
      break;
  }
}

inline bool column_is_zero(const double* c, alula_index rows) {
  for (alula_index r = 0; r < rows; ++r)
    if (c[r] != 0.0) return false;
  return true;
}

// Write nc columns (column-major, ld = rows) starting at local column c0, one
// add_block per run of columns that are not identically zero.
inline void write_columns(const alula_jacobian_writer& jw, const double* block,
                          alula_index rows, alula_index c0, int nc) {
  int j = 0;
  while (j < nc) {
    while (j < nc && column_is_zero(block + j * rows, rows)) ++j;
    const int start = j;
    while (j < nc && !column_is_zero(block + j * rows, rows)) ++j;
    if (j == start) continue;
    if (jw.add_block) {
      jw.add_block(jw.ctx, 0, c0 + start, rows, j - start, block + start * rows, rows);
    } else {
      for (int m = start; m < j; ++m)
        for (alula_index r = 0; r < rows; ++r)
          if (block[m * rows + r] != 0.0) jw.add(jw.ctx, r, c0 + m, block[m * rows + r]);
    }
  }
}

template <class F, class S>
alula_status invoke(F& f, const EvalAD<S>& e, S* out) {
  using R = std::invoke_result_t<F&, const EvalAD<S>&, S*>;
  if constexpr (std::is_void_v<R>) {
    f(e, out);
    return ALULA_OK;
  } else {
    static_assert(std::is_same_v<R, alula_status>,
                  "residual callable must return void or alula_status");
    return f(e, out);
  }
}

}  // namespace detail

// Buffers for one instance: nn nodes, ni internal unknowns, chunks of N columns.
template <int N>
class Workspace {
  static_assert(N >= 1, "Workspace<N>: N >= 1");

 public:
  Workspace(alula_index n_nodes, alula_index n_internal)
      : nn_(n_nodes < 0 ? 0 : n_nodes), ni_(n_internal < 0 ? 0 : n_internal) {
    const auto nn = static_cast<std::size_t>(nn_), ni = static_cast<std::size_t>(ni_);
    plain.allocate(nn, ni);
    dual.allocate(nn, ni);
    rate.allocate(nn, ni);
    rate2.allocate(nn, ni);
    rate_dual.allocate(nn, ni);
    block.resize(static_cast<std::size_t>(n_rows()) * N);
  }

  alula_index n_nodes() const { return nn_; }
  alula_index n_internal() const { return ni_; }
  alula_index n_rows() const { return 6 * nn_ + ni_; }
  alula_index n_cols() const { return 12 * nn_ + ni_; }
  // Whether an evaluation has this workspace's sizes.
  bool fits(const alula_eval& ev) const {
    return ev.n_nodes == nn_ && ev.n_internal == ni_ && (nn_ == 0 || ev.nodes != nullptr);
  }

  // Scratch, one set per scalar type the helpers evaluate with. Public for the helpers
  // below; not an interface.
  detail::Buffers<double> plain;
  detail::Buffers<Dual<N>> dual;
  detail::Buffers<Dual<1>> rate;
  detail::Buffers<Dual<1, Dual<1>>> rate2;
  detail::Buffers<Dual<1, Dual<N>>> rate_dual;
  std::vector<double> block;  // n_rows x N, column-major

 private:
  alula_index nn_, ni_;
};

// The double residual, ADDED into out (n_rows entries), as the residual hook wants.
template <int N, class F>
alula_status evaluate(Workspace<N>& ws, const alula_eval& ev, F&& f, double* out) {
  if (!ws.fits(ev)) return ALULA_FATAL;
  auto& b = ws.plain;
  detail::load(b, ev);
  b.zero_out();
  const EvalAD<double> e = detail::make_eval(b, ev, ev.t);
  const alula_status st = detail::invoke(f, e, b.out.data());
  if (st != ALULA_OK) return st;
  for (std::size_t r = 0; r < b.out.size(); ++r) out[r] += b.out[r];
  return ALULA_OK;
}

// alpha dF/dy + beta dF/dy' through jw, in chunks of N columns (see the top of the
// file); identically zero columns are skipped.
template <int N, class F>
alula_status jacobian(Workspace<N>& ws, const alula_eval& ev, double alpha, double beta,
                      const alula_jacobian_writer& jw, F&& f) {
  if (!ws.fits(ev)) return ALULA_FATAL;
  auto& b = ws.dual;
  detail::load(b, ev);
  const EvalAD<Dual<N>> e = detail::make_eval(b, ev, Dual<N>(ev.t));
  const alula_index rows = ws.n_rows(), cols = ws.n_cols();
  for (alula_index c0 = 0; c0 < cols; c0 += N) {
    const int nc = static_cast<int>(std::min<alula_index>(N, cols - c0));
    for (int j = 0; j < nc; ++j) detail::seed(b, c0 + j, j, alpha, beta);
    b.zero_out();
    const alula_status st = detail::invoke(f, e, b.out.data());
    for (int j = 0; j < nc; ++j) detail::seed(b, c0 + j, j, 0.0, 0.0);
    if (st != ALULA_OK) return st;
    for (int j = 0; j < nc; ++j)
      for (alula_index r = 0; r < rows; ++r)
        ws.block[static_cast<std::size_t>(j * rows + r)] =
            b.out[static_cast<std::size_t>(r)].grad[j];
    detail::write_columns(jw, ws.block.data(), rows, c0, nc);
  }
  return ALULA_OK;
}

// Total time derivatives of every row along the motion (lift() above), ASSIGNED to d1
// and d2 (n_rows entries each; either may be null). d1 is exact for every row; d2 for
// rows that depend on x, R, q and t only (no jerk is known), i.e. a constraint's g.
template <int N, class F>
alula_status time_derivatives(Workspace<N>& ws, const alula_eval& ev, F&& f, double* d1,
                              double* d2 = nullptr) {
  if (!ws.fits(ev)) return ALULA_FATAL;
  detail::load(ws.plain, ev);
  detail::lift(ws.plain, ws.rate);
  if (d2 == nullptr) {
    auto& b = ws.rate;
    b.zero_out();
    const auto e = detail::make_eval(b, ev, detail::dual1(ev.t, 1.0));
    const alula_status st = detail::invoke(f, e, b.out.data());
    if (st != ALULA_OK) return st;
    if (d1)
      for (std::size_t r = 0; r < b.out.size(); ++r) d1[r] = b.out[r].grad[0];
    return ALULA_OK;
  }
  auto& b = ws.rate2;
  detail::lift(ws.rate, b);
  b.zero_out();
  const Dual<1> t1 = detail::dual1(ev.t, 1.0);
  const auto e = detail::make_eval(b, ev, detail::dual1(t1, Dual<1>(1.0)));
  const alula_status st = detail::invoke(f, e, b.out.data());
  if (st != ALULA_OK) return st;
  for (std::size_t r = 0; r < b.out.size(); ++r) {
    if (d1) d1[r] = b.out[r].val.grad[0];
    d2[r] = b.out[r].grad[0].grad[0];
  }
  return ALULA_OK;
}

// The residual hook of a constraint whose callable writes g in rows 6 nn + k and the
// reactions in the node rows: ADDS to out the node rows as they are and, in the
// constraint rows, the ev.level-th time derivative of g (level 0, 1 or 2).
template <int N, class F>
alula_status constraint_residual(Workspace<N>& ws, const alula_eval& ev, F&& f,
                                 double* out) {
  if (!ws.fits(ev)) return ALULA_FATAL;
  if (ev.level == 0) return evaluate(ws, ev, f, out);
  if (ev.level != 1 && ev.level != 2) return ALULA_FATAL;
  const std::size_t node_rows = 6 * static_cast<std::size_t>(ws.n_nodes());
  detail::load(ws.plain, ev);
  detail::lift(ws.plain, ws.rate);
  if (ev.level == 1) {
    auto& b = ws.rate;
    b.zero_out();
    const auto e = detail::make_eval(b, ev, detail::dual1(ev.t, 1.0));
    const alula_status st = detail::invoke(f, e, b.out.data());
    if (st != ALULA_OK) return st;
    for (std::size_t r = 0; r < b.out.size(); ++r)
      out[r] += r < node_rows ? b.out[r].val : b.out[r].grad[0];
    return ALULA_OK;
  }
  auto& b = ws.rate2;
  detail::lift(ws.rate, b);
  b.zero_out();
  const Dual<1> t1 = detail::dual1(ev.t, 1.0);
  const auto e = detail::make_eval(b, ev, detail::dual1(t1, Dual<1>(1.0)));
  const alula_status st = detail::invoke(f, e, b.out.data());
  if (st != ALULA_OK) return st;
  for (std::size_t r = 0; r < b.out.size(); ++r)
    out[r] += r < node_rows ? b.out[r].val.val : b.out[r].grad[0].grad[0];
  return ALULA_OK;
}

// The Jacobian hook of such a constraint. Level 0: jacobian(). Level 1: the Jacobian of
// (node rows, dg/dt), from a Dual<1, Dual<N>>: the inner Dual<N> carries the column
// seeds, the outer direction the motion built from the seeded state (so dg/dt =
// G(x, R) (v, w) + g_t is differentiated in x, R and in v, w alike). Level 2 is not
// required by the ABI and returns ALULA_FATAL.
template <int N, class F>
alula_status constraint_jacobian(Workspace<N>& ws, const alula_eval& ev, double alpha,
                                 double beta, const alula_jacobian_writer& jw, F&& f) {
  if (!ws.fits(ev)) return ALULA_FATAL;
  if (ev.level == 0) return jacobian(ws, ev, alpha, beta, jw, f);
  if (ev.level != 1) return ALULA_FATAL;
  auto& b = ws.dual;
  auto& l = ws.rate_dual;
  detail::load(b, ev);
  const auto e = detail::make_eval(l, ev, detail::dual1(Dual<N>(ev.t), Dual<N>(1.0)));
  const alula_index rows = ws.n_rows(), cols = ws.n_cols(), node_rows = 6 * ws.n_nodes();
  for (alula_index c0 = 0; c0 < cols; c0 += N) {
    const int nc = static_cast<int>(std::min<alula_index>(N, cols - c0));
    for (int j = 0; j < nc; ++j) detail::seed(b, c0 + j, j, alpha, beta);
    detail::lift(b, l);
    l.zero_out();
    const alula_status st = detail::invoke(f, e, l.out.data());
    for (int j = 0; j < nc; ++j) detail::seed(b, c0 + j, j, 0.0, 0.0);
    if (st != ALULA_OK) return st;
    for (int j = 0; j < nc; ++j)
      for (alula_index r = 0; r < rows; ++r) {
        const auto& o = l.out[static_cast<std::size_t>(r)];
        ws.block[static_cast<std::size_t>(j * rows + r)] =
            r < node_rows ? o.val.grad[j] : o.grad[0].grad[j];
      }
    detail::write_columns(jw, ws.block.data(), rows, c0, nc);
  }
  return ALULA_OK;
}

}  // namespace alula::ad
