// The model file's reader of its demonstrations (docs/formats.md, "Model
// file"): LogReader (task/log_reader.hpp) with a cache in front of it for
// the texts a model file is made of, "b3(0.5) b4(1) ...". Private to the
// model file's reader (and its tests).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "task/log_reader.hpp"
#include "task/step_text_table.hpp"
#include "util/ascii.hpp"

namespace precon::detail {

// Reads demonstrations into `out` exactly as LogReader does (the same log,
// catalogue, parameters and errors), faster for a model file's texts: one
// made of steps "ID(AMOUNT)" that LogReader has read before, each followed
// by one space, is pushed from the cache, a lookup per step where the log
// reader scans, hashes and probes, and a call per step. Any other text
// (states, arguments, blanks other than one space, a step not seen, longer
// than 15 bytes, or "St (1/4)") goes to LogReader whole, which is the
// specification; the cache only learns from what LogReader read, and only
// steps whose text is read the same wherever it stands (below).
class CachedStepReader {
 public:
  explicit CachedStepReader(LoggedTask& out) : out_(out), reader_(out) {}

  // LogReader::read: one demonstration's text, which starts at `start`;
  // false when it has no steps. The bytes from `text` up to `readable`
  // (its end, or further: the rest of the file it is a view of) may be
  // read, for a word at a time up to its end.
  bool read(std::string_view text, const Location& start,
            const char* readable = nullptr) {
    if (read_known(text, readable != nullptr ? readable : text.data() + text.size())) {
      out_.log.push_all(symbols_.data(), symbols_.data() + known_);
      out_.log.end_demonstration(start.line);
      return true;
    }
    const std::size_t before = out_.log.step_count();
    const bool has_steps = reader_.read(text, start);
    if (has_steps) learn(text, before);
    return has_steps;
  }

  // Steps the cache holds (for tests).
  [[nodiscard]] std::size_t cached() const { return used_; }

  // Whether `token` is "ID(X)": an ID, '(' and one or more characters that
  // are none of "()=,[]" or a space, then ')'. LogReader reads such a token
  // between spaces as exactly one step that ends at its ')' (its table's
  // lookup, plain_step_end and the step reader all stop there), whatever
  // stands before or after it, with no arguments: so its symbol is the
  // token's alone.
  [[nodiscard]] static bool strict_step(std::string_view token) {
    std::size_t i = 0;
    if (token.empty() || !is_id_start(token[0])) return false;
    while (i < token.size() && is_id_char(token[i])) ++i;
    if (i == token.size() || token[i] != '(' || token.back() != ')') return false;
    const std::size_t close = token.size() - 1;
    if (close == i + 1) return false;
    for (std::size_t j = i + 1; j < close; ++j) {
      const char c = token[j];
      if (c == '(' || c == ')' || c == '=' || c == ',' || c == '[' || c == ']' ||
          is_space(c))
        return false;
    }
    return true;
  }

 private:
  static constexpr std::size_t kMaxLength = 15;  // a token and its space in 16 bytes
  static constexpr std::size_t kMaxCached = std::size_t{1} << 14;
  static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
  // A token's bytes in two words, in order, the rest zero (no strict token
  // has a zero byte, so the words are the token).
  struct Slot {
    std::uint64_t a = 0;
    std::uint64_t b = 0;
    std::uint32_t symbol = kEmpty;
  };

  // LogReader's table's load of 8 bytes (task/step_text_table.hpp).
  static std::uint64_t load8(const char* p) { return step_text_load8(p); }
  // The low n bytes of a word (n at most 8), a shift of all ones without
  // a branch: n = 0 shifts by 64, done as two shifts of 32.
  static std::uint64_t low_bytes(std::size_t n) {
    return ~((~std::uint64_t{0} << (4 * n)) << (4 * n));
  }
  // The index of the first space byte of `word` (little endian), 8 when
  // none: the lowest marked byte of (x - ones) & ~x & highs is exactly the
  // first zero byte of x (a borrow only marks bytes above a true one).
  static std::size_t first_space(std::uint64_t word) {
    constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
    constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
    constexpr std::uint64_t kSpaces = 0x2020202020202020ULL;
    const std::uint64_t x = word ^ kSpaces;
    const std::uint64_t marks = (x - kOnes) & ~x & kHighs;
    return static_cast<std::size_t>(std::countr_zero(marks) / 8);  // 64 / 8 when none
  }
  // Mixed twice: the tokens differ in a byte or two ("b3(1)", "b13(1)"),
  // which one multiplication leaves in clusters of slots (0.7 probes more
  // per lookup in a table a quarter full, measured on a model file's steps).
  [[nodiscard]] std::size_t first_probe(std::uint64_t a, std::uint64_t b) const {
    std::uint64_t h = (a * 0x9e3779b97f4a7c15ULL) ^ (b * 0xc2b2ae3d27d4eb4fULL);
    h ^= h >> 32;
    return static_cast<std::size_t>((h * 0x9e3779b97f4a7c15ULL) >> 32) & mask_;
  }
  [[nodiscard]] std::uint32_t find(std::uint64_t a, std::uint64_t b) const {
    for (std::size_t i = first_probe(a, b);; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (slot.symbol == kEmpty || (slot.a == a && slot.b == b)) return slot.symbol;
    }
  }

  // Every step of `text` from the cache into symbols_[0, known_): false
  // unless the text is cached tokens each followed by one space, the last by
  // the end.
  bool read_known(std::string_view text, const char* readable) {
    if constexpr (std::endian::native != std::endian::little) return false;
    if (used_ == 0 || text.empty()) return false;
    // A token takes two bytes at least, with its space.
    if (symbols_.size() < text.size() / 2 + 1) symbols_.resize(text.size() / 2 + 1);
    std::uint32_t* out = symbols_.data();
    const char* p = text.data();
    const char* const end = p + text.size();
    char tail[16];
    while (true) {
      std::uint64_t a = 0;
      std::uint64_t b = 0;
      const auto left = static_cast<std::size_t>(end - p);
      if (readable - p >= 16) {
        a = load8(p);
        b = load8(p + 8);
      } else {
        // The text's last bytes, then spaces: its end ends the token.
        std::memset(tail, ' ', sizeof tail);
        std::memcpy(tail, p, left);
        a = load8(tail);
        b = load8(tail + 8);
      }
      const std::size_t in_a = first_space(a);
      // The token ends at its space or at the text's end, whichever is first.
      const std::size_t n = std::min(in_a < 8 ? in_a : 8 + first_space(b), left);
      if (n == 0 || n > kMaxLength) return false;
      const std::uint32_t symbol =
          find(a & low_bytes(n), b & low_bytes(n < 8 ? 0 : n - 8));
      if (symbol == kEmpty) return false;
      *out++ = symbol;
      if (n == left) break;
      p += n + 1;                  // past the token and its space
      if (p == end) return false;  // a space at the end: LogReader's
    }
    known_ = static_cast<std::size_t>(out - symbols_.data());
    return true;
  }

  // Caches the tokens of `text`, just read by LogReader into steps from
  // `first` on, when each is a strict step, as many as the steps.
  void learn(std::string_view text, std::size_t first) {
    tokens_.clear();
    std::size_t at = 0;
    while (true) {
      const std::size_t space = text.find(' ', at);
      const std::string_view token = text.substr(
          at, space == std::string_view::npos ? std::string_view::npos : space - at);
      if (token.size() > kMaxLength || !strict_step(token)) return;
      tokens_.push_back(token);
      if (space == std::string_view::npos) break;
      at = space + 1;
    }
    const auto steps = out_.log.demonstration(out_.log.demonstration_count() - 1);
    if (steps.size() != tokens_.size() || out_.log.step_count() - first != steps.size())
      return;
    for (std::size_t i = 0; i < tokens_.size(); ++i) insert(tokens_[i], steps[i]);
  }

  void insert(std::string_view token, std::uint32_t symbol) {
    if (used_ >= kMaxCached) return;
    char bytes[16] = {};
    std::memcpy(bytes, token.data(), token.size());
    const std::uint64_t a = load8(bytes);
    const std::uint64_t b = load8(bytes + 8);
    if (find(a, b) != kEmpty) return;
    if (8 * (used_ + 1) > slots_.size()) {  // an eighth full at most
      std::vector<Slot> old(slots_.size() * 2);
      old.swap(slots_);
      mask_ = slots_.size() - 1;
      for (const Slot& slot : old) {
        if (slot.symbol != kEmpty) place(slot);
      }
    }
    place(Slot{a, b, symbol});
    ++used_;
  }

  void place(const Slot& slot) {
    std::size_t i = first_probe(slot.a, slot.b);
    while (slots_[i].symbol != kEmpty) i = (i + 1) & mask_;
    slots_[i] = slot;
  }

  LoggedTask& out_;
  LogReader reader_;
  std::vector<Slot> slots_ = std::vector<Slot>(64);
  std::size_t mask_ = 63;
  std::size_t used_ = 0;
  std::vector<std::uint32_t> symbols_;  // the demonstration being read: known_ of them
  std::size_t known_ = 0;
  std::vector<std::string_view> tokens_;  // the one being learned from
};

}  // namespace precon::detail
