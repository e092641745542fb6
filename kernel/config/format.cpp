#include "alula/config/format.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace alula::config {

std::string quote(std::string_view text, std::size_t max_bytes) {
  std::size_t cut = text.size();
  if (cut > max_bytes) {
    cut = max_bytes;
    // Do not cut a UTF-8 sequence: back up over continuation bytes (10xxxxxx).
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;
  }
  std::string out;
  out.reserve(cut + 5);
  out += '\'';
  out.append(text.data(), cut);
  if (cut < text.size()) out += "...";
  out += '\'';
  return out;
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string dump_json(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string describe(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "the number " + dump_json(value);
    case nlohmann::json::value_t::string:
      return "a string " + quote(value.get_ref<const std::string&>());
    case nlohmann::json::value_t::array:
      return value.empty() ? std::string("an empty array")
                           : "an array of " + std::to_string(value.size()) +
                                 (value.size() == 1 ? " element" : " elements");
    case nlohmann::json::value_t::object:
      return value.empty() ? std::string("an empty object") : std::string("an object");
    case nlohmann::json::value_t::binary:
      return "binary data";
    case nlohmann::json::value_t::discarded:
      break;
  }
  return "an invalid value";
}

}  // namespace alula::config
