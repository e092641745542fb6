// The uvlm tests' harness: one uvlm instance driven through its C function table
// (as aero_coupling drives it), the output and cell-field offsets, wing builders and
// the closed form of one straight segment. Shared by test_uvlm.cpp and
// test_uvlm_pressure.cpp (one test executable per file).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "../biot_savart.hpp"
#include "model_fixture.hpp"

namespace {

using alula::test::ModelFixture;
using Eigen::Vector3d;
using Vec = std::vector<double>;

// Output field offsets (uvlm.cpp's declaration order).
enum Out {
  kForce = 0,
  kMoment = 3,
  kLift = 6,
  kDrag = 7,
  kSide = 8,
  kCL = 9,
  kCD = 10,
  kCY = 11,
  kCT = 12,
  kPower = 13,
  kCirculation = 14,
  kCirculationRate = 15,
  kWakeRows = 16,
  kInflow = 18,
  kInflowArea = 21,
  kNOut = 22
};

// Cell fields of the drawing (uvlm.cpp's declaration order).
enum Cell { kCellGamma = 0, kCellDp = 1, kCellCore = 2, kCellDpCirc = 3, kCellDpAm = 4 };

std::string config(const std::string& params) {
  return R"({"alula": 1, "nodes": [{"label": "n0", "position": [0, 0, 0]}],
             "aerodynamics": [{"type": "uvlm", "label": "w", )" +
         params + R"(}], "analysis": {"type": "check"}})";
}

// One uvlm instance driven through its C function table, as aero_coupling drives it.
struct Aero {
  ModelFixture f;
  alula::kernel::Instance* in;
  std::size_t n = 0;
  alula_message msg{};

  explicit Aero(const std::string& params) : f({"uvlm"}, config(params)) {
    in = &f.instance("w");
    alula_index np = 0;
    check(in->vt().aero_n_points(in->self, &np, &msg));
    n = static_cast<std::size_t>(np);
  }
  void check(alula_status s) {
    if (s != ALULA_OK) throw std::runtime_error(msg.text);
  }
  Vec reference() {
    Vec x(3 * n);
    check(in->vt().aero_reference_points(in->self, x.data(), &msg));
    return x;
  }
  Vec loads(double t, const Vec& x, const Vec& v, const Vec& a) {
    Vec f(3 * n);
    check(in->vt().aero_loads_rates(in->self, t, x.data(), v.data(), a.data(), f.data(),
                                    &msg));
    return f;
  }
  void advance(double t, const Vec& x, const Vec& v) {
    check(in->vt().aero_advance(in->self, t, x.data(), v.data(), &msg));
  }
  double next_event(double t) {
    double te = 0.0;
    check(in->vt().next_event(in->self, t, &te, &msg));
    return te;
  }
  Vec outputs() {
    Vec o(kNOut);
    alula_eval ev{};
    check(in->vt().output(in->self, &ev, o.data(), &msg));
    return o;
  }
  std::vector<unsigned char> save() {
    alula_index nb = 0;
    check(in->vt().state_size(in->self, &nb, &msg));
    std::vector<unsigned char> b(static_cast<std::size_t>(nb));
    check(in->vt().save_state(in->self, b.data(), nb, &msg));
    return b;
  }
  void load(const std::vector<unsigned char>& b) {
    check(in->vt().load_state(in->self, b.data(), static_cast<alula_index>(b.size()),
                              &msg));
  }
  Eigen::MatrixXd jacobian(double t, const Vec& x, const Vec& v, const Vec& a,
                           double alpha, double beta) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * n, 6 * n);
    alula_jacobian_writer w{};
    w.ctx = &J;
    w.add = [](void* c, alula_index r, alula_index col, alula_real v) {
      (*static_cast<Eigen::MatrixXd*>(c))(r, col) += v;
    };
    w.add_block = [](void* c, alula_index r0, alula_index c0, alula_index nr,
                     alula_index nc, const alula_real* v, alula_index ld) {
      auto& M = *static_cast<Eigen::MatrixXd*>(c);
      for (alula_index j = 0; j < nc; ++j)
        for (alula_index i = 0; i < nr; ++i) M(r0 + i, c0 + j) += v[j * ld + i];
    };
    check(in->vt().aero_jacobian(in->self, t, x.data(), v.data(), a.data(), alpha, beta,
                                 &w, &msg));
    return J;
  }
  // Cell field k (enum Cell) of the drawing.
  Vec cell_field(int k) {
    alula_index np = 0, nc = 0, nconn = 0;
    check(in->vt().visual_size(in->self, nullptr, &np, &nc, &nconn, &msg));
    Vec pts(3 * static_cast<std::size_t>(np)), vals(5 * static_cast<std::size_t>(nc));
    std::vector<alula_index> off(static_cast<std::size_t>(nc)),
        conn(static_cast<std::size_t>(nconn));
    std::vector<int32_t> types(static_cast<std::size_t>(nc));
    check(in->vt().visual_mesh(in->self, nullptr, pts.data(), off.data(), conn.data(),
                               types.data(), vals.data(), &msg));
    return Vec(vals.begin() + k * nc, vals.begin() + (k + 1) * nc);
  }
};

Vector3d total(const Vec& f) {
  Vector3d s = Vector3d::Zero();
  for (std::size_t q = 0; q < f.size() / 3; ++q)
    s += Vector3d(f[3 * q], f[3 * q + 1], f[3 * q + 2]);
  return s;
}

inline double max_abs_diff(const Vec& a, const Vec& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
inline double max_abs(const Vec& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

std::string num(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

std::string rectangle(double chord, double span, int nc, int ns, double alpha,
                      const std::string& extra = "") {
  return R"({"type": "rectangle", "chord": )" + num(chord) + R"(, "span": )" + num(span) +
         R"(, "nc": )" + std::to_string(nc) + R"(, "ns": )" + std::to_string(ns) +
         R"(, "rotation": [0, )" + num(alpha) + ", 0]" + extra + "}";
}

// ------------------------------------------------------------------ Biot-Savart

// Velocity of one segment by the textbook geometric form u = Gamma / (4 pi h)
// (cos theta_1 - cos theta_2) e, e the unit vector of r0 x r1 (Katz and Plotkin,
// eq. 2.68 specialised to a straight segment), written independently of the kernel.
Vector3d segment_closed_form(const Vector3d& a, const Vector3d& b, const Vector3d& p,
                             double gamma) {
  const Vector3d r0 = b - a, r1 = p - a, r2 = p - b;
  const Vector3d e = r0.cross(r1).normalized();
  const double h = r0.cross(r1).norm() / r0.norm();
  const double c1 = r0.dot(r1) / (r0.norm() * r1.norm());
  const double c2 = r0.dot(r2) / (r0.norm() * r2.norm());
  // The bound cut-off as a Vatistas core of r_c^2 = kCutoff |r0|^2.
  const double rc2 = uvlm::kCutoff * r0.squaredNorm();
  const double K = h * h / std::sqrt(rc2 * rc2 + std::pow(h, 4));
  return K * gamma / (4.0 * M_PI * h) * (c1 - c2) * e;
}

// A rigid pitch th = 0.1 sin(om t) about the spanwise axis through x = 0.25 and a heave
// h = 0.05 cos(om t) of the reference points x0 (x chordwise, z normal): positions,
// velocities and accelerations at t; returns th.
inline double pitch_heave(const Vec& x0, double om, double t, Vec& X, Vec& V, Vec& A) {
  const double th = 0.1 * std::sin(om * t), thd = 0.1 * om * std::cos(om * t),
               thdd = -0.1 * om * om * std::sin(om * t);
  const double h = 0.05 * std::cos(om * t), hd = -0.05 * om * std::sin(om * t),
               hdd = -0.05 * om * om * std::cos(om * t);
  const double c = std::cos(th), s = std::sin(th);
  for (std::size_t q = 0; q < x0.size() / 3; ++q) {
    const double rx = x0[3 * q] - 0.25, rz = x0[3 * q + 2];
    X[3 * q] = 0.25 + c * rx + s * rz;
    X[3 * q + 1] = x0[3 * q + 1];
    X[3 * q + 2] = -s * rx + c * rz + h;
    V[3 * q] = thd * (-s * rx + c * rz);
    V[3 * q + 1] = 0.0;
    V[3 * q + 2] = thd * (-c * rx - s * rz) + hd;
    A[3 * q] = thdd * (-s * rx + c * rz) + thd * thd * (-c * rx - s * rz);
    A[3 * q + 1] = 0.0;
    A[3 * q + 2] = thdd * (-c * rx - s * rz) + thd * thd * (s * rx - c * rz) + hdd;
  }
  return th;
}

}  // namespace
