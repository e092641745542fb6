// A config document: its file name and parsed JSON, read from a file or from text.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace alula::config {

// Objects and arrays nested deeper than this are refused (bounds recursion later on).
inline constexpr int kMaxNesting = 256;

// A config file larger than this is refused; reading stops at the limit, so /dev/zero
// or a pipe cannot fill the memory. 64 MiB: the largest config in the repository is
// 13 KB, and large meshes come from mesh files (read by the mesh reader, not here).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{64} << 20;

struct Source {
  std::string file;     // as given to load_file / parse_text; used in every message
  nlohmann::json root;  // always an object
  std::vector<std::string> overrides;  // "pointer=value" texts applied, in order
};

// Reads and parses a file. A missing or unreadable file, or one larger than
// kMaxConfigBytes, is a ConfigError naming the file and the reason; malformed JSON
// reports line and column.
Source load_file(const std::string& path);

// Parses text; name stands for the file in messages. Malformed JSON or ill-formed UTF-8
// is a ConfigError "<name>:<line>:<column>: <reason>" (UTF-8: the first bad byte); a key
// repeated in one object, nesting deeper than kMaxNesting, or a root that is not an
// object are ConfigErrors at their pointer.
Source parse_text(std::string_view text, const std::string& name);

}  // namespace alula::config
