// nearest_operator: for each aerodynamic point, the index of its nearest support point
// (a k-d tree, nanoflann), ties to 1e-9 relative in distance keeping the lowest index.
// A plain function of the two clouds, independent of the SDK registration, so that
// bench/ can include it. H is then one weight 1 per row (README.md).
#pragma once

#include <alula/errors.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <span>
#include <string>
#include <vector>

namespace alula::nearest {

// Two distances within this relative difference are a tie (so the round-off of a
// rigidly moved copy of the clouds never changes the choice).
inline constexpr double tie_tolerance = 1e-9;
// ... plus this fraction of the support cloud's size, so that a point coinciding with
// several (duplicated) support points up to round-off still ties them.
inline constexpr double tie_floor = 1e-12;

namespace detail {

// nanoflann's dataset adaptor over an interleaved xyz span.
struct Cloud {
  std::span<const double> x;
  std::size_t kdtree_get_point_count() const { return x.size() / 3; }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return x[3 * i + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                        Cloud, 3, std::uint32_t>;

// A result set that keeps the lowest index among the points with squared distance
// <= bound (nanoflann adds a point when its distance is below worstDist()).
struct LowestIndexWithin {
  double bound, search;
  std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
  explicit LowestIndexWithin(double b)
      : bound(b), search(std::nextafter(b, std::numeric_limits<double>::infinity())) {}
  std::size_t size() const {
    return best == std::numeric_limits<std::uint32_t>::max() ? 0 : 1;
  }
  bool full() const { return true; }
  bool addPoint(double d2, std::uint32_t i) {
    if (d2 <= bound && i < best) best = i;
    return true;
  }
  double worstDist() const { return search; }
};

inline void require_finite(std::span<const double> x, const char* cloud) {
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k]))
      throw alula::Error(std::string("nearest: ") + cloud + " point " +
                         std::to_string(k / 3) + " has a non-finite coordinate (" +
                         std::to_string(x[k]) + "): no nearest point can be chosen");
}

}  // namespace detail

// For each aerodynamic point p (x_a, xyz interleaved), the support point it takes:
// the nearest, the lowest index among ties. Throws alula::Error on an empty support
// cloud or a non-finite coordinate.
inline std::vector<std::uint32_t> nearest_support(std::span<const double> x_s,
                                                  std::span<const double> x_a) {
  const std::size_t ns = x_s.size() / 3, na = x_a.size() / 3;
  if (ns == 0)
    throw alula::Error("nearest: the support cloud is empty: there is no point to take");
  if (ns > std::numeric_limits<std::uint32_t>::max())
    throw alula::Error("nearest: " + std::to_string(ns) +
                       " support points exceed the 32-bit index of the k-d tree");
  detail::require_finite(x_s, "support");
  detail::require_finite(x_a, "aerodynamic");
  // The cloud's size (the largest distance from the centroid: rotation invariant).
  double c[3] = {0, 0, 0}, size2 = 0.0;
  for (std::size_t j = 0; j < ns; ++j)
    for (int d = 0; d < 3; ++d) c[d] += x_s[3 * j + d] / static_cast<double>(ns);
  for (std::size_t j = 0; j < ns; ++j) {
    double r2 = 0.0;
    for (int d = 0; d < 3; ++d) r2 += (x_s[3 * j + d] - c[d]) * (x_s[3 * j + d] - c[d]);
    size2 = std::max(size2, r2);
  }
  const double floor = tie_floor * std::sqrt(size2);

  const detail::Cloud cloud{x_s};
  detail::Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  std::vector<std::uint32_t> choice(na);
  for (std::size_t p = 0; p < na; ++p) {
    const double* q = x_a.data() + 3 * p;
    std::uint32_t i = 0;
    double d2 = 0.0;
    tree.knnSearch(q, 1, &i, &d2);
    // Every point within the tie distance of the nearest: the lowest index wins.
    const double r = std::sqrt(d2) * (1.0 + tie_tolerance) + floor;
    detail::LowestIndexWithin ties(r * r);
    tree.findNeighbors(ties, q, nanoflann::SearchParams());
    choice[p] = ties.best <= i ? ties.best : i;
  }
  return choice;
}

}  // namespace alula::nearest
