// A mapper instance (from the type's example) built on a cloud, or the refusal its build
// gave; the matrix H it applies, formed column by column from apply.
#pragma once

#include <Eigen/Core>
#include <string>

#include "aero_calls.hpp"
#include "fixture.hpp"
#include "mapper_clouds.hpp"

namespace alula::kernel::conformance {

struct BuiltMapper {
  Fixture f;
  MapperCloud cloud;
  std::string refused;  // the build's message if it refused the cloud, else empty
  MapperOrder order;    // after the build
  Instance& mapper() { return *f.inst; }
};

BuiltMapper build_on(const TypeEntry& e, const MapperCloud& c);

// H (n_a x n_s) from apply on unit support fields (scalar weights: one coordinate
// carries them; the others are checked to stay zero).
Eigen::MatrixXd matrix_of_apply(Instance& m, const MapperCloud& c);

// The degree the checks test against: mapper_order's declared degree, 0 without it.
int declared_order(const BuiltMapper& b);
// The degree a cloud is tested at: the declared one, except on the beam cloud, whose
// one-sided triads make quadratics degenerate (u_2^2 = (l / rho) u_2 at every support
// point): there a mapper may fall back from 2, but never below 1 if it declares 1 or
// more (a rigid rotation must still be carried).
int tested_order(const BuiltMapper& b);

}  // namespace alula::kernel::conformance
