// Small text helpers shared by the error messages of the config library.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace alula::config {

// 'text' in single quotes, cut (at a UTF-8 boundary, with "...") past max_bytes.
std::string quote(std::string_view text, std::size_t max_bytes = 80);

// Shortest decimal text that reads back as the same double ("inf", "-inf", "nan").
std::string format_number(double value);

// A short description of a JSON value for "got ..." in messages, e.g. "a string 'abc'",
// "an array of 2 elements", "null", "the number 3.5".
std::string describe(const nlohmann::json& value);

// JSON text of a value that never throws (invalid UTF-8 is replaced).
std::string dump_json(const nlohmann::json& value);

}  // namespace alula::config
