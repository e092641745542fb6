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

// Six significant digits, the shortest form (printf %.6g): "1e-22", "0.5", "2.12346".
// For times, load factors and steps in messages, where std::to_string's six decimals
// print 1e-22 as 0.000000.
std::string short_number(double value);

// A short description of a JSON value for "got ..." in messages, e.g. "a string 'abc'",
// "an array of 2 elements", "null", "the number 3.5".
std::string describe(const nlohmann::json& value);

// JSON text of a value that never throws (invalid UTF-8 is replaced).
std::string dump_json(const nlohmann::json& value);

// The 0-based offset of the first byte of text that does not start (or continue) a
// well-formed UTF-8 sequence (RFC 3629: no overlong forms, surrogates or code points
// past U+10FFFF, the same bytes nlohmann's parser refuses in strings); npos if every
// byte is valid.
std::size_t first_invalid_utf8(std::string_view text);

// text with each byte of an ill-formed UTF-8 sequence replaced by '?', so that a
// message quoting hostile input stays valid UTF-8 (it may end up in summary.json).
std::string replace_invalid_utf8(std::string_view text);

// "0xFF": one byte in hex, for messages about bytes.
std::string hex_byte(unsigned char byte);

// nlohmann's exception text without "[json.exception.<kind>.N] " and without its
// "parse error at line L, column C: " (callers report the position themselves).
std::string json_error_reason(const std::string& what);

}  // namespace alula::config
