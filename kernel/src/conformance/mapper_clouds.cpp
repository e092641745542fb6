#include "mapper_clouds.hpp"

#include <Eigen/Geometry>

namespace alula::kernel::conformance {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The placement of every cloud: a rotation of 0.7 rad about (0.3, -0.5, 0.8) and a
// translation, so that the plate and the beam axis are oblique to the global axes.
struct Placement {
  Matrix3d Q;
  Vector3d t;
};
Placement placement() {
  return {
      Eigen::AngleAxisd(0.7, Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix(),
      Vector3d(0.2, -0.1, 0.35)};
}

void finish(MapperCloud& c, const std::vector<Vector3d>& s,
            const std::vector<Vector3d>& a) {
  const Placement p = placement();
  c.x_s.resize(3 * static_cast<Eigen::Index>(s.size()));
  c.x_a.resize(3 * static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < s.size(); ++i)
    c.x_s.segment<3>(3 * static_cast<Eigen::Index>(i)) = p.Q * s[i] + p.t;
  for (std::size_t i = 0; i < a.size(); ++i)
    c.x_a.segment<3>(3 * static_cast<Eigen::Index>(i)) = p.Q * a[i] + p.t;
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (Eigen::Index j = 0; j < c.n_s(); ++j) {
    lo = lo.cwiseMin(c.x_s.segment<3>(3 * j));
    hi = hi.cwiseMax(c.x_s.segment<3>(3 * j));
  }
  c.centre = 0.5 * (lo + hi);
  c.size = (hi - lo).norm();
}

constexpr double kChord = 0.1, kSpan = 0.3;  // the plate (local x chordwise, y spanwise)

std::vector<Vector3d> plate_nodes(int ne1, int ne2) {
  std::vector<Vector3d> n;
  for (int j = 0; j <= ne2; ++j)
    for (int i = 0; i <= ne1; ++i) n.emplace_back(kChord * i / ne1, kSpan * j / ne2, 0.0);
  return n;
}

std::vector<Vector3d> plate_lattice(int na1, int na2) {
  std::vector<Vector3d> a;
  for (int j = 0; j <= na2; ++j)
    for (int i = 0; i <= na1; ++i) a.emplace_back(kChord * i / na1, kSpan * j / na2, 0.0);
  return a;
}

constexpr int kBeamElements = 10;
constexpr double kBeamLength = 0.3, kBeamChord = 0.06;

std::vector<Vector3d> beam_nodes() {
  std::vector<Vector3d> n;
  for (int i = 0; i <= kBeamElements; ++i)
    n.emplace_back(kBeamLength * i / kBeamElements, 0.0, 0.0);
  return n;
}

std::vector<Vector3d> beam_lattice() {
  std::vector<Vector3d> a;
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 4; ++i)
      a.emplace_back(kBeamLength * j / 20, kBeamChord * (-0.4 + i / 4.0), 0.0);
  return a;
}

}  // namespace

MapperCloud shell_cloud(int ne1, int ne2, int na1, int na2, bool triad) {
  MapperCloud c;
  c.tag = "shell";
  c.name = "shell (" + std::to_string(ne1) + " x " + std::to_string(ne2) + " elements, " +
           std::to_string(na1) + " x " + std::to_string(na2) + " panels, " +
           (triad ? "triad" : "normal") + " offsets)";
  const double h = std::min(kChord / ne1, kSpan / ne2), l = 0.5 * h;
  std::vector<Vector3d> s;
  for (const Vector3d& x : plate_nodes(ne1, ne2)) {
    s.push_back(x);
    if (triad) {
      for (int k = 0; k < 3; ++k) s.push_back(x + l * Vector3d::Unit(k));
    } else {
      s.push_back(x + l * Vector3d::UnitZ());
      s.push_back(x - l * Vector3d::UnitZ());
    }
  }
  finish(c, s, plate_lattice(na1, na2));
  return c;
}

MapperCloud standard_shell_cloud() {
  return shell_cloud(5, 15, 8, 24);
}

MapperCloud standard_beam_cloud() {
  MapperCloud c;
  c.tag = "beam";
  c.name = "beam (10 elements, 4 x 20 panels, triad offsets)";
  const double l = 0.5 * kBeamLength / kBeamElements;
  std::vector<Vector3d> s;
  for (const Vector3d& x : beam_nodes()) {
    s.push_back(x);
    for (int k = 0; k < 3; ++k) s.push_back(x + l * Vector3d::Unit(k));
  }
  finish(c, s, beam_lattice());
  return c;
}

MapperCloud moved_cloud(const MapperCloud& c, const Matrix3d& Q, const Vector3d& t) {
  MapperCloud m = c;
  for (Eigen::Index j = 0; j < c.n_s(); ++j)
    m.x_s.segment<3>(3 * j) = Q * c.x_s.segment<3>(3 * j) + t;
  for (Eigen::Index p = 0; p < c.n_a(); ++p)
    m.x_a.segment<3>(3 * p) = Q * c.x_a.segment<3>(3 * p) + t;
  m.centre = Q * c.centre + t;
  return m;
}

std::vector<MapperCloud> degenerate_clouds() {
  std::vector<MapperCloud> out;
  {
    // Every support point of the first two nodes repeated (as two offsets of
    // neighbouring nodes would coincide).
    MapperCloud c = standard_shell_cloud();
    const Eigen::Index extra = 6;
    Eigen::VectorXd s(c.x_s.size() + 3 * extra);
    s << c.x_s, c.x_s.head(3 * extra);
    c.x_s = s;
    c.tag = "duplicated";
    c.name = "duplicated support points (the shell cloud with its first 6 repeated)";
    out.push_back(c);
  }
  {
    MapperCloud c;
    c.tag = "flat";
    c.name = "flat support (the plate's nodes without offsets)";
    finish(c, plate_nodes(5, 15), plate_lattice(8, 24));
    out.push_back(c);
  }
  {
    MapperCloud c;
    c.tag = "collinear";
    c.name = "collinear support (the beam's nodes without offsets)";
    finish(c, beam_nodes(), beam_lattice());
    out.push_back(c);
  }
  {
    MapperCloud c = standard_shell_cloud();
    const Placement p = placement();
    Eigen::VectorXd a(c.x_a.size() + 3);
    a << c.x_a, c.centre + 10.0 * c.size * (p.Q * Vector3d(0.3, 0.2, 1.0).normalized());
    c.x_a = a;
    c.tag = "far point";
    c.name = "an aerodynamic point 10 cloud sizes off the shell cloud";
    out.push_back(c);
  }
  return out;
}

}  // namespace alula::kernel::conformance
