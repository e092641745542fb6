// Cost of one beam3 element through the C boundary, at a deformed state: residual
// (strains from the objective interpolation, forces B^T sigma with B from one Dual<18>
// pass), and Jacobian (the material part from B, the geometric and damping parts from
// one nested Dual<18, Dual<9>> pass over the rotation columns, the inertia from the
// SDK's Dual<12>). Two sections, the seed's: the spar (solid circle) and the rib
// (rectangle), carbon fibre with its density, so the consistent mass is in. Jacobian
// goes through the kernel's checking evaluation (instance_jacobian: a fresh matrix,
// range and pattern checks per entry); JacobianIntoBlock calls the plugin's hook with a
// writer like the assembler's (adds into a preallocated local matrix), the cost a Newton
// iteration pays per element.
//
// Checked once per benchmark, outside the timed loop: the residual's central difference
// along a generic direction of positions and spatial rotations equals the Jacobian's
// position and rotation columns applied to it (at rest, so the inertia terms and their
// derivatives vanish and the columns' velocity convention does not enter), and the
// matrix JacobianIntoBlock fills equals the checking path's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "alula/rotation.hpp"
#include "block_jacobian.hpp"
#include "model_fixture.hpp"
#include "relative_difference.hpp"

namespace {

// One 20 mm element along x (the seed's spar elements are a few mm to 40 mm long).
std::string element(const std::string& section, const std::string& type = "beam3") {
  return R"({"alula": 1,
    "nodes": [{"label": "a", "position": [0, 0, 0]}, {"label": "b", "position": [0.01, 0, 0]},
              {"label": "c", "position": [0.02, 0, 0]}],
    "contributions": [{"type": ")" +
         type + R"(", "label": "s", "nodes": ["a", "b", "c"], )" + section +
         R"(, "young_modulus": 2.2e11, "shear_modulus": 5e9, "density": 1600}],
    "analysis": {"type": "check"}})";
}
const char* const kSpar = R"("section": "circle", "diameter": 0.0015)";
const char* const kRib =
    R"("section": "rectangle", "width": 0.00508, "thickness": 0.00254, "orientation": [0, 1, 0])";

// Bent, stretched and twisted: the nodes moved off the line by a fraction of the length
// and rotated by a few tenths of a radian (relative rotations well below a half turn).
alula::kernel::InstanceEvalInput deformed(alula::test::ModelFixture& f) {
  auto in = f.input("s");
  for (std::size_t n = 0; n < in.nodes.size(); ++n) {
    const double k = static_cast<double>(n) + 1.0;
    in.nodes[n].x[0] += 2e-4 * std::cos(k);
    in.nodes[n].x[2] += 1e-3 * std::sin(k);
    Eigen::Map<Eigen::Matrix3d>(in.nodes[n].R) =
        alula::so3::exp(Eigen::Vector3d(0.1 * k, -0.05 * k, 0.02));
  }
  return in;
}

// The input moved by h along a fixed generic direction: positions by h L d_x, rotations
// by exp(h d_theta) R (spatial, the Jacobian's rotation columns, alula/abi.h).
alula::kernel::InstanceEvalInput moved(const alula::kernel::InstanceEvalInput& in,
                                       double h, double length) {
  auto out = in;
  for (std::size_t n = 0; n < out.nodes.size(); ++n) {
    const double k = static_cast<double>(n);
    for (int c = 0; c < 3; ++c)
      out.nodes[n].x[c] += h * length * std::sin(1.0 + 3 * k + c);
    const Eigen::Vector3d dtheta(std::cos(2.0 + k), std::sin(0.5 + 2 * k), 0.7);
    Eigen::Map<Eigen::Matrix3d> R(out.nodes[n].R);
    R = (alula::so3::exp(Eigen::Vector3d(h * dtheta)) * R).eval();
  }
  return out;
}

// The residual and the checking path's Jacobian agree along a direction: |CD - J d| /
// |J d| about 1e-9 is what an exact Jacobian gives with h = 1e-5 (O(h^2) truncation,
// eps |r| / h rounding); a wrong term would give 1e-3 or worse, hence 1e-6.
bool residual_matches_jacobian(alula::test::ModelFixture& f,
                               const alula::kernel::InstanceEvalInput& in,
                               benchmark::State& st) {
  const double h = 1e-5, length = 0.02;
  const Eigen::VectorXd cd =
      (f.residual("s", moved(in, h, length)) - f.residual("s", moved(in, -h, length))) /
      (2 * h);
  const Eigen::MatrixXd J = f.jacobian("s", in, 1.0, 0.0);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(J.cols());
  for (Eigen::Index n = 0; n < static_cast<Eigen::Index>(in.nodes.size()); ++n) {
    const double k = static_cast<double>(n);
    for (int c = 0; c < 3; ++c) d(12 * n + c) = length * std::sin(1.0 + 3 * k + c);
    d.segment<3>(12 * n + 3) =
        Eigen::Vector3d(std::cos(2.0 + k), std::sin(0.5 + 2 * k), 0.7);
  }
  const Eigen::VectorXd Jd = J * d;
  const double err = (cd - Jd).norm() / Jd.norm();
  st.counters["cd_error"] = err;
  if (!(err < 1e-6)) {
    st.SkipWithError(
        ("residual's central difference differs from J d by " + std::to_string(err))
            .c_str());
    return false;
  }
  return true;
}

void Residual(benchmark::State& st, const char* section) {
  alula::test::ModelFixture f({"beam3"}, element(section));
  const auto in = deformed(f);
  if (!residual_matches_jacobian(f, in, st)) return;
  Eigen::VectorXd r;
  for (auto _ : st) {
    r = f.residual("s", in);
    benchmark::DoNotOptimize(r.data());
  }
}

void Jacobian(benchmark::State& st, const char* section) {
  alula::test::ModelFixture f({"beam3"}, element(section));
  const auto in = deformed(f);
  if (!residual_matches_jacobian(f, in, st)) return;
  Eigen::MatrixXd J;
  for (auto _ : st) {
    J = f.jacobian("s", in, 1.0, 0.0);
    benchmark::DoNotOptimize(J.data());
  }
}

void JacobianIntoBlock(benchmark::State& st, const char* section) {
  alula::test::ModelFixture f({"beam3"}, element(section));
  const auto in = deformed(f);
  if (!residual_matches_jacobian(f, in, st)) return;
  alula::bench::BlockJacobian block(f.instance("s"), in);
  // The same hook as the checking path, so the same matrix to rounding (1e-14 of the
  // largest entry leaves room for a different order of the sums, nothing more).
  if (!block.fill() ||
      !(relative_difference(block.J, f.jacobian("s", in, 1.0, 0.0)) < 1e-14)) {
    st.SkipWithError("the block writer's Jacobian differs from instance_jacobian's");
    return;
  }
  for (auto _ : st) {
    if (!block.fill()) st.SkipWithError("jacobian failed");
    benchmark::DoNotOptimize(block.J.data());
  }
}

// The SDK's generic forward-mode AD of the same residual_t (beam3 built without its
// Jacobian: plugin beam3_sdk_ad), into the same block writer: what an author who writes
// only the residual pays per element. Its matrix equals the hand-organised one to
// rounding (checked once, outside the timed loop).
void JacobianSdkAdIntoBlock(benchmark::State& st, const char* section) {
  alula::test::ModelFixture f({"beam3_sdk_ad"}, element(section, "beam3_sdk_ad"));
  alula::test::ModelFixture hand({"beam3"}, element(section));
  const auto in = deformed(f);
  const auto in_hand = deformed(hand);
  alula::bench::BlockJacobian ad(f.instance("s"), in),
      reference(hand.instance("s"), in_hand);
  if (!ad.fill() || !reference.fill()) {
    st.SkipWithError("a Jacobian hook failed");
    return;
  }
  const double diff = (ad.J - reference.J).norm() / reference.J.norm();
  st.counters["vs_hand"] = diff;
  // Both exact: they agree to rounding (1e-14 of the norm measured).
  if (!(diff < 1e-10)) {
    st.SkipWithError(
        ("AD Jacobian differs from the hand one by " + std::to_string(diff)).c_str());
    return;
  }
  for (auto _ : st) {
    ad.fill();
    benchmark::DoNotOptimize(ad.J.data());
  }
}

BENCHMARK_CAPTURE(Residual, spar, kSpar);
BENCHMARK_CAPTURE(Residual, rib, kRib);
BENCHMARK_CAPTURE(Jacobian, spar, kSpar);
BENCHMARK_CAPTURE(Jacobian, rib, kRib);
BENCHMARK_CAPTURE(JacobianIntoBlock, spar, kSpar);
BENCHMARK_CAPTURE(JacobianIntoBlock, rib, kRib);
BENCHMARK_CAPTURE(JacobianSdkAdIntoBlock, spar, kSpar);
BENCHMARK_CAPTURE(JacobianSdkAdIntoBlock, rib, kRib);

}  // namespace

BENCHMARK_MAIN();
