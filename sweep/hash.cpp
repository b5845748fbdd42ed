#include "sweep/hash.hpp"

#include <array>

#include "engine/hash.hpp"

namespace clogmap::sweep {
namespace {

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

template <typename T>
std::string hex(T value, int digits) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out(static_cast<std::size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i, value >>= 4) out[static_cast<std::size_t>(i)] = kDigits[value & 0xF];
  return out;
}

template <typename T>
bool parse_hex(std::string_view text, std::size_t digits, T& value) {
  if (text.size() != digits) return false;
  T v = 0;
  for (char ch : text) {
    int d;
    if (ch >= '0' && ch <= '9')
      d = ch - '0';
    else if (ch >= 'a' && ch <= 'f')
      d = ch - 'a' + 10;
    else
      return false;  // upper case is never written, so it marks corruption
    v = static_cast<T>((v << 4) | static_cast<T>(d));
  }
  value = v;
  return true;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) { return engine::fnv1a64(bytes); }

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char ch : bytes) c = table[(c ^ ch) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::uint64_t splitmix64(std::uint64_t x) { return engine::splitmix64(x); }

std::string hex64(std::uint64_t value) { return hex(value, 16); }
std::string hex32(std::uint32_t value) { return hex(value, 8); }
bool parse_hex64(std::string_view text, std::uint64_t& value) { return parse_hex(text, 16, value); }
bool parse_hex32(std::string_view text, std::uint32_t& value) { return parse_hex(text, 8, value); }

}  // namespace clogmap::sweep
