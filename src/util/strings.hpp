// Words and lists for messages: the pieces every text output builds from.
#pragma once

#include <array>
#include <charconv>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace precon {

// The parts with `separator` between them: join({"a", "b"}, ", ") is "a, b".
[[nodiscard]] std::string join(const std::vector<std::string>& parts,
                               std::string_view separator);

// "1st", "5th", "22nd".
[[nodiscard]] std::string ordinal(std::size_t n);
// "once", "twice", "3 times".
[[nodiscard]] std::string times_word(std::size_t n);
// `word` in the plural unless n is 1: plural(1, "step") is "step",
// plural(2, "pinch") is "pinches".
[[nodiscard]] std::string plural(std::size_t n, std::string_view word);
// A count and what it counts, the one way every text output writes them:
// count_noun(0, "step") is "0 steps", count_noun(1, "step") "1 step".
[[nodiscard]] std::string count_noun(std::size_t n, std::string_view noun);
// An English noun's plural by the regular rules: "steps", "pinches",
// "berries", "leaves", "knives"; a word already ending in one s is kept
// ("minutes", "grams").
[[nodiscard]] std::string plural_noun(std::string_view noun);
// The one of `values` whose name, to_string(value), is `text`: the parse of
// an enum that has a to_string (found by argument-dependent lookup).
template <typename Enum>
[[nodiscard]] std::optional<Enum> parse_name(std::string_view text,
                                             std::initializer_list<Enum> values) {
  for (Enum value : values) {
    if (to_string(value) == text) return value;
  }
  return std::nullopt;
}

// Appends `value` in decimal ("42", "-7"): the numbers of the outputs that
// are built a piece at a time (check text, check --file's "line N: "),
// without the temporary string of std::to_string.
template <std::integral Integer>
void append_decimal(std::string& out, Integer value) {
  std::array<char, 24> text{};  // any 64-bit integer, with its sign
  out.append(text.data(),
             std::to_chars(text.data(), text.data() + text.size(), value).ptr);
}

// `text` made safe to quote in a one-line message: whole UTF-8 characters
// as they are, control characters and bytes that are not UTF-8 as \xNN
// (a terminal shows neither raw).
[[nodiscard]] std::string printable(std::string_view text);
// The character at text[pos] (all of its UTF-8 bytes), as printable() shows it.
[[nodiscard]] std::string character_at(std::string_view text, std::size_t pos);

// Rounded percentage of k/n in integers (no floating point): "67%"; "0%"
// when n is 0.
[[nodiscard]] std::string percent(std::int64_t k, std::int64_t n);

// A strength (a probability) as the outputs show it: rounded to 4 places in
// JSON, "0.80" (2 places) in text.
[[nodiscard]] double rounded_strength(double strength);
[[nodiscard]] std::string strength_text(double strength);

// The number of single-character edits (insert, delete, substitute, swap
// of neighbours) from a to b: how far a typo is from what was meant (the
// suggestions of the CLI and of `interactive`).
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace precon
