// Hostile test plugin: its entry point alula_plugin_manifest is a data symbol, not a
// function. dlsym finds it, and calling it jumps into non-executable data: SIGSEGV in
// the loader. `alula run`, `validate` and `plugins` must name this file as they die
// (test_cli_hostile). Built into a directory of its own, off every search path the
// other tests use.
extern "C" __attribute__((visibility("default")))
const unsigned char alula_plugin_manifest[64] = {0};
