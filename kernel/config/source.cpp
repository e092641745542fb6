#include "alula/config/source.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <set>
#include <system_error>

#include "alula/config/error.hpp"
#include "alula/config/format.hpp"

namespace alula::config {
namespace {

using json = nlohmann::json;

// Line and column (1-based, column in bytes) of the byte at 1-based offset `byte`.
void line_column(std::string_view text, std::size_t byte, std::size_t& line,
                 std::size_t& column) {
  const std::size_t index = byte == 0 ? 0 : std::min(byte - 1, text.size());
  line = 1;
  std::size_t line_start = 0;
  for (std::size_t k = 0; k < index; ++k) {
    if (text[k] == '\n') {
      ++line;
      line_start = k + 1;
    }
  }
  column = index - line_start + 1;
}

// Tracks the JSON pointer of the value being parsed, to refuse repeated keys and deep
// nesting while nlohmann parses (it keeps the last of repeated keys silently).
class Tracker {
 public:
  explicit Tracker(const std::string& file) : file_(file) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        if (depth >= kMaxNesting) {
          throw ConfigError(file_, pointer(),
                            "objects and arrays are nested deeper than " +
                                std::to_string(kMaxNesting) + " levels");
        }
        frames_.push_back(Frame{event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        const std::string& key = parsed.get_ref<const std::string&>();
        top.key = key;
        if (!top.keys.insert(key).second) {
          throw ConfigError(file_, pointer(),
                            "key " + quote(key) + " appears twice in the same object");
        }
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        element_done();
        break;
      case json::parse_event_t::value:
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };

  void element_done() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }

  std::string pointer() const {
    std::string out;
    for (const Frame& f : frames_) {
      out += '/';
      out += f.object ? escape_pointer_token(f.key) : std::to_string(f.index);
    }
    return out;
  }

  const std::string& file_;
  std::vector<Frame> frames_;
};

// nlohmann refuses ill-formed UTF-8 inside strings only, with a message that quotes
// the raw bytes, and elsewhere as an "invalid literal"; every later dump of such a
// string would throw (type_error.316). One check up front names the first bad byte.
void refuse_invalid_utf8(std::string_view text, const std::string& name) {
  const std::size_t bad = first_invalid_utf8(text);
  if (bad == std::string_view::npos) return;
  std::size_t line = 0;
  std::size_t column = 0;
  line_column(text, bad + 1, line, column);
  throw ConfigError(
      name, line, column,
      "invalid UTF-8: byte " + hex_byte(static_cast<unsigned char>(text[bad])) +
          " at byte offset " + std::to_string(bad) + " (a config must be UTF-8 text)");
}

}  // namespace

Source parse_text(std::string_view text, const std::string& name) {
  refuse_invalid_utf8(text, name);
  Source source;
  source.file = name;
  Tracker tracker(name);
  try {
    source.root =
        json::parse(text.begin(), text.end(),
                    [&tracker](int depth, json::parse_event_t event, json& parsed) {
                      return tracker(depth, event, parsed);
                    });
  } catch (const json::parse_error& e) {
    std::size_t line = 0;
    std::size_t column = 0;
    line_column(text, e.byte, line, column);
    throw ConfigError(name, line, column, json_error_reason(e.what()));
  } catch (const json::exception& e) {
    throw ConfigError(name, "", json_error_reason(e.what()));
  }
  if (!source.root.is_object()) {
    throw ConfigError(name, "",
                      "expected a JSON object at the root, got " + describe(source.root));
  }
  return source;
}

Source load_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path, "", "cannot read the file: it is a directory");
  }
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) {
    const int error = errno;
    throw ConfigError(path, "",
                      std::string("cannot open the file: ") +
                          (error != 0 ? std::strerror(error) : "unknown error"));
  }
  // Read in chunks up to the cap: a special file (/dev/zero, a pipe) has no size to ask
  // for, and a huge file must be refused before it fills the memory.
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    if (text.size() + n > kMaxConfigBytes) {
      throw ConfigError(path, "",
                        "cannot read the file: it is larger than " +
                            std::to_string(kMaxConfigBytes >> 20) +
                            " MiB, the limit for a config file");
    }
    text.append(buffer, n);
    if (n < sizeof buffer) {
      if (std::ferror(file.get()) != 0) {
        const int error = errno;
        throw ConfigError(path, "",
                          std::string("cannot read the file: ") +
                              (error != 0 ? std::strerror(error) : "read error"));
      }
      break;
    }
  }
  return parse_text(text, path);
}

}  // namespace alula::config
