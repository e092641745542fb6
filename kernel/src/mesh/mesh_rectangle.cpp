// "rectangle": a structured grid of a rectangle in the plane of the axes ex, ey.
#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {

Mesh generate_rectangle(const MeshReader& r) {
  const Eigen::Vector3d origin = r.point("origin");
  const auto size = r.pair("size");
  for (std::size_t k = 0; k < 2; ++k)
    // A negative length would flip the normal; a zero one makes degenerate quads.
    if (!(size[k] > 0.0))
      r.at("size").child(k).fail("expected a length > 0 for item " + std::to_string(k) +
                                 " of 'size', got " + config::format_number(size[k]));
  const auto n = r.divisions("divisions");
  const Eigen::Matrix3d axes = r.axes("axes");
  const Eigen::Vector3d ex = axes.col(0), ey = axes.col(1);

  const Grid grid(n[0], n[1]);
  // (i, j) along (ex, ey): quads in grid order are counter-clockwise about ex x ey.
  Mesh mesh = grid.make(
      r.name(), "rectangle",
      [&](alula_index i, alula_index j) -> Eigen::Vector3d {
        return origin + (grid.s1(i) * size[0]) * ex + (grid.s2(j) * size[1]) * ey;
      },
      false);
  Grid::add_set(mesh, "x0", grid.along_2(0));
  Grid::add_set(mesh, "x1", grid.along_2(n[0]));
  Grid::add_set(mesh, "y0", grid.along_1(0));
  Grid::add_set(mesh, "y1", grid.along_1(n[1]));
  Grid::add_set(mesh, "x0y0", {grid.index(0, 0)});
  Grid::add_set(mesh, "x1y0", {grid.index(n[0], 0)});
  Grid::add_set(mesh, "x0y1", {grid.index(0, n[1])});
  Grid::add_set(mesh, "x1y1", {grid.index(n[0], n[1])});
  return mesh;
}

}  // namespace alula::kernel::detail
