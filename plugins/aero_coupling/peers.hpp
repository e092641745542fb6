// The aerodynamic model and the mapper aero_coupling drives, called through their C
// function tables (the host's find_instance): each call checks the status and turns a
// failure into the SDK's exceptions (recoverable stays recoverable), naming the peer.
#pragma once

#include <alula/sdk.hpp>
#include <cmath>
#include <string>

namespace aero_coupling {

inline void check_peer(alula_status s, const alula_message& msg, const std::string& who,
                       const char* hook) {
  if (s == ALULA_OK) return;
  const std::string text = who + ": " + hook + ": " + msg.text;
  if (s == ALULA_RECOVERABLE) throw alula::Recoverable(text);
  throw alula::Error(text);
}

// Adds the entries a peer writes into a dense column-major matrix at a column offset
// (the model's aero_jacobian, the mapper's weights).
struct DenseSink {
  double* data = nullptr;
  alula_index ld = 0;      // rows
  alula_index n_cols = 0;  // columns the peer may write (others are refused)
  alula_index col0 = 0;    // where its column 0 lands
  bool out_of_range = false;

  static void add(void* ctx, alula_index r, alula_index c, alula_real v) {
    auto* s = static_cast<DenseSink*>(ctx);
    if (r < 0 || r >= s->ld || c < 0 || c >= s->n_cols) {
      s->out_of_range = true;
      return;
    }
    s->data[(s->col0 + c) * s->ld + r] += v;
  }
  static void add_block(void* ctx, alula_index r0, alula_index c0, alula_index nr,
                        alula_index nc, const alula_real* v, alula_index ld) {
    for (alula_index j = 0; j < nc; ++j)
      for (alula_index i = 0; i < nr; ++i) add(ctx, r0 + i, c0 + j, v[j * ld + i]);
  }
  alula_jacobian_writer writer() { return {this, &add, &add_block}; }
};

class AeroModelPeer {
 public:
  AeroModelPeer() = default;
  AeroModelPeer(const alula::InstanceRef& r, std::string label)
      : r_(r), label_("aerodynamic model '" + std::move(label) + "'") {}

  std::size_t n_points() const {
    alula_message m{};
    alula_index n = 0;
    check_peer(vt().aero_n_points(r_.self(), &n, &m), m, label_, "aero_n_points");
    if (n <= 0) throw alula::Error(label_ + " has no points");
    return static_cast<std::size_t>(n);
  }
  void reference_points(double* xyz) const {
    alula_message m{};
    check_peer(vt().aero_reference_points(r_.self(), xyz, &m), m, label_,
               "aero_reference_points");
  }
  // aero_loads_rates; a model of ABI minor 0 has only aero_loads (no accelerations).
  void loads(double t, const double* x, const double* v, const double* a,
             double* f) const {
    alula_message m{};
    if (vt().aero_loads_rates != nullptr)
      check_peer(vt().aero_loads_rates(r_.self(), t, x, v, a, f, &m), m, label_,
                 "aero_loads_rates");
    else
      check_peer(vt().aero_loads(r_.self(), t, x, v, f, &m), m, label_, "aero_loads");
  }
  bool has_jacobian() const { return vt().aero_jacobian != nullptr; }
  void jacobian(double t, const double* x, const double* v, const double* a, double alpha,
                double beta, DenseSink& sink) const {
    alula_message m{};
    const alula_jacobian_writer w = sink.writer();
    check_peer(vt().aero_jacobian(r_.self(), t, x, v, a, alpha, beta, &w, &m), m, label_,
               "aero_jacobian");
    if (sink.out_of_range)
      throw alula::Error(label_ + ": aero_jacobian wrote outside its 3n x 6n range");
  }
  void advance(double t, const double* x, const double* v) const {
    if (vt().aero_advance == nullptr) return;
    alula_message m{};
    check_peer(vt().aero_advance(r_.self(), t, x, v, &m), m, label_, "aero_advance");
  }
  double next_event(double t) const {
    if (vt().next_event == nullptr) return HUGE_VAL;
    alula_message m{};
    double te = HUGE_VAL;
    check_peer(vt().next_event(r_.self(), t, &te, &m), m, label_, "next_event");
    return te;
  }

 private:
  const alula_type_vtable& vt() const { return r_.vtable(); }
  alula::InstanceRef r_;
  std::string label_;
};

class MapperPeer {
 public:
  MapperPeer() = default;
  MapperPeer(const alula::InstanceRef& r, std::string label)
      : r_(r), label_("mapper '" + std::move(label) + "'") {}

  void build(std::size_t n_s, const double* x_s, std::size_t n_a,
             const double* x_a) const {
    alula_message m{};
    check_peer(vt().mapper_build(r_.self(), static_cast<alula_index>(n_s), x_s,
                                 static_cast<alula_index>(n_a), x_a, &m),
               m, label_, "mapper_build");
  }
  void apply(const double* x_s, double* x_a) const {
    alula_message m{};
    check_peer(vt().mapper_apply(r_.self(), x_s, x_a, &m), m, label_, "mapper_apply");
  }
  void apply_transpose(const double* f_a, double* f_s) const {
    alula_message m{};
    check_peer(vt().mapper_apply_transpose(r_.self(), f_a, f_s, &m), m, label_,
               "mapper_apply_transpose");
  }
  bool has_weights() const { return vt().mapper_weights != nullptr; }
  // The degrees of mapper_order (ABI 1.2): declared, built; false without the hook.
  bool order(int& declared, int& built) const {
    if (vt().mapper_order == nullptr) return false;
    alula_message m{};
    int32_t d = 0, b = -1;
    check_peer(vt().mapper_order(r_.self(), &d, &b, &m), m, label_, "mapper_order");
    declared = d;
    built = b;
    return true;
  }
  const std::string& label() const { return label_; }
  void weights(DenseSink& sink) const {
    alula_message m{};
    const alula_jacobian_writer w = sink.writer();
    check_peer(vt().mapper_weights(r_.self(), &w, &m), m, label_, "mapper_weights");
    if (sink.out_of_range)
      throw alula::Error(label_ + ": mapper_weights wrote outside n_a x n_s");
  }

 private:
  const alula_type_vtable& vt() const { return r_.vtable(); }
  alula::InstanceRef r_;
  std::string label_;
};

}  // namespace aero_coupling
