// XXH64 (xxHash, 64 bits, seed 0), fed in pieces: the checksum of the
// binary model file and of the JSON model file from version 6
// (docs/formats.md). Private: not installed.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace precon::detail {

// The same value for the same bytes however they are cut into pieces: the
// JSON model file's checksum is over text that is never held whole. It
// reads 32 bytes a round in four independent lanes, so it runs at memory
// speed, where FNV-1a waits on a multiplication per byte.
class Xxh64 {
 public:
  Xxh64& operator+=(std::string_view bytes) {
    total_ += bytes.size();
    if (buffered_ + bytes.size() < kStripe) {
      std::memcpy(buffer_ + buffered_, bytes.data(), bytes.size());
      buffered_ += bytes.size();
      return *this;
    }
    const char* p = bytes.data();
    const char* const end = p + bytes.size();
    if (buffered_ > 0) {
      const std::size_t fill = kStripe - buffered_;
      std::memcpy(buffer_ + buffered_, p, fill);
      stripe(buffer_);
      p += fill;
      buffered_ = 0;
    }
    for (; end - p >= static_cast<std::ptrdiff_t>(kStripe); p += kStripe) stripe(p);
    buffered_ = static_cast<std::size_t>(end - p);
    std::memcpy(buffer_, p, buffered_);
    return *this;
  }
  Xxh64& operator+=(char c) {
    if (buffered_ + 1 < kStripe) {
      buffer_[buffered_++] = c;
      ++total_;
      return *this;
    }
    return *this += std::string_view(&c, 1);
  }

  [[nodiscard]] std::uint64_t value() const {
    std::uint64_t h = 0;
    if (total_ >= kStripe) {
      h = std::rotl(v1_, 1) + std::rotl(v2_, 7) + std::rotl(v3_, 12) + std::rotl(v4_, 18);
      for (std::uint64_t v : {v1_, v2_, v3_, v4_}) h = (h ^ round(0, v)) * kP1 + kP4;
    } else {
      h = kP5;
    }
    h += total_;
    const char* p = buffer_;
    const char* const end = buffer_ + buffered_;
    for (; end - p >= 8; p += 8) h = std::rotl(h ^ round(0, word(p)), 27) * kP1 + kP4;
    if (end - p >= 4) {
      h = std::rotl(h ^ (little_endian(p, 4) * kP1), 23) * kP2 + kP3;
      p += 4;
    }
    for (; p < end; ++p)
      h = std::rotl(h ^ (std::uint64_t{static_cast<unsigned char>(*p)} * kP5), 11) * kP1;
    h ^= h >> 33;
    h *= kP2;
    h ^= h >> 29;
    h *= kP3;
    h ^= h >> 32;
    return h;
  }

  // "xxh64:" and 16 hex digits: the JSON model file's "checksum".
  [[nodiscard]] std::string hex() const {
    static const char* kHex = "0123456789abcdef";
    const std::uint64_t h = value();
    std::string out = "xxh64:";
    for (int shift = 60; shift >= 0; shift -= 4) out += kHex[(h >> shift) & 0xF];
    return out;
  }

 private:
  static constexpr std::size_t kStripe = 32;
  static constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ULL;
  static constexpr std::uint64_t kP2 = 0xC2B2AE3D27D4EB4FULL;
  static constexpr std::uint64_t kP3 = 0x165667B19E3779F9ULL;
  static constexpr std::uint64_t kP4 = 0x85EBCA77C2B2AE63ULL;
  static constexpr std::uint64_t kP5 = 0x27D4EB2F165667C5ULL;

  // The little-endian number in `n` bytes at `at`, as the reference reads.
  static std::uint64_t little_endian(const char* at, std::size_t n) {
    std::uint64_t w = 0;
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(&w, at, n);
    } else {
      for (std::size_t i = n; i-- > 0;) w = (w << 8) | static_cast<unsigned char>(at[i]);
    }
    return w;
  }
  static std::uint64_t word(const char* at) { return little_endian(at, 8); }
  static std::uint64_t round(std::uint64_t acc, std::uint64_t input) {
    return std::rotl(acc + input * kP2, 31) * kP1;
  }
  void stripe(const char* p) {
    v1_ = round(v1_, word(p));
    v2_ = round(v2_, word(p + 8));
    v3_ = round(v3_, word(p + 16));
    v4_ = round(v4_, word(p + 24));
  }

  std::uint64_t v1_ = kP1 + kP2;
  std::uint64_t v2_ = kP2;
  std::uint64_t v3_ = 0;
  std::uint64_t v4_ = 0 - kP1;
  std::uint64_t total_ = 0;
  std::size_t buffered_ = 0;
  char buffer_[kStripe] = {};
};

}  // namespace precon::detail
