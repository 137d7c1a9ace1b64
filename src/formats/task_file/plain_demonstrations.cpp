#include "formats/task_file/plain_demonstrations.hpp"

#include <array>
#include <cstddef>

namespace precon::detail {
namespace {

constexpr std::string_view kKey = "demonstrations:";

constexpr bool is_letter_or_digit(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

// A character of an item's text whose YAML meaning is itself wherever it is
// after the first (no comment, no mapping, no quote; `[ ] ,` are flow
// indicators only in a flow collection, and an item here is a block one).
constexpr bool is_plain_character(char c) {
  return is_letter_or_digit(c) || c == ' ' || c == '_' || c == '(' || c == ')' ||
         c == '.' || c == '/' || c == '+' || c == '-' || c == '=' || c == ',' ||
         c == '[' || c == ']';
}

// is_plain_character of each byte, looked up: an item's every byte is
// tested, and the chain of comparisons cost more than the rest of splitting
// the list (callgrind, a parameterized task's quoted items).
constexpr std::array<bool, 256> kPlain = [] {
  std::array<bool, 256> table{};
  for (std::size_t c = 0; c < table.size(); ++c)
    table[c] = is_plain_character(static_cast<char>(c));
  return table;
}();

bool is_plain(char c) { return kPlain[static_cast<unsigned char>(c)]; }

std::size_t leading_spaces(std::string_view line) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == ' ') ++n;
  return n;
}

// The key alone on its line: `demonstrations:` and nothing but spaces after.
bool is_key_line(std::string_view line) {
  if (!line.starts_with(kKey)) return false;
  return leading_spaces(line.substr(kKey.size())) == line.size() - kKey.size();
}

enum class LineKind : std::uint8_t { blank, comment, item, next_key, other };

LineKind kind_of(std::string_view line) {
  const std::size_t indent = leading_spaces(line);
  if (indent == line.size()) return LineKind::blank;
  const char first = line[indent];
  if (first == '#') return LineKind::comment;
  if (first == '-' && indent + 1 < line.size() && line[indent + 1] == ' ')
    return LineKind::item;
  // A new key at column 1 ends the list; anything else at column 1 (a
  // document marker, another sequence) or deeper (a text continued) is left
  // to yaml-cpp.
  if (indent == 0 && (is_letter_or_digit(first) || first == '_' || first == '"' ||
                      first == '\''))
    return LineKind::next_key;
  return LineKind::other;
}

// The item's text at [from, end of line), trailing spaces dropped: when it is
// plain, its length; else 0.
std::size_t plain_text_length(std::string_view line, std::size_t from) {
  std::size_t end = line.size();
  while (end > from && line[end - 1] == ' ') --end;
  if (end == from) return 0;
  const char first = line[from];
  if (!is_letter_or_digit(first) && first != '_') return 0;
  for (std::size_t i = from; i < end; ++i)
    if (!is_plain(line[i])) return 0;
  const std::string_view text = line.substr(from, end - from);
  if (text == "null" || text == "Null" || text == "NULL") return 0;
  return end - from;
}

// The item at [from, end of line) when it is one scalar in quotes, `"TEXT"`
// or `'TEXT'`, then only spaces, and TEXT of the plain characters, not all
// spaces: the length of TEXT, else 0. In YAML 1.2 such a scalar means TEXT
// as it is (in double quotes only a `\` escape and the folding of a line
// break change the text, in single quotes only `''`; none can be in it), and
// a leading `[` (a scene) or space is text inside quotes. A blank TEXT is
// left to yaml-cpp: its "empty demonstration" is at the quote, not the text.
std::size_t quoted_text_length(std::string_view line, std::size_t from) {
  if (from >= line.size()) return 0;  // `- ` and nothing after it
  const char quote = line[from];
  if (quote != '"' && quote != '\'') return 0;
  std::size_t end = line.size();
  while (end > from + 1 && line[end - 1] == ' ') --end;
  if (end < from + 3 || line[end - 1] != quote) return 0;
  bool blank = true;
  for (std::size_t i = from + 1; i + 1 < end; ++i) {
    if (!is_plain(line[i])) return 0;
    blank = blank && line[i] == ' ';
  }
  return blank ? 0 : end - from - 2;
}

}  // namespace

std::optional<PlainDemonstrations> split_plain_demonstrations(std::string_view text) {
  if (text.find('\r') != std::string_view::npos || text.find('\t') != std::string_view::npos)
    return std::nullopt;
  PlainDemonstrations out;
  out.rest.reserve(text.size() / 8 + 64);
  std::size_t copied = 0;  // text[0, copied) is in out.rest
  std::size_t indent = std::string_view::npos;
  bool in_list = false;
  bool list_done = false;
  int line_number = 0;
  for (std::size_t at = 0; at < text.size();) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(at, end - at);
    ++line_number;
    if (!in_list) {
      if (is_key_line(line)) {
        if (list_done) return std::nullopt;  // the key twice: yaml-cpp says so
        out.rest.append(text.substr(copied, at - copied));
        out.rest.append("demonstrations: []");
        copied = end;
        out.key_line = line_number;
        in_list = true;
      }
    } else {
      const LineKind kind = kind_of(line);
      if (kind == LineKind::item) {
        const std::size_t dash = leading_spaces(line);
        if (indent == std::string_view::npos) indent = dash;
        if (dash != indent) return std::nullopt;
        const std::size_t from = dash + 1 + leading_spaces(line.substr(dash + 1));
        std::size_t length = plain_text_length(line, from);
        const bool quoted = length == 0;
        if (quoted) length = quoted_text_length(line, from);
        if (length == 0) return std::nullopt;
        const std::size_t text_from = from + (quoted ? 1 : 0);
        out.items.push_back(PlainItem{line.substr(text_from, length), line_number,
                                      static_cast<int>(text_from) + 1, quoted});
        out.rest.append(text.substr(copied, at - copied));
        copied = end;  // the item's line stays, empty
      } else if (kind == LineKind::next_key) {
        in_list = false;
        list_done = true;
      } else if (kind == LineKind::other) {
        return std::nullopt;
      }
    }
    at = end + 1;
  }
  if (out.items.empty()) return std::nullopt;
  out.rest.append(text.substr(copied));
  return out;
}

}  // namespace precon::detail
