#pragma once
/// \file FNV-1a 64-bit hashing, for provenance (input hashes) and determinism checks (state hashes).
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace fuselab {

class Hasher {
 public:
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ull;
    }
  }
  void add(std::string_view s) { add(s.data(), s.size()); }
  void add_u64(std::uint64_t v) { add(&v, sizeof v); }
  void add_double(double v) {
    if (v == 0.0) v = 0.0;
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    add_u64(bits);
  }
  std::uint64_t value() const { return h_; }
  /// 16 lowercase hex digits.
  std::string hex() const {
    static const char* d = "0123456789abcdef";
    std::string s(16, '0');
    for (int i = 0; i < 16; ++i) s[15 - i] = d[(h_ >> (4 * i)) & 0xF];
    return s;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace fuselab
