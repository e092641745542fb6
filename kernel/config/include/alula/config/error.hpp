// The one exception class of the config library, and Where, the place in a config file
// (file name + JSON pointer) that every check reports against.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace alula::config {

// Every error of the config library. what() is one line:
//   "<file>:<json pointer>: <message>"   (the root pointer "" is shown as "/")
//   "<file>:<line>:<column>: <message>"  (a JSON syntax error)
// Line breaks and other control characters in any part are replaced by spaces.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string pointer, std::string message);
  ConfigError(std::string file, std::size_t line, std::size_t column,
              std::string message);

  const std::string& file() const noexcept { return file_; }
  const std::string& pointer() const noexcept { return pointer_; }  // "" for the root
  const std::string& message() const noexcept { return message_; }
  // 1-based position of a syntax error; 0 when the error is located by a pointer.
  std::size_t line() const noexcept { return line_; }
  std::size_t column() const noexcept { return column_; }

 private:
  std::string file_;
  std::string pointer_;
  std::string message_;
  std::size_t line_ = 0;
  std::size_t column_ = 0;
};

// Escapes one reference token for a JSON pointer ("~" -> "~0", "/" -> "~1").
std::string escape_pointer_token(std::string_view token);

// A place in a config: the file and the JSON pointer of a value in it.
struct Where {
  std::string file;
  std::string pointer;  // "" is the root

  Where child(std::string_view key) const;  // pointer + "/" + escaped key
  Where child(std::size_t index) const;     // pointer + "/" + index
  [[noreturn]] void fail(std::string message) const;
};

}  // namespace alula::config
