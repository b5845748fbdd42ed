// Checksums and ids with fixed, platform-independent definitions: FNV-1a 64 for task and spec
// ids, CRC-32 (IEEE, as zlib) for journal records, SplitMix64 for seed derivation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace clogmap::sweep {

std::uint64_t fnv1a64(std::string_view bytes);
std::uint32_t crc32(std::string_view bytes);
// One SplitMix64 step from state x (the engine's generator seeds itself with the same function).
std::uint64_t splitmix64(std::uint64_t x);

// Fixed-width lower-case hex (16 digits for 64 bits, 8 for 32 bits).
std::string hex64(std::uint64_t value);
std::string hex32(std::uint32_t value);
// Parses exactly 16 (or 8) hex digits; false on anything else.
bool parse_hex64(std::string_view text, std::uint64_t& value);
bool parse_hex32(std::string_view text, std::uint32_t& value);

}  // namespace clogmap::sweep
