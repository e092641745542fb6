// uvlm: unsteady vortex-lattice aerodynamics of thin lifting surfaces with a free,
// prescribed or frozen wake (README.md has the equations, the wake scheme, the loads
// and the Jacobian).
//
// The aerodynamic points are the grid points of the surfaces (surface_grid.hpp); the
// vortex rings, collocation points and normals are linear in them, so x, v, a of the
// points give every position, velocity and acceleration of the lattice, and a load at
// a ring point goes back to the grid points by the transpose of the same weights.
#include <Eigen/Dense>
#include <algorithm>
#include <alula/sdk.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "biot_savart.hpp"
#include "surface_grid.hpp"

namespace {

using Eigen::Vector3d;
using V3 = Eigen::Map<Vector3d>;
using CV3 = Eigen::Map<const Vector3d>;
inline V3 m3(double* p) {
  return V3(p);
}
inline CV3 c3(const double* p) {
  return CV3(p);
}

// Core growth constant of the Lamb-Oseen vortex, r_c^2 = r_0^2 + 4 alpha nu t.
constexpr double kLambAlpha = 1.25643;

enum class WakeMode { free, prescribed, frozen };
enum class JacobianMode { full, added_mass, none };

// One surface's place in the instance's arrays.
struct SurfaceBlock {
  int nc = 0, ns = 0;
  std::size_t point0 = 0;  // first grid point (= first ring vertex)
  std::size_t panel0 = 0;  // first panel
  std::size_t te0 = 0;     // first trailing-edge station (wake vertex column)
  std::size_t ter0 = 0;    // first trailing-edge ring (wake ring column)
  std::size_t seg0 = 0;    // first unique bound segment
  std::size_t point(int i, int j) const {
    return point0 + static_cast<std::size_t>(i * (ns + 1) + j);
  }
  std::size_t panel(int i, int j) const {
    return panel0 + static_cast<std::size_t>(i * ns + j);
  }
};

// A unique bound segment: end ring vertices a -> b, the two rings whose circulations
// give its net circulation Gamma_plus - Gamma_minus (-1: none), and whether it lies in
// the symmetry plane (then it meets its mirror image and carries nothing).
struct BoundSegment {
  std::size_t a = 0, b = 0;
  long plus = -1, minus = -1;
  bool spanwise = false;
  bool in_plane = false;
};

// What the outputs and the drawing report: the most recent loads evaluation.
struct Record {
  Vector3d force = Vector3d::Zero(), moment = Vector3d::Zero();
  double power = 0.0, circulation = 0.0, circulation_rate = 0.0, lift = 0.0, drag = 0.0,
         side = 0.0;
  double CL = 0.0, CD = 0.0, CY = 0.0;
  bool valid = false;
};

class Uvlm {
 public:
  static constexpr const char* doc =
      "Unsteady vortex-lattice method: vortex rings on lifting surfaces given as grids "
      "of aerodynamic points (planform generator, point lists or node sets), an "
      "implicit-Kutta trailing-edge row, a free, prescribed or frozen wake shed at "
      "every aerodynamic step dt (regularised Vatistas or Lamb-Oseen cores, "
      "truncation), loads from the local velocity on every bound segment plus the "
      "unsteady term rho A n dGamma/dt, an optional symmetry plane.";
  static constexpr const char* example =
      R"({"surfaces": [{"type": "rectangle", "chord": 1, "span": 4, "nc": 2, "ns": 3,
          "rotation": [0, 0.0872665, 0]}], "dt": 0.025,
          "wake_rows": 20})";

  static void declare(alula::ParamSpec& p) {
    p.json("surfaces",
           "array of surfaces: {\"type\": \"rectangle\" | \"points\" | \"nodes\", ...} "
           "(README: fields of each type); grid points chordwise x spanwise, spanwise "
           "index fastest");
    p.nodes("nodes", "nodes whose reference positions give surfaces of type 'nodes'")
        .optional();
    p.vec3("free_stream", "m/s", "free-stream velocity U_inf (global)")
        .defaults({0.0, 0.0, 0.0});
    p.drive("free_stream_scale", "scale s(t) of the free stream: U = s U_inf")
        .defaults("1");
    p.real("density", "kg/m^3", "air density rho").defaults(1.225).positive();
    p.real("dt", "s", "aerodynamic step (wake shedding interval)").optional().positive();
    p.integer("steps_per_cycle",
              "aerodynamic steps per cycle (with frequency), dt = "
              "1 / (frequency steps_per_cycle)")
        .optional()
        .min(1.0);
    p.real("frequency", "Hz", "cycle frequency (with steps_per_cycle)")
        .optional()
        .positive();
    p.choice("wake", "free|prescribed|frozen",
             "wake vertices convected with the local velocity (free), the free stream "
             "(prescribed) or not at all (frozen)")
        .defaults("prescribed");
    p.real("shed_fraction", "",
           "speed of the newest wake row during its first step, as a fraction of the "
           "trailing-edge velocity it would be convected with (1: it is a full step "
           "behind at the next event; smaller puts the shed vorticity nearer the edge, "
           "like the 0.2-0.3 of Katz & Plotkin)")
        .defaults(1.0)
        .min(0.0, true)
        .max(1.0);
    p.integer("wake_rows", "maximum number of wake ring rows (truncation beyond)")
        .defaults(200.0)
        .min(1.0)
        .max(100000.0);
    p.integer("wake_fade_rows",
              "number of the oldest ring rows of a full wake whose circulation fades "
              "(half cosine, by age) to zero before they are dropped; 0: dropped whole")
        .defaults(0.0)
        .min(0.0)
        .max(100000.0);
    p.choice("core", "vatistas|lamb_oseen", "regularised core of the wake rings")
        .defaults("vatistas");
    p.real("core_radius", "m", "core radius r_0 of the wake rings")
        .defaults(0.0)
        .min(0.0);
    p.real("core_growth_viscosity", "m^2/s",
           "nu_eff of the core growth r_c^2 = r_0^2 + 4 (1.25643) nu_eff age")
        .defaults(0.0)
        .min(0.0);
    p.choice("symmetry", "none|x|y|z",
             "symmetry plane through the origin normal to that axis (mirror images)")
        .defaults("none");
    p.choice("jacobian", "full|added_mass|none",
             "aero_jacobian: full (dF/dx, dF/dv, dF/da), added_mass (dF/da only, "
             "approximate), none (approximate)")
        .defaults("full");
    p.vec3("moment_reference", "m", "point the moment output is taken about")
        .defaults({0.0, 0.0, 0.0});
    p.real("reference_area", "m^2", "S of the coefficients (default: the lattice area)")
        .optional()
        .positive();
    p.real("reference_chord", "m",
           "c of the coefficients (default: the lattice area over its leading-edge "
           "length)")
        .optional()
        .positive();
    p.real("reference_speed", "m/s", "V of the coefficients (default: |free_stream|)")
        .optional()
        .positive();
    p.vec3("lift_axis", "", "direction of the lift output").defaults({0.0, 0.0, 1.0});
    p.vec3("drag_axis", "",
           "direction of the drag output (default: free_stream, else [1, 0, 0])")
        .optional();
    p.reals("inflow_radii", "m",
            "inner and outer radius of the disc sector where the output 'inflow' "
            "samples the induced velocity (README: Inflow); not given: no sector",
            2)
        .optional();
    p.vec3("inflow_centre", "m", "centre of the inflow disc sector")
        .defaults({0.0, 0.0, 0.0});
    p.vec3("inflow_normal", "", "normal of the inflow disc sector's plane")
        .defaults({0.0, 0.0, 1.0});
    p.vec3("inflow_bisector", "",
           "in-plane direction of the sector's bisector (its component along the "
           "normal is dropped)")
        .defaults({1.0, 0.0, 0.0});
    p.real("inflow_angle", "rad", "included angle of the sector (2 pi: the whole disc)")
        .defaults(2.0 * M_PI)
        .min(0.0, true)
        .max(2.0 * M_PI);
    p.integer("inflow_radial", "cells of the sector's polar grid along the radius")
        .defaults(16.0)
        .min(1.0)
        .max(1000.0);
    p.integer("inflow_angular", "cells of the sector's polar grid along the angle")
        .defaults(32.0)
        .min(1.0)
        .max(1000.0);
  }

  Uvlm(const alula::Params& p, const alula::Host& host) : host_(host) {
    std::vector<Vector3d> node_x;
    for (alula_index id : p.nodes("nodes")) {
      Vector3d x0;
      alula::Mat3 R0;
      host.reference(id, x0, R0);
      node_x.push_back(x0);
    }
    const auto grids = uvlm::parse_surfaces(p.json("surfaces"), node_x.size(),
                                            [&](std::size_t k) { return node_x[k]; });
    read_params(p);
    layout(grids);
    allocate();
    if (p.given("inflow_radii")) build_sector(p);
    reference_record();
  }

  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    if (jacobian_ != JacobianMode::full) i.flags |= ALULA_FLAG_APPROXIMATE_JACOBIAN;
    i.outputs = {{"force", "N", ALULA_OUTPUT_INSTANCE, 3},
                 {"moment", "N m", ALULA_OUTPUT_INSTANCE, 3},
                 {"lift", "N", ALULA_OUTPUT_INSTANCE, 1},
                 {"drag", "N", ALULA_OUTPUT_INSTANCE, 1},
                 {"side", "N", ALULA_OUTPUT_INSTANCE, 1},
                 {"CL", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"CD", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"CY", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"CT", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"power", "W", ALULA_OUTPUT_INSTANCE, 1},
                 {"circulation", "m^2/s", ALULA_OUTPUT_INSTANCE, 1},
                 {"circulation_rate", "m^2/s^2", ALULA_OUTPUT_INSTANCE, 1},
                 {"wake_rows", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"wake_panels", "", ALULA_OUTPUT_INSTANCE, 1},
                 {"inflow", "m/s", ALULA_OUTPUT_INSTANCE, 3},
                 {"inflow_area", "m^2", ALULA_OUTPUT_INSTANCE, 1}};
    i.visual_fields = {{"circulation", "m^2/s", ALULA_OUTPUT_INSTANCE, 1},
                       {"delta_p", "Pa", ALULA_OUTPUT_INSTANCE, 1},
                       {"core_radius", "m", ALULA_OUTPUT_INSTANCE, 1},
                       {"delta_p_circulatory", "Pa", ALULA_OUTPUT_INSTANCE, 1},
                       {"delta_p_added_mass", "Pa", ALULA_OUTPUT_INSTANCE, 1}};
    return i;
  }

  // ------------------------------------------------------------ aero model hooks

  std::size_t n_points() const { return n_points_; }
  void reference_points(std::span<double> xyz) const {
    std::copy(reference_.begin(), reference_.end(), xyz.begin());
  }

  void loads(double t, std::span<const double> x, std::span<const double> v,
             std::span<const double> a, std::span<double> f) const {
    evaluate(t, x.data(), v.data(), a.data(), f.data(), true);
  }

  void jacobian(double t, std::span<const double> x, std::span<const double> v,
                std::span<const double> a, double alpha, double beta,
                const alula::JacobianWriter& jw) const {
    if (jacobian_ == JacobianMode::none) return;
    const std::size_t n3 = 3 * n_points_;
    std::copy(x.begin(), x.end(), jx_.begin());
    std::copy(v.begin(), v.end(), jv_.begin());
    std::copy(a.begin(), a.end(), ja_.begin());
    auto column = [&](std::vector<double>& y, std::size_t k, double h, double scale,
                      alula_index col) {
      const double y0 = y[k];
      y[k] = y0 + h;
      evaluate(t, jx_.data(), jv_.data(), ja_.data(), jf_plus_.data(), false);
      y[k] = y0 - h;
      evaluate(t, jx_.data(), jv_.data(), ja_.data(), jf_minus_.data(), false);
      y[k] = y0;
      for (std::size_t r = 0; r < n3; ++r)
        jcol_[r] = scale * (jf_plus_[r] - jf_minus_[r]) / (2.0 * h);
      jw.raw()->add_block(jw.raw()->ctx, 0, col, static_cast<alula_index>(n3), 1,
                          jcol_.data(), static_cast<alula_index>(n3));
    };
    // dF/dx and dF/dv by central differences: the loads are quadratic in v (README),
    // so those are exact to round-off at any step; in x the truncation error is
    // O(h^2) with h = 1e-6 of the reference chord (relative 1e-12), round-off ~1e-10.
    if (jacobian_ == JacobianMode::full)
      for (std::size_t k = 0; k < n3; ++k) {
        column(jx_, k, h_x_, alpha, static_cast<alula_index>(k));
        column(jv_, k, h_v_, alpha, static_cast<alula_index>(n3 + k));
      }
    // dF/da analytically (F is linear in a): the lattice's LU at (t, x), no loads
    // evaluation.
    if (beta != 0.0) {
      factor_lattice(t, x.data(), v.data(), a.data());
      write_added_mass(beta, jw);
    }
  }

  // The wake step at an event (and its initialisation at the first call).
  void advance(double t, std::span<const double> x, std::span<const double> v) {
    std::fill(ja_.begin(), ja_.end(), 0.0);
    solve_state(t, x.data(), v.data(), ja_.data(), false);
    const std::size_t nte = n_te_;
    // Velocities at the current wake vertices, rows 0 (the trailing edge) .. M.
    const std::size_t rows = active_rows();  // vertex rows beyond W_0 in Wt_
    const Vector3d U = free_stream(t);
    for (std::size_t r = 0; r <= rows; ++r)
      for (std::size_t q = 0; q < nte; ++q) {
        const std::size_t k = r * nte + q;
        Vector3d u = Vector3d::Zero();
        if (wake_mode_ != WakeMode::frozen) u = U;
        m3(&wu_now_[3 * k]) = u;
      }
    if (wake_mode_ == WakeMode::free) {
      wtargets_.clear();
      for (std::size_t k = 0; k < (rows + 1) * nte; ++k) wtargets_.push(&wt_[3 * k]);
      std::fill(wtargets_.ux.begin(), wtargets_.ux.end(), 0.0);
      std::fill(wtargets_.uy.begin(), wtargets_.uy.end(), 0.0);
      std::fill(wtargets_.uz.begin(), wtargets_.uz.end(), 0.0);
      uvlm::induce(core_, flow_, wtargets_);
      for (std::size_t k = 0; k < wtargets_.n; ++k) {
        wu_now_[3 * k] += wtargets_.ux[k];
        wu_now_[3 * k + 1] += wtargets_.uy[k];
        wu_now_[3 * k + 2] += wtargets_.uz[k];
      }
    }
    const std::size_t cap = static_cast<std::size_t>(wake_rows_);
    const double elapsed = initialised_ ? t - t_n_ : 0.0;
    if (!initialised_) {
      m_ = 1;
    } else {
      // Shift: row k+1 <- row k at time t (k = M .. 1), ring k+1 <- ring k.
      const std::size_t new_m = std::min(m_ + 1, cap);
      for (std::size_t k = new_m; k >= 2; --k) {
        const std::size_t from = k - 1;  // row index (1-based) moving to k
        std::copy_n(&wt_[3 * from * nte], 3 * nte, &w_[3 * (k - 1) * nte]);
        std::copy_n(&wu_now_[3 * from * nte], 3 * nte, &wu_[3 * (k - 1) * nte]);
        age_[k - 1] = age_[from - 1] + elapsed;
      }
      // Rings: ring k (1-based, k >= 2) <- ring k-1; ring 1 <- the trailing-edge rings.
      for (std::size_t k = new_m - 1; k >= 2; --k)
        std::copy_n(&g_[(k - 2) * n_ter_], n_ter_, &g_[(k - 1) * n_ter_]);
      if (new_m >= 2)
        for (const auto& s : blocks_)
          for (int j = 0; j < s.ns; ++j)
            g_[s.ter0 + static_cast<std::size_t>(j)] = gamma_[s.panel(s.nc - 1, j)];
      m_ = new_m;
      ++n_events_;
    }
    // Row 1 <- the trailing edge now, moving with the trailing-edge vertex velocity.
    std::copy_n(&wt_[0], 3 * nte, &w_[0]);
    for (std::size_t k = 0; k < 3 * nte; ++k) wu_[k] = shed_fraction_ * wu_now_[k];
    age_[0] = 0.0;
    t_n_ = t;
    initialised_ = true;
  }

  double next_event(double t) const {
    const double n = std::floor(t / dt_ + 1e-9);
    return (n + 1.0) * dt_;
  }

  // ----------------------------------------------------------------- outputs

  void output(const alula::Eval&, std::span<double> out) const {
    const Record& r = record_;
    std::size_t k = 0;
    for (int c = 0; c < 3; ++c) out[k++] = r.force[c];
    for (int c = 0; c < 3; ++c) out[k++] = r.moment[c];
    out[k++] = r.lift;
    out[k++] = r.drag;
    out[k++] = r.side;
    out[k++] = r.CL;
    out[k++] = r.CD;
    out[k++] = r.CY;
    out[k++] = -r.CD;
    out[k++] = r.power;
    out[k++] = r.circulation;
    out[k++] = r.circulation_rate;
    out[k++] = static_cast<double>(m_);
    out[k++] = static_cast<double>(m_ * n_ter_);
    const Vector3d u = inflow();
    for (int c = 0; c < 3; ++c) out[k++] = u[c];
    out[k++] = sector_area_;
  }

  alula::VisualSizes visual_size() const {
    const std::size_t rows = rec_rows_;
    alula::VisualSizes s;
    s.points = static_cast<alula_index>(n_points_ + (rows + 1) * n_te_);
    s.cells = static_cast<alula_index>(n_panels_ + rows * n_ter_);
    s.connectivity = 4 * s.cells;
    return s;
  }

  void visual_mesh(alula::VisualMesh& m) const {
    const std::size_t rows = rec_rows_;
    std::copy_n(rec_rv_.begin(), 3 * n_points_, m.points.begin());
    std::copy_n(rec_wt_.begin(), 3 * (rows + 1) * n_te_,
                m.points.begin() + 3 * n_points_);
    const std::size_t cells = n_panels_ + rows * n_ter_;
    std::size_t c = 0;
    auto quad = [&](std::size_t p0, std::size_t p1, std::size_t p2, std::size_t p3,
                    double gamma, double dp, double rc, double dp_c, double dp_a) {
      const std::size_t o = 4 * c;
      m.connectivity[o] = static_cast<alula_index>(p0);
      m.connectivity[o + 1] = static_cast<alula_index>(p1);
      m.connectivity[o + 2] = static_cast<alula_index>(p2);
      m.connectivity[o + 3] = static_cast<alula_index>(p3);
      m.offsets[c] = static_cast<alula_index>(o + 4);
      m.cell_types[c] = ALULA_CELL_QUAD;
      m.cell_values[c] = gamma;
      m.cell_values[cells + c] = dp;
      m.cell_values[2 * cells + c] = rc;
      m.cell_values[3 * cells + c] = dp_c;
      m.cell_values[4 * cells + c] = dp_a;
      ++c;
    };
    for (const auto& s : blocks_)
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j)
          quad(s.point(i, j), s.point(i, j + 1), s.point(i + 1, j + 1), s.point(i + 1, j),
               rec_gamma_[s.panel(i, j)], rec_dp_[s.panel(i, j)], 0.0,
               rec_dp_c_[s.panel(i, j)], rec_dp_a_[s.panel(i, j)]);
    for (std::size_t k = 0; k < rows; ++k)
      for (const auto& s : blocks_)
        for (int j = 0; j < s.ns; ++j) {
          const std::size_t q = s.te0 + static_cast<std::size_t>(j);
          const std::size_t b = n_points_;
          const double g =
              k == 0
                  ? rec_gamma_[s.panel(s.nc - 1, j)]
                  : ring_weight(k) *
                        rec_g_[(k - 1) * n_ter_ + s.ter0 + static_cast<std::size_t>(j)];
          quad(b + k * n_te_ + q, b + k * n_te_ + q + 1, b + (k + 1) * n_te_ + q + 1,
               b + (k + 1) * n_te_ + q, g, 0.0, std::sqrt(rec_core2_[k]), 0.0, 0.0);
        }
  }

  // ------------------------------------------------------------ checkpoints

  std::size_t state_size() const {
    return sizeof(double) * (4 + w_.size() + wu_.size() + age_.size() + g_.size());
  }
  void save(std::span<std::byte> b) const {
    std::byte* p = b.data();
    auto put = [&](const double* d, std::size_t n) {
      std::memcpy(p, d, n * sizeof(double));
      p += n * sizeof(double);
    };
    const double head[4] = {initialised_ ? 1.0 : 0.0, static_cast<double>(n_events_),
                            t_n_, static_cast<double>(m_)};
    put(head, 4);
    put(w_.data(), w_.size());
    put(wu_.data(), wu_.size());
    put(age_.data(), age_.size());
    put(g_.data(), g_.size());
  }
  void load(std::span<const std::byte> b) {
    const std::byte* p = b.data();
    auto get = [&](double* d, std::size_t n) {
      std::memcpy(d, p, n * sizeof(double));
      p += n * sizeof(double);
    };
    double head[4];
    get(head, 4);
    if (!(head[3] >= 0.0 && head[3] <= wake_rows_))
      throw alula::Error("load_state: the saved wake has " + std::to_string(head[3]) +
                         " rows, this instance holds at most " +
                         std::to_string(wake_rows_));
    initialised_ = head[0] != 0.0;
    n_events_ = static_cast<long long>(head[1]);
    t_n_ = head[2];
    m_ = static_cast<std::size_t>(head[3]);
    get(w_.data(), w_.size());
    get(wu_.data(), wu_.size());
    get(age_.data(), age_.size());
    get(g_.data(), g_.size());
  }

 private:
  // ------------------------------------------------------------ construction

  void read_params(const alula::Params& p) {
    u_inf_ = p.vec3("free_stream");
    scale_drive_ = p.drive("free_stream_scale");
    rho_ = p.real("density");
    const bool has_dt = p.given("dt"), has_steps = p.given("steps_per_cycle"),
               has_f = p.given("frequency");
    if (has_dt && (has_steps || has_f))
      throw alula::Error(
          "give either 'dt' or 'steps_per_cycle' with 'frequency', not both");
    if (has_dt) {
      dt_ = p.real("dt");
    } else if (has_steps && has_f) {
      dt_ =
          1.0 / (p.real("frequency") * static_cast<double>(p.integer("steps_per_cycle")));
    } else {
      throw alula::Error(
          "the aerodynamic step is not given: set 'dt' (s), or 'steps_per_cycle' and "
          "'frequency' (Hz)");
    }
    const std::string w = p.choice("wake");
    wake_mode_ = w == "free"         ? WakeMode::free
                 : w == "prescribed" ? WakeMode::prescribed
                                     : WakeMode::frozen;
    wake_rows_ = p.integer("wake_rows");
    fade_rows_ = p.integer("wake_fade_rows");
    if (fade_rows_ >= wake_rows_)
      throw alula::Error("wake_fade_rows: must be below wake_rows (" +
                         std::to_string(wake_rows_) + "), got " +
                         std::to_string(fade_rows_));
    shed_fraction_ = p.real("shed_fraction");
    core_ =
        p.choice("core") == "vatistas" ? uvlm::Core::vatistas : uvlm::Core::lamb_oseen;
    r0_ = p.real("core_radius");
    nu_ = p.real("core_growth_viscosity");
    const std::string sym = p.choice("symmetry");
    symmetry_ = sym == "none" ? -1 : sym == "x" ? 0 : sym == "y" ? 1 : 2;
    const std::string jm = p.choice("jacobian");
    jacobian_ = jm == "full"         ? JacobianMode::full
                : jm == "added_mass" ? JacobianMode::added_mass
                                     : JacobianMode::none;
    mref_ = p.vec3("moment_reference");
    if (p.given("reference_area")) s_ref_ = p.real("reference_area");
    if (p.given("reference_chord")) c_ref_ = p.real("reference_chord");
    v_ref_ = p.given("reference_speed") ? p.real("reference_speed") : u_inf_.norm();
    lift_axis_ = p.vec3("lift_axis");
    if (!(lift_axis_.norm() > 0.0)) throw alula::Error("lift_axis: must not be zero");
    lift_axis_.normalize();
    if (p.given("drag_axis"))
      drag_axis_ = p.vec3("drag_axis");
    else
      drag_axis_ = u_inf_.norm() > 0.0 ? u_inf_ : Vector3d(1, 0, 0);
    if (!(drag_axis_.norm() > 0.0)) throw alula::Error("drag_axis: must not be zero");
    drag_axis_.normalize();
    side_axis_ = lift_axis_.cross(drag_axis_);
  }

  void layout(const std::vector<uvlm::SurfaceGrid>& grids) {
    std::size_t point = 0, panel = 0, te = 0, ter = 0, seg = 0;
    double area = 0.0, le_length = 0.0;
    for (const auto& g : grids) {
      SurfaceBlock b;
      b.nc = g.nc;
      b.ns = g.ns;
      b.point0 = point;
      b.panel0 = panel;
      b.te0 = te;
      b.ter0 = ter;
      b.seg0 = seg;
      for (const auto& x : g.points)
        for (int c = 0; c < 3; ++c) reference_.push_back(x[c]);
      for (int i = 0; i < g.nc; ++i)
        for (int j = 0; j < g.ns; ++j) {
          auto P = [&](int a, int c) {
            return g.points[static_cast<std::size_t>(a * (g.ns + 1) + c)];
          };
          area +=
              0.5 * (P(i + 1, j + 1) - P(i, j)).cross(P(i, j + 1) - P(i + 1, j)).norm();
          if (i == 0) le_length += (P(0, j + 1) - P(0, j)).norm();
        }
      point += static_cast<std::size_t>((g.nc + 1) * (g.ns + 1));
      panel += static_cast<std::size_t>(g.nc * g.ns);
      te += static_cast<std::size_t>(g.ns + 1);
      ter += static_cast<std::size_t>(g.ns);
      seg += static_cast<std::size_t>(g.nc * g.ns + g.nc * (g.ns + 1));
      blocks_.push_back(b);
    }
    n_points_ = point;
    n_panels_ = panel;
    n_te_ = te;
    n_ter_ = ter;
    if (s_ref_ <= 0.0) s_ref_ = area;
    if (c_ref_ <= 0.0) c_ref_ = area / le_length;
    // Unique bound segments: spanwise (i, j) on rows 0..nc-1, net Gamma(i,j) -
    // Gamma(i-1,j); chordwise (i, j) at stations 0..ns, net Gamma(i,j-1) - Gamma(i,j).
    // The trailing-edge spanwise segments carry Gamma_TE - Gamma_TE = 0 (implicit
    // Kutta row) and are left out.
    double scale = 0.0;
    for (double c : reference_) scale = std::max(scale, std::abs(c));
    scale = std::max(scale, c_ref_);
    for (const auto& s : blocks_) {
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j) {
          BoundSegment b;
          b.a = s.point(i, j);
          b.b = s.point(i, j + 1);
          b.plus = static_cast<long>(s.panel(i, j));
          b.minus = i > 0 ? static_cast<long>(s.panel(i - 1, j)) : -1;
          b.spanwise = true;
          segments_.push_back(b);
        }
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j <= s.ns; ++j) {
          BoundSegment b;
          b.a = s.point(i, j);
          b.b = s.point(i + 1, j);
          b.plus = j > 0 ? static_cast<long>(s.panel(i, j - 1)) : -1;
          b.minus = j < s.ns ? static_cast<long>(s.panel(i, j)) : -1;
          if (symmetry_ >= 0) {
            const double ca = reference_[3 * s.point(i, j) + symmetry_];
            const double cb = reference_[3 * s.point(i + 1, j) + symmetry_];
            b.in_plane = std::abs(ca) <= 1e-9 * scale && std::abs(cb) <= 1e-9 * scale;
          }
          segments_.push_back(b);
        }
    }
    h_x_ = 1e-6 * c_ref_;
    const double vs = std::max(1.0, u_inf_.norm());
    h_v_ = 1e-3 * vs;
  }

  void allocate() {
    const std::size_t np = n_points_, npan = n_panels_, cap = wake_rows_;
    const std::size_t mirror = symmetry_ >= 0 ? 2 : 1;
    for (auto* v : {&rv_, &rvv_}) v->assign(3 * np, 0.0);
    for (auto* v : {&col_, &col_v_, &col_a_, &nrm_, &nrm_dot_}) v->assign(3 * npan, 0.0);
    area_.assign(npan, 0.0);
    w_.assign(3 * cap * n_te_, 0.0);
    wu_.assign(3 * cap * n_te_, 0.0);
    age_.assign(cap, 0.0);
    g_.assign(cap * n_ter_, 0.0);
    wt_.assign(3 * (cap + 1) * n_te_, 0.0);
    wt_rate_.assign(3 * (cap + 1) * n_te_, 0.0);
    wu_now_.assign(3 * (cap + 1) * n_te_, 0.0);
    row_core2_.assign(cap + 1, 0.0);
    const std::size_t ncol = mirror * (4 * npan + 3 * n_ter_);
    const std::size_t nwake = mirror * 4 * cap * n_ter_;
    col_segs_.reserve(ncol);
    col_rate_.reserve(ncol);
    col_off_.assign(npan + 1, 0);
    wake_.reserve(nwake);
    wake_rate_.reserve(nwake);
    flow_.reserve(ncol + nwake);
    flow_rate_.reserve(ncol + nwake);
    ctargets_.reserve(npan);
    mtargets_.reserve(segments_.size());
    wtargets_.reserve((cap + 1) * n_te_);
    aic_.resize(static_cast<Eigen::Index>(npan), static_cast<Eigen::Index>(npan));
    lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(static_cast<Eigen::Index>(npan));
    rhs_.resize(static_cast<Eigen::Index>(npan));
    gamma_.resize(static_cast<Eigen::Index>(npan));
    gamma_dot_.resize(static_cast<Eigen::Index>(npan));
    panel_circ_.assign(3 * npan, 0.0);
    panel_am_.assign(3 * npan, 0.0);
    for (auto* v : {&jx_, &jv_, &ja_, &jf_plus_, &jf_minus_, &jcol_})
      v->assign(3 * np, 0.0);
    am_rhs_.resize(static_cast<Eigen::Index>(npan));
    am_rate_.resize(static_cast<Eigen::Index>(npan));
    rec_rv_.assign(3 * np, 0.0);
    rec_wt_.assign(3 * (cap + 1) * n_te_, 0.0);
    rec_gamma_.assign(npan, 0.0);
    rec_dp_.assign(npan, 0.0);
    rec_dp_c_.assign(npan, 0.0);
    rec_dp_a_.assign(npan, 0.0);
    rec_g_.assign(cap * n_ter_, 0.0);
    rec_core2_.assign(cap + 1, 0.0);
  }

  // The inflow sector's polar grid (README: Inflow): nr x ntheta cells of the annular
  // sector r_in <= r <= r_out, |theta| <= Theta / 2 from the bisector, in the plane
  // normal to `inflow_normal` through `inflow_centre`. Each cell is sampled at its
  // centroid (exact for a linear field) with its exact area as weight, so the weights
  // add up to the sector's area Theta / 2 (r_out^2 - r_in^2) up to round-off.
  void build_sector(const alula::Params& p) {
    const auto radii = p.reals("inflow_radii");
    const double r_in = radii[0], r_out = radii[1];
    if (!(r_in >= 0.0 && r_out > r_in))
      throw alula::Error("inflow_radii: need 0 <= inner < outer, got [" +
                         std::to_string(r_in) + ", " + std::to_string(r_out) + "]");
    const Vector3d centre = p.vec3("inflow_centre");
    Vector3d n = p.vec3("inflow_normal");
    if (!(n.norm() > 0.0)) throw alula::Error("inflow_normal: must not be zero");
    n.normalize();
    Vector3d e1 = p.vec3("inflow_bisector");
    e1 -= n * n.dot(e1);
    if (!(e1.norm() > 1e-9 * p.vec3("inflow_bisector").norm()) || !(e1.norm() > 0.0))
      throw alula::Error("inflow_bisector: must not be zero or along inflow_normal");
    e1.normalize();
    const Vector3d e2 = n.cross(e1);
    const double angle = p.real("inflow_angle");
    const auto nr = static_cast<std::size_t>(p.integer("inflow_radial"));
    const auto nt = static_cast<std::size_t>(p.integer("inflow_angular"));
    const double dth = angle / static_cast<double>(nt);
    // Centroid of an annular cell: (2/3) (r2^3 - r1^3) / (r2^2 - r1^2) along its
    // mid-angle, times sin(dth / 2) / (dth / 2).
    const double sinc = std::sin(0.5 * dth) / (0.5 * dth);
    sector_.reserve(nr * nt);
    sector_w_.assign(nr * nt, 0.0);
    sector_area_ = 0.0;
    for (std::size_t i = 0; i < nr; ++i) {
      const double r1 = r_in +
                        (r_out - r_in) * static_cast<double>(i) / static_cast<double>(nr),
                   r2 = r_in + (r_out - r_in) * static_cast<double>(i + 1) /
                                   static_cast<double>(nr);
      const double rc =
          2.0 / 3.0 * (r2 * r2 * r2 - r1 * r1 * r1) / (r2 * r2 - r1 * r1) * sinc;
      const double w = 0.5 * dth * (r2 * r2 - r1 * r1);
      for (std::size_t j = 0; j < nt; ++j) {
        const double th = -0.5 * angle + dth * (static_cast<double>(j) + 0.5);
        const Vector3d q = centre + rc * (std::cos(th) * e1 + std::sin(th) * e2);
        sector_w_[sector_.n] = w;
        sector_.push(q.data());
        sector_area_ += w;
      }
    }
    const std::size_t mirror = symmetry_ >= 0 ? 2 : 1;
    rec_flow_.reserve(mirror * (4 * n_panels_ + 3 * n_ter_) +
                      mirror * 4 * static_cast<std::size_t>(wake_rows_) * n_ter_);
  }

  // The drawing before any evaluation: the lattice at the reference points.
  void reference_record() {
    ring_vertices(reference_.data(), rec_rv_.data());
    rec_rows_ = 0;
  }

  // ------------------------------------------------------------ kinematics

  Vector3d free_stream(double t) const {
    return host_.drive(scale_drive_, t, 1.0).value * u_inf_;
  }
  Vector3d free_stream_rate(double t) const {
    return host_.drive(scale_drive_, t, 1.0).rate * u_inf_;
  }

  // Ring vertex (i, j): the quarter chord of panel i, P + (P_next - P) / 4; the last
  // row a quarter panel past the trailing edge, 1.25 P_nc - 0.25 P_(nc-1). Linear in the
  // points, so the same map takes x, v or a.
  void ring_vertices(const double* x, double* out) const {
    for (const auto& s : blocks_)
      for (int i = 0; i <= s.nc; ++i)
        for (int j = 0; j <= s.ns; ++j) {
          const CV3 p(&x[3 * s.point(i, j)]);
          const std::size_t o = 3 * s.point(i, j);
          if (i < s.nc)
            m3(&out[o]) = 0.75 * p + 0.25 * c3(&x[3 * s.point(i + 1, j)]);
          else
            m3(&out[o]) = 1.25 * p - 0.25 * c3(&x[3 * s.point(i - 1, j)]);
        }
  }

  // Collocation point of panel (i, j): the three-quarter chord at mid-span.
  void collocation(const double* x, double* out) const {
    for (const auto& s : blocks_)
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j) {
          auto P = [&](int a, int b) { return c3(&x[3 * s.point(a, b)]); };
          m3(&out[3 * s.panel(i, j)]) = 0.5 * (0.25 * (P(i, j) + P(i, j + 1)) +
                                               0.75 * (P(i + 1, j) + P(i + 1, j + 1)));
        }
  }

  // Geometry of the lattice at the points' x, v, a.
  void geometry(const double* x, const double* v, const double* a) const {
    ring_vertices(x, rv_.data());
    ring_vertices(v, rvv_.data());
    collocation(x, col_.data());
    collocation(v, col_v_.data());
    collocation(a, col_a_.data());
    for (const auto& s : blocks_)
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j) {
          auto P = [&](const double* y, int r, int c) {
            return c3(&y[3 * s.point(r, c)]);
          };
          const Vector3d d1 = P(x, i + 1, j + 1) - P(x, i, j);
          const Vector3d d2 = P(x, i, j + 1) - P(x, i + 1, j);
          const Vector3d d1r = P(v, i + 1, j + 1) - P(v, i, j);
          const Vector3d d2r = P(v, i, j + 1) - P(v, i + 1, j);
          const Vector3d d = d1.cross(d2), dr = d1r.cross(d2) + d1.cross(d2r);
          const double len = d.norm();
          const Vector3d n = d / len;
          const std::size_t p = s.panel(i, j);
          m3(&nrm_[3 * p]) = n;
          m3(&nrm_dot_[3 * p]) = (dr - n * n.dot(dr)) / len;
          area_[p] = 0.5 * len;
        }
  }

  std::size_t active_rows() const { return initialised_ ? m_ : 1; }

  // Weight of wake ring k (1-based, its age k steps): 1, but on the oldest
  // wake_fade_rows rings a full wake holds it falls as a half cosine towards 0, so the
  // truncated end of the wake does not carry the whole circulation of the last ring as
  // one concentrated vortex dropped at the next event (in hover it lies under the wing).
  double ring_weight(std::size_t k) const {
    const auto start = static_cast<std::size_t>(wake_rows_ - 1 - fade_rows_);
    if (k <= start) return 1.0;
    const double s = static_cast<double>(k - start) / static_cast<double>(fade_rows_ + 1);
    return 0.5 * (1.0 + std::cos(M_PI * s));
  }

  double core2_of_row(std::size_t k, double t) const {
    if (k == 0) return r0_ * r0_;
    return r0_ * r0_ + 4.0 * kLambAlpha * nu_ * (age_[k - 1] + (t - t_n_));
  }

  // Wake vertex rows at t: row 0 the current trailing edge, rows k >= 1 moved linearly
  // from the last event with their frozen velocities. Before the first event the wake
  // is the single zero-length row W_1 = W_0 (so the trailing-edge rings are closed).
  void wake_now(double t) const {
    const std::size_t nte = n_te_;
    for (const auto& s : blocks_)
      for (int j = 0; j <= s.ns; ++j) {
        const std::size_t q = s.te0 + static_cast<std::size_t>(j);
        m3(&wt_[3 * q]) = c3(&rv_[3 * s.point(s.nc, j)]);
        m3(&wt_rate_[3 * q]) = c3(&rvv_[3 * s.point(s.nc, j)]);
      }
    if (!initialised_) {
      std::copy_n(&wt_[0], 3 * nte, &wt_[3 * nte]);
      std::copy_n(&wt_rate_[0], 3 * nte, &wt_rate_[3 * nte]);
      row_core2_[0] = row_core2_[1] = r0_ * r0_;
      return;
    }
    const double dt = t - t_n_;
    for (std::size_t k = 1; k <= m_; ++k)
      for (std::size_t q = 0; q < nte; ++q) {
        const std::size_t o = 3 * (k * nte + q), os = 3 * ((k - 1) * nte + q);
        m3(&wt_[o]) = c3(&w_[os]) + dt * c3(&wu_[os]);
        m3(&wt_rate_[o]) = c3(&wu_[os]);
      }
    for (std::size_t k = 0; k <= m_; ++k) row_core2_[k] = core2_of_row(k, t);
  }

  // Appends segment a -> b (rates ar, br) of circulation g and squared core c2 (rate
  // c2r) to (segs, rate), and its mirror image (reflected ends, -g) with a symmetry
  // plane. The numerical cut-off is added to every core (see biot_savart.hpp).
  void push_segment(uvlm::Segments& segs, uvlm::Segments& rate, const double* a,
                    const double* b, const double* ar, const double* br, double g,
                    double c2, double c2r) const {
    const Vector3d r0 = c3(b) - c3(a), r0r = c3(br) - c3(ar);
    const double cut = uvlm::kCutoff * r0.squaredNorm();
    const double cut_r = uvlm::kCutoff * 2.0 * r0.dot(r0r);
    segs.push(a, b, g, c2 + cut);
    rate.push(ar, br, 0.0, c2r + cut_r);
    if (symmetry_ >= 0) {
      double ma[3] = {a[0], a[1], a[2]}, mb[3] = {b[0], b[1], b[2]};
      double mar[3] = {ar[0], ar[1], ar[2]}, mbr[3] = {br[0], br[1], br[2]};
      ma[symmetry_] = -ma[symmetry_];
      mb[symmetry_] = -mb[symmetry_];
      mar[symmetry_] = -mar[symmetry_];
      mbr[symmetry_] = -mbr[symmetry_];
      segs.push(ma, mb, -g, c2 + cut);
      rate.push(mar, mbr, 0.0, c2r + cut_r);
    }
  }

  // The unit-circulation segments of every AIC column: bound ring (i, j), and for a
  // trailing-edge ring also wake ring 0 (same circulation, implicit Kutta); their
  // shared trailing-edge segment cancels and is left out of both.
  void build_columns() const {
    col_segs_.clear();
    col_rate_.clear();
    for (const auto& s : blocks_)
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j) {
          const std::size_t p = s.panel(i, j);
          col_off_[p] = col_segs_.n;
          auto R = [&](int r, int c) { return &rv_[3 * s.point(r, c)]; };
          auto Rr = [&](int r, int c) { return &rvv_[3 * s.point(r, c)]; };
          push_segment(col_segs_, col_rate_, R(i, j), R(i, j + 1), Rr(i, j), Rr(i, j + 1),
                       1.0, 0.0, 0.0);
          push_segment(col_segs_, col_rate_, R(i, j + 1), R(i + 1, j + 1), Rr(i, j + 1),
                       Rr(i + 1, j + 1), 1.0, 0.0, 0.0);
          if (i < s.nc - 1)
            push_segment(col_segs_, col_rate_, R(i + 1, j + 1), R(i + 1, j),
                         Rr(i + 1, j + 1), Rr(i + 1, j), 1.0, 0.0, 0.0);
          push_segment(col_segs_, col_rate_, R(i + 1, j), R(i, j), Rr(i + 1, j), Rr(i, j),
                       1.0, 0.0, 0.0);
          if (i == s.nc - 1) {
            const std::size_t q = s.te0 + static_cast<std::size_t>(j);
            auto W = [&](std::size_t k, std::size_t c) {
              return &wt_[3 * (k * n_te_ + c)];
            };
            auto Wr = [&](std::size_t k, std::size_t c) {
              return &wt_rate_[3 * (k * n_te_ + c)];
            };
            const double c2 = row_core2_[0], c2r = 0.0;  // row 0 is always new
            push_segment(col_segs_, col_rate_, W(0, q + 1), W(1, q + 1), Wr(0, q + 1),
                         Wr(1, q + 1), 1.0, c2, c2r);
            push_segment(col_segs_, col_rate_, W(1, q + 1), W(1, q), Wr(1, q + 1),
                         Wr(1, q), 1.0, c2, c2r);
            push_segment(col_segs_, col_rate_, W(1, q), W(0, q), Wr(1, q), Wr(0, q), 1.0,
                         c2, c2r);
          }
        }
    col_off_[n_panels_] = col_segs_.n;
  }

  // The frozen wake rings k = 1 .. M-1 with their circulations.
  void build_wake(double t) const {
    wake_.clear();
    wake_rate_.clear();
    if (!initialised_) return;
    const double growth = 4.0 * kLambAlpha * nu_;
    for (std::size_t k = 1; k + 1 <= m_; ++k) {
      const double c2 = core2_of_row(k, t);
      for (const auto& s : blocks_)
        for (int j = 0; j < s.ns; ++j) {
          const std::size_t q = s.te0 + static_cast<std::size_t>(j);
          const double g = ring_weight(k) *
                           g_[(k - 1) * n_ter_ + s.ter0 + static_cast<std::size_t>(j)];
          auto W = [&](std::size_t r, std::size_t c) {
            return &wt_[3 * (r * n_te_ + c)];
          };
          auto Wr = [&](std::size_t r, std::size_t c) {
            return &wt_rate_[3 * (r * n_te_ + c)];
          };
          push_segment(wake_, wake_rate_, W(k, q), W(k, q + 1), Wr(k, q), Wr(k, q + 1), g,
                       c2, growth);
          push_segment(wake_, wake_rate_, W(k, q + 1), W(k + 1, q + 1), Wr(k, q + 1),
                       Wr(k + 1, q + 1), g, c2, growth);
          push_segment(wake_, wake_rate_, W(k + 1, q + 1), W(k + 1, q), Wr(k + 1, q + 1),
                       Wr(k + 1, q), g, c2, growth);
          push_segment(wake_, wake_rate_, W(k + 1, q), W(k, q), Wr(k + 1, q), Wr(k, q), g,
                       c2, growth);
        }
    }
  }

  // Geometry, wake, lattice coefficients and circulation at (t, x, v); fills flow_
  // (every segment with its circulation) and, with rates, gamma_dot_ from a.
  // Geometry at (x, v, a), the wake rows at t, the lattice coefficients and their LU:
  // what Gamma, dGamma/dt and the added-mass Jacobian solve with.
  void factor_lattice(double t, const double* x, const double* v, const double* a) const {
    geometry(x, v, a);
    wake_now(t);
    build_columns();
    const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n_panels_);
#pragma omp parallel for schedule(static) if (np > 64)
    for (std::ptrdiff_t i = 0; i < np; ++i) {
      const std::size_t pi = static_cast<std::size_t>(i);
      const CV3 n(&nrm_[3 * pi]);
      const double px = col_[3 * pi], py = col_[3 * pi + 1], pz = col_[3 * pi + 2];
      for (std::size_t j = 0; j < n_panels_; ++j) {
        double ux = 0.0, uy = 0.0, uz = 0.0;
        uvlm::velocity_at(core_, col_segs_, col_off_[j], col_off_[j + 1], px, py, pz, ux,
                          uy, uz);
        aic_(i, static_cast<Eigen::Index>(j)) = ux * n[0] + uy * n[1] + uz * n[2];
      }
    }
    lu_.compute(aic_);
  }

  // Geometry, wake, lattice coefficients and circulation at (t, x, v); fills flow_
  // (every segment with its circulation) and, with rates, gamma_dot_ from a.
  void solve_state(double t, const double* x, const double* v, const double* a,
                   bool rates) const {
    factor_lattice(t, x, v, a);
    build_wake(t);
    const Vector3d U = free_stream(t);
    // Wake-induced velocity at the collocation points.
    ctargets_.clear();
    for (std::size_t p = 0; p < n_panels_; ++p) ctargets_.push(&col_[3 * p]);
    for (auto* u : {&ctargets_.ux, &ctargets_.uy, &ctargets_.uz})
      std::fill(u->begin(), u->end(), 0.0);
    uvlm::induce(core_, wake_, ctargets_);
    const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n_panels_);
    for (std::ptrdiff_t i = 0; i < np; ++i) {
      const std::size_t pi = static_cast<std::size_t>(i);
      const Vector3d uw(ctargets_.ux[pi], ctargets_.uy[pi], ctargets_.uz[pi]);
      rhs_[i] = -(U - c3(&col_v_[3 * pi]) + uw).dot(c3(&nrm_[3 * pi]));
    }
    gamma_.noalias() = lu_.solve(rhs_);
    // Every segment with its circulation: the columns times Gamma, then the wake.
    flow_.clear();
    flow_rate_.clear();
    auto append = [&](const uvlm::Segments& s, const uvlm::Segments& r, std::size_t i,
                      double g) {
      const double a_[3] = {s.ax[i], s.ay[i], s.az[i]},
                   b_[3] = {s.bx[i], s.by[i], s.bz[i]};
      const double ar[3] = {r.ax[i], r.ay[i], r.az[i]},
                   br[3] = {r.bx[i], r.by[i], r.bz[i]};
      flow_.push(a_, b_, g, s.core2[i]);
      flow_rate_.push(ar, br, 0.0, r.core2[i]);
    };
    for (std::size_t p = 0; p < n_panels_; ++p)
      for (std::size_t i = col_off_[p]; i < col_off_[p + 1]; ++i)
        append(col_segs_, col_rate_, i,
               col_segs_.gamma[i] * gamma_[static_cast<Eigen::Index>(p)]);
    for (std::size_t i = 0; i < wake_.n; ++i)
      append(wake_, wake_rate_, i, wake_.gamma[i]);
    if (!rates) return;
    // dGamma/dt along x' = v, v' = a, W_k' = u_k with Gamma held in the flow: A dG/dt
    // = d b / dt - (dA / dt) Gamma = -(U' - a_C + u_dot) . n - (U - v_C + u) . n_dot.
    const Vector3d Ur = free_stream_rate(t);
    // Parallel once the work (targets x segments, as in uvlm::induce) pays for the
    // region: a 4 x 13 half wing has 52 targets but thousands of segments.
    const std::ptrdiff_t work = np * static_cast<std::ptrdiff_t>(flow_.n);
#pragma omp parallel for schedule(static) if (work > 20000)
    for (std::ptrdiff_t i = 0; i < np; ++i) {
      const std::size_t pi = static_cast<std::size_t>(i);
      double u[3] = {0.0, 0.0, 0.0}, ur[3] = {0.0, 0.0, 0.0};
      uvlm::velocity_and_rate_at(core_, flow_, flow_rate_, &col_[3 * pi], &col_v_[3 * pi],
                                 u, ur);
      const CV3 n(&nrm_[3 * pi]), nd(&nrm_dot_[3 * pi]);
      rhs_[i] = -(Ur - c3(&col_a_[3 * pi]) + c3(ur)).dot(n) -
                (U - c3(&col_v_[3 * pi]) + c3(u)).dot(nd);
    }
    gamma_dot_.noalias() = lu_.solve(rhs_);
  }

  // Ring vertex (i, j) of a load back to the grid points: the transpose of the ring
  // vertex map (equal virtual work: F . delta R = sum_q w_q F . delta x_q).
  void scatter_vertex(const SurfaceBlock& s, std::size_t vertex, const Vector3d& F,
                      double* f) const {
    const std::size_t local = vertex - s.point0;
    const int i = static_cast<int>(local) / (s.ns + 1),
              j = static_cast<int>(local) % (s.ns + 1);
    if (i < s.nc) {
      m3(&f[3 * s.point(i, j)]) += 0.75 * F;
      m3(&f[3 * s.point(i + 1, j)]) += 0.25 * F;
    } else {
      m3(&f[3 * s.point(i, j)]) += 1.25 * F;
      m3(&f[3 * s.point(i - 1, j)]) -= 0.25 * F;
    }
  }

  const SurfaceBlock& block_of_point(std::size_t point) const {
    for (std::size_t k = blocks_.size(); k-- > 0;)
      if (point >= blocks_[k].point0) return blocks_[k];
    return blocks_[0];
  }

  // The unsteady term rho A n dGamma/dt of every panel, at the panel's centre (a
  // quarter to each corner point), added to f and, if given, to the panel forces. Linear
  // in gamma_rate: the added-mass Jacobian applies it to the columns of d(dGamma/dt)/da.
  void add_unsteady_loads(const double* gamma_rate, double* f,
                          double* panel_force) const {
    for (const auto& s : blocks_)
      for (int i = 0; i < s.nc; ++i)
        for (int j = 0; j < s.ns; ++j) {
          const std::size_t p = s.panel(i, j);
          const Vector3d F = rho_ * area_[p] * gamma_rate[p] * c3(&nrm_[3 * p]);
          if (panel_force != nullptr) m3(&panel_force[3 * p]) += F;
          for (std::size_t q : {s.point(i, j), s.point(i, j + 1), s.point(i + 1, j),
                                s.point(i + 1, j + 1)})
            m3(&f[3 * q]) += 0.25 * F;
        }
  }

  // beta dF/da into the columns 3n + 3q + c (README "Jacobian"). The point
  // accelerations enter the loads only through dGamma/dt, whose right-hand side holds
  // a_C,i . n_i with a_C,i = sum_q w_iq a_q (the collocation weights: 1/8 at the
  // panel's leading corners, 3/8 at its trailing ones), so
  //   d(dGamma/dt) / d a_(q,c) = A^-1 (w_iq n_i[c])_i,
  // one solve with the lattice's LU per column (factor_lattice at (t, x) first), and
  // the column of dF/da is the unsteady term of that circulation rate.
  void write_added_mass(double beta, const alula::JacobianWriter& jw) const {
    const std::size_t n3 = 3 * n_points_;
    for (const auto& s : blocks_)
      for (int pi = 0; pi <= s.nc; ++pi)
        for (int pj = 0; pj <= s.ns; ++pj) {
          const std::size_t q = s.point(pi, pj);
          for (int c = 0; c < 3; ++c) {
            am_rhs_.setZero();
            // Panels with q as a trailing corner (row pi - 1) and as a leading one (pi).
            for (int i : {pi - 1, pi})
              for (int j : {pj - 1, pj}) {
                if (i < 0 || i >= s.nc || j < 0 || j >= s.ns) continue;
                const std::size_t p = s.panel(i, j);
                const double w = i == pi ? 0.125 : 0.375;
                am_rhs_[static_cast<Eigen::Index>(p)] = w * nrm_[3 * p + c];
              }
            am_rate_.noalias() = lu_.solve(am_rhs_);
            std::fill(jcol_.begin(), jcol_.end(), 0.0);
            add_unsteady_loads(am_rate_.data(), jcol_.data(), nullptr);
            for (double& e : jcol_) e *= beta;
            jw.raw()->add_block(jw.raw()->ctx, 0,
                                static_cast<alula_index>(n3 + 3 * q + c),
                                static_cast<alula_index>(n3), 1, jcol_.data(),
                                static_cast<alula_index>(n3));
          }
        }
  }

  // The loads at (t, x, v, a) into f; with `keep` also the record the outputs and the
  // drawing report.
  void evaluate(double t, const double* x, const double* v, const double* a, double* f,
                bool keep) const {
    solve_state(t, x, v, a, true);
    const Vector3d U = free_stream(t);
    // The bound segments' cores for the local velocity: r_c = kLoadCore |r0|. The
    // velocity a neighbouring segment induces at a segment's midpoint is zero when the
    // two are collinear (a straight spanwise line) and grows like Gamma h / (2 pi r_c^2)
    // when a deformation moves the midpoint a distance h off that line: with only the
    // numerical cut-off the loads would have x-derivatives of order 1e6 Gamma / c^2 and
    // no meaningful Jacobian. At the other segments (half a panel and more away) this
    // core changes the velocity by (0.05 / 0.5)^4 / 2 = 5e-5 relative. The lattice
    // coefficients keep the numerical cut-off only.
    for (std::size_t i = 0; i < col_segs_.n; ++i) {
      const double dx = flow_.bx[i] - flow_.ax[i], dy = flow_.by[i] - flow_.ay[i],
                   dz = flow_.bz[i] - flow_.az[i];
      flow_.core2[i] = std::max(flow_.core2[i], uvlm::kLoadCore * uvlm::kLoadCore *
                                                    (dx * dx + dy * dy + dz * dz));
    }
    // Local velocity at the midpoint of every unique bound segment.
    mtargets_.clear();
    for (const auto& b : segments_) {
      const Vector3d m = 0.5 * (c3(&rv_[3 * b.a]) + c3(&rv_[3 * b.b]));
      mtargets_.push(m.data());
    }
    for (auto* u : {&mtargets_.ux, &mtargets_.uy, &mtargets_.uz})
      std::fill(u->begin(), u->end(), 0.0);
    uvlm::induce(core_, flow_, mtargets_);
    std::fill(f, f + 3 * n_points_, 0.0);
    std::fill(panel_circ_.begin(), panel_circ_.end(), 0.0);
    std::fill(panel_am_.begin(), panel_am_.end(), 0.0);
    for (std::size_t k = 0; k < segments_.size(); ++k) {
      const BoundSegment& b = segments_[k];
      const Vector3d vs = 0.5 * (c3(&rvv_[3 * b.a]) + c3(&rvv_[3 * b.b]));
      const Vector3d V =
          U + Vector3d(mtargets_.ux[k], mtargets_.uy[k], mtargets_.uz[k]) - vs;
      const Vector3d l = c3(&rv_[3 * b.b]) - c3(&rv_[3 * b.a]);
      const Vector3d unit = b.in_plane ? Vector3d::Zero() : Vector3d(rho_ * V.cross(l));
      const double gp = b.plus >= 0 ? gamma_[b.plus] : 0.0;
      const double gm = b.minus >= 0 ? gamma_[b.minus] : 0.0;
      const Vector3d F = (gp - gm) * unit;
      // The panels' circulatory forces (delta_p_circulatory): a spanwise segment
      // belongs to the panel behind it (its leading segment: net Gamma_ij -
      // Gamma_(i-1)j, as Katz and Plotkin's pressure jump), a chordwise one half to
      // each panel beside it; they add up to the total of the segment loads.
      if (b.spanwise) {
        m3(&panel_circ_[3 * static_cast<std::size_t>(b.plus)]) += F;
      } else {
        const double share = b.plus >= 0 && b.minus >= 0 ? 0.5 : 1.0;
        if (b.plus >= 0)
          m3(&panel_circ_[3 * static_cast<std::size_t>(b.plus)]) += share * F;
        if (b.minus >= 0)
          m3(&panel_circ_[3 * static_cast<std::size_t>(b.minus)]) += share * F;
      }
      const SurfaceBlock& s = block_of_point(b.a);
      scatter_vertex(s, b.a, 0.5 * F, f);
      scatter_vertex(s, b.b, 0.5 * F, f);
    }
    // The panels' added-mass forces (delta_p_added_mass): the same unsteady term the
    // point loads get, so the two parts of delta_p are the loads' own.
    add_unsteady_loads(gamma_dot_.data(), f, panel_am_.data());
    if (keep) keep_record(t, x, v, f);
  }

  void keep_record(double t, const double* x, const double* v, const double* f) const {
    Record& r = record_;
    r.force.setZero();
    r.moment.setZero();
    r.power = 0.0;
    for (std::size_t q = 0; q < n_points_; ++q) {
      const CV3 F(&f[3 * q]);
      r.force += F;
      r.moment += (c3(&x[3 * q]) - mref_).cross(F);
      r.power += F.dot(c3(&v[3 * q]));
    }
    r.circulation = r.circulation_rate = 0.0;
    for (const auto& s : blocks_)
      for (int j = 0; j < s.ns; ++j) {
        r.circulation += gamma_[static_cast<Eigen::Index>(s.panel(s.nc - 1, j))];
        r.circulation_rate += gamma_dot_[static_cast<Eigen::Index>(s.panel(s.nc - 1, j))];
      }
    r.lift = r.force.dot(lift_axis_);
    r.drag = r.force.dot(drag_axis_);
    r.side = r.force.dot(side_axis_);
    const double qs = 0.5 * rho_ * v_ref_ * v_ref_ * s_ref_;
    r.CL = qs > 0.0 ? r.lift / qs : 0.0;
    r.CD = qs > 0.0 ? r.drag / qs : 0.0;
    r.CY = qs > 0.0 ? r.side / qs : 0.0;
    r.valid = true;
    // The drawing.
    const std::size_t rows = active_rows();
    rec_rows_ = rows;
    std::copy(rv_.begin(), rv_.end(), rec_rv_.begin());
    std::copy_n(wt_.begin(), 3 * (rows + 1) * n_te_, rec_wt_.begin());
    // Delta p = p_u - p_l = -F_panel . n / A of the panel's total force (circulatory
    // plus added-mass), and each part by the same formula on its own force: the
    // added-mass part is -rho A dGamma/dt n . n / A = -rho dGamma_ij/dt.
    for (std::size_t p = 0; p < n_panels_; ++p) {
      const CV3 n(&nrm_[3 * p]), fc(&panel_circ_[3 * p]), fa(&panel_am_[3 * p]);
      rec_gamma_[p] = gamma_[static_cast<Eigen::Index>(p)];
      rec_dp_[p] = -(fc + fa).dot(n) / area_[p];
      rec_dp_c_[p] = -fc.dot(n) / area_[p];
      rec_dp_a_[p] = -fa.dot(n) / area_[p];
    }
    std::copy(g_.begin(), g_.end(), rec_g_.begin());
    for (std::size_t k = 0; k <= rows && k < rec_core2_.size(); ++k)
      rec_core2_[k] = initialised_ ? core2_of_row(k, t) : r0_ * r0_;
    // The segments of this evaluation (bound lattice with its circulation, the wake)
    // for the inflow output, which `output` evaluates on demand (README: Inflow).
    if (sector_.n > 0) {
      copy_segments(flow_, rec_flow_);
      ++rec_serial_;
    }
  }

  static void copy_segments(const uvlm::Segments& from, uvlm::Segments& to) {
    const std::size_t n = from.n;
    std::copy_n(from.ax.begin(), n, to.ax.begin());
    std::copy_n(from.ay.begin(), n, to.ay.begin());
    std::copy_n(from.az.begin(), n, to.az.begin());
    std::copy_n(from.bx.begin(), n, to.bx.begin());
    std::copy_n(from.by.begin(), n, to.by.begin());
    std::copy_n(from.bz.begin(), n, to.bz.begin());
    std::copy_n(from.gamma.begin(), n, to.gamma.begin());
    std::copy_n(from.core2.begin(), n, to.core2.begin());
    to.n = n;
  }

  // The area-weighted mean over the sector's polar grid of the velocity the recorded
  // segments (bound lattice and wake, no free stream) induce: computed once per loads
  // record, however many probes ask for it.
  Vector3d inflow() const {
    if (sector_.n == 0 || !record_.valid) return Vector3d::Zero();
    if (inflow_serial_ != rec_serial_) {
      for (auto* u : {&sector_.ux, &sector_.uy, &sector_.uz})
        std::fill(u->begin(), u->end(), 0.0);
      uvlm::induce(core_, rec_flow_, sector_);
      Vector3d sum = Vector3d::Zero();
      for (std::size_t k = 0; k < sector_.n; ++k)
        sum += sector_w_[k] * Vector3d(sector_.ux[k], sector_.uy[k], sector_.uz[k]);
      inflow_ = sum / sector_area_;
      inflow_serial_ = rec_serial_;
    }
    return inflow_;
  }

 public:
  // Read access for the tests (through the output hook in the plugin's users).
  double delta_p(std::size_t panel) const {
    return rec_dp_[panel];
  }

 private:
  alula::Host host_;
  // parameters
  Vector3d u_inf_ = Vector3d::Zero(), mref_ = Vector3d::Zero();
  Vector3d lift_axis_, drag_axis_, side_axis_;
  alula_index scale_drive_ = 0;
  double rho_ = 1.225, dt_ = 0.0, r0_ = 0.0, nu_ = 0.0;
  double s_ref_ = 0.0, c_ref_ = 0.0, v_ref_ = 0.0;
  double h_x_ = 0.0, h_v_ = 0.0;
  WakeMode wake_mode_ = WakeMode::prescribed;
  JacobianMode jacobian_ = JacobianMode::full;
  uvlm::Core core_ = uvlm::Core::vatistas;
  long long wake_rows_ = 1;
  long long fade_rows_ = 0;     // oldest rings fading out (README: Wake)
  double shed_fraction_ = 1.0;  // first-step speed of the newest row (README: Wake)
  int symmetry_ = -1;
  // layout
  std::vector<SurfaceBlock> blocks_;
  std::vector<BoundSegment> segments_;
  std::vector<double> reference_;
  std::size_t n_points_ = 0, n_panels_ = 0, n_te_ = 0, n_ter_ = 0;
  // wake state (saved): rows W_1..W_M at t_n (row k at index k-1), their velocities,
  // ages since shedding, ring circulations g_1..g_(M-1) (ring k at index k-1)
  bool initialised_ = false;
  long long n_events_ = 0;
  double t_n_ = 0.0;
  std::size_t m_ = 0;
  std::vector<double> w_, wu_, age_, g_;
  // scratch of one evaluation (sizes fixed at create)
  mutable std::vector<double> rv_, rvv_, col_, col_v_, col_a_, nrm_, nrm_dot_, area_;
  mutable std::vector<double> wt_, wt_rate_, wu_now_, row_core2_;
  mutable uvlm::Segments col_segs_, col_rate_, wake_, wake_rate_, flow_, flow_rate_;
  mutable std::vector<std::size_t> col_off_;
  mutable uvlm::Targets ctargets_, mtargets_, wtargets_;
  mutable Eigen::MatrixXd aic_;
  mutable Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  mutable Eigen::VectorXd rhs_, gamma_, gamma_dot_;
  mutable std::vector<double> panel_circ_, panel_am_;  // per panel: the two parts
  mutable std::vector<double> jx_, jv_, ja_, jf_plus_, jf_minus_, jcol_;
  mutable Eigen::VectorXd am_rhs_, am_rate_;  // one added-mass column
  // the record of the most recent loads evaluation (outputs, drawing); not state
  mutable Record record_;
  mutable std::size_t rec_rows_ = 0;
  mutable std::vector<double> rec_rv_, rec_wt_, rec_gamma_, rec_dp_, rec_dp_c_, rec_dp_a_,
      rec_g_, rec_core2_;
  // the inflow sector (empty without `inflow_radii`): sample points, their weights and
  // induced velocities, the recorded segments and the cached mean of that record
  mutable uvlm::Targets sector_;
  std::vector<double> sector_w_;
  double sector_area_ = 0.0;
  mutable uvlm::Segments rec_flow_;
  mutable unsigned long long rec_serial_ = 0, inflow_serial_ = ~0ULL;
  mutable Vector3d inflow_ = Vector3d::Zero();
};

}  // namespace

ALULA_REGISTER_AERO_MODEL(Uvlm, "uvlm")
ALULA_PLUGIN("uvlm", "1.0.0")
