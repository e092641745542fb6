// The kernel's services, as seen from a plugin instance (a thin C++ face of alula_host).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "alula/abi.h"
#include "alula/errors.hpp"
#include "alula/node.hpp"

namespace alula {

// A drive's value and first two time derivatives at (t, lambda).
struct DriveValue {
  double value = 0.0, rate = 0.0, second_rate = 0.0;
};

// A compiled user expression of named variables (alula_host.expression_*).
class Expression {
 public:
  Expression() = default;
  Expression(const alula_host* h, alula_index id, std::size_t n_vars)
      : h_(h), id_(id), n_(n_vars) {}
  // Value at vars; if grad is not empty (n_vars entries) also the partial derivatives.
  double operator()(std::span<const double> vars, std::span<double> grad = {}) const {
    if (h_ == nullptr) throw Error("expression used before it was compiled");
    if (vars.size() != n_ || (!grad.empty() && grad.size() != n_))
      throw Error("expression evaluated with the wrong number of variables");
    double v = 0.0;
    if (h_->expression_eval(h_->ctx, id_, vars.data(), &v,
                            grad.empty() ? nullptr : grad.data()) != ALULA_OK)
      throw Recoverable("expression evaluation failed (not finite?)");
    return v;
  }
  std::size_t n_vars() const { return n_; }

 private:
  const alula_host* h_ = nullptr;
  alula_index id_ = -1;
  std::size_t n_ = 0;
};

// Another instance found by label: its handle and its C function table.
struct InstanceRef {
  alula_instance_ref ref{};
  const alula_type_vtable& vtable() const { return *ref.vtable; }
  void* self() const { return ref.self; }
};

class Host {
 public:
  explicit Host(const alula_host* h = nullptr) : h_(h) {}

  void log(alula_log_level level, const std::string& message) const {
    if (h_ != nullptr && h_->log != nullptr) h_->log(h_->ctx, level, message.c_str());
  }
  void debug(const std::string& m) const { log(ALULA_LOG_DEBUG, m); }
  void info(const std::string& m) const { log(ALULA_LOG_INFO, m); }
  void warn(const std::string& m) const { log(ALULA_LOG_WARN, m); }

  Node node(alula_index id) const {
    alula_node_state s{};
    check(h_->node_state(h_->ctx, id, &s), "node_state");
    return to_node(s);
  }
  // Reference (initial) position and orientation of a node.
  void reference(alula_index id, Vec3& x0, Mat3& R0) const {
    check(h_->node_reference(h_->ctx, id, x0.data(), R0.data()), "node_reference");
  }
  double time() const { return h_->time(h_->ctx); }
  double load_parameter() const { return h_->load_parameter(h_->ctx); }
  DriveValue drive(alula_index id, double t, double lambda) const {
    double out[3] = {0, 0, 0};
    check(h_->drive(h_->ctx, id, t, lambda, out), "drive");
    return {out[0], out[1], out[2]};
  }
  // kind 0 accepts any kind. Call from a hook, not from a constructor.
  InstanceRef find(const std::string& label, int kind = 0) const {
    InstanceRef r;
    if (h_->find_instance(h_->ctx, label.c_str(), kind, &r.ref) != ALULA_OK)
      throw Error("no instance labelled '" + label + "' of the expected kind");
    return r;
  }
  // Compiles a user expression of the named variables (and the config's constants).
  Expression expression(const std::string& text,
                        const std::vector<std::string>& vars) const {
    if (h_ == nullptr || h_->expression_compile == nullptr)
      throw Error("this host offers no expression service");
    std::vector<const char*> names;
    for (const auto& v : vars) names.push_back(v.c_str());
    alula_index id = -1;
    alula_message msg{};
    if (h_->expression_compile(h_->ctx, text.c_str(),
                               static_cast<alula_index>(names.size()), names.data(), &id,
                               &msg) != ALULA_OK)
      throw Error("expression '" + text + "': " + msg.text);
    return Expression(h_, id, vars.size());
  }
  std::string label() const {
    const char* l =
        h_ != nullptr && h_->instance_label ? h_->instance_label(h_->ctx) : "";
    return l != nullptr ? l : "";
  }
  const alula_host* raw() const { return h_; }

 private:
  static void check(alula_status s, const char* what) {
    if (s != ALULA_OK) throw Error(std::string("host service '") + what + "' failed");
  }
  const alula_host* h_;
};

}  // namespace alula
