// The grids of aerodynamic points of the lifting surfaces, read from the `surfaces`
// parameter (a JSON array). Every surface is a structured grid of (nc + 1) x (ns + 1)
// points, point (i, j) (i chordwise from the leading edge, j spanwise) at index
// i (ns + 1) + j: the spanwise index runs fastest, rows of constant i follow each other
// from the leading edge to the trailing edge.
//
// Three ways to give a surface:
//   {"type": "rectangle", "chord", "span", "nc", "ns", "taper", "sweep_deg",
//    "dihedral_deg", "origin", "rotation", "centered", "spacing"}
//     planform in a local frame (x chordwise downstream, y spanwise, z up), its root
//     leading edge at the local origin; centered: y in [-span/2, span/2] (the planform
//     symmetric about y = 0), else y in [0, span]; chord(y) = c (1 - (1 - taper) |y| / s)
//     with s the semispan (centered) or the span; leading edge at x = |y| tan(sweep),
//     z = |y| tan(dihedral); spacing "uniform" or "cosine" (spanwise: full cosine for a
//     centered planform, half cosine clustering at the tip otherwise). The local frame
//     is turned by the rotation vector `rotation` (rad, axis times angle) and moved to
//     `origin`: a rotation [0, alpha, 0] sets an incidence alpha in a stream along +x.
//   {"type": "points", "nc", "ns", "points": [[x, y, z], ...]}  in the order above;
//   {"type": "nodes", "nc", "ns", "offset"}  (nc + 1)(ns + 1) consecutive entries of
//     the instance's `nodes` list from `offset` (default 0), positions from the nodes'
//     reference positions, in the order above.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <alula/errors.hpp>

namespace uvlm {

struct SurfaceGrid {
  int nc = 0, ns = 0;
  std::vector<Eigen::Vector3d> points;  // (nc + 1)(ns + 1), index i (ns + 1) + j
};

namespace detail {

inline const nlohmann::json& field(const nlohmann::json& s, std::size_t k,
                                   const char* name) {
  if (!s.contains(name))
    throw alula::Error("surfaces[" + std::to_string(k) + "]: missing field '" + name +
                       "'");
  return s.at(name);
}

inline double number(const nlohmann::json& s, std::size_t k, const char* name,
                     const double* fallback = nullptr) {
  if (!s.contains(name)) {
    if (fallback != nullptr) return *fallback;
    field(s, k, name);  // throws
  }
  const auto& v = s.at(name);
  if (!v.is_number())
    throw alula::Error("surfaces[" + std::to_string(k) + "]." + name +
                       ": expected a number, got " + v.dump());
  return v.get<double>();
}

inline int count(const nlohmann::json& s, std::size_t k, const char* name) {
  const auto& v = field(s, k, name);
  if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 100000)
    throw alula::Error("surfaces[" + std::to_string(k) + "]." + name +
                       ": expected a positive integer, got " + v.dump());
  return static_cast<int>(v.get<long long>());
}

inline Eigen::Vector3d vec3(const nlohmann::json& s, std::size_t k, const char* name,
                            const Eigen::Vector3d& fallback) {
  if (!s.contains(name)) return fallback;
  const auto& v = s.at(name);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number())
    throw alula::Error("surfaces[" + std::to_string(k) + "]." + name +
                       ": expected an array of 3 numbers, got " + v.dump());
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

inline SurfaceGrid rectangle(const nlohmann::json& s, std::size_t k) {
  const std::string at = "surfaces[" + std::to_string(k) + "].";
  SurfaceGrid g;
  const double chord = number(s, k, "chord"), span = number(s, k, "span");
  if (!(chord > 0.0)) throw alula::Error(at + "chord: must be > 0");
  if (!(span > 0.0)) throw alula::Error(at + "span: must be > 0");
  g.nc = count(s, k, "nc");
  g.ns = count(s, k, "ns");
  const double one = 1.0, zero = 0.0;
  const double taper = number(s, k, "taper", &one);
  if (!(taper > 0.0)) throw alula::Error(at + "taper: must be > 0");
  const double sweep = number(s, k, "sweep_deg", &zero) * M_PI / 180.0;
  const double dihedral = number(s, k, "dihedral_deg", &zero) * M_PI / 180.0;
  if (std::abs(sweep) >= 0.5 * M_PI * 0.99 || std::abs(dihedral) >= 0.5 * M_PI * 0.99)
    throw alula::Error(at + "sweep_deg and dihedral_deg: must lie in (-89.1, 89.1)");
  const Eigen::Vector3d origin = vec3(s, k, "origin", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rot = vec3(s, k, "rotation", Eigen::Vector3d::Zero());
  bool centered = true;
  if (s.contains("centered")) {
    if (!s.at("centered").is_boolean())
      throw alula::Error(at + "centered: expected true or false");
    centered = s.at("centered").get<bool>();
  }
  std::string spacing = "uniform";
  if (s.contains("spacing")) {
    if (!s.at("spacing").is_string() ||
        (s.at("spacing") != "uniform" && s.at("spacing") != "cosine"))
      throw alula::Error(at + "spacing: expected \"uniform\" or \"cosine\", got " +
                         s.at("spacing").dump());
    spacing = s.at("spacing").get<std::string>();
  }
  for (const auto& [name, v] : s.items()) {
    static const char* known[] = {"type",   "chord",    "span",      "nc",
                                  "ns",     "taper",    "sweep_deg", "dihedral_deg",
                                  "origin", "rotation", "centered",  "spacing"};
    bool ok = false;
    for (const char* n : known) ok = ok || name == n;
    if (!ok) throw alula::Error(at + name + ": unknown field of a rectangle surface");
  }
  const double angle = rot.norm();
  const Eigen::Matrix3d R = angle > 0.0
                                ? Eigen::AngleAxisd(angle, rot / angle).toRotationMatrix()
                                : Eigen::Matrix3d::Identity();
  const double semi = centered ? 0.5 * span : span;
  g.points.resize(static_cast<std::size_t>((g.nc + 1) * (g.ns + 1)));
  for (int j = 0; j <= g.ns; ++j) {
    const double u = static_cast<double>(j) / g.ns;
    double y;
    if (spacing == "uniform")
      y = centered ? span * (u - 0.5) : span * u;
    else
      y = centered ? -0.5 * span * std::cos(M_PI * u) : span * std::sin(0.5 * M_PI * u);
    const double ay = std::abs(y);
    const double c = chord * (1.0 - (1.0 - taper) * ay / semi);
    const double xle = ay * std::tan(sweep), z = ay * std::tan(dihedral);
    for (int i = 0; i <= g.nc; ++i) {
      const Eigen::Vector3d local(xle + c * i / g.nc, y, z);
      g.points[static_cast<std::size_t>(i * (g.ns + 1) + j)] = origin + R * local;
    }
  }
  return g;
}

}  // namespace detail

// node_position(k) gives the reference position of entry k of the `nodes` list
// (n_nodes entries).
inline std::vector<SurfaceGrid> parse_surfaces(
    const std::string& text, std::size_t n_nodes,
    const std::function<Eigen::Vector3d(std::size_t)>& node_position) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw alula::Error(std::string("surfaces: not valid JSON: ") + e.what());
  }
  if (!doc.is_array() || doc.empty())
    throw alula::Error("surfaces: expected a non-empty array of surface objects");
  std::vector<SurfaceGrid> out;
  for (std::size_t k = 0; k < doc.size(); ++k) {
    const auto& s = doc[k];
    const std::string at = "surfaces[" + std::to_string(k) + "]";
    if (!s.is_object()) throw alula::Error(at + ": expected an object");
    const auto& type = detail::field(s, k, "type");
    if (type == "rectangle") {
      out.push_back(detail::rectangle(s, k));
    } else if (type == "points") {
      SurfaceGrid g;
      g.nc = detail::count(s, k, "nc");
      g.ns = detail::count(s, k, "ns");
      const auto& p = detail::field(s, k, "points");
      const std::size_t n = static_cast<std::size_t>((g.nc + 1) * (g.ns + 1));
      if (!p.is_array() || p.size() != n)
        throw alula::Error(at + ".points: expected " + std::to_string(n) +
                           " points ((nc + 1) x (ns + 1)), got " +
                           (p.is_array() ? std::to_string(p.size()) : p.dump()));
      for (std::size_t q = 0; q < n; ++q) {
        const auto& v = p[q];
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
            !v[2].is_number())
          throw alula::Error(at + ".points[" + std::to_string(q) +
                             "]: expected [x, y, z], got " + v.dump());
        g.points.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      }
      out.push_back(std::move(g));
    } else if (type == "nodes") {
      SurfaceGrid g;
      g.nc = detail::count(s, k, "nc");
      g.ns = detail::count(s, k, "ns");
      long long offset = 0;
      if (s.contains("offset")) {
        if (!s.at("offset").is_number_integer() || s.at("offset").get<long long>() < 0)
          throw alula::Error(at + ".offset: expected a non-negative integer");
        offset = s.at("offset").get<long long>();
      }
      const std::size_t n = static_cast<std::size_t>((g.nc + 1) * (g.ns + 1));
      if (static_cast<std::size_t>(offset) + n > n_nodes)
        throw alula::Error(at + ": needs " + std::to_string(n) + " nodes from offset " +
                           std::to_string(offset) + ", the 'nodes' list has " +
                           std::to_string(n_nodes));
      for (std::size_t q = 0; q < n; ++q)
        g.points.push_back(node_position(static_cast<std::size_t>(offset) + q));
      out.push_back(std::move(g));
    } else {
      throw alula::Error(at +
                         ".type: expected \"rectangle\", \"points\" or \"nodes\", got " +
                         type.dump());
    }
    // A surface must span an area: every panel's diagonals must not be parallel.
    const SurfaceGrid& g = out.back();
    for (int i = 0; i < g.nc; ++i)
      for (int j = 0; j < g.ns; ++j) {
        auto P = [&](int a, int b) {
          return g.points[static_cast<std::size_t>(a * (g.ns + 1) + b)];
        };
        const Eigen::Vector3d d1 = P(i + 1, j + 1) - P(i, j),
                              d2 = P(i, j + 1) - P(i + 1, j);
        if (!(d1.cross(d2).norm() > 1e-12 * (d1.squaredNorm() + d2.squaredNorm())))
          throw alula::Error(at + ": panel (" + std::to_string(i) + ", " +
                             std::to_string(j) + ") spans no area");
      }
  }
  return out;
}

}  // namespace uvlm
