// A run's state as bytes, for checkpoints: values and arrays copied bit for bit, in the order
// the owner writes them and reads them back. No format beyond that order: a state is read
// only by the build that wrote it (ResumableRun checks a fingerprint first). In memory only;
// the caller decides where the bytes go.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace clogmap::engine {

class StateWriter {
 public:
  template <typename T>
    requires std::is_trivially_copyable_v<T>
  void put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <typename T, typename A>
  void put(const std::vector<T, A>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if constexpr (std::is_same_v<T, bool>) {
      for (const bool b : v) put(static_cast<std::uint8_t>(b));
    } else {
      static_assert(std::is_trivially_copyable_v<T>);
      bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Throws std::runtime_error when the bytes end early; done() says whether all were read.
class StateReader {
 public:
  explicit StateReader(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
    requires std::is_trivially_copyable_v<T>
  void get(T& value) {
    std::memcpy(&value, take(sizeof(T)), sizeof(T));
  }
  template <typename T, typename A>
  void get(std::vector<T, A>& v) {
    const std::uint64_t n = count(std::is_same_v<T, bool> ? 1 : sizeof(T));
    if constexpr (std::is_same_v<T, bool>) {
      v.assign(n, false);
      for (std::uint64_t k = 0; k < n; ++k) v[k] = *take(1) != 0;
    } else {
      v.resize(n);
      if (n > 0) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    }
  }
  void get(std::string& s) {
    const std::uint64_t n = count(1);
    s.assign(take(n), n);
  }
  bool done() const { return offset_ == bytes_.size(); }

 private:
  // An element count, checked against the bytes left before anything is allocated.
  std::uint64_t count(std::size_t element_size) {
    std::uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - offset_) / element_size) throw std::runtime_error("run state: truncated");
    return n;
  }
  const char* take(std::size_t n) {
    if (n > bytes_.size() - offset_) throw std::runtime_error("run state: truncated");
    const char* at = bytes_.data() + offset_;
    offset_ += n;
    return at;
  }
  std::string_view bytes_;
  std::size_t offset_ = 0;
};

}  // namespace clogmap::engine
