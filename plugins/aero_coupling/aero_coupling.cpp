// aero_coupling: joins an aerodynamic model, a mapper and structural nodes (README.md has
// the derivation). The model's points are carried by support points (each node and its
// offsets, support_points.hpp) through the mapper, x_a = H s, built once on the
// reference; the model's loads come back as f_s = H^T f_a and enter the node rows as
// applied loads (minus signs, alula/abi.h):
//     r_F,n = -sum_{k in n} f_s,k,     r_M,n = -sum_{k in n} d_k x f_s,k.
// The wake advances only in `event` (at the model's event times, after commit, and
// once at t0), never in the residual.
//
// Two schemes (README.md, "Schemes"): `strong` evaluates the model's loads inside the
// residual at the current Newton iterate (wake frozen within the aerodynamic step);
// `loose` evaluates them once per aerodynamic step, in `event` (the accepted state at
// t_n, after the wake advance), and applies those node forces and moments unchanged over
// (t_n, t_n+1]: lagged and explicit, a residual independent of the node state and a zero
// Jacobian. The lagged loads are the instance's saved state (checkpoints).
//
// Lazy state: find_instance is not valid inside create, so the peers are found, the
// mapper built and every buffer sized at the first hook call after create (`ensure`,
// mutable members). After that no hook allocates.
#include <Eigen/SparseCore>
#include <alula/sdk.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "peers.hpp"
#include "support_points.hpp"

namespace {

using aero_coupling::AeroModelPeer;
using aero_coupling::DenseSink;
using aero_coupling::MapperPeer;
using aero_coupling::skew;
using aero_coupling::support_kinematics;
using aero_coupling::support_variation;
using alula::Mat3;
using alula::Vec3;
using Eigen::MatrixXd;

class AeroCoupling {
 public:
  static constexpr const char* doc =
      "Carries an aerodynamic model's points on structural nodes through a mapper "
      "(support points: each node and its offsets moving with its rotation) and returns "
      "its loads as node forces and moments by H^T (equal virtual work); advances the "
      "model's wake at its event times.";
  // Approximate: the model's aero_jacobian holds the wake frozen and may itself be
  // approximate or absent (README.md, "Jacobian").
  static constexpr uint32_t flags = ALULA_FLAG_APPROXIMATE_JACOBIAN;
  // The model's own OpenMP region must not nest in the assembly's parallel loop.
  static constexpr bool concurrent = false;
  static constexpr const char* example =
      R"({"model": "aero", "mapper": "map", "nodes": ["n0", "n1"], "offsets": "triad",
          "offset_length": 0.1})";

  static void declare(alula::ParamSpec& p) {
    p.instance("model", "label of the aerodynamic model whose points are carried");
    p.instance("mapper", "label of the mapper (built once on the reference)");
    p.nodes("nodes", "structural nodes carrying the lattice (labels or a node set)");
    p.choice("offsets", "triad|normal",
             "offset points per node: triad x + R (l e_i), i = 1..3; normal x +- R (l "
             "e_3) (shells, meshless mappers)")
        .defaults("triad");
    p.real("offset_length", "m",
           "l; 0: half the median distance from a node to its nearest other node (the "
           "structure's spacing, which sets a meshless mapper's support radius); one "
           "node: a tenth of the diagonal of the aerodynamic points' bounding box")
        .defaults(0.0)
        .min(0.0);
    p.drive("load_scale", "factor on the aerodynamic loads (ramps them in)")
        .defaults("1");
    p.choice(
         "scheme", "strong|loose",
         "strong: the loads inside the residual at the current iterate (wake frozen "
         "within an aerodynamic step); loose: the loads of the accepted state at each "
         "event, held constant until the next (lagged, explicit, zero Jacobian)")
        .defaults("strong");
    p.real("jacobian_radius", "m",
           "strong scheme: the Jacobian keeps the blocks of node pairs whose reference "
           "positions lie within this distance (a reduced pattern: the near-field added "
           "mass and damping); 0: every pair (dense)")
        .defaults(0.0)
        .min(0.0);
  }

  AeroCoupling(const alula::Params& p, const alula::Host& host)
      : host_(host),
        model_label_(p.instance("model")),
        mapper_label_(p.instance("mapper")),
        scale_(p.drive("load_scale")),
        loose_(p.choice("scheme") == "loose") {
    for (alula_index n : p.nodes("nodes")) nodes_.push_back(n);
    if (nodes_.empty()) throw alula::Error("'nodes' must list at least one node");
    for (std::size_t a = 0; a < nodes_.size(); ++a)
      for (std::size_t b = a + 1; b < nodes_.size(); ++b)
        if (nodes_[a] == nodes_[b])
          throw alula::Error("node " + std::to_string(a) + " and node " +
                             std::to_string(b) + " of 'nodes' are the same node");
    for (alula_index n : nodes_) {
      Vec3 x0;
      Mat3 R0;
      host.reference(n, x0, R0);
      x0_.push_back(x0);
      R0_.push_back(R0);
    }
    // The node pairs the Jacobian keeps (the declared pattern): all, or those within
    // jacobian_radius on the reference.
    const double radius = p.real("jacobian_radius");
    const std::size_t N = nodes_.size();
    coupled_.assign(N * N, radius == 0.0 ? 1 : 0);
    if (radius > 0.0)
      for (std::size_t a = 0; a < N; ++a)
        for (std::size_t b = 0; b < N; ++b)
          coupled_[a * N + b] = (x0_[a] - x0_[b]).norm() <= radius ? 1 : 0;
    reduced_ = radius > 0.0;
    triad_ = p.choice("offsets") == "triad";
    double l = p.real("offset_length");
    if (l == 0.0 && nodes_.size() > 1) l = 0.5 * aero_coupling::median_spacing(x0_);
    length_ = l;  // 0 left for one node: set from the aerodynamic points in ensure()
    offsets_ = aero_coupling::body_offsets(triad_, l);
    // Zero until the first event (t0): the consistent initial state is computed without
    // aerodynamic loads in the loose scheme.
    if (loose_) lagged_.assign(6 * nodes_.size(), 0.0);
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = nodes_;
    i.cell_type = nodes_.size() == 1 ? ALULA_CELL_VERTEX : ALULA_CELL_NONE;
    i.outputs = {{"force", "N", ALULA_OUTPUT_INSTANCE, 3},
                 {"moment", "N m", ALULA_OUTPUT_INSTANCE, 3},
                 {"power", "W", ALULA_OUTPUT_INSTANCE, 1}};
    // Every node couples with every other through the model: dense, or the reduced
    // pattern of jacobian_radius (the loose scheme's Jacobian is zero: dense is free).
    i.dense = !reduced_ || loose_;
    if (!i.dense) {
      const std::size_t N = nodes_.size();
      for (std::size_t a = 0; a < N; ++a)
        for (std::size_t b = 0; b < N; ++b) {
          if (coupled_[a * N + b] == 0) continue;
          for (alula_index r = 0; r < 6; ++r)
            for (alula_index c = 0; c < 12; ++c) {
              i.pattern_rows.push_back(alula::row_of(static_cast<alula_index>(a), r));
              i.pattern_cols.push_back(alula::col_of(static_cast<alula_index>(b), c));
            }
        }
    }
    return i;
  }

  void residual(const alula::Eval& e, std::span<double> f) const {
    if (loose_) {
      // The loads of the last event, whatever the state: an applied load enters with a
      // minus sign.
      for (std::size_t i = 0; i < lagged_.size(); ++i) f[i] -= lagged_[i];
      return;
    }
    loads_at(e);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const auto [F, M] = node_load(n);
      for (int c = 0; c < 3; ++c) {
        f[6 * n + static_cast<std::size_t>(c)] -= F[c];
        f[6 * n + 3 + static_cast<std::size_t>(c)] -= M[c];
      }
    }
  }

  void jacobian(const alula::Eval& e, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    // Loose: the residual does not depend on the unknowns (constant node loads, their
    // moments already about the node), so its Jacobian is exactly zero.
    if (loose_) return;
    loads_at(e);  // f_s for the moment term, s and its rates for the model's Jacobian
    if (!model_.has_jacobian()) {
      // Only the dependence of the moment arms on the rotations remains.
      Jn_.setZero();
      moment_arm_terms(alpha);
      write(jw);
      return;
    }
    const std::size_t na = n_a_, ns = n_s_, N = nodes_.size(), m = offsets_.size();
    const auto ena = static_cast<Eigen::Index>(3 * na);
    // [A_x | A_v | A_a] of the model at (x_a, v_a, a_a): one call with (1, 0) for the
    // first two, one with (0, 1) shifted by 3 n_a columns for the third (its zero
    // position entries land on A_v and add nothing).
    M_.setZero();
    DenseSink sink{M_.data(), ena, 2 * ena, 0, false};
    model_.jacobian(e.t, xa_.data(), va_.data(), aa_.data(), 1.0, 0.0, sink);
    sink.col0 = ena;
    model_.jacobian(e.t, xa_.data(), va_.data(), aa_.data(), 0.0, 1.0, sink);
    M_ *= lambda_;
    // Onto the support points, G_p = (H x I3)^T A_p (H x I3) for each part p (x, v, a)
    // the model wrote: H is sparse (a meshless mapper has tens of weights per row), so
    // both products go through the sparse H3 = H x I3; a part left zero (an added-mass
    // Jacobian writes A_a only) costs nothing below.
    for (Eigen::Index part = 0; part < 3; ++part) {
      const auto Mp = M_.middleCols(part * ena, ena);
      part_nz_[part] = (Mp.array() != 0.0).any();
      if (!part_nz_[part]) continue;
      T_.noalias() = Mp * H3_;
      G_[part].noalias() = H3_.transpose() * T_;
    }
    // The node kinematics of every support point once (they do not depend on the row).
    for (std::size_t j = 0; j < ns; ++j) sv_[j] = support_variation(node_[j / m], d_[j]);
    // Through the offset kinematics: C(k, node q) per column kind (x, theta, v, w).
    Jn_.setZero();
    const bool px = part_nz_[0], pv = part_nz_[1], pa = part_nz_[2];
    for (std::size_t k = 0; k < ns; ++k) {
      const std::size_t rn = k / m;
      const Mat3 Dk = skew(d_[k]);
      const bool arm = !d_[k].isZero(0.0);  // the node itself has no moment arm
      const auto bk = static_cast<Eigen::Index>(3 * k);
      for (std::size_t q = 0; q < N; ++q) {
        if (coupled_[rn * N + q] == 0) continue;  // outside the reduced pattern
        Mat3 Cx = Mat3::Zero(), Ct = Mat3::Zero(), Cv = Mat3::Zero(), Cw = Mat3::Zero();
        for (std::size_t j = q * m; j < (q + 1) * m; ++j) {
          const auto bj = static_cast<Eigen::Index>(3 * j);
          const auto& sv = sv_[j];
          if (px) {
            const Mat3 Gx = G_[0].block<3, 3>(bk, bj);
            Cx.noalias() += alpha * Gx;
            Ct.noalias() += alpha * Gx * sv.s_theta;
          }
          if (pv) {
            const Mat3 Gv = G_[1].block<3, 3>(bk, bj);
            Ct.noalias() += alpha * Gv * sv.sdot_theta;
            Cv.noalias() += alpha * Gv;
            Cw.noalias() += alpha * Gv * sv.sdot_w;
          }
          if (pa) {
            const Mat3 Ga = G_[2].block<3, 3>(bk, bj);
            Ct.noalias() += alpha * Ga * sv.sddot_theta;
            Cv.noalias() += beta * Ga;
            Cw.noalias() += Ga * (alpha * sv.sddot_w + beta * sv.sddot_wdot);
          }
        }
        const auto r = static_cast<Eigen::Index>(6 * rn);
        const auto col = static_cast<Eigen::Index>(12 * q);
        const Mat3* C[4] = {&Cx, &Ct, &Cv, &Cw};
        for (Eigen::Index kind = 0; kind < 4; ++kind) {
          Jn_.block<3, 3>(r, col + 3 * kind) -= *C[kind];
          if (arm) Jn_.block<3, 3>(r + 3, col + 3 * kind).noalias() -= Dk * *C[kind];
        }
      }
    }
    moment_arm_terms(alpha);
    write(jw);
  }

  void output(const alula::Eval& e, std::span<double> out) const {
    if (!loose_) loads_at(e);
    Vec3 F = Vec3::Zero(), M = Vec3::Zero();
    double P = 0.0;
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const auto [Fn, Mn] = loose_ ? lagged_load(n) : node_load(n);
      const alula::Node& s = e.nodes[n];
      F += Fn;
      M += Mn + s.x.cross(Fn);
      P += Fn.dot(s.v) + Mn.dot(s.w);
    }
    for (int c = 0; c < 3; ++c) {
      out[static_cast<std::size_t>(c)] = F[c];
      out[3 + static_cast<std::size_t>(c)] = M[c];
    }
    out[6] = P;
  }

  double next_event(double t) const {
    ensure();
    return model_.next_event(t);
  }

  void event(const alula::Eval& e) {
    kinematics_at(e);
    model_.advance(e.t, xa_.data(), va_.data());
    if (!loose_) return;
    // Loose: the loads of the accepted state with the advanced wake (the shed row at the
    // trailing edge), held until the next event.
    loads_at(e);
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      const auto [F, M] = node_load(n);
      for (int c = 0; c < 3; ++c) {
        lagged_[6 * n + static_cast<std::size_t>(c)] = F[c];
        lagged_[6 * n + 3 + static_cast<std::size_t>(c)] = M[c];
      }
    }
  }

  // Checkpoints: the loose scheme's lagged loads (the strong scheme has no state).
  std::size_t state_size() const { return lagged_.size() * sizeof(double); }
  void save(std::span<std::byte> b) const {
    if (!lagged_.empty()) std::memcpy(b.data(), lagged_.data(), b.size());
  }
  void load(std::span<const std::byte> b) {
    if (!lagged_.empty()) std::memcpy(lagged_.data(), b.data(), b.size());
  }

 private:
  // What the built H reproduces, in the log: a degree below 1 does not carry rotations
  // exactly (the lattice moves with its support points, not rigidly with the nodes).
  void report_mapper_order() const {
    int declared = 0, built = 0;
    const std::string what = mapper_.label() + ": H of " + std::to_string(n_a_) + " x " +
                             std::to_string(n_s_) +
                             " built on the reference, offset length " +
                             std::to_string(length_) + " m";
    if (!mapper_.order(declared, built)) {
      host_.info(what + " (no mapper_order: its degree is unknown)");
      return;
    }
    host_.info(what + ", reproducing degree " + std::to_string(built) + " (declared " +
               std::to_string(declared) + ")");
    if (built < 1)
      host_.warn(mapper_.label() + " reproduces degree " + std::to_string(built) +
                 ": a rigid rotation of the structure does not move the lattice rigidly");
  }

  // Finds the peers, builds the mapper on the reference, sizes every buffer.
  void ensure() const {
    if (ready_) return;
    model_ = AeroModelPeer(host_.find(model_label_, ALULA_KIND_AERO_MODEL), model_label_);
    mapper_ = MapperPeer(host_.find(mapper_label_, ALULA_KIND_MAPPER), mapper_label_);
    n_a_ = model_.n_points();
    std::vector<double> xa0(3 * n_a_);
    model_.reference_points(xa0.data());
    if (length_ == 0.0) {
      // One node, automatic length: the offsets span a tenth of the lattice, so that a
      // meshless mapper extrapolates from a support of the lattice's scale.
      Vec3 lo = Vec3::Constant(HUGE_VAL), hi = Vec3::Constant(-HUGE_VAL);
      for (std::size_t q = 0; q < n_a_; ++q) {
        const Vec3 x(xa0[3 * q], xa0[3 * q + 1], xa0[3 * q + 2]);
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
      const double diag = n_a_ > 0 ? (hi - lo).norm() : 0.0;
      length_ = diag > 0.0 ? 0.1 * diag : 0.01;
      offsets_ = aero_coupling::body_offsets(triad_, length_);
    }
    const std::size_t N = nodes_.size(), m = offsets_.size();
    n_s_ = N * m;
    std::vector<double> xs0(3 * n_s_);
    for (std::size_t n = 0; n < N; ++n)
      for (std::size_t k = 0; k < m; ++k) {
        const Vec3 s = x0_[n] + R0_[n] * offsets_[k];
        for (int c = 0; c < 3; ++c)
          xs0[3 * (n * m + k) + static_cast<std::size_t>(c)] = s[c];
      }
    mapper_.build(n_s_, xs0.data(), n_a_, xa0.data());
    report_mapper_order();
    // H's non-zeros, from the mapper's weights or, without that hook, from applying it
    // to each support point in turn (scalar weights: the x coordinates suffice).
    const auto na = static_cast<Eigen::Index>(n_a_), ns = static_cast<Eigen::Index>(n_s_);
    MatrixXd H = MatrixXd::Zero(na, ns);
    if (mapper_.has_weights()) {
      DenseSink sink{H.data(), na, ns, 0, false};
      mapper_.weights(sink);
    } else {
      std::vector<double> unit(3 * n_s_, 0.0), col(3 * n_a_);
      for (Eigen::Index j = 0; j < ns; ++j) {
        unit[static_cast<std::size_t>(3 * j)] = 1.0;
        mapper_.apply(unit.data(), col.data());
        unit[static_cast<std::size_t>(3 * j)] = 0.0;
        for (Eigen::Index p = 0; p < na; ++p)
          H(p, j) = col[static_cast<std::size_t>(3 * p)];
      }
    }
    // H x I3 as a sparse matrix (3 n_a x 3 n_s), for the Jacobian's products.
    std::vector<Eigen::Triplet<double>> h3;
    for (Eigen::Index j = 0; j < ns; ++j)
      for (Eigen::Index p = 0; p < na; ++p)
        if (H(p, j) != 0.0)
          for (Eigen::Index c = 0; c < 3; ++c)
            h3.emplace_back(3 * p + c, 3 * j + c, H(p, j));
    H3_.resize(3 * na, 3 * ns);
    H3_.setFromTriplets(h3.begin(), h3.end());
    H3_.makeCompressed();
    s_.assign(3 * n_s_, 0.0);
    sdot_.assign(3 * n_s_, 0.0);
    sddot_.assign(3 * n_s_, 0.0);
    fs_.assign(3 * n_s_, 0.0);
    d_.assign(n_s_, Vec3::Zero());
    xa_.assign(3 * n_a_, 0.0);
    va_.assign(3 * n_a_, 0.0);
    aa_.assign(3 * n_a_, 0.0);
    fa_.assign(3 * n_a_, 0.0);
    node_.assign(N, alula::Node{});
    const auto ena = 3 * na, ens = 3 * ns;
    if (model_.has_jacobian()) {
      M_.resize(ena, 3 * ena);
      T_.resize(ena, ens);
      for (auto& g : G_) g.resize(ens, ens);
      sv_.resize(n_s_);
    }
    Jn_.resize(static_cast<Eigen::Index>(6 * N), static_cast<Eigen::Index>(12 * N));
    ready_ = true;
  }

  // Support kinematics at e (s, s_dot, s_ddot, d), then x_a, v_a, a_a = H (.).
  void kinematics_at(const alula::Eval& e) const {
    ensure();
    const std::size_t m = offsets_.size();
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      node_[n] = e.nodes[n];
      for (std::size_t k = 0; k < m; ++k) {
        const auto sk = support_kinematics(node_[n], offsets_[k]);
        const std::size_t i = n * m + k;
        d_[i] = sk.d;
        for (int c = 0; c < 3; ++c) {
          const std::size_t ic = 3 * i + static_cast<std::size_t>(c);
          s_[ic] = sk.s[c];
          sdot_[ic] = sk.s_dot[c];
          sddot_[ic] = sk.s_ddot[c];
        }
      }
    }
    mapper_.apply(s_.data(), xa_.data());
    mapper_.apply(sdot_.data(), va_.data());
    mapper_.apply(sddot_.data(), aa_.data());
  }

  // f_a = load_scale(t) times the model's loads at the carried points; f_s = H^T f_a.
  void loads_at(const alula::Eval& e) const {
    kinematics_at(e);
    lambda_ = host_.drive(scale_, e.t, e.lambda).value;
    model_.loads(e.t, xa_.data(), va_.data(), aa_.data(), fa_.data());
    for (double& v : fa_) v *= lambda_;
    mapper_.apply_transpose(fa_.data(), fs_.data());
  }

  // The applied force and moment (about the node) node n receives from f_s.
  std::pair<Vec3, Vec3> node_load(std::size_t n) const {
    const std::size_t m = offsets_.size();
    Vec3 F = Vec3::Zero(), M = Vec3::Zero();
    for (std::size_t k = n * m; k < (n + 1) * m; ++k) {
      const Vec3 fk(fs_[3 * k], fs_[3 * k + 1], fs_[3 * k + 2]);
      F += fk;
      M += d_[k].cross(fk);
    }
    return {F, M};
  }

  // The loose scheme's held force and moment on node n.
  std::pair<Vec3, Vec3> lagged_load(std::size_t n) const {
    const double* l = lagged_.data() + 6 * n;
    return {Vec3(l[0], l[1], l[2]), Vec3(l[3], l[4], l[5])};
  }

  // The moment rows' dependence on their own arms: delta(-d x f) = -[f][d] theta.
  void moment_arm_terms(double alpha) const {
    const std::size_t m = offsets_.size();
    for (std::size_t k = 0; k < n_s_; ++k) {
      const std::size_t n = k / m;
      const Vec3 fk(fs_[3 * k], fs_[3 * k + 1], fs_[3 * k + 2]);
      Jn_.block<3, 3>(static_cast<Eigen::Index>(6 * n + 3),
                      static_cast<Eigen::Index>(12 * n + 3)) -=
          alpha * skew(fk) * skew(d_[k]);
    }
  }

  // The node block in one call (the raw writer: no copy of the dynamic matrix).
  void write(const alula::JacobianWriter& jw) const {
    const alula_jacobian_writer* w = jw.raw();
    w->add_block(w->ctx, 0, 0, Jn_.rows(), Jn_.cols(), Jn_.data(), Jn_.rows());
  }

  alula::Host host_;
  std::string model_label_, mapper_label_;
  alula_index scale_;
  bool loose_ = false;
  // Node pairs (a, b) the Jacobian keeps, a * N + b; reduced_: not all of them.
  std::vector<char> coupled_;
  bool reduced_ = false;
  // Loose: node forces and moments (6 per node, node rows' order) of the last event.
  std::vector<double> lagged_;
  std::vector<alula_index> nodes_;
  std::vector<Vec3> x0_;
  std::vector<Mat3> R0_;
  bool triad_ = true;
  // Per node: 0 (the node), then the body offsets. Set at create, or, for one node with
  // the automatic length, at the lazy set-up (the aerodynamic points are not known
  // before it).
  mutable double length_ = 0.0;
  mutable std::vector<Vec3> offsets_;

  // Lazily initialised (ensure) and per-evaluation scratch, sized once.
  mutable bool ready_ = false;
  mutable AeroModelPeer model_;
  mutable MapperPeer mapper_;
  mutable std::size_t n_a_ = 0, n_s_ = 0;
  mutable Eigen::SparseMatrix<double> H3_;  // H x I3
  mutable std::vector<double> s_, sdot_, sddot_, fs_, xa_, va_, aa_, fa_;
  mutable std::vector<Vec3> d_;
  mutable std::vector<alula::Node> node_;
  mutable double lambda_ = 1.0;
  mutable MatrixXd M_, T_, Jn_;
  mutable MatrixXd G_[3];  // (H x I3)^T A_p (H x I3) for p = x, v, a
  mutable bool part_nz_[3] = {false, false, false};
  mutable std::vector<aero_coupling::SupportVariation> sv_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(AeroCoupling, "aero_coupling")
ALULA_PLUGIN("aero_coupling", "1.0.0")
