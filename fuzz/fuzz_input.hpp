// What the fuzz target does with one input, shared by fuzz/fuzz_config.cpp and the
// regression test that replays fuzz/regressions/ (tests/unit/test_fuzz_regressions.cpp).
//
// An input is split at NUL bytes (a config accepted by the kernel cannot hold one, and
// a command-line argument cannot either):
//
//   <config text> [NUL <override "/pointer=value">]... [NUL $MeshFormat ...]
//
// The first part is the config, each further part an override for `--set` (at most
// kMaxOverrides), and a part that starts with "$MeshFormat" the text of the Gmsh file
// "fuzz.msh" next to the config (so "file": "fuzz.msh" reads it). Then the input goes
// through what `alula validate` does (command_validate in kernel/src/run.cpp): parse,
// apply the overrides in order, load the plugins (the config's and the search path's),
// build and validate the model. An error the command reports (ConfigError, KernelError,
// any other std::exception) is an expected outcome; a crash, a hang, a sanitizer report,
// a memory blow-up or std::bad_alloc is a finding.
//
// Two things the harness leaves out (Outcome::skipped), both documented in
// docs/testing.md:
// - "plugins" entries that are paths ('/' or ".so"): a config may load native code
//   (the trust model), and a fuzzer loading arbitrary shared objects finds nothing
//   about the kernel; names are kept (they resolve on the search path).
// - models larger than kMaxFuzzNodes generated mesh nodes in all: the kernel accepts
//   meshes up to 1e7 nodes on purpose, and one of those costs seconds and gigabytes
//   to validate, which would drown the fuzzer's budget and its RSS limit. "divisions"
//   must then be plain numbers or names of plain-number constants.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "alula/config/error.hpp"
#include "alula/config/overrides.hpp"
#include "alula/config/source.hpp"
#include "alula/kernel/builder.hpp"
#include "alula/kernel/error.hpp"

namespace alula::fuzz {

inline constexpr std::size_t kMaxOverrides = 8;
inline constexpr double kMaxFuzzNodes = 1e4;

struct Input {
  std::string config;
  std::vector<std::string> overrides;
  std::optional<std::string> msh;
};

inline Input split_input(std::string_view data) {
  Input in;
  std::size_t start = 0;
  bool first = true;
  while (true) {
    const std::size_t nul = data.find('\0', start);
    const std::string_view part = data.substr(
        start, nul == std::string_view::npos ? std::string_view::npos : nul - start);
    if (first) {
      in.config = std::string(part);
      first = false;
    } else if (part.starts_with("$MeshFormat")) {
      in.msh = std::string(part);
    } else if (in.overrides.size() < kMaxOverrides) {
      in.overrides.emplace_back(part);
    }
    if (nul == std::string_view::npos) break;
    start = nul + 1;
  }
  return in;
}

enum class Outcome { valid, refused, skipped };

namespace detail {

// A plain number, or the name of a constant that is a plain number; nullopt otherwise.
inline std::optional<double> plain_number(const nlohmann::json& v,
                                          const nlohmann::json& root) {
  if (v.is_number()) return v.get<double>();
  if (!v.is_string()) return std::nullopt;
  const auto c = root.find("constants");
  if (c == root.end() || !c->is_object()) return std::nullopt;
  const auto k = c->find(v.get<std::string>());
  if (k == c->end() || !k->is_number()) return std::nullopt;
  return k->get<double>();
}

// False when the harness leaves the input out (see the header comment).
inline bool within_harness_limits(const nlohmann::json& root) {
  const auto p = root.find("plugins");
  if (p != root.end() && p->is_array()) {
    for (const auto& e : *p) {
      if (!e.is_string()) continue;
      const std::string& s = e.get_ref<const std::string&>();
      if (s.find('/') != std::string::npos || s.ends_with(".so")) return false;
    }
  }
  const auto m = root.find("meshes");
  if (m == root.end() || !m->is_object()) return true;
  double nodes = 0.0;
  for (const auto& mesh : *m) {
    if (!mesh.is_object()) continue;
    const auto d = mesh.find("divisions");
    if (d == mesh.end()) continue;
    if (d->is_array()) {
      double n = 1.0;
      for (const auto& x : *d) {
        const auto v = plain_number(x, root);
        if (!v) return false;
        n *= (*v > 0.0 ? *v : 0.0) + 1.0;
      }
      nodes += n;
    } else {
      const auto v = plain_number(*d, root);
      if (!v) return false;
      nodes += (*v > 0.0 ? *v : 0.0) + 1.0;
    }
    if (!(nodes <= kMaxFuzzNodes)) return false;
  }
  return true;
}

}  // namespace detail

// Runs one input as `alula validate` would, the config named dir/fuzz.json (dir holds
// fuzz.msh when the input has one; any earlier fuzz.msh is removed otherwise).
// std::bad_alloc is not caught: running out of memory on a bounded model is a finding.
// what, if given, receives the error's text (Outcome::refused), and kind its class:
// "ConfigError", "KernelError" or the mangled name of any other std::exception.
inline Outcome validate_input(const Input& in, const std::filesystem::path& dir,
                              std::string* what = nullptr, std::string* kind = nullptr) {
  const std::filesystem::path msh = dir / "fuzz.msh";
  if (in.msh) {
    std::ofstream(msh, std::ios::binary | std::ios::trunc) << *in.msh;
  } else {
    std::error_code ec;
    std::filesystem::remove(msh, ec);
  }
  try {
    config::Source src = config::parse_text(in.config, (dir / "fuzz.json").string());
    for (const auto& o : in.overrides) config::apply_override(src, o);
    if (!detail::within_harness_limits(src.root)) return Outcome::skipped;
    kernel::Loader loader;
    kernel::Registry registry;
    kernel::load_plugins(src, loader, registry);
    const kernel::BuiltModel b = kernel::build_model(src, registry);
    return Outcome::valid;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // ConfigError, KernelError and any other std::exception: what the command prints.
    if (what != nullptr) *what = e.what();
    if (kind != nullptr) {
      if (dynamic_cast<const config::ConfigError*>(&e) != nullptr)
        *kind = "ConfigError";
      else if (dynamic_cast<const kernel::KernelError*>(&e) != nullptr)
        *kind = "KernelError";
      else
        *kind = typeid(e).name();
    }
  }
  return Outcome::refused;
}

}  // namespace alula::fuzz
