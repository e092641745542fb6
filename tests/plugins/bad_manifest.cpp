// Test plugin: a hand-made manifest that this kernel must refuse. Built twice:
//   BAD_MAJOR  declares ABI major ALULA_ABI_MAJOR + 1
//   BAD_SIZES  declares this ABI but a wrong size for alula_eval
//   BAD_REAL   declares 4-byte reals
#include <alula/abi.h>

extern "C" __attribute__((visibility("default"))) const alula_manifest*
alula_plugin_manifest(void) {
  static alula_manifest m = [] {
    alula_manifest x{};
    x.abi_major = ALULA_ABI_MAJOR;
    x.abi_minor = ALULA_ABI_MINOR;
    x.sizes = ALULA_STRUCT_SIZES_INIT;
    x.sizeof_real = sizeof(alula_real);
    x.sizeof_index = sizeof(alula_index);
#if defined(BAD_MAJOR)
    x.abi_major = ALULA_ABI_MAJOR + 1;
#elif defined(BAD_SIZES)
    x.sizes.eval += 8;
#elif defined(BAD_REAL)
    x.sizeof_real = 4;
#endif
    x.sdk_version = "0.0.0";
    x.toolchain = "compiler=other-1.0";
    x.plugin_name = "bad_manifest";
    x.plugin_version = "0";
    x.n_types = 0;
    x.types = nullptr;
    return x;
  }();
  return &m;
}
