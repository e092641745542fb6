#include "alula/config/error.hpp"

namespace alula::config {
namespace {

// One line: every control character (line breaks, tabs, ...) becomes a space.
std::string one_line(std::string text) {
  for (char& c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  return text;
}

std::string pointer_text(const std::string& pointer) {
  return pointer.empty() ? std::string("/") : pointer;
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string pointer, std::string message)
    : std::runtime_error(one_line(file) + ":" + one_line(pointer_text(pointer)) + ": " +
                         one_line(message)),
      file_(std::move(file)),
      pointer_(std::move(pointer)),
      message_(std::move(message)) {}

ConfigError::ConfigError(std::string file, std::size_t line, std::size_t column,
                         std::string message)
    : std::runtime_error(one_line(file) + ":" + std::to_string(line) + ":" +
                         std::to_string(column) + ": " + one_line(message)),
      file_(std::move(file)),
      message_(std::move(message)),
      line_(line),
      column_(column) {}

std::string escape_pointer_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

Where Where::child(std::string_view key) const {
  return Where{file, pointer + "/" + escape_pointer_token(key)};
}

Where Where::child(std::size_t index) const {
  return Where{file, pointer + "/" + std::to_string(index)};
}

void Where::fail(std::string message) const {
  throw ConfigError(file, pointer, std::move(message));
}

}  // namespace alula::config
