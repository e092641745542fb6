// Finite differences of an instance's residual in the local numbering of alula/abi.h:
// columns by central differences, a Taylor-remainder sequence along a direction, and
// the comparison of an analytic Jacobian with its differences by row/column block.
//
// A displacement (dy, dyp, eps) of a probe moves
//   x += eps dy_x,  R <- exp(eps dy_theta) R   (spatial, as the rotation columns are),
//   v += eps dy_v,  w += eps dy_w,  q += eps dy_q     (the d/dy part),
//   a += eps dyp_v, w_dot += eps dyp_w, q_dot += eps dyp_q   (the d/dy' part);
// dyp has no position or rotation entries (residuals never depend on dx/dt).
#pragma once

#include <Eigen/Core>
#include <initializer_list>
#include <vector>

#include "alula/kernel/model.hpp"
#include "states.hpp"

namespace alula::kernel::conformance {

// Central-difference step, relative to each column's scale (1 for node columns, the
// declared internal_scale for internal ones): truncation h^2 |F'''| / 6 ~ 2e-11 and
// round-off ~ 1e-16 |F| / h ~ 1e-11, both far below the 1e-6 limit.
inline constexpr double kStep = 1e-5;

Eigen::VectorXd column_scales(const Instance& inst);

Probe displaced(const Probe& p, const Eigen::VectorXd& dy, const Eigen::VectorXd& dyp,
                double eps);

// The round-off of a central difference, (F+ - F-) / 2h with F+- rounded to about
// u |F+-| each: kRoundoffFactor u (|F+| + |F-|) / 2h per entry (u the unit round-off).
inline constexpr double kRoundoffFactor = 4.0;

// dF/dy (rate = false) or dF/dy' (rate = true) by central differences; the position and
// rotation columns of dF/dy' are zero by convention. roundoff (if given): each entry's
// round-off, as above.
Eigen::MatrixXd central_differences(Instance& inst, const Probe& p, bool rate,
                                    Eigen::MatrixXd* roundoff = nullptr);

// The floor of a block's scale, relative to the instance's scale (below).
inline constexpr double kBlockFloor = 1e-8;

// The instance's scale at one state (and level): the largest finite magnitude in any of
// the matrices given (its Jacobian parts and their differences).
double instance_scale(std::initializer_list<const Eigen::MatrixXd*> matrices);

// |J - FD| entry by entry, normalised per 3x3 block (node force/moment rows x node
// position/rotation/velocity/angular velocity columns; the internal rows and the
// internal columns form one block each): the error of an entry is
//   max(0, |J - FD| - r) / max(b, kBlockFloor S)
// with b the largest magnitude of J or FD in its block, S the instance's scale and r
// the entry's round-off (central_differences; 0 without roundoff), so a small wrong
// block does not hide behind a stiff one, a block that is zero (or nearly) is judged
// against the floor, and neither fails on the round-off of a residual that is large
// beside the block (a weak damper beside a stiff spring).
struct Comparison {
  double measure = 0.0;  // worst error, per block as above
  alula_index row = -1, col = -1;
  double analytic = 0.0, differenced = 0.0;
  double block_scale = 0.0;  // max(b, floor) of the worst entry's block
  double whole = 0.0;        // the worst |J - FD| / S (against the instance's scale)
  int blocks = 0, blocks_over = 0;  // blocks over the limit
};
Comparison compare(const Instance& inst, const Eigen::MatrixXd& J,
                   const Eigen::MatrixXd& FD, double limit, double scale,
                   const Eigen::MatrixXd* roundoff = nullptr);

// The Taylor remainder r(eps) = ||F(y + eps d) - F(y) - eps (J d)||_inf at
// eps = kTaylorEps0 / 2^k, k = 0 .. kTaylorSteps - 1, and the observed ratios
// r(eps) / r(eps / 2) (4 for an exact Jacobian, 2 for a wrong one). A ratio counts
// only when both remainders are well above round-off: r > 100 noise with
// noise = 1e-12 (||F(y)|| + ||F(y + eps d)|| + eps ||J d|| + max|J|).
inline constexpr double kTaylorEps0 = 1e-2;
inline constexpr int kTaylorSteps = 7;
struct Taylor {
  std::vector<double> eps, remainder;
  int last_valid = -1;  // index k of the last counted ratio r_k / r_{k+1}, -1 if none
  double ratio = 0.0;   // that ratio
};
Taylor taylor_remainder(Instance& inst, const Probe& p, const Eigen::VectorXd& dy,
                        const Eigen::VectorXd& dyp, const Eigen::MatrixXd& J_y,
                        const Eigen::MatrixXd& J_yp);

}  // namespace alula::kernel::conformance
