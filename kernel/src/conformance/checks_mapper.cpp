// Mappers, exactness on the standard clouds (mapper_clouds.hpp: a lattice over a shell
// with normal offsets, a lattice around a beam axis with triad offsets), each against
// the degree the mapper declares (ABI 1.2 mapper_order): apply_transpose the exact
// transpose of apply, the weights equal to apply, partition of unity and force
// conservation, the declared polynomials reproduced, a finite rigid motion and the
// total moment (degree >= 1), frame invariance of the built H, and no fallback.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "checks.hpp"
#include "mapper_built.hpp"

namespace alula::kernel::conformance {
namespace {

// Limits. Round-off of a sum of O(100) products of O(1) weights is ~1e-14; the weights
// themselves come from small dense solves whose conditioning on the standard clouds
// costs up to two more digits, hence 1e-12 for exact identities of H (transpose,
// weights, row sums, frame invariance) and 1e-10 for fields built through H (the
// polynomials and motions of the acceptance list).
constexpr double kIdentityLimit = kMapperLimit;  // 1e-12
constexpr double kFieldLimit = 1e-10;

// One cloud's figure: the error and where it is worst.
struct Figure {
  double error = 0.0;
  std::string where;
};
// nullopt: the check does not apply to this mapper (e.g. its declared degree).
using PerCloud = std::function<std::optional<Figure>(BuiltMapper&)>;

// Runs fn on each standard cloud the mapper builds on. A cloud it refuses is reported
// (a layout it does not take: rigid_attachment wants groups of 4); refusing all fails.
Outcome over_standard_clouds(const TypeEntry& e, const std::string& what, double limit,
                             const PerCloud& fn, const std::string& not_applicable = "") {
  std::string figures, refusals;
  int built = 0, applied = 0;
  double worst = 0.0;
  for (const MapperCloud& c : {standard_shell_cloud(), standard_beam_cloud()}) {
    BuiltMapper b = build_on(e, c);
    if (!b.refused.empty()) {
      refusals += "; " + c.tag + " cloud refused by build: " + b.refused;
      continue;
    }
    ++built;
    const std::optional<Figure> f = fn(b);
    if (!f) continue;
    ++applied;
    if (!(f->error <= limit))
      return Outcome::fail(what + " on the " + c.name + ": " + sci(f->error) +
                           " > limit " + sci(limit) + (f->where.empty() ? "" : ", ") +
                           f->where)
          .with(f->error, limit);
    worst = std::max(worst, f->error);
    figures += (figures.empty() ? "" : ", ") + c.tag + " " + sci(f->error);
  }
  if (built == 0)
    return Outcome::fail("the mapper built on none of the standard clouds" + refusals);
  if (applied == 0) return Outcome::skip(not_applicable);
  return Outcome::pass(what + ": " + figures + " (limit " + sci(limit) + ")" + refusals)
      .with(worst, limit);
}

Eigen::VectorXd random_vector(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = rng.uniform(-1.0, 1.0);
  return v;
}

// Scaled coordinates of a point: (x - centre) / (size / 2), within the unit ball.
Eigen::Vector3d scaled(const MapperCloud& c, const Eigen::Vector3d& x) {
  return (x - c.centre) / (0.5 * c.size);
}

// The monomials of degree exactly d in the scaled coordinates (3 at a time: x, y, z
// of a field each carry one).
std::vector<std::function<double(const Eigen::Vector3d&)>> monomials(int d) {
  std::vector<std::function<double(const Eigen::Vector3d&)>> m;
  for (int a = d; a >= 0; --a)
    for (int b = d - a; b >= 0; --b) {
      const int c = d - a - b;
      m.emplace_back([a, b, c](const Eigen::Vector3d& u) {
        return std::pow(u.x(), a) * std::pow(u.y(), b) * std::pow(u.z(), c);
      });
    }
  return m;
}

Eigen::Matrix3d oblique_rotation(double degrees, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
}

}  // namespace

Outcome check_mapper_transpose(const TypeEntry& e, std::uint64_t seed) {
  return over_standard_clouds(
      e, "max rel. error of H^T entry by entry and of f_a . H x_s = H^T f_a . x_s",
      kIdentityLimit, [&](BuiltMapper& b) -> std::optional<Figure> {
        Instance& m = b.mapper();
        const MapperCloud& c = b.cloud;
        const Eigen::MatrixXd H = matrix_of_apply(m, c);
        Eigen::MatrixXd Ht(c.n_s(), c.n_a());
        Eigen::VectorXd u = Eigen::VectorXd::Zero(c.x_a.size());
        for (Eigen::Index p = 0; p < c.n_a(); ++p) {
          u[3 * p] = 1.0;
          const Eigen::VectorXd col = mapper_apply_transpose(m, u, c.n_s());
          u[3 * p] = 0.0;
          if (!col.allFinite())
            return Figure{HUGE_VAL,
                          "apply_transpose left non-finite entries in f_s (it must "
                          "write every entry, not add into it)"};
          for (Eigen::Index j = 0; j < c.n_s(); ++j) Ht(j, p) = col[3 * j];
        }
        const double scale = std::max(H.cwiseAbs().maxCoeff(), 1e-300);
        Eigen::Index r = 0, col = 0;
        const double entry = (Ht - H.transpose()).cwiseAbs().maxCoeff(&r, &col) / scale;
        // With every coordinate at once: the virtual work on both sides.
        const Eigen::VectorXd xs = random_vector(c.x_s.size(), seed ^ 0x7A11ull);
        const Eigen::VectorXd fa = random_vector(c.x_a.size(), seed ^ 0x7A12ull);
        const Eigen::VectorXd Hx = mapper_apply(m, xs, c.n_a());
        const Eigen::VectorXd Htf = mapper_apply_transpose(m, fa, c.n_s());
        const double size =
            fa.cwiseProduct(Hx).cwiseAbs().sum() + Htf.cwiseProduct(xs).cwiseAbs().sum();
        const double work = std::abs(fa.dot(Hx) - Htf.dot(xs)) / std::max(size, 1e-300);
        if (entry >= work)
          return Figure{entry, "at support point " + std::to_string(r) + ", aero point " +
                                   std::to_string(col) + ": H^T " + exact(Ht(r, col)) +
                                   ", H " + exact(H(col, r))};
        return Figure{work, "in f_a . H x_s against H^T f_a . x_s"};
      });
}

Outcome check_mapper_weights(const TypeEntry& e, std::uint64_t) {
  return over_standard_clouds(
      e, "max rel. difference of the weights' triplets against apply", kIdentityLimit,
      [&](BuiltMapper& b) -> std::optional<Figure> {
        Instance& m = b.mapper();
        if (m.vt().mapper_weights == nullptr) return std::nullopt;
        const Eigen::MatrixXd H = matrix_of_apply(m, b.cloud);
        const Eigen::MatrixXd W = mapper_weights(m, b.cloud.n_a(), b.cloud.n_s());
        const double scale = std::max(H.cwiseAbs().maxCoeff(), 1e-300);
        Eigen::Index r = 0, c = 0;
        const double worst = (W - H).cwiseAbs().maxCoeff(&r, &c) / scale;
        return Figure{worst, "at aero point " + std::to_string(r) + ", support point " +
                                 std::to_string(c) + ": weight " + exact(W(r, c)) +
                                 ", apply " + exact(H(r, c))};
      },
      "no mapper_weights hook");
}

Outcome check_mapper_partition_of_unity(const TypeEntry& e, std::uint64_t seed) {
  // Rows summing to one: a uniform field (and so a rigid translation) is reproduced, and
  // through H^T the total force is the same on both sides.
  return over_standard_clouds(
      e, "max |row sum - 1| and rel. error of the total force through H^T",
      kIdentityLimit, [&](BuiltMapper& b) -> std::optional<Figure> {
        Instance& m = b.mapper();
        const MapperCloud& c = b.cloud;
        const Eigen::VectorXd ones =
            mapper_apply(m, Eigen::VectorXd::Ones(c.x_s.size()), c.n_a());
        Eigen::Index at = 0;
        const double rows = (ones.array() - 1.0).abs().maxCoeff(&at);
        const Eigen::VectorXd fa = random_vector(c.x_a.size(), seed ^ 0xF0CEull);
        const Eigen::VectorXd fs = mapper_apply_transpose(m, fa, c.n_s());
        Eigen::Vector3d Fa = Eigen::Vector3d::Zero(), Fs = Eigen::Vector3d::Zero();
        for (Eigen::Index p = 0; p < c.n_a(); ++p) Fa += fa.segment<3>(3 * p);
        for (Eigen::Index j = 0; j < c.n_s(); ++j) Fs += fs.segment<3>(3 * j);
        const double force = (Fs - Fa).norm() / fa.cwiseAbs().sum();
        if (rows >= force)
          return Figure{rows, "the row of aero point " + std::to_string(at / 3) +
                                  " sums to " + exact(ones[at])};
        return Figure{force, "total force " + exact(Fa.norm()) + " N against " +
                                 exact(Fs.norm()) + " N after H^T"};
      });
}

Outcome check_mapper_polynomials(const TypeEntry& e, std::uint64_t) {
  return over_standard_clouds(
      e, "max error of the declared polynomials (scaled coordinates)", kFieldLimit,
      [&](BuiltMapper& b) -> std::optional<Figure> {
        const int order = tested_order(b);
        if (order < 1) return std::nullopt;  // degree 0 is mapper_partition_of_unity
        Instance& m = b.mapper();
        const MapperCloud& c = b.cloud;
        Figure worst;
        for (int d = 1; d <= order; ++d) {
          const auto mono = monomials(d);
          for (std::size_t k = 0; k < mono.size(); k += 3) {
            Eigen::VectorXd fs(c.x_s.size()), fa_exact(c.x_a.size());
            for (Eigen::Index j = 0; j < c.n_s(); ++j)
              for (Eigen::Index i = 0; i < 3; ++i)
                fs[3 * j + i] = mono[(k + static_cast<std::size_t>(i)) % mono.size()](
                    scaled(c, c.x_s.segment<3>(3 * j)));
            for (Eigen::Index p = 0; p < c.n_a(); ++p)
              for (Eigen::Index i = 0; i < 3; ++i)
                fa_exact[3 * p + i] =
                    mono[(k + static_cast<std::size_t>(i)) % mono.size()](
                        scaled(c, c.x_a.segment<3>(3 * p)));
            Eigen::Index at = 0;
            const double err =
                (mapper_apply(m, fs, c.n_a()) - fa_exact).cwiseAbs().maxCoeff(&at);
            if (err > worst.error)
              worst = {err, "a monomial of degree " + std::to_string(d) +
                                " at aero point " + std::to_string(at / 3)};
          }
        }
        worst.where += " (tested degree " + std::to_string(order) + ", declared " +
                       std::to_string(declared_order(b)) + ")";
        return worst;
      },
      "declared degree 0: its only polynomial, the constant, is "
      "mapper_partition_of_unity");
}

Outcome check_mapper_rigid_motion(const TypeEntry& e, std::uint64_t) {
  // 30 deg about an oblique axis and a translation: an affine map, so exact for degree 1.
  const Eigen::Matrix3d Q = oblique_rotation(30.0, Eigen::Vector3d(1.0, -2.0, 3.0));
  const Eigen::Vector3d t(0.4, -0.3, 0.2);
  return over_standard_clouds(
      e, "max error of a finite rigid motion (30 deg, oblique axis) / cloud size",
      kFieldLimit,
      [&](BuiltMapper& b) -> std::optional<Figure> {
        if (tested_order(b) < 1) return std::nullopt;
        const MapperCloud moved = moved_cloud(b.cloud, Q, t);
        const Eigen::VectorXd xa = mapper_apply(b.mapper(), moved.x_s, b.cloud.n_a());
        Eigen::Index at = 0;
        const double err = (xa - moved.x_a).cwiseAbs().maxCoeff(&at) / b.cloud.size;
        return Figure{err, "at aero point " + std::to_string(at / 3)};
      },
      "declared degree 0: a rotation is not reproduced (only translations)");
}

Outcome check_mapper_moment(const TypeEntry& e, std::uint64_t seed) {
  // sum_j (x_j - r) x (H^T f)_j = sum_p (H x - r) x f_p = sum_p (x_p - r) x f_p when H
  // reproduces affine fields: the moment about any point r is conserved.
  return over_standard_clouds(
      e, "rel. error of the total moment about an arbitrary point through H^T",
      kFieldLimit,
      [&](BuiltMapper& b) -> std::optional<Figure> {
        if (tested_order(b) < 1) return std::nullopt;
        const MapperCloud& c = b.cloud;
        const Eigen::Vector3d r = c.centre + c.size * Eigen::Vector3d(0.7, -0.4, 0.5);
        const Eigen::VectorXd fa = random_vector(c.x_a.size(), seed ^ 0x303Eull);
        const Eigen::VectorXd fs = mapper_apply_transpose(b.mapper(), fa, c.n_s());
        Eigen::Vector3d Ma = Eigen::Vector3d::Zero(), Ms = Eigen::Vector3d::Zero();
        double size = 0.0;
        for (Eigen::Index p = 0; p < c.n_a(); ++p) {
          const Eigen::Vector3d arm = c.x_a.segment<3>(3 * p) - r;
          Ma += arm.cross(Eigen::Vector3d(fa.segment<3>(3 * p)));
          size += arm.norm() * fa.segment<3>(3 * p).norm();
        }
        for (Eigen::Index j = 0; j < c.n_s(); ++j)
          Ms +=
              (c.x_s.segment<3>(3 * j) - r).cross(Eigen::Vector3d(fs.segment<3>(3 * j)));
        return Figure{(Ms - Ma).norm() / size, "moment " + exact(Ma.norm()) +
                                                   " N m against " + exact(Ms.norm()) +
                                                   " N m after H^T"};
      },
      "declared degree 0: moments are not conserved (only forces)");
}

Outcome check_mapper_frame_invariance(const TypeEntry& e, std::uint64_t) {
  // The mapping lives in the material frame: H from rigidly moved copies of both clouds
  // must be the same matrix (neighbourhoods, ties and bases may not depend on the axes).
  const Eigen::Matrix3d Q = oblique_rotation(50.0, Eigen::Vector3d(2.0, 1.0, -1.0));
  const Eigen::Vector3d t(1.5, -0.7, 0.4);
  return over_standard_clouds(
      e, "max difference of H built on rigidly moved copies of both clouds (50 deg)",
      kIdentityLimit, [&](BuiltMapper& b) -> std::optional<Figure> {
        const Eigen::MatrixXd H = matrix_of_apply(b.mapper(), b.cloud);
        BuiltMapper moved = build_on(e, moved_cloud(b.cloud, Q, t));
        if (!moved.refused.empty())
          return Figure{HUGE_VAL, "the moved copy was refused: " + moved.refused};
        const Eigen::MatrixXd H2 = matrix_of_apply(moved.mapper(), moved.cloud);
        Eigen::Index r = 0, c = 0;
        const double err = (H2 - H).cwiseAbs().maxCoeff(&r, &c) /
                           std::max(H.cwiseAbs().maxCoeff(), 1e-300);
        return Figure{err, "at aero point " + std::to_string(r) + ", support point " +
                               std::to_string(c) + ": " + exact(H(r, c)) + " against " +
                               exact(H2(r, c))};
      });
}

Outcome check_mapper_order(const TypeEntry& e, std::uint64_t) {
  // Declared before the build, constant, and reached by every row of the shell cloud
  // (aerodynamic points on the film's mid-surface, offsets of half the node spacing): a
  // fallback there means the mapper is not fit for the clouds it is made for. On the
  // beam's one-sided triads quadratics are degenerate, so there degree 1 is enough.
  Fixture f = make_fixture(e);
  const MapperOrder before = mapper_order(*f.inst);
  if (!before.has)
    return Outcome::skip("no mapper_order hook (ABI < 1.2): the checks take degree 0");
  if (before.declared < 0 || before.declared > 3)
    return Outcome::fail("declared degree " + std::to_string(before.declared) +
                         " outside 0..3");
  if (before.built != -1)
    return Outcome::fail("before any build the built degree must be -1, not " +
                         std::to_string(before.built));
  const Outcome o = over_standard_clouds(
      e, "declared minus built degree", 2.0,
      [&](BuiltMapper& b) -> std::optional<Figure> {
        if (b.order.declared != before.declared)
          return Figure{HUGE_VAL, "the declared degree changed from " +
                                      std::to_string(before.declared) + " to " +
                                      std::to_string(b.order.declared) + " at build"};
        // The shell cloud (aerodynamic points on the film's mid-surface) must reach the
        // declared degree; the beam's triads at least min(declared, 1) (tested_order).
        const int want = b.cloud.tag == "beam" ? tested_order(b) : b.order.declared;
        if (b.order.built < want)
          return Figure{HUGE_VAL, "a row fell back to degree " +
                                      std::to_string(b.order.built) + " (declared " +
                                      std::to_string(b.order.declared) + ")"};
        return Figure{static_cast<double>(b.order.declared - b.order.built), ""};
      });
  if (o.status != Status::Pass) return o;
  return Outcome::pass("declared degree " + std::to_string(before.declared) +
                       ", reached by every row of the shell cloud (the beam's triads: at "
                       "least 1); " +
                       o.detail);
}

}  // namespace alula::kernel::conformance
