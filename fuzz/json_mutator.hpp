// A structure-aware mutation for fuzz_config: most byte mutations of a config break its
// JSON syntax (a corpus replay of 7000 inputs: all but 70 ended in a parse error), so
// half of the mutations parse the config part of the input and change the document
// instead: a value replaced (by a boundary number, another value or key of the same
// document, an empty container), a member or element removed or duplicated, a key
// renamed, or an override "/pointer=value" added for a value of the document. The
// other half are libFuzzer's own. Deterministic for a given seed (CI: -seed=1).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alula/config/error.hpp"
#include "fuzz_input.hpp"

namespace alula::fuzz {

namespace mutation_detail {

using json = nlohmann::json;

struct Node {
  json* value;
  json* parent;  // nullptr for the root
  std::string pointer;
  std::string key;      // in an object parent
  std::size_t index{};  // in an array parent
};

inline void collect(json& v, json* parent, const std::string& pointer,
                    const std::string& key, std::size_t index, std::vector<Node>& out,
                    int depth = 0) {
  out.push_back({&v, parent, pointer, key, index});
  if (depth > 64) return;
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      collect(it.value(), &v, pointer + "/" + config::escape_pointer_token(it.key()),
              it.key(), 0, out, depth + 1);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i)
      collect(v[i], &v, pointer + "/" + std::to_string(i), "", i, out, depth + 1);
  }
}

inline json boundary_number(std::minstd_rand& rng, const json& old) {
  const double x = old.is_number() ? old.get<double>() : 1.0;
  switch (rng() % 12) {
    case 0:
      return 0;
    case 1:
      return -1;
    case 2:
      return 1e308;
    case 3:
      return -1e308;
    case 4:
      return 1e-300;
    case 5:
      return std::numeric_limits<std::int64_t>::max();
    case 6:
      return 4294967296.0;
    case 7:
      return x * 1000;
    case 8:
      return -x;
    case 9:
      return x + 1;
    case 10:
      return 0.5;
    default:
      return 2147483647;
  }
}

}  // namespace mutation_detail

// Mutates data[0, size) in place (capacity max_size); returns the new size, or 0 when
// the input's config does not parse (the caller then uses libFuzzer's mutation).
inline std::size_t mutate_structure(std::uint8_t* data, std::size_t size,
                                    std::size_t max_size, unsigned seed) {
  using namespace mutation_detail;
  std::minstd_rand rng(seed);
  Input in = split_input(std::string_view(reinterpret_cast<const char*>(data), size));
  // nlohmann's dump recurses: leave deep documents to the byte mutations.
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < in.config.size(); ++i) {
    const char c = in.config[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > 200) return 0;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  json doc;
  try {
    doc = json::parse(in.config);
  } catch (const std::exception&) {
    return 0;
  }
  std::vector<Node> nodes;
  collect(doc, nullptr, "", "", 0, nodes);
  if (nodes.empty()) return 0;
  const Node& n = nodes[rng() % nodes.size()];
  const Node& other = nodes[rng() % nodes.size()];
  std::vector<std::string> keys;
  for (const auto& m : nodes)
    if (m.parent != nullptr && m.parent->is_object()) keys.push_back(m.key);
  try {
    switch (rng() % 9) {
      case 0:  // a boundary number
        *n.value = boundary_number(rng, *n.value);
        break;
      case 1:  // another value of the document (a copy: other may contain n)
        if (other.value != n.value) *n.value = json(*other.value);
        break;
      case 2:  // a key of the document as a string value (labels, types, names)
        if (!keys.empty()) *n.value = keys[rng() % keys.size()];
        break;
      case 3: {  // empty container, null, bool
        const json choices[] = {json::object(), json::array(), nullptr, true, ""};
        *n.value = choices[rng() % 5];
        break;
      }
      case 4:  // remove
        if (n.parent != nullptr && n.parent->is_object())
          n.parent->erase(n.key);
        else if (n.parent != nullptr)
          n.parent->erase(n.index);
        break;
      case 5:  // duplicate an array element
        if (n.parent != nullptr && n.parent->is_array())
          n.parent->push_back(json(*n.value));
        break;
      case 6:  // rename a member to another key of the document
        if (n.parent != nullptr && n.parent->is_object() && !keys.empty()) {
          json moved = *n.value;
          n.parent->erase(n.key);
          (*n.parent)[keys[rng() % keys.size()]] = std::move(moved);
        }
        break;
      default: {  // an override of a value of the document, with another's value
        if (in.overrides.size() < kMaxOverrides) {
          const std::string pointer = n.pointer.empty() ? "/title" : n.pointer;
          const json value = (rng() % 2) ? boundary_number(rng, *n.value) : *other.value;
          in.overrides.push_back(pointer + "=" + value.dump());
        }
        break;
      }
    }
  } catch (const std::exception&) {
    return 0;
  }
  std::string out;
  try {
    out = doc.dump(rng() % 2 ? -1 : 1);
  } catch (const std::exception&) {  // invalid UTF-8 in a string
    return 0;
  }
  for (const auto& o : in.overrides) out += std::string(1, '\0') + o;
  if (in.msh) out += std::string(1, '\0') + *in.msh;
  if (out.size() > max_size) return 0;
  std::copy(out.begin(), out.end(), data);
  return out.size();
}

}  // namespace alula::fuzz
