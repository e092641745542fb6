// "annular_sector": a structured grid of a flat ring sector in the plane of ex, ey.
#include <cmath>

#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {

Mesh generate_annular_sector(const MeshReader& r) {
  const Eigen::Vector3d centre = r.point("centre");
  const double r0 = r.number("inner_radius");
  const double r1 = r.number("outer_radius");
  if (!(r0 >= 0.0))
    r.at("inner_radius")
        .fail("expected an inner radius >= 0, got " + config::format_number(r0));
  if (!(r1 > r0))
    r.at("outer_radius")
        .fail("expected an outer radius > the inner radius " + config::format_number(r0) +
              ", got " + config::format_number(r1));
  const auto th = r.pair("angles");
  check_angles(r, "angles", th);
  const auto n = r.divisions("divisions");
  const Eigen::Matrix3d axes = r.axes("axes");
  const Eigen::Vector3d ex = axes.col(0), ey = axes.col(1);

  const Grid grid(n[0], n[1]);
  // i along the radius e_r, j along the angle: e_r x e_theta = +ez when the angle
  // increases with j, so the grid order is counter-clockwise about +ez; decreasing
  // angles (th1 < th0) reverse it to keep the normal +ez.
  Mesh mesh = grid.make(
      r.name(), "annular_sector",
      [&](alula_index i, alula_index j) -> Eigen::Vector3d {
        const double radius = std::lerp(r0, r1, grid.s1(i));
        const double angle = std::lerp(th[0], th[1], grid.s2(j));
        return centre + radius * (std::cos(angle) * ex + std::sin(angle) * ey);
      },
      th[1] < th[0]);
  Grid::add_set(mesh, "inner", grid.along_2(0));
  Grid::add_set(mesh, "outer", grid.along_2(n[0]));
  Grid::add_set(mesh, "start", grid.along_1(0));
  Grid::add_set(mesh, "end", grid.along_1(n[1]));
  return mesh;
}

}  // namespace alula::kernel::detail
