// nearest: a mapper giving each aerodynamic point the motion of its nearest support
// point (weight 1), order 0 (nearest_operator.hpp chooses; README.md). Its transpose
// hands each aerodynamic load to that support point whole.
#include <alula/sdk.hpp>
#include <cstdint>
#include <span>
#include <vector>

#include "nearest_operator.hpp"

namespace {

class Nearest {
 public:
  static constexpr const char* doc =
      "Mapper: each aerodynamic point follows its nearest support point (weight 1; "
      "ties keep the lowest index); reproduces constants (order 0).";
  static constexpr const char* example = R"({})";

  static void declare(alula::ParamSpec&) {}

  Nearest(const alula::Params&, const alula::Host&) {}

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    // A refused build leaves the mapper unbuilt, not stale.
    choice_.clear();
    ns_ = 0;
    built_ = false;
    choice_ = alula::nearest::nearest_support(x_s, x_a);
    ns_ = x_s.size() / 3;
    built_ = true;
  }

  static int order() { return 0; }
  int built_order() const { return built_ ? 0 : -1; }

  std::size_t n_support() const { return ns_; }
  std::size_t n_target() const { return choice_.size(); }

  void apply(std::span<const double> x_s, std::span<double> x_a) const {
    for (std::size_t p = 0; p < choice_.size(); ++p)
      for (std::size_t c = 0; c < 3; ++c) x_a[3 * p + c] = x_s[3 * choice_[p] + c];
  }

  void apply_transpose(std::span<const double> f_a, std::span<double> f_s) const {
    std::fill(f_s.begin(), f_s.end(), 0.0);
    for (std::size_t p = 0; p < choice_.size(); ++p)
      for (std::size_t c = 0; c < 3; ++c) f_s[3 * choice_[p] + c] += f_a[3 * p + c];
  }

  void weights(const alula::JacobianWriter& jw) const {
    for (std::size_t p = 0; p < choice_.size(); ++p)
      jw.add(static_cast<alula_index>(p), static_cast<alula_index>(choice_[p]), 1.0);
  }

 private:
  std::size_t ns_ = 0;
  bool built_ = false;
  std::vector<std::uint32_t> choice_;  // per aerodynamic point: its support point
};

}  // namespace

ALULA_REGISTER_MAPPER(Nearest, "nearest")
ALULA_PLUGIN("nearest", "1.0.0")
