#include "alula/config/overrides.hpp"

#include <charconv>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"

namespace alula::config {
namespace {

using json = nlohmann::json;

// Splits a JSON pointer (RFC 6901) into unescaped reference tokens.
std::vector<std::string> split_pointer(std::string_view pointer, const std::string& file,
                                       const std::string& intro) {
  std::vector<std::string> tokens;
  if (pointer.empty()) {
    throw ConfigError(file, "",
                      intro + "needs a JSON pointer before '=', e.g. /solver/tol=1e-8");
  }
  if (pointer.front() != '/') {
    throw ConfigError(
        file, "", intro + "the JSON pointer must start with '/', got " + quote(pointer));
  }
  std::string prefix;
  std::size_t k = 1;
  for (;;) {
    std::string token;
    while (k < pointer.size() && pointer[k] != '/') {
      if (pointer[k] == '~') {
        const char next = k + 1 < pointer.size() ? pointer[k + 1] : '\0';
        if (next != '0' && next != '1') {
          throw ConfigError(file, prefix,
                            intro +
                                "bad JSON pointer: '~' must be followed by 0 (for '~') "
                                "or 1 (for '/')");
        }
        token += next == '0' ? '~' : '/';
        k += 2;
      } else {
        token += pointer[k++];
      }
    }
    prefix += '/';
    prefix += escape_pointer_token(token);
    tokens.push_back(std::move(token));
    if (k >= pointer.size()) break;
    ++k;  // the '/'
  }
  return tokens;
}

// A value text that starts like JSON structure or a JSON string is meant as JSON: if it
// does not parse, the parse error is the message (as a string fallback it would only
// meet "expected an object, got a string" later). Anything else that does not parse is
// the text itself (/analysis/type=check needs no quotes).
bool looks_like_json(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\n\r");
  return first != std::string_view::npos &&
         (text[first] == '{' || text[first] == '[' || text[first] == '"');
}

// The override's value as JSON, refusing nesting the config file would refuse: the
// value lands `levels` containers deep (the root and each object or array the pointer
// passes through), and the whole config keeps within kMaxNesting levels, so that every
// later recursion over it (the summary's dump, validation) stays bounded.
json parse_value(std::string_view value_text, std::size_t levels, const std::string& file,
                 const std::string& where, const std::string& intro) {
  const auto too_deep = [&] {
    return ConfigError(file, where,
                       intro + "objects and arrays are nested deeper than " +
                           std::to_string(kMaxNesting) +
                           " levels, the limit of config files (the pointer's path "
                           "counts for " +
                           std::to_string(levels) +
                           (levels == 1 ? " level)" : " levels)"));
  };
  if (levels > static_cast<std::size_t>(kMaxNesting)) throw too_deep();
  const auto depth_check = [&](int depth, json::parse_event_t event, json&) {
    const bool opens = event == json::parse_event_t::object_start ||
                       event == json::parse_event_t::array_start;
    if (opens &&
        levels + static_cast<std::size_t>(depth) >= static_cast<std::size_t>(kMaxNesting))
      throw too_deep();
    return true;
  };
  try {
    return json::parse(value_text.begin(), value_text.end(), depth_check);
  } catch (const json::parse_error& e) {
    if (!looks_like_json(value_text)) return json(std::string(value_text));
    throw ConfigError(file, where,
                      intro + "the value is not valid JSON (at byte " +
                          std::to_string(e.byte) +
                          " of the value): " + json_error_reason(e.what()));
  }
}

std::string pointer_of(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) out += "/" + escape_pointer_token(t);
  return out;
}

}  // namespace

void apply_override(Source& source, std::string_view override_text) {
  // Invalid UTF-8 would reach the summary and every message; quote it replaced.
  const std::size_t bad = first_invalid_utf8(override_text);
  const std::string intro =
      "override " +
      quote(bad == std::string_view::npos ? std::string(override_text)
                                          : replace_invalid_utf8(override_text)) +
      ": ";
  if (bad != std::string_view::npos) {
    throw ConfigError(source.file, "",
                      intro + "invalid UTF-8: byte " +
                          hex_byte(static_cast<unsigned char>(override_text[bad])) +
                          " at byte offset " + std::to_string(bad) +
                          " of the override (values must be UTF-8 text)");
  }
  const auto equal = override_text.find('=');
  if (equal == std::string_view::npos) {
    throw ConfigError(source.file, "",
                      intro + "expected '/json/pointer=value', found no '='");
  }
  const std::string_view pointer = override_text.substr(0, equal);
  const std::string_view value_text = override_text.substr(equal + 1);
  const std::vector<std::string> tokens = split_pointer(pointer, source.file, intro);

  json value =
      parse_value(value_text, tokens.size(), source.file, pointer_of(tokens), intro);

  // Work on a copy so that a failed override leaves the source as it was.
  json root = source.root;
  json* node = &root;
  std::string where;
  for (const std::string& token : tokens) {
    if (node->is_null()) *node = json::object();  // created on the way
    if (node->is_object()) {
      node = &(*node)[token];
    } else if (node->is_array()) {
      std::size_t index = 0;
      if (token == "-") {
        index = node->size();
      } else {
        const char* first = token.data();
        const char* last = token.data() + token.size();
        const auto [end, error] = std::from_chars(first, last, index);
        if (token.empty() || error != std::errc() || end != last ||
            (token.size() > 1 && token.front() == '0')) {
          throw ConfigError(source.file, where,
                            intro + "expected an array index or '-' after " +
                                (where.empty() ? std::string("/") : where) + ", got " +
                                quote(token));
        }
        if (index > node->size()) {
          throw ConfigError(source.file, where,
                            intro + "index " + token +
                                " is past the end of an array of " +
                                std::to_string(node->size()) + " elements (use '-' or " +
                                std::to_string(node->size()) + " to append)");
        }
      }
      if (index == node->size()) node->push_back(json());
      node = &(*node)[index];
    } else {
      throw ConfigError(
          source.file, where,
          intro + "cannot descend into " + describe(*node) + " with " + quote(token));
    }
    where += '/';
    where += escape_pointer_token(token);
  }
  *node = std::move(value);
  source.root = std::move(root);
  source.overrides.emplace_back(override_text);
}

void apply_overrides(Source& source, const std::vector<std::string>& override_texts) {
  for (const std::string& text : override_texts) apply_override(source, text);
}

}  // namespace alula::config
