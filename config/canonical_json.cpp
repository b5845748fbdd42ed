// The canonical text of a JSON value, our own definition rather than a library's dump(), so
// task ids and spec hashes do not move when the JSON library does: keys in byte order, no
// spaces, integers in decimal, doubles in their shortest round-trip digits (std::to_chars)
// laid out as "1.0", "0.16", "0.0001", "1e-05", "1.5e+20" (the layout nlohmann::json 3.11
// writes, so ids computed before this definition existed stay the same).
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

#include "config/run_config_json.hpp"

namespace clogmap::config {
namespace {

void append_string(std::string& out, const std::string& text) {
  out += '"';
  for (const char ch : text) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(ch));
          out += escape;
        } else {
          out += ch;  // UTF-8 bytes pass through: a parsed document is valid UTF-8
        }
    }
  }
  out += '"';
}

// Decimal exponent as a sign and at least two digits ("e-05", "e+20", "e+308").
void append_exponent(std::string& out, int exponent) {
  out += exponent < 0 ? '-' : '+';
  const int magnitude = std::abs(exponent);
  if (magnitude < 10) out += '0';
  out += std::to_string(magnitude);
}

void append_double(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";  // JSON has no NaN or infinity
    return;
  }
  if (std::signbit(value)) {
    out += '-';
    value = -value;
  }
  if (value == 0) {
    out += "0.0";
    return;
  }
  // Shortest round-trip digits d.ddd and exponent from the scientific form.
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
  const std::string scientific(buffer, result.ptr);
  const std::size_t e = scientific.find('e');
  std::string digits(1, scientific[0]);
  if (e > 2) digits.append(scientific, 2, e - 2);
  const int k = static_cast<int>(digits.size());
  const int n = std::atoi(scientific.c_str() + e + 1) + 1;  // value = 0.digits x 10^n
  constexpr int kMinExponent = -4, kMaxExponent = 15;
  // Appended piece by piece: operator+ chains of substrings trip a GCC 12 -Wrestrict false positive.
  if (k <= n && n <= kMaxExponent) {  // 1234.0
    out += digits;
    out.append(static_cast<std::size_t>(n - k), '0');
    out += ".0";
  } else if (0 < n && n <= kMaxExponent) {  // 12.34
    out.append(digits, 0, static_cast<std::size_t>(n));
    out += '.';
    out.append(digits, static_cast<std::size_t>(n));
  } else if (kMinExponent < n && n <= 0) {  // 0.001234
    out += "0.";
    out.append(static_cast<std::size_t>(-n), '0');
    out += digits;
  } else {  // 1.234e-05
    out += digits[0];
    if (k > 1) {
      out += '.';
      out.append(digits, 1);
    }
    out += 'e';
    append_exponent(out, n - 1);
  }
}

void append(std::string& out, const json& value) {
  switch (value.type()) {
    case json::value_t::object: {
      out += '{';
      bool first = true;
      for (auto it = value.begin(); it != value.end(); ++it) {  // std::map: keys in byte order
        if (!first) out += ',';
        first = false;
        append_string(out, it.key());
        out += ':';
        append(out, it.value());
      }
      out += '}';
      return;
    }
    case json::value_t::array: {
      out += '[';
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (i > 0) out += ',';
        append(out, value[i]);
      }
      out += ']';
      return;
    }
    case json::value_t::string: append_string(out, value.get_ref<const std::string&>()); return;
    case json::value_t::boolean: out += value.get<bool>() ? "true" : "false"; return;
    case json::value_t::number_integer: out += std::to_string(value.get<std::int64_t>()); return;
    case json::value_t::number_unsigned: out += std::to_string(value.get<std::uint64_t>()); return;
    case json::value_t::number_float: append_double(out, value.get<double>()); return;
    default: out += "null"; return;  // null, and the binary/discarded kinds a config never holds
  }
}

}  // namespace

std::string canonical_dump(const json& value) {
  std::string out;
  append(out, value);
  return out;
}

}  // namespace clogmap::config
