// "line": n + 1 equally spaced nodes on the segment from origin to end, no quads. Beams
// and other node chains are made on its node sets with the reserved key "along".
#include <cmath>

#include "alula/config/format.hpp"
#include "mesh_generators.hpp"

namespace alula::kernel::detail {

Mesh generate_line(const MeshReader& r) {
  const Eigen::Vector3d origin = r.point("origin");
  const Eigen::Vector3d end = r.point("end");
  if (origin == end)
    r.at("end").fail("the end must differ from the origin, got [" +
                     config::format_number(end.x()) + ", " +
                     config::format_number(end.y()) + ", " +
                     config::format_number(end.z()) + "] for both");
  const alula_index n = r.count("divisions");

  Mesh mesh;
  const auto size = static_cast<std::size_t>(n + 1);
  mesh.labels.resize(size);
  mesh.positions.resize(size);
  std::vector<alula_index> all(size);
  for (alula_index i = 0; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // s = i / n is exactly 0 and 1 at the ends, and lerp(a, b, 1) is exactly b: both
    // end nodes land exactly on the given points.
    const double s = static_cast<double>(i) / static_cast<double>(n);
    for (int c = 0; c < 3; ++c) mesh.positions[k][c] = std::lerp(origin[c], end[c], s);
    mesh.labels[k] = r.name() + "." + std::to_string(i);
    all[k] = i;
  }
  mesh.name = r.name();
  Grid::add_set(mesh, "all", std::move(all));
  Grid::add_set(mesh, "start", {0});
  Grid::add_set(mesh, "end", {n});
  return mesh;
}

}  // namespace alula::kernel::detail
