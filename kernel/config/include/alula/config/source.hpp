// A config document: its file name and parsed JSON, read from a file or from text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace alula::config {

// Objects and arrays nested deeper than this are refused (bounds recursion later on).
inline constexpr int kMaxNesting = 256;

struct Source {
  std::string file;     // as given to load_file / parse_text; used in every message
  nlohmann::json root;  // always an object
  std::vector<std::string> overrides;  // "pointer=value" texts applied, in order
};

// Reads and parses a file. A missing or unreadable file is a ConfigError naming the file
// and the OS reason; malformed JSON reports line and column.
Source load_file(const std::string& path);

// Parses text; name stands for the file in messages. Malformed JSON is a ConfigError
// "<name>:<line>:<column>: <reason>"; a key repeated in one object, nesting deeper than
// kMaxNesting, or a root that is not an object are ConfigErrors at their pointer.
Source parse_text(std::string_view text, const std::string& name);

}  // namespace alula::config
