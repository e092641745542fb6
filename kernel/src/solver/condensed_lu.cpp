#include "alula/kernel/solver/condensed_lu.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "alula/kernel/error.hpp"

namespace alula::kernel {
namespace {

using Mat = Eigen::Map<Eigen::MatrixXd>;

// Dense LU with partial pivoting of the m x m column-major block a, in place (unit
// lower L below the diagonal, U on and above), row interchanges in piv. False when a
// pivot is zero to working precision against the block's largest entry.
bool dense_lu(double* a, alula_index m, alula_index* piv) {
  double amax = 0.0;
  for (alula_index k = 0; k < m * m; ++k) amax = std::max(amax, std::abs(a[k]));
  if (!(amax > 0.0) || !std::isfinite(amax)) return false;
  const double tiny = 1e-14 * amax;
  const auto at = [&](alula_index i, alula_index j) -> double& { return a[i + j * m]; };
  for (alula_index k = 0; k < m; ++k) {
    alula_index p = k;
    for (alula_index i = k + 1; i < m; ++i)
      if (std::abs(at(i, k)) > std::abs(at(p, k))) p = i;
    piv[k] = p;
    if (!(std::abs(at(p, k)) > tiny)) return false;
    if (p != k)
      for (alula_index j = 0; j < m; ++j) std::swap(at(k, j), at(p, j));
    const double inv = 1.0 / at(k, k);
    for (alula_index i = k + 1; i < m; ++i) at(i, k) *= inv;
    for (alula_index j = k + 1; j < m; ++j) {
      const double u = at(k, j);
      if (u == 0.0) continue;
      for (alula_index i = k + 1; i < m; ++i) at(i, j) -= at(i, k) * u;
    }
  }
  return true;
}

// x <- A^-1 x for the factors of dense_lu, ncol right-hand sides of leading dimension
// m (column-major).
void dense_lu_solve(const double* a, alula_index m, const alula_index* piv, double* x,
                    alula_index ncol) {
  for (alula_index c = 0; c < ncol; ++c) {
    double* v = x + c * m;
    for (alula_index k = 0; k < m; ++k)
      if (piv[k] != k) std::swap(v[k], v[piv[k]]);
    for (alula_index j = 0; j < m; ++j) {
      const double vj = v[j];
      if (vj == 0.0) continue;
      for (alula_index i = j + 1; i < m; ++i) v[i] -= a[i + j * m] * vj;
    }
    for (alula_index j = m - 1; j >= 0; --j) {
      v[j] /= a[j + j * m];
      const double vj = v[j];
      if (vj == 0.0) continue;
      for (alula_index i = 0; i < j; ++i) v[i] -= a[i + j * m] * vj;
    }
  }
}

// Slot lookup in a CSC pattern: rows sorted within each column (a copy), binary search.
class SlotFinder {
 public:
  SlotFinder(const std::vector<alula_index>& ptr, const std::vector<alula_index>& row)
      : ptr_(ptr), order_(row.size()) {
    std::iota(order_.begin(), order_.end(), alula_index{0});
    for (std::size_t c = 0; c + 1 < ptr.size(); ++c)
      std::sort(order_.begin() + ptr[c], order_.begin() + ptr[c + 1],
                [&](alula_index a, alula_index b) {
                  return row[static_cast<std::size_t>(a)] <
                         row[static_cast<std::size_t>(b)];
                });
    rows_.resize(row.size());
    for (std::size_t k = 0; k < row.size(); ++k)
      rows_[k] = row[static_cast<std::size_t>(order_[k])];
  }
  alula_index find(alula_index r, alula_index c) const {
    const auto b = rows_.begin() + ptr_[static_cast<std::size_t>(c)];
    const auto e = rows_.begin() + ptr_[static_cast<std::size_t>(c) + 1];
    const auto it = std::lower_bound(b, e, r);
    if (it == e || *it != r) return -1;
    return order_[static_cast<std::size_t>(it - rows_.begin())];
  }

 private:
  const std::vector<alula_index>& ptr_;
  std::vector<alula_index> order_, rows_;
};

}  // namespace

CondensedLU::CondensedLU(alula_index n, const std::vector<alula_index>& col_ptr,
                         const std::vector<alula_index>& row_idx,
                         const std::vector<std::vector<alula_index>>& private_sets,
                         const CondensedLUOptions& options,
                         const std::vector<KinematicBlock>& kinematic)
    : n_(n),
      col_ptr_(col_ptr),
      row_idx_(row_idx),
      opt_(options),
      private_sets_(opt_.condense ? private_sets
                                  : std::vector<std::vector<alula_index>>{}) {
  if (opt_.eliminate_kinematic && !kinematic.empty()) {
    kin_ = std::make_unique<KinematicElimination>(n_, col_ptr_, row_idx_, kinematic,
                                                  opt_.eliminated);
    if (kin_->eliminated_blocks() == 0) kin_.reset();
  }
  build_stages();
}

// Everything after the kinematic stage, on its reduced matrix (or on A): the groups,
// S, its scaling and KLU.
void CondensedLU::build_stages() {
  groups_.clear();
  idx_.clear();
  slot_.clear();
  s_slot_.clear();
  piv_.clear();
  pool_.clear();
  work_.clear();
  if (kin_) {
    en_ = kin_->size();
    e_ptr_ = &kin_->col_ptr();
    e_row_ = &kin_->row_idx();
    k_val_.assign(kin_->row_idx().size(), 0.0);
    k_rhs_.assign(static_cast<std::size_t>(en_), 0.0);
  } else {
    en_ = n_;
    e_ptr_ = &col_ptr_;
    e_row_ = &row_idx_;
  }
  if (opt_.condense) {
    std::vector<std::vector<alula_index>> sets;
    for (const auto& set : private_sets_) {
      std::vector<alula_index> mapped;
      for (alula_index u : set) {
        const alula_index r = kin_ ? kin_->reduced_of(u) : u;
        if (r >= 0) mapped.push_back(r);
      }
      if (!mapped.empty()) sets.push_back(std::move(mapped));
    }
    find_groups(sets, opt_.max_group);
  }
  build_reduced();
  const auto nf = static_cast<std::size_t>(nr_);
  row_scale_.assign(nf, 1.0);
  col_scale_.assign(nf, 1.0);
  cf_.assign(nf, 1.0);
  lu_ = std::make_unique<SparseLU>(nr_, s_ptr_, s_row_);
}

alula_index CondensedLU::original(alula_index u) const {
  return kin_ && u >= 0 ? kin_->unknown_of(u) : u;
}

CondensedLU::~CondensedLU() = default;

void CondensedLU::find_groups(const std::vector<std::vector<alula_index>>& private_sets,
                              alula_index max_group) {
  const std::vector<alula_index>& ecp = *e_ptr_;  // the stage's input pattern
  const std::vector<alula_index>& eri = *e_row_;
  const auto N = static_cast<std::size_t>(en_);
  const SlotFinder finder(ecp, eri);
  // Row-wise access (the transpose pattern) for the columns a group's rows touch.
  std::vector<alula_index> row_ptr(N + 1, 0), row_col(eri.size());
  for (alula_index r : eri) ++row_ptr[static_cast<std::size_t>(r) + 1];
  std::partial_sum(row_ptr.begin(), row_ptr.end(), row_ptr.begin());
  {
    std::vector<alula_index> next(row_ptr.begin(), row_ptr.end() - 1);
    for (std::size_t c = 0; c < N; ++c)
      for (alula_index k = ecp[c]; k < ecp[c + 1]; ++k)
        row_col[static_cast<std::size_t>(
            next[static_cast<std::size_t>(eri[static_cast<std::size_t>(k)])]++)] =
            static_cast<alula_index>(c);
  }
  std::vector<char> candidate(N, 0);
  for (const auto& set : private_sets)
    for (alula_index u : set) candidate[static_cast<std::size_t>(u)] = 1;

  std::vector<alula_index> parent(N), comp(N, -1), stamp(N, -1);
  alula_index stamp_id = 0;
  const auto root = [&](alula_index u) {
    while (parent[static_cast<std::size_t>(u)] != u)
      u = parent[static_cast<std::size_t>(u)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(u)])];
    return u;
  };
  std::vector<char> in_set(N, 0);
  for (const auto& set : private_sets) {
    for (alula_index u : set) {
      parent[static_cast<std::size_t>(u)] = u;
      in_set[static_cast<std::size_t>(u)] = 1;
    }
    // Connected components of the set's internal-internal pattern.
    for (alula_index c : set)
      for (alula_index k = ecp[static_cast<std::size_t>(c)];
           k < ecp[static_cast<std::size_t>(c) + 1]; ++k) {
        const alula_index r = eri[static_cast<std::size_t>(k)];
        if (in_set[static_cast<std::size_t>(r)])
          parent[static_cast<std::size_t>(root(r))] = root(c);
      }
    std::vector<std::vector<alula_index>> components;
    for (alula_index u : set) {
      const alula_index ru = root(u);
      if (comp[static_cast<std::size_t>(ru)] < 0) {
        comp[static_cast<std::size_t>(ru)] = static_cast<alula_index>(components.size());
        components.emplace_back();
      }
      components[static_cast<std::size_t>(comp[static_cast<std::size_t>(ru)])].push_back(
          u);
    }
    for (alula_index u : set) {
      comp[static_cast<std::size_t>(u)] = -1;
      in_set[static_cast<std::size_t>(u)] = 0;
    }

    for (auto& I : components) {
      const auto m = static_cast<alula_index>(I.size());
      if (m > max_group) continue;
      std::sort(I.begin(), I.end());
      ++stamp_id;
      for (alula_index u : I) stamp[static_cast<std::size_t>(u)] = stamp_id;
      const auto in_group = [&](alula_index u) {
        return stamp[static_cast<std::size_t>(u)] == stamp_id;
      };
      bool ok = true;
      for (alula_index u : I) ok = ok && finder.find(u, u) >= 0;
      // R: rows outside I in I's columns; C: columns outside I in I's rows. Neither may
      // be another group's candidate (the Schur complement would couple two groups).
      std::vector<alula_index> R, C;
      for (alula_index u : I) {
        for (alula_index k = ecp[static_cast<std::size_t>(u)];
             ok && k < ecp[static_cast<std::size_t>(u) + 1]; ++k) {
          const alula_index r = eri[static_cast<std::size_t>(k)];
          if (in_group(r)) continue;
          if (candidate[static_cast<std::size_t>(r)]) ok = false;
          R.push_back(r);
        }
        for (alula_index k = row_ptr[static_cast<std::size_t>(u)];
             ok && k < row_ptr[static_cast<std::size_t>(u) + 1]; ++k) {
          const alula_index c = row_col[static_cast<std::size_t>(k)];
          if (in_group(c)) continue;
          if (candidate[static_cast<std::size_t>(c)]) ok = false;
          C.push_back(c);
        }
      }
      if (!ok) continue;
      std::sort(R.begin(), R.end());
      R.erase(std::unique(R.begin(), R.end()), R.end());
      std::sort(C.begin(), C.end());
      C.erase(std::unique(C.begin(), C.end()), C.end());
      // No fill: every (r, c) of R x C already in the pattern.
      std::vector<alula_index> rc;
      rc.reserve(R.size() * C.size());
      for (alula_index c : C)
        for (alula_index r : R) {
          const alula_index s = finder.find(r, c);
          if (s < 0) ok = false;
          rc.push_back(s);
        }
      if (!ok) continue;

      Group g;
      g.m = m;
      g.nrow = static_cast<alula_index>(R.size());
      g.ncol = static_cast<alula_index>(C.size());
      g.unknowns = idx_.size();
      idx_.insert(idx_.end(), I.begin(), I.end());
      idx_.insert(idx_.end(), R.begin(), R.end());
      idx_.insert(idx_.end(), C.begin(), C.end());
      g.slots = slot_.size();
      for (alula_index b : I)  // A_ii, col-major
        for (alula_index a : I) slot_.push_back(finder.find(a, b));
      for (alula_index c : C)  // A_in
        for (alula_index a : I) slot_.push_back(finder.find(a, c));
      for (alula_index b : I)  // A_ni
        for (alula_index r : R) slot_.push_back(finder.find(r, b));
      g.s_slots = s_slot_.size();
      s_slot_.insert(s_slot_.end(), rc.begin(), rc.end());  // A slots, mapped to S later
      g.values = pool_.size();
      pool_.resize(pool_.size() +
                   static_cast<std::size_t>(m * m + m * g.ncol + g.nrow * m));
      g.pivots = piv_.size();
      piv_.resize(piv_.size() + static_cast<std::size_t>(m));
      work_.resize(
          std::max(work_.size(), static_cast<std::size_t>(std::max(g.nrow * g.ncol, m))));
      groups_.push_back(g);
    }
  }
}

void CondensedLU::build_reduced() {
  const std::vector<alula_index>& ecp = *e_ptr_;  // the stage's input pattern
  const std::vector<alula_index>& eri = *e_row_;
  const auto N = static_cast<std::size_t>(en_);
  reduced_of_.assign(N, 0);
  for (const Group& g : groups_)
    for (alula_index k = 0; k < g.m; ++k)
      reduced_of_[static_cast<std::size_t>(
          idx_[g.unknowns + static_cast<std::size_t>(k)])] = -1;
  retained_.clear();
  for (std::size_t u = 0; u < N; ++u)
    if (reduced_of_[u] == 0) {
      reduced_of_[u] = static_cast<alula_index>(retained_.size());
      retained_.push_back(static_cast<alula_index>(u));
    }
  nr_ = static_cast<alula_index>(retained_.size());
  // S's pattern: A's retained rows and columns (the groups add no fill).
  std::vector<alula_index> s_of_a(eri.size(), -1);
  s_ptr_.assign(1, 0);
  s_row_.clear();
  s_from_.clear();
  for (alula_index c : retained_) {
    for (alula_index k = ecp[static_cast<std::size_t>(c)];
         k < ecp[static_cast<std::size_t>(c) + 1]; ++k) {
      const alula_index r =
          reduced_of_[static_cast<std::size_t>(eri[static_cast<std::size_t>(k)])];
      if (r < 0) continue;
      s_of_a[static_cast<std::size_t>(k)] = static_cast<alula_index>(s_row_.size());
      s_row_.push_back(r);
      s_from_.push_back(k);
    }
    s_ptr_.push_back(static_cast<alula_index>(s_row_.size()));
  }
  for (alula_index& s : s_slot_) s = s_of_a[static_cast<std::size_t>(s)];
  s_val_.assign(s_row_.size(), 0.0);
  rhs_.assign(static_cast<std::size_t>(nr_), 0.0);
}

// S_RC -= A_ni A_ii^-1 A_in for one group, keeping A_ii's factors, X = A_ii^-1 A_in
// and A_ni for the solves.
bool CondensedLU::condense(const Group& g, const double* values) {
  const alula_index m = g.m, nrow = g.nrow, ncol = g.ncol;
  double* lu = pool_.data() + g.values;
  double* x = lu + m * m;
  double* ani = x + m * ncol;
  const alula_index* slot = slot_.data() + g.slots;
  const auto load = [&](double* to, alula_index count) {
    for (alula_index k = 0; k < count; ++k) to[k] = slot[k] >= 0 ? values[slot[k]] : 0.0;
    slot += count;
  };
  load(lu, m * m);
  load(x, m * ncol);
  load(ani, nrow * m);
  alula_index* piv = piv_.data() + g.pivots;
  if (!dense_lu(lu, m, piv)) return false;
  dense_lu_solve(lu, m, piv, x, ncol);
  Mat T(work_.data(), nrow, ncol);
  T.noalias() = Mat(ani, nrow, m).lazyProduct(Mat(x, m, ncol));
  const alula_index* s = s_slot_.data() + g.s_slots;
  for (alula_index k = 0; k < nrow * ncol; ++k)
    s_val_[static_cast<std::size_t>(s[k])] -= T.data()[k];
  return true;
}

// Ruiz's equilibration: each sweep divides every row and column of the current scaled
// matrix by the square root of its largest entry; a few sweeps bring all of them
// within a small factor of 1 (Ruiz 2001, "A scaling algorithm to equilibrate both rows
// and columns norms in matrices").
void CondensedLU::equilibrate() {
  constexpr int kSweeps = 3;
  std::fill(row_scale_.begin(), row_scale_.end(), 1.0);
  std::fill(col_scale_.begin(), col_scale_.end(), 1.0);
  const std::vector<alula_index>& ptr = s_ptr_;
  const std::vector<alula_index>& row = s_row_;
  std::vector<double>& val = s_val_;
  const alula_index nf = nr_;
  std::vector<double>& rf = rhs_;  // scratch until solve()
  for (int sweep = 0; sweep < kSweeps; ++sweep) {
    std::fill(rf.begin(), rf.end(), 0.0);
    for (alula_index c = 0; c < nf; ++c) {
      double cmax = 0.0;
      for (alula_index k = ptr[static_cast<std::size_t>(c)];
           k < ptr[static_cast<std::size_t>(c) + 1]; ++k) {
        const double v = std::abs(val[static_cast<std::size_t>(k)]);
        cmax = std::max(cmax, v);
        double& r = rf[static_cast<std::size_t>(row[static_cast<std::size_t>(k)])];
        r = std::max(r, v);
      }
      cf_[static_cast<std::size_t>(c)] = cmax > 0.0 ? 1.0 / std::sqrt(cmax) : 1.0;
    }
    for (double& r : rf) r = r > 0.0 ? 1.0 / std::sqrt(r) : 1.0;
    for (std::size_t j = 0; j < rf.size(); ++j) {
      row_scale_[j] *= rf[j];
      col_scale_[j] *= cf_[j];
    }
    for (alula_index c = 0; c < nf; ++c)
      for (alula_index k = ptr[static_cast<std::size_t>(c)];
           k < ptr[static_cast<std::size_t>(c) + 1]; ++k)
        val[static_cast<std::size_t>(k)] *=
            cf_[static_cast<std::size_t>(c)] *
            rf[static_cast<std::size_t>(row[static_cast<std::size_t>(k)])];
  }
}

bool CondensedLU::factor(const double* values) {
  singular_col_ = -1;
  // The kinematic stage first. A rank-deficient pivot block: that node keeps its
  // unknowns (the stages rebuilt without it, a rare path that allocates).
  const double* v = values;
  while (kin_ && !kin_->reduce_matrix(values, k_val_.data())) {
    kin_->exclude(kin_->failed_candidate());
    if (kin_->eliminated_blocks() == 0) kin_.reset();
    build_stages();
  }
  if (kin_) v = k_val_.data();
  for (std::size_t k = 0; k < s_from_.size(); ++k)
    s_val_[k] = v[static_cast<std::size_t>(s_from_[k])];
  for (const Group& g : groups_)
    if (!condense(g, v)) {
      singular_col_ = original(idx_[g.unknowns]);
      return false;
    }
  if (opt_.equilibrate) equilibrate();
  if (!lu_->factor(s_val_.data())) {
    const alula_index c = lu_->singular_column();
    singular_col_ =
        c >= 0 && c < nr_ ? original(retained_[static_cast<std::size_t>(c)]) : -1;
    return false;
  }
  return true;
}

void CondensedLU::solve(double* x) {
  // The kinematic stage's reduction (w: its right-hand side, then solution), or x.
  double* b = x;
  if (kin_) {
    kin_->reduce_rhs(x, k_rhs_.data());
    b = k_rhs_.data();
  }
  // Reduce: z_I = A_ii^-1 b_I (kept in b_I), b_R -= A_ni z_I.
  for (const Group& g : groups_) {
    const alula_index m = g.m;
    const alula_index* I = idx_.data() + g.unknowns;
    const alula_index* R = I + m;
    const double* lu = pool_.data() + g.values;
    const double* ani = lu + m * m + m * g.ncol;
    double* z = work_.data();
    for (alula_index k = 0; k < m; ++k) z[k] = b[I[k]];
    dense_lu_solve(lu, m, piv_.data() + g.pivots, z, 1);
    for (alula_index k = 0; k < m; ++k) {
      b[I[k]] = z[k];
      for (alula_index r = 0; r < g.nrow; ++r) b[R[r]] -= ani[r + k * g.nrow] * z[k];
    }
  }
  // S x_n = b_n, scaled: (Dr S Dc) y = Dr b_n, x_n = Dc y.
  for (std::size_t j = 0; j < retained_.size(); ++j)
    rhs_[j] = b[retained_[j]] * row_scale_[j];
  lu_->solve(rhs_.data());
  for (std::size_t j = 0; j < retained_.size(); ++j)
    b[retained_[j]] = rhs_[j] * col_scale_[j];
  // Back-substitute: x_I = z_I - X x_C.
  for (const Group& g : groups_) {
    const alula_index m = g.m;
    const alula_index* I = idx_.data() + g.unknowns;
    const alula_index* C = I + m + g.nrow;
    const double* xg = pool_.data() + g.values + m * m;
    for (alula_index c = 0; c < g.ncol; ++c) {
      const double xc = b[C[c]];
      if (xc == 0.0) continue;
      for (alula_index k = 0; k < m; ++k) b[I[k]] -= xg[k + c * m] * xc;
    }
  }
  if (kin_) kin_->back_substitute(b, x);
}

std::vector<std::vector<alula_index>> private_unknowns(const Model& m, const DofMap& d) {
  std::vector<std::vector<alula_index>> sets;
  for (std::size_t i = 0; i < m.instances.size(); ++i) {
    const Instance& inst = *m.instances[i];
    if (inst.kind() != ALULA_KIND_CONTRIBUTION || d.first_internal[i] < 0) continue;
    std::vector<alula_index> s;
    for (alula_index k = 0; k < inst.info.n_internal; ++k) {
      const alula_index u = d.first_internal[i] + k;
      if (d.kind[static_cast<std::size_t>(u)] != DofKind::Multiplier) s.push_back(u);
    }
    if (!s.empty()) sets.push_back(std::move(s));
  }
  return sets;
}

}  // namespace alula::kernel
