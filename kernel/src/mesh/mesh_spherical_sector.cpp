// "spherical_sector": a structured latitude-longitude grid of a zone of a sphere about
// ez = ex x ey (the pinched hemisphere of the shell obstacle course).
#include <cmath>
#include <numbers>

#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {

Mesh generate_spherical_sector(const MeshReader& r) {
  const Eigen::Vector3d centre = r.point("centre");
  const double radius = r.number("radius");
  if (!(radius > 0.0))
    r.at("radius").fail("expected a radius > 0, got " + config::format_number(radius));
  const auto lat = r.pair("latitudes");
  // A pole would collapse a whole grid row into one point (degenerate quads).
  for (std::size_t k = 0; k < 2; ++k)
    if (!(std::abs(lat[k]) < 0.5 * std::numbers::pi))
      r.at("latitudes")
          .child(k)
          .fail(
              "expected a latitude strictly between -pi/2 and pi/2 (a pole makes "
              "degenerate quads: leave a hole), got " +
              config::format_number(lat[k]));
  if (lat[0] == lat[1])
    r.at("latitudes")
        .fail("expected two distinct latitudes, got twice " +
              config::format_number(lat[0]));
  const auto th = r.pair("angles");
  check_angles(r, "angles", th);
  const auto n = r.divisions("divisions");
  const Eigen::Matrix3d axes = r.axes("axes");
  const Eigen::Vector3d ex = axes.col(0), ey = axes.col(1), ez = axes.col(2);

  const Grid grid(n[0], n[1]);
  // i along the latitude, j along the longitude: d(phi) x d(theta) = -e_r when both
  // increase, so the grid order points inward; it is reversed when the two increase
  // together (or decrease together) so the normal points outward.
  Mesh mesh = grid.make(
      r.name(), "spherical_sector",
      [&](alula_index i, alula_index j) -> Eigen::Vector3d {
        const double phi = std::lerp(lat[0], lat[1], grid.s1(i));
        const double angle = std::lerp(th[0], th[1], grid.s2(j));
        return centre +
               radius * (std::cos(phi) * (std::cos(angle) * ex + std::sin(angle) * ey) +
                         std::sin(phi) * ez);
      },
      (lat[1] > lat[0]) == (th[1] > th[0]));
  Grid::add_set(mesh, "lat0", grid.along_2(0));
  Grid::add_set(mesh, "lat1", grid.along_2(n[0]));
  Grid::add_set(mesh, "start", grid.along_1(0));
  Grid::add_set(mesh, "end", grid.along_1(n[1]));
  return mesh;
}

}  // namespace alula::kernel::detail
