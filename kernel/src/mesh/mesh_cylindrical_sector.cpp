// "cylindrical_sector": a structured grid of a sector of a cylinder about ez = ex x ey.
#include <cmath>

#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {

Mesh generate_cylindrical_sector(const MeshReader& r) {
  const Eigen::Vector3d centre = r.point("centre");
  const double radius = r.number("radius");
  const double length = r.number("length");
  if (!(radius > 0.0))
    r.at("radius").fail("expected a radius > 0, got " + config::format_number(radius));
  if (!(length > 0.0))
    r.at("length").fail("expected a length > 0, got " + config::format_number(length));
  const auto th = r.pair("angles");
  check_angles(r, "angles", th);
  const auto n = r.divisions("divisions");
  const Eigen::Matrix3d axes = r.axes("axes");
  const Eigen::Vector3d ex = axes.col(0), ey = axes.col(1), ez = axes.col(2);

  const Grid grid(n[0], n[1]);
  // i along the axis ez, j along the angle: ez x e_theta = -e_r, so the grid order
  // would point inward; it is reversed for increasing angles (and kept for decreasing
  // ones, where the tangent flips) so the normal points outward.
  Mesh mesh = grid.make(
      r.name(), "cylindrical_sector",
      [&](alula_index i, alula_index j) -> Eigen::Vector3d {
        const double angle = std::lerp(th[0], th[1], grid.s2(j));
        return centre + (grid.s1(i) * length) * ez +
               radius * (std::cos(angle) * ex + std::sin(angle) * ey);
      },
      th[1] > th[0]);
  Grid::add_set(mesh, "z0", grid.along_2(0));
  Grid::add_set(mesh, "z1", grid.along_2(n[0]));
  Grid::add_set(mesh, "start", grid.along_1(0));
  Grid::add_set(mesh, "end", grid.along_1(n[1]));
  return mesh;
}

}  // namespace alula::kernel::detail
