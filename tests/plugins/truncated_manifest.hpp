// The manifest of a plugin built for an older ABI minor under this SDK: it declares
// `minor` with that minor's function-table size, and its table is that many bytes of the
// real one followed in memory by poison (0xAB) where the later minors appended hooks, so
// a kernel that read it as this minor's table would call garbage (test_abi_minors.cpp).
#pragma once

#include <alula/sdk.hpp>

#include <cstring>

namespace alula_test {

inline const alula_manifest* truncated_manifest(const char* plugin, uint32_t minor,
                                                uint32_t vtable_size) {
  static unsigned char table[sizeof(alula_type_vtable) + 64];
  static alula_type_decl decl{};
  static const alula_manifest m = [&] {
    alula_manifest x = *alula::detail::make_manifest(plugin, "1.0.0");
    x.abi_minor = minor;
    x.sizes.vtable = vtable_size;
    decl = x.types[0];
    std::memset(table, 0xAB, sizeof table);
    std::memcpy(table, decl.vtable, x.sizes.vtable);
    decl.vtable = reinterpret_cast<const alula_type_vtable*>(table);
    x.types = &decl;
    return x;
  }();
  return &m;
}

}  // namespace alula_test
