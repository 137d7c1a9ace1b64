#include "util/text_checks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "precon/util/error.hpp"
#include "util/strings.hpp"
#include "util/utf8.hpp"

namespace precon::detail {
namespace {

constexpr int kMaxFlowDepth = 200;
constexpr std::size_t kMaxBlockIndent = 2000;

// True when the eight bytes at text[i] are ASCII characters other than NUL
// and newline: each moves the column by one. Event logs are millions of
// lines, so check_text takes them eight at a time.
bool is_plain_word(std::string_view text, std::size_t i) {
  constexpr std::uint64_t kLow = 0x0101010101010101ULL;
  constexpr std::uint64_t kHigh = 0x8080808080808080ULL;
  auto has_zero_byte = [&](std::uint64_t w) { return ((w - kLow) & ~w & kHigh) != 0; };
  if (i + 8 > text.size()) return false;
  std::uint64_t word = 0;
  std::memcpy(&word, text.data() + i, 8);
  return (word & kHigh) == 0 && !has_zero_byte(word) &&
         !has_zero_byte(word ^ (kLow * static_cast<unsigned char>('\n'))) &&
         !has_zero_byte(word ^ (kLow * static_cast<unsigned char>('\r')));
}

}  // namespace

std::size_t check_text(std::string_view text, const std::string& file,
                       std::size_t max_line_bytes) {
  int line = 1;
  // Counted in 64 bits: a model file's line may pass 2^31 bytes. The column
  // counts characters (what an editor shows); the limit counts bytes (what
  // memory holds: a line of 4-byte characters is no longer allowed 4 MiB).
  std::size_t column = 1;
  std::size_t line_start = 0;
  auto at = [&] {
    return Location{
        file, line,
        static_cast<int>(std::min<std::size_t>(
            column, static_cast<std::size_t>(std::numeric_limits<int>::max())))};
  };
  for (std::size_t i = 0; i < text.size();) {
    if (i + 8 - line_start <= max_line_bytes && is_plain_word(text, i)) {
      column += 8;
      i += 8;
      continue;
    }
    if (text[i] == '\0') {
      throw InputError("binary data (a NUL byte): expected a text file", at());
    }
    std::size_t length = decode_utf8(text, i).length;
    if (length == 0) throw InputError("invalid UTF-8", at());
    // A CR alone ends a line too (old Mac files), as for_each_line reads it.
    if (text[i] == '\n' ||
        (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) {
      ++line;
      column = 1;
      line_start = i + length;
    } else if (i + length - line_start > max_line_bytes) {
      throw InputError(
          "line longer than 1 MiB: expected one demonstration or setting per line", at());
    } else {
      ++column;
    }
    i += length;
  }
  return static_cast<std::size_t>(line);
}

void check_nesting(std::string_view text, const std::string& file) {
  int line = 1;
  std::size_t line_start = 0;
  int depth = 0;
  std::size_t indent = 0;
  bool at_line_start = true;
  char quote = 0;
  // Where the current line ends: a quoted string or a comment is skipped to
  // its end in one search (a model file is mostly quoted demonstrations).
  auto line_end = [&](std::size_t from) {
    std::size_t end = text.find('\n', from);
    return end == std::string_view::npos ? text.size() : end;
  };
  std::size_t next_newline = line_end(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      indent = 0;
      at_line_start = true;
      quote = 0;
      next_newline = line_end(i + 1);
      continue;
    }
    if (at_line_start) {
      if (c == ' ' || c == '-') {
        if (++indent > kMaxBlockIndent) {
          throw InputError("nested too deeply (more than " +
                               std::to_string(kMaxBlockIndent) +
                               " columns of indentation)",
                           Location{file, line, static_cast<int>(indent)});
        }
        continue;
      }
      at_line_start = false;
    }
    if (quote != 0) {
      // At the closing quote, or at the line's last character (a quote
      // never spans lines here).
      std::size_t close = text.substr(0, next_newline).find(quote, i);
      if (close == std::string_view::npos) {
        i = next_newline - 1;
      } else {
        i = close;
        quote = 0;
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      i = next_newline - 1;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowDepth) {
        throw InputError("nested too deeply (more than " + std::to_string(kMaxFlowDepth) +
                             " levels of brackets)",
                         Location{file, line, static_cast<int>(i - line_start + 1)});
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

std::string_view without_bom(std::string_view text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  return text.starts_with(kBom) ? text.substr(kBom.size()) : text;
}

void for_each_line(std::string_view text,
                   const std::function<void(std::string_view, int)>& line) {
  text = without_bom(text);
  int line_number = 0;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find_first_of("\r\n", begin);
    if (end == std::string_view::npos) end = text.size();
    line(text.substr(begin, end - begin), ++line_number);
    if (end == text.size()) break;
    // CR LF is one line end; CR alone or LF alone is one too.
    begin = end +
            (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
  }
}

void for_each_demonstration_line(std::string_view text, const std::string& file,
                                 const std::function<bool(std::string_view, int)>& line) {
  bool any = false;
  for_each_line(text, [&](std::string_view content, int line_number) {
    if (auto hash = content.find('#'); hash != std::string_view::npos)
      content = content.substr(0, hash);
    if (line(content, line_number)) any = true;
  });
  if (!any) {
    throw InputError(
        "no demonstrations: expected one demonstration per line, such as "
        "\"F(2) Sa(1) St(1)\"",
        Location{file, 1, 1});
  }
}

}  // namespace precon::detail
