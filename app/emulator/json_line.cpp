#include "emulator/json_line.h"

#include <array>
#include <charconv>
#include <cmath>

namespace ps::emu {

std::string jsonString(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char c : text) {
    const auto code = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (code < 0x20) {
      out += "\\u00";
      out += kHex[code >> 4];
      out += kHex[code & 0xFU];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string jsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (ec != std::errc{}) return "null";
  return std::string(buffer.data(), end);
}

std::string pathsLine(std::string_view drivePath, std::string_view encoderPath) {
  return "{\"drive\": " + jsonString(drivePath) + ", \"encoder\": " + jsonString(encoderPath) + "}";
}

std::string okLine(std::optional<std::string_view> fault) {
  return "{\"ok\": true, \"fault\": " + (fault ? jsonString(*fault) : std::string("null")) + "}";
}

std::string errorLine(std::string_view error) {
  return "{\"ok\": false, \"error\": " + jsonString(error) + "}";
}

}  // namespace ps::emu
