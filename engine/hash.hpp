// FNV-1a 64 and SplitMix64 with fixed, platform-independent definitions: the one copy of each,
// for the run's generator (rng.hpp), state fingerprints (tests, bench/support.hpp) and the
// sweep's task ids and seeds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace clogmap::engine {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 0xcbf29ce484222325ull;

// FNV-1a 64 over `bytes` bytes from `data`, continuing from `h` (the offset basis to start).
inline std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t h = kFnv1aOffsetBasis) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 0x100000001b3ull;
  return h;
}
inline std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = kFnv1aOffsetBasis) noexcept {
  return fnv1a64(text.data(), text.size(), h);
}

inline constexpr std::uint64_t kSplitmix64Increment = 0x9e3779b97f4a7c15ull;

// SplitMix64's output from state x: its step (x + the increment), then its mix.
inline std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += kSplitmix64Increment;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace clogmap::engine
