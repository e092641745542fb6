// mls_rbf: the Moving Least Squares mapper (linear or quadratic basis, Wendland C2
// weights over a k-nearest-neighbour radius). The operator is built in
// mls_rbf_operator.hpp (README.md has the equations); this class reads the parameters,
// forwards the hooks and logs the one fallback warning per build.
#include <alula/sdk.hpp>
#include <string>

#include "mls_rbf_operator.hpp"

namespace {

class MlsRbf {
 public:
  static constexpr const char* doc =
      "Mapper: Moving Least Squares with compactly supported Wendland C2 weights over "
      "the k nearest support points (linear or quadratic basis; a singular row falls "
      "back to a lower order with a warning).";
  static constexpr const char* example = R"({"basis": "linear", "neighbours": 0})";

  static void declare(alula::ParamSpec& p) {
    p.choice("basis", "linear|quadratic",
             "polynomial basis reproduced exactly: linear (order 1) or quadratic "
             "(order 2)")
        .defaults("linear");
    p.integer("neighbours",
              "k: the support radius is 1.5 times the distance to the k-th nearest "
              "support point; 0 = automatic (10 linear, 20 quadratic); "
              "otherwise at least the basis size (4 linear, 10 quadratic)")
        .defaults(0.0)
        .min(0.0);
    p.real("radius_factor", "-",
           "multiplier >= 1 on that radius (more neighbours, smoother, less local)")
        .defaults(1.0)
        .min(1.0);
  }

  MlsRbf(const alula::Params& p, const alula::Host& host) : host_(host) {
    opt_.order = p.choice("basis") == "quadratic" ? 2 : 1;
    opt_.neighbours = static_cast<std::size_t>(p.integer("neighbours"));
    opt_.radius_factor = p.real("radius_factor");
    const auto terms = static_cast<std::size_t>(alula::mls::basis_size(opt_.order));
    if (opt_.neighbours != 0 && opt_.neighbours < terms)
      throw alula::Error(
          "neighbours = " + std::to_string(opt_.neighbours) + " is below the " +
          std::to_string(terms) + " terms of the " + p.choice("basis") +
          " basis: every moment matrix would be singular (use 0 for "
          "the automatic " +
          std::to_string(alula::mls::effective_neighbours({opt_.order, 0, 1.0})) + ")");
  }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    built_ = false;
    op_.build(x_s, x_a, opt_);
    built_ = true;
    const auto& r = op_.report();
    if (r.fallbacks(opt_.order) != 0) host_.warn(r.summary(opt_.order, op_.n_target()));
  }

  int order() const { return opt_.order; }
  int built_order() const {
    if (!built_) return -1;
    // No aero point: nothing fell back, the declared order holds.
    return op_.n_target() == 0 ? opt_.order : op_.report().built_order;
  }

  std::size_t n_support() const { return op_.n_support(); }
  std::size_t n_target() const { return op_.n_target(); }

  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    op_.apply(x_s, x_a);
  }
  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    op_.apply_transpose(f_a, f_s);
  }

  void weights(const alula::JacobianWriter& jw) const {
    const auto& row = op_.row_offsets();
    const auto& col = op_.columns();
    const auto& w = op_.values();
    for (std::size_t p = 0; p < op_.n_target(); ++p)
      for (std::size_t e = row[p]; e < row[p + 1]; ++e)
        jw.add(static_cast<alula_index>(p), static_cast<alula_index>(col[e]), w[e]);
  }

 private:
  alula::Host host_;
  alula::mls::Options opt_;
  alula::mls::MlsOperator op_;
  bool built_ = false;
};

}  // namespace

ALULA_REGISTER_MAPPER(MlsRbf, "mls_rbf")
ALULA_PLUGIN("mls_rbf", "1.0.0")
