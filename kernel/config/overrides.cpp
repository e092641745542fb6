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

}  // namespace

void apply_override(Source& source, std::string_view override_text) {
  const std::string intro = "override " + quote(override_text) + ": ";
  const auto equal = override_text.find('=');
  if (equal == std::string_view::npos) {
    throw ConfigError(source.file, "",
                      intro + "expected '/json/pointer=value', found no '='");
  }
  const std::string_view pointer = override_text.substr(0, equal);
  const std::string_view value_text = override_text.substr(equal + 1);
  const std::vector<std::string> tokens = split_pointer(pointer, source.file, intro);

  json value = json::parse(value_text.begin(), value_text.end(), nullptr, false);
  if (value.is_discarded()) value = std::string(value_text);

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
