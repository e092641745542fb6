// Command-line overrides "/json/pointer=value" applied to a loaded config.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "alula/config/source.hpp"

namespace alula::config {

// Applies one override "pointer=value" (split at the first '='; a pointer holding '='
// cannot be overridden). The value is JSON if it parses as JSON, otherwise the text
// itself as a string (so /solver/method=newton needs no quotes); a value starting with
// '{', '[' or '"' is meant as JSON, and one that does not parse is a ConfigError with
// the parse error. Ill-formed UTF-8 anywhere in the text, and nesting that would take
// the config past kMaxNesting levels (the pointer's containers plus the value's), are
// ConfigErrors too. Missing object members
// on the way are created (as objects); in an array a token is an index <= size (== size
// appends) or "-" (appends). Descending into a number, string, bool or null already in
// the config, a malformed pointer, an index past the end or a leading zero are
// ConfigErrors naming the override text. On success the text is appended to
// source.overrides; on failure source is unchanged.
void apply_override(Source& source, std::string_view override_text);

// apply_override for each text, in order.
void apply_overrides(Source& source, const std::vector<std::string>& override_texts);

}  // namespace alula::config
