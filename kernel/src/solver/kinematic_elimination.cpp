#include "alula/kernel/solver/kinematic_elimination.hpp"

#include <Eigen/Core>
#include <Eigen/Householder>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace alula::kernel {
namespace {

using ConstMat = Eigen::Map<const Eigen::MatrixXd>;
using Mat77 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

// A pivot of R below this fraction of the largest: M is taken as rank-deficient. The
// assembler's M has singular values 1 and |q|/2, so only a broken block comes near.
constexpr double kRankTolerance = 1e-10;

// Where a node's rows land among its x and q indices (the reduced matrix's rows): the
// force rows on x, the kept kinematic row on the quaternion's scalar s, the moment rows
// on its vector part u. For rotations below a half turn these are the entries KLU's
// diagonal preference should pivot on: the kept row is about q^T (c q) on s, the moment
// rows reach u through the tangent map 2/|q|^2 (s I + [u x]), and s through -u only.
constexpr alula_index kKeptRowAt = 3;
alula_index force_row_at(alula_index velocity) {
  return velocity < 3 ? velocity : velocity + 1;
}

std::size_t at(alula_index i) {
  return static_cast<std::size_t>(i);
}

// Slot of (r, c) in a CSC pattern whose rows need not be sorted within a column.
class Slots {
 public:
  Slots(const std::vector<alula_index>& ptr, const std::vector<alula_index>& row)
      : ptr_(ptr), entries_(row.size()) {
    for (std::size_t c = 0; c + 1 < ptr.size(); ++c) {
      for (alula_index k = ptr[c]; k < ptr[c + 1]; ++k) entries_[at(k)] = {row[at(k)], k};
      const auto b = entries_.begin() + ptr[c], e = entries_.begin() + ptr[c + 1];
      if (!std::is_sorted(b, e)) std::sort(b, e);  // the assembler's are sorted
    }
  }
  alula_index find(alula_index r, alula_index c) const {
    const auto b = entries_.begin() + ptr_[at(c)];
    const auto e = entries_.begin() + ptr_[at(c) + 1];
    const auto it = std::lower_bound(b, e, std::pair<alula_index, alula_index>{r, -1});
    return it != e && it->first == r ? it->second : -1;
  }

 private:
  const std::vector<alula_index>& ptr_;
  std::vector<std::pair<alula_index, alula_index>> entries_;  // (row, slot), sorted
};

}  // namespace

std::vector<KinematicBlock> kinematic_blocks(const DofMap& d) {
  std::vector<KinematicBlock> blocks;
  if (!d.dynamic()) return blocks;
  for (const NodeDofs& nd : d.nodes) {
    KinematicBlock b;
    for (int i = 0; i < 3; ++i) b.rows[at(i)] = nd.x + i;
    for (int i = 0; i < 4; ++i) b.rows[at(3 + i)] = nd.rot + i;
    for (int i = 0; i < 3; ++i) {
      b.cols[at(i)] = nd.v + i;
      b.cols[at(3 + i)] = nd.w + i;
    }
    blocks.push_back(b);
  }
  return blocks;
}

KinematicElimination::KinematicElimination(alula_index n,
                                           const std::vector<alula_index>& col_ptr,
                                           const std::vector<alula_index>& row_idx,
                                           std::vector<KinematicBlock> candidates,
                                           Eliminated eliminated)
    : n_(n),
      p_(eliminated == Eliminated::Velocities ? 6 : 7),
      col_ptr_(col_ptr),
      row_idx_(row_idx),
      candidates_(std::move(candidates)) {
  build();
}

// The unknowns a block eliminates: its velocities, or its x and q (the rows' own).
const alula_index* KinematicElimination::eliminated_of(const KinematicBlock& b) const {
  return p_ == 6 ? b.cols.data() : b.rows.data();
}

void KinematicElimination::exclude(alula_index candidate) {
  excluded_.push_back(candidate);
  build();
}

void KinematicElimination::build() {
  const auto N = at(n_);
  blocks_.clear();
  idx_.clear();
  slot_.clear();
  target_.clear();
  pool_.clear();
  copy_from_.clear();
  copy_to_.clear();
  failed_ = -1;
  const Slots slots(col_ptr_, row_idx_);
  // Row-wise access: the columns of each row.
  std::vector<alula_index> row_ptr(N + 1, 0), row_col(row_idx_.size());
  for (alula_index r : row_idx_) ++row_ptr[at(r) + 1];
  std::partial_sum(row_ptr.begin(), row_ptr.end(), row_ptr.begin());
  {
    std::vector<alula_index> next(row_ptr.begin(), row_ptr.end() - 1);
    for (std::size_t c = 0; c < N; ++c)
      for (alula_index k = col_ptr_[c]; k < col_ptr_[c + 1]; ++k)
        row_col[at(next[at(row_idx_[at(k)])]++)] = static_cast<alula_index>(c);
  }

  // Choose the blocks: greedily in order, each independent of those chosen before.
  // k_owner: the chosen block of a kinematic row; v_owner, v_pos: of an eliminated
  // unknown, and its place in the block.
  std::vector<alula_index> k_owner(N, -1), v_owner(N, -1), v_pos(N, -1);
  std::vector<alula_index> chosen;
  for (std::size_t b = 0; b < candidates_.size(); ++b) {
    const auto id = static_cast<alula_index>(b);
    if (std::find(excluded_.begin(), excluded_.end(), id) != excluded_.end()) continue;
    const KinematicBlock& kb = candidates_[b];
    const alula_index* E = eliminated_of(kb);
    bool ok = true;
    const auto free = [&](alula_index u) {
      return u >= 0 && u < n_ && k_owner[at(u)] < 0 && v_owner[at(u)] < 0;
    };
    for (alula_index r : kb.rows) ok = ok && free(r);
    for (alula_index c : kb.cols) ok = ok && free(c);
    if (!ok) continue;
    const auto in_rows = [&](alula_index r) {
      return std::find(kb.rows.begin(), kb.rows.end(), r) != kb.rows.end();
    };
    // Every eliminated column has an entry in the block's rows and none in a chosen
    // block's; no kinematic row has an entry on a chosen block's eliminated unknowns.
    for (const alula_index* e = E; e != E + p_; ++e) {
      const alula_index c = *e;
      bool any = false;
      for (alula_index k = col_ptr_[at(c)]; k < col_ptr_[at(c) + 1]; ++k) {
        const alula_index r = row_idx_[at(k)];
        if (in_rows(r))
          any = true;
        else if (k_owner[at(r)] >= 0)
          ok = false;
      }
      ok = ok && any;
    }
    for (alula_index r : kb.rows)
      for (alula_index k = row_ptr[at(r)]; k < row_ptr[at(r) + 1]; ++k)
        if (v_owner[at(row_col[at(k)])] >= 0) ok = false;
    if (!ok) continue;
    for (alula_index r : kb.rows) k_owner[at(r)] = id;
    for (alula_index j = 0; j < p_; ++j) {
      v_owner[at(E[j])] = id;
      v_pos[at(E[j])] = j;
    }
    chosen.push_back(id);
  }

  // Reduced numbering: the columns kept in order; rows as in the header.
  col_of_.assign(N, -1);
  kept_.clear();
  for (std::size_t u = 0; u < N; ++u)
    if (v_owner[u] < 0) {
      col_of_[u] = static_cast<alula_index>(kept_.size());
      kept_.push_back(static_cast<alula_index>(u));
    }
  n2_ = static_cast<alula_index>(kept_.size());
  row_of_.assign(N, -1);
  for (std::size_t r = 0; r < N; ++r) {
    if (k_owner[r] >= 0) continue;  // pivot rows (or the kept one, below)
    if (v_owner[r] >= 0)            // velocities eliminated: a force or moment row
      row_of_[r] =
          col_of_[at(candidates_[at(v_owner[r])].rows[at(force_row_at(v_pos[r]))])];
    else
      row_of_[r] = col_of_[r];
  }

  std::vector<std::pair<alula_index, alula_index>> entries;  // reduced (col, row)
  std::vector<alula_index> copy_entry;  // per copied A slot, its index in entries
  for (std::size_t c = 0; c < N; ++c) {
    if (col_of_[c] < 0) continue;
    for (alula_index k = col_ptr_[c]; k < col_ptr_[c + 1]; ++k) {
      const alula_index r = row_of_[at(row_idx_[at(k)])];
      if (r < 0) continue;
      copy_from_.push_back(k);
      entries.emplace_back(col_of_[c], r);
    }
  }
  std::size_t work = 0;
  for (alula_index id : chosen) {
    const KinematicBlock& kb = candidates_[at(id)];
    std::vector<alula_index> C, R;  // in A's numbering
    for (alula_index r : kb.rows)
      for (alula_index k = row_ptr[at(r)]; k < row_ptr[at(r) + 1]; ++k) {
        const alula_index c = row_col[at(k)];
        if (v_owner[at(c)] != id) C.push_back(c);
      }
    const alula_index* E = eliminated_of(kb);
    for (const alula_index* e = E; e != E + p_; ++e)
      for (alula_index k = col_ptr_[at(*e)]; k < col_ptr_[at(*e) + 1]; ++k) {
        const alula_index r = row_idx_[at(k)];
        if (k_owner[at(r)] != id) R.push_back(r);
      }
    for (auto* v : {&C, &R}) {
      std::sort(v->begin(), v->end());
      v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    Block b;
    b.candidate = id;
    b.nc = static_cast<alula_index>(C.size());
    b.nr = static_cast<alula_index>(R.size());
    b.kept_row = p_ == 6 ? col_of_[at(kb.rows[kKeptRowAt])] : -1;
    b.idx = idx_.size();
    for (alula_index c : C) idx_.push_back(col_of_[at(c)]);
    for (alula_index r : R) idx_.push_back(row_of_[at(r)]);
    b.slots = slot_.size();
    for (const alula_index* e = E; e != E + p_; ++e)  // K x E, then K x C, col-major
      for (alula_index r : kb.rows) slot_.push_back(slots.find(r, *e));
    for (alula_index c : C)
      for (alula_index r : kb.rows) slot_.push_back(slots.find(r, c));
    for (const alula_index* e = E; e != E + p_; ++e)  // R x E
      for (alula_index r : R) slot_.push_back(slots.find(r, *e));
    b.targets = target_.size();
    for (alula_index c : C) {  // R x C, then the kept row x C (entries' indices for now)
      for (alula_index r : R) {
        target_.push_back(static_cast<alula_index>(entries.size()));
        entries.emplace_back(col_of_[at(c)], row_of_[at(r)]);
      }
    }
    if (b.kept_row >= 0)
      for (alula_index c : C) {
        target_.push_back(static_cast<alula_index>(entries.size()));
        entries.emplace_back(col_of_[at(c)], b.kept_row);
      }
    b.values = pool_.size();
    pool_.resize(pool_.size() + at(7 * p_ + 7 + p_ + p_ * (b.nc + b.nr) + p_));
    work = std::max(work, at(7 * (p_ + b.nc)) + at(b.nr * b.nc));
    blocks_.push_back(b);
  }
  work_.assign(work, 0.0);

  // The reduced pattern, and every entry's slot in it: entries bucketed by column,
  // rows sorted within each, duplicates merged.
  std::vector<alula_index> start(at(n2_) + 2, 0);
  for (const auto& e : entries) ++start[at(e.first) + 2];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<alula_index, std::size_t>> by_col(
      entries.size());  // (row, entry)
  for (std::size_t k = 0; k < entries.size(); ++k)
    by_col[at(start[at(entries[k].first) + 1]++)] = {entries[k].second, k};
  std::vector<alula_index> slot_of(entries.size());
  s_ptr_.assign(at(n2_) + 1, 0);
  s_row_.clear();
  for (std::size_t c = 0; c < at(n2_); ++c) {
    const auto b = by_col.begin() + start[c], e = by_col.begin() + start[c + 1];
    if (!std::is_sorted(b, e)) std::sort(b, e);
    for (auto it = b; it != e; ++it) {
      if (it == b || it->first != (it - 1)->first) {
        s_row_.push_back(it->first);
        ++s_ptr_[c + 1];
      }
      slot_of[it->second] = static_cast<alula_index>(s_row_.size()) - 1;
    }
  }
  std::partial_sum(s_ptr_.begin(), s_ptr_.end(), s_ptr_.begin());
  copy_to_.resize(copy_from_.size());
  for (std::size_t k = 0; k < copy_from_.size(); ++k) copy_to_[k] = slot_of[k];
  for (alula_index& t : target_) t = slot_of[at(t)];
  // The slots no copy writes (fill and kept rows): zeroed before the updates.
  std::vector<char> copied(s_row_.size(), 0);
  for (alula_index k : copy_to_) copied[at(k)] = 1;
  zero_.clear();
  for (std::size_t k = 0; k < copied.size(); ++k)
    if (!copied[k]) zero_.push_back(static_cast<alula_index>(k));
}

bool KinematicElimination::reduce_matrix(const double* a, double* s) {
  return p_ == 7 ? reduce_matrix<7>(a, s) : reduce_matrix<6>(a, s);
}
void KinematicElimination::reduce_rhs(const double* b, double* reduced) {
  if (p_ == 7)
    reduce_rhs<7>(b, reduced);
  else
    reduce_rhs<6>(b, reduced);
}
void KinematicElimination::back_substitute(const double* reduced, double* x) {
  if (p_ == 7)
    back_substitute<7>(reduced, x);
  else
    back_substitute<6>(reduced, x);
}

// The per-block work with the pivot block's width P fixed: small fixed-size products
// (Eigen's general product kernel on these sizes cost as much as the products).
template <int P>
bool KinematicElimination::reduce_matrix(const double* a, double* s) {
  using PivotP = Eigen::Matrix<double, 7, P>;
  using InverseP = Eigen::Matrix<double, P, 7>;
  using VecPP = Eigen::Matrix<double, P, 1>;
  using Cols = Eigen::Map<Eigen::Matrix<double, P, Eigen::Dynamic>>;
  using Rows = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, P, Eigen::RowMajor>>;
  failed_ = -1;
  for (alula_index k : zero_) s[k] = 0.0;
  for (std::size_t k = 0; k < copy_from_.size(); ++k) s[copy_to_[k]] = a[copy_from_[k]];
  for (const Block& b : blocks_) {
    const alula_index nc = b.nc, nr = b.nr;
    const alula_index* slot = slot_.data() + b.slots;
    double* g = work_.data();  // K x [E, C]
    for (alula_index k = 0; k < 7 * (P + nc); ++k) g[k] = slot[k] >= 0 ? a[slot[k]] : 0.0;
    const PivotP M = Eigen::Map<const PivotP>(g);
    const Eigen::HouseholderQR<PivotP> qr(M);
    const VecPP Rd = qr.matrixQR().diagonal().cwiseAbs();
    const double rmax = Rd.maxCoeff();
    if (!std::isfinite(rmax) || !(Rd.minCoeff() > kRankTolerance * rmax)) {
      failed_ = b.candidate;
      return false;
    }
    const Mat77 Q = qr.householderQ();
    double* pool = pool_.data() + b.values;
    Eigen::Map<InverseP> W(pool);
    Cols X(pool + 7 * P + 7 + P, P, nc);
    Rows Y(pool + 7 * P + 7 + P + P * nc, nr, P);
    W = Q.template leftCols<P>().transpose();
    qr.matrixQR()
        .template topLeftCorner<P, P>()
        .template triangularView<Eigen::Upper>()
        .solveInPlace(W);
    const ConstMat Nk(g + 7 * P, 7, nc);
    X.noalias() = W.lazyProduct(Nk);
    const alula_index* yslot = slot + 7 * (P + nc);  // column-major
    for (int e = 0; e < P; ++e)
      for (alula_index i = 0; i < nr; ++i, ++yslot)
        Y(i, e) = *yslot >= 0 ? a[*yslot] : 0.0;
    const alula_index* t = target_.data() + b.targets;
    for (alula_index j = 0; j < nc; ++j) {  // S_RC -= Y X, column by column
      const VecPP xj = X.col(j);
      for (alula_index i = 0; i < nr; ++i) s[t[i + j * nr]] -= Y.row(i).dot(xj);
    }
    t += nr * nc;
    if (b.kept_row < 0) continue;
    // The kept row q7^T K, less its (round-off) part on the velocities through dV.
    Eigen::Map<Vec7> q7(pool + 7 * P);
    Eigen::Map<VecPP> m7(pool + 7 * P + 7);
    q7 = Q.col(6);
    m7.noalias() = M.transpose() * q7;
    for (alula_index j = 0; j < nc; ++j) s[t[j]] += q7.dot(Nk.col(j)) - m7.dot(X.col(j));
  }
  return true;
}

template <int P>
void KinematicElimination::reduce_rhs(const double* b, double* reduced) {
  using VecPP = Eigen::Matrix<double, P, 1>;
  for (std::size_t r = 0; r < row_of_.size(); ++r)
    if (row_of_[r] >= 0) reduced[row_of_[r]] = b[r];
  for (const Block& bl : blocks_) {
    const KinematicBlock& kb = candidates_[at(bl.candidate)];
    double* pool = pool_.data() + bl.values;
    const Eigen::Map<const Eigen::Matrix<double, P, 7>> W(pool);
    const double* Y = pool + 7 * P + 7 + P + P * bl.nc;  // nr x P, row-major
    Eigen::Map<VecPP> z(pool + 7 * P + 7 + P + P * (bl.nc + bl.nr));
    Vec7 bk;
    for (int i = 0; i < 7; ++i) bk[i] = b[kb.rows[at(i)]];
    z.noalias() = W * bk;
    const alula_index* R = idx_.data() + bl.idx + bl.nc;
    for (alula_index i = 0; i < bl.nr; ++i)
      reduced[R[i]] -= Eigen::Map<const VecPP>(Y + P * i).dot(z);
    if (bl.kept_row >= 0)
      reduced[bl.kept_row] = Eigen::Map<const Vec7>(pool + 7 * P).dot(bk) -
                             Eigen::Map<const VecPP>(pool + 7 * P + 7).dot(z);
  }
}

template <int P>
void KinematicElimination::back_substitute(const double* reduced, double* x) {
  using VecPP = Eigen::Matrix<double, P, 1>;
  for (std::size_t j = 0; j < kept_.size(); ++j) x[kept_[j]] = reduced[j];
  for (const Block& bl : blocks_) {
    const KinematicBlock& kb = candidates_[at(bl.candidate)];
    const double* pool = pool_.data() + bl.values;
    const double* X = pool + 7 * P + 7 + P;  // P x nc, column-major
    VecPP de = Eigen::Map<const VecPP>(pool + 7 * P + 7 + P + P * (bl.nc + bl.nr));
    const alula_index* C = idx_.data() + bl.idx;
    for (alula_index j = 0; j < bl.nc; ++j)
      de -= Eigen::Map<const VecPP>(X + P * j) * reduced[C[j]];
    const alula_index* E = eliminated_of(kb);
    for (int i = 0; i < P; ++i) x[E[i]] = de[i];
  }
}

}  // namespace alula::kernel
