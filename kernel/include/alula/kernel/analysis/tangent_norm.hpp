// The weighted RMS norm IDA measures errors and Newton corrections with, with each
// node's quaternion block split into its rotation and its norm.
//
// A diagonal weight cannot tell the two apart: the part of a correction dq along q
// changes |q| only, which no rotation depends on, yet with one weight per component it
// counts as much as a rotation. Near the identity the per-component weights of before
// (1 / (rtol |q_c| + atol)) happened to leave it loose (it is then the scalar part, the
// one component near 1); error_weights' angle weight (error_test.hpp) does not, and
// Newton then spent its iterations on |q| (the hover down-stroke: 50 convergence
// failures in 749 steps against 32). So IDA's vectors carry this norm instead of
// N_Vector_Serial's: for every node
//   (w_theta |dq_perp|)^2 + (w_norm dq_par)^2,   dq_par = dq . q / |q|,
// with w_theta the angle weight (the quaternion entries of ewt) and w_norm = 1 /
// (|q| (rtol + atol_rotation)), the norm held like a value of size |q|; every other
// unknown as N_VWrmsNorm does. q is the state of the last weights' update (IDA updates
// them at the start of every step).
#pragma once

#include <nvector/nvector_serial.h>

#include <vector>

#include "alula/kernel/analysis/dynamic_settings.hpp"
#include "alula/kernel/solver/dof_map.hpp"

namespace alula::kernel {

class TangentNorm {
 public:
  explicit TangentNorm(const DofMap& d);
  ~TangentNorm();
  TangentNorm(const TangentNorm&) = delete;
  TangentNorm& operator=(const TangentNorm&) = delete;

  // Puts the norm into y's operations; IDA's own vectors are clones of y, so call it
  // before IDAInit. One norm is active per process at a time (the operations have no
  // user data): the last installed.
  void install(N_Vector y);
  // The nodes' directions q / |q| and norm weights at the unknowns y.
  void update(const DynamicSettings& s, const double* y);

  // sqrt(sum / n) of the weighted squares above (mask: only entries with id > 0).
  double wrms(const double* x, const double* w, const double* id, long n) const;

 private:
  const DofMap& d_;
  std::vector<char> in_quaternion_;  // per unknown
  std::vector<double> direction_;    // 4 per node, q / |q|
  std::vector<double> norm_weight_;  // per node
};

}  // namespace alula::kernel
