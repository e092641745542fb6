// Test plugin `test_abi_minor1`: a mapper built for ABI 1.1 under a 1.2 kernel. Its
// manifest declares minor 1 with minor 1's struct sizes, and its function table is 1.1's
// length followed in memory by poison bytes where 1.2 appended mapper_order: a kernel
// that read a 1.1 table as a 1.2 one would call garbage. The type takes each aerodynamic
// point to its nearest support point (brute force; ties to 1e-9 keep the lowest index).
#include <alula/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include "truncated_manifest.hpp"

namespace {

class Minor1Nearest {
 public:
  static constexpr const char* doc = "Test: a nearest-point mapper in an ABI 1.1 plugin.";
  static constexpr const char* example = "{}";
  static void declare(alula::ParamSpec&) {}
  Minor1Nearest(const alula::Params&, const alula::Host&) {}
  // Declared for the SDK to detect; the truncated table below hides it from the kernel.
  static int order() { return 0; }

  void build(std::span<const double> x_s, std::span<const double> x_a) {
    ns_ = x_s.size() / 3;
    choice_.assign(x_a.size() / 3, 0);
    for (std::size_t p = 0; p < choice_.size(); ++p) {
      double best = HUGE_VAL;
      for (std::size_t j = 0; j < ns_; ++j) {
        double d = 0.0;
        for (std::size_t c = 0; c < 3; ++c)
          d += (x_a[3 * p + c] - x_s[3 * j + c]) * (x_a[3 * p + c] - x_s[3 * j + c]);
        if (d < best * (1.0 - 1e-9)) {
          best = d;
          choice_[p] = j;
        }
      }
    }
  }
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

 private:
  std::size_t ns_ = 0;
  std::vector<std::size_t> choice_;
};

}  // namespace

ALULA_REGISTER_MAPPER(Minor1Nearest, "test_minor1_nearest")

extern "C" __attribute__((visibility("default"))) const alula_manifest*
alula_plugin_manifest(void) {
  return alula_test::truncated_manifest(
      "test_abi_minor1", 1,
      static_cast<uint32_t>(offsetof(alula_type_vtable, mapper_order)));
}
