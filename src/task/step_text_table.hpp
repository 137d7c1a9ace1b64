// The table of step texts already read (detail::StepTextTable): private,
// and its lookup inline, since every reader of step notation (the log
// reader, check --file's step reader) looks up every step in it.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "precon/util/hash.hpp"

namespace precon::detail {

// Step texts already read, and their symbols: an open-addressing table over
// the short texts of a log's distinct steps, looked up once per step (a
// std::unordered_map's string hashing, bucket division and comparison cost
// more than the rest of reading a step).
class StepTextTable {
 public:
  // A text of up to 16 bytes is its length and its bytes in two words, in
  // order, the rest zero; a longer one is a hash and a place in texts_.
  struct Key {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::uint32_t length = 0;
  };
  static constexpr std::size_t kInline = 16;

  [[nodiscard]] const std::uint32_t* find(std::string_view text) const;
  // The same with the key already made (a reader that loaded the text's
  // bytes a word at a time: key_of_words).
  [[nodiscard]] const std::uint32_t* find(std::string_view text, const Key& key) const;
  void insert(std::string_view text, std::uint32_t symbol);
  // The key of a text of at most kInline bytes from its first 16 bytes
  // (bytes past its length are ignored).
  [[nodiscard]] static Key key_of_words(std::uint64_t a, std::uint64_t b,
                                        std::size_t length);

 private:
  struct Slot {
    Key key;
    std::uint32_t offset = 0;  // a long text's place in texts_
    std::uint32_t symbol = kEmpty;
  };
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  [[nodiscard]] static Key key_of(std::string_view text);
  [[nodiscard]] std::size_t first_probe(const Key& key) const;
  // The slot holding `text`, or the empty one where it would go.
  [[nodiscard]] std::size_t slot_of(std::string_view text, const Key& key) const;

  std::vector<Slot> slots_ = std::vector<Slot>(64);
  std::size_t used_ = 0;
  std::string texts_;
};

inline std::uint64_t step_text_load8(const char* p) {
  std::uint64_t word = 0;
  std::memcpy(&word, p, 8);
  return word;
}

inline std::uint64_t step_text_load4(const char* p) {
  std::uint32_t word = 0;
  std::memcpy(&word, p, 4);
  return word;
}

inline StepTextTable::Key StepTextTable::key_of_words(std::uint64_t a, std::uint64_t b,
                                                      std::size_t length) {
  auto low_bytes = [](std::size_t n) {
    return n >= 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * n)) - 1;
  };
  Key key;
  key.length = static_cast<std::uint32_t>(length);
  key.a = a & low_bytes(length);
  key.b = length > 8 ? b & low_bytes(length - 8) : 0;
  return key;
}

inline StepTextTable::Key StepTextTable::key_of(std::string_view text) {
  // The bytes in order, loaded without reading past the text: fixed-size
  // loads that overlap where they must, the overlap shifted out. (Little
  // endian: byte i of a word is bits 8i..8i+7; elsewhere byte by byte.)
  const char* p = text.data();
  const std::size_t n = text.size();
  if (n > kInline) {
    Key key;
    key.length = static_cast<std::uint32_t>(n);
    std::uint64_t h = mix64(n);
    for (std::size_t i = 0; i + 8 <= n; i += 8) h = mix64(h ^ step_text_load8(p + i));
    key.a = mix64(h ^ step_text_load8(p + n - 8));
    return key;
  }
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  if constexpr (std::endian::native == std::endian::little) {
    if (n >= 8) {
      a = step_text_load8(p);
      if (n > 8) b = step_text_load8(p + n - 8) >> (8 * (16 - n));
    } else if (n >= 4) {
      a = step_text_load4(p) | ((step_text_load4(p + n - 4) >> (8 * (8 - n))) << 32);
    } else {
      for (std::size_t i = 0; i < n; ++i)
        a |= std::uint64_t{static_cast<unsigned char>(p[i])} << (8 * i);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      auto byte = std::uint64_t{static_cast<unsigned char>(p[i])};
      if (i < 8) {
        a |= byte << (8 * i);
      } else {
        b |= byte << (8 * (i - 8));
      }
    }
  }
  return key_of_words(a, b, n);
}

// Two multiplications and a fold: the table is looked up once per step, and
// its keys are already the texts' bytes (or, for long ones, a mixed hash).
inline std::size_t StepTextTable::first_probe(const Key& key) const {
  std::uint64_t h =
      (key.a * 0x9e3779b97f4a7c15ULL) ^ (key.b * 0xc2b2ae3d27d4eb4fULL) ^ key.length;
  h ^= h >> 32;
  h ^= h >> 16;
  return static_cast<std::size_t>(h) & (slots_.size() - 1);
}

inline std::size_t StepTextTable::slot_of(std::string_view text, const Key& key) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = first_probe(key);; i = (i + 1) & mask) {
    const Slot& slot = slots_[i];
    if (slot.symbol == kEmpty) return i;
    if (slot.key.a != key.a || slot.key.b != key.b || slot.key.length != key.length)
      continue;
    if (text.size() <= kInline ||
        std::memcmp(texts_.data() + slot.offset, text.data(), text.size()) == 0) {
      return i;
    }
  }
}

inline const std::uint32_t* StepTextTable::find(std::string_view text,
                                                const Key& key) const {
  const Slot& slot = slots_[slot_of(text, key)];
  return slot.symbol == kEmpty ? nullptr : &slot.symbol;
}

inline const std::uint32_t* StepTextTable::find(std::string_view text) const {
  return find(text, key_of(text));
}

}  // namespace precon::detail
