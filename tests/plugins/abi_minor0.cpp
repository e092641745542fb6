// Test plugin `test_abi_minor0`: a plugin built for ABI 1.0 under a later kernel. Its
// manifest declares minor 0 with minor 0's struct sizes, and its function table is
// 1.0's length followed in memory by poison bytes where 1.1 appended its hooks: a
// kernel that read a 1.0 table as a 1.1 one would call garbage. The type is a linear
// axial spring (tests/plugins/axial_spring.hpp).
#include <alula/sdk.hpp>

#include <cstddef>
#include <cstring>

#include "axial_spring.hpp"

#include "truncated_manifest.hpp"

namespace {

class Minor0Spring {
 public:
  static constexpr const char* doc = "Test: a linear axial spring in an ABI 1.0 plugin.";
  static constexpr const char* example =
      R"({"node1": "n0", "node2": "n1", "stiffness": 100, "length": 1})";
  static void declare(alula::ParamSpec& p) {
    p.node("node1", "first node");
    p.node("node2", "second node");
    p.real("stiffness", "N/m", "axial stiffness").positive();
    p.real("length", "m", "free length").positive();
  }
  Minor0Spring(const alula::Params& p, const alula::Host&)
      : n1_(p.node("node1")),
        n2_(p.node("node2")),
        k_(p.real("stiffness")),
        L0_(p.real("length")) {}
  alula::InstanceInfo info() const {
    alula::InstanceInfo i;
    i.nodes = {n1_, n2_};
    return i;
  }
  void residual(const alula::Eval& e, std::span<double> f) const {
    alula_test::add_spring_rows(f, alula_test::axial_spring(e, k_, L0_).F);
  }
  void jacobian(const alula::Eval& e, double alpha, double,
                const alula::JacobianWriter& jw) const {
    alula_test::add_spring_block(jw, alpha, alula_test::axial_spring(e, k_, L0_).K);
  }

 private:
  alula_index n1_, n2_;
  double k_, L0_;
};

}  // namespace

ALULA_REGISTER_CONTRIBUTION(Minor0Spring, "test_minor0_spring")

extern "C" __attribute__((visibility("default"))) const alula_manifest*
alula_plugin_manifest(void) {
  return alula_test::truncated_manifest(
      "test_abi_minor0", 0,
      static_cast<uint32_t>(offsetof(alula_type_vtable, aero_loads_rates)));
}
