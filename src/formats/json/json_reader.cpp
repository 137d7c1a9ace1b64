#include "formats/json/json_reader.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "util/strings.hpp"
#include "util/utf8.hpp"

namespace precon::detail {
namespace {

constexpr std::string_view kJsonBom = "\xEF\xBB\xBF";

bool json_is_digit(char c) { return c >= '0' && c <= '9'; }

int json_hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

// Sixteen bytes at a time where the compiler has vectors (a report of many
// broken orders writes hundreds of megabytes of such texts, a model file
// holds as many of its demonstrations), the marks gathered without a branch
// and the last sixteen read again for the rest; eight, then one, for what
// is shorter (a note is some thirty).
bool json_plain_text(std::string_view text) {
  constexpr std::uint64_t kOnes = 0x0101010101010101ULL;
  constexpr std::uint64_t kHighs = 0x8080808080808080ULL;
  std::size_t i = 0;
#if defined(__GNUC__) || defined(__clang__)
  if (text.size() >= 16) {
    using Bytes = signed char __attribute__((vector_size(16)));
    // As signed bytes, those under 0x20 and those from 0x80 (negative) are
    // the ones less than 0x20; each comparison is all ones where it holds.
    auto special = [&](std::size_t at) {
      Bytes v;
      std::memcpy(&v, text.data() + at, 16);
      return (v < 0x20) | (v == '"') | (v == '\\');
    };
    Bytes marks = special(text.size() - 16);
    for (; i + 16 <= text.size(); i += 16) marks |= special(i);
    std::uint64_t halves[2];
    std::memcpy(halves, &marks, 16);
    return (halves[0] | halves[1]) == 0;
  }
#endif
  for (; i + 8 <= text.size(); i += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, text.data() + i, 8);
    // A byte under 0x20, one with its high bit, or one equal to '"' or
    // '\\' (a zero byte after the xor) sets its high bit here.
    std::uint64_t low = (w - kOnes * 0x20) & ~w;
    std::uint64_t quote = w ^ (kOnes * '"');
    std::uint64_t backslash = w ^ (kOnes * '\\');
    std::uint64_t special =
        low | w | ((quote - kOnes) & ~quote) | ((backslash - kOnes) & ~backslash);
    if ((special & kHighs) != 0) return false;
  }
  for (; i < text.size(); ++i) {
    auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x20 || byte >= 0x80 || byte == '"' || byte == '\\') return false;
  }
  return true;
}

bool json_as_is(std::string_view text) {
  if (json_plain_text(text)) return true;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == '"' || byte == '\\') return false;
  }
  return valid_utf8(text);
}

namespace {

// Where the string whose bytes start at `begin` closes (its '"'), when
// every byte before it is one json_plain_text takes; npos otherwise (an
// escape, a control or non-ASCII byte, no closing quote). One pass, sixteen
// bytes at a time where SSE2 is, where finding the quote and then checking
// the bytes before it is two.
std::size_t plain_string_end(std::string_view text, std::size_t begin) {
  std::size_t i = begin;
#if defined(__SSE2__)
  const __m128i quote = _mm_set1_epi8('"');
  const __m128i backslash = _mm_set1_epi8('\\');
  const __m128i space = _mm_set1_epi8(0x20);
  for (; i + 16 <= text.size(); i += 16) {
    __m128i v;
    std::memcpy(&v, text.data() + i, 16);
    const auto quotes =
        static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, quote)));
    // As signed bytes, those under 0x20 and those from 0x80 are less than 0x20.
    const auto special = static_cast<unsigned>(_mm_movemask_epi8(
        _mm_or_si128(_mm_cmplt_epi8(v, space), _mm_cmpeq_epi8(v, backslash))));
    if ((quotes | special) == 0) continue;
    if (quotes == 0) return std::string_view::npos;  // a special byte first
    const auto at = static_cast<unsigned>(std::countr_zero(quotes));
    if ((special & ((1u << at) - 1)) != 0) return std::string_view::npos;
    return i + at;
  }
#endif
  for (; i < text.size(); ++i) {
    auto byte = static_cast<unsigned char>(text[i]);
    if (byte == '"') return i;
    if (byte < 0x20 || byte >= 0x80 || byte == '\\') return std::string_view::npos;
  }
  return std::string_view::npos;
}

}  // namespace

JsonReader::JsonReader(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  if (text_.starts_with(kJsonBom)) pos_ = line_start_ = kJsonBom.size();
}

JsonReader::JsonReader(std::string_view text, std::string file, JsonPosition value)
    : text_(text),
      file_(std::move(file)),
      pos_(value.offset),
      line_(value.line),
      line_start_(value.line_start),
      one_value_(true) {}

Location json_location(const std::string& file, JsonPosition at) {
  constexpr auto kMax = static_cast<std::size_t>(std::numeric_limits<int>::max());
  return Location{file, static_cast<int>(std::min(at.line, kMax)),
                  static_cast<int>(std::min(at.offset - at.line_start + 1, kMax))};
}

void JsonReader::fail(const std::string& what) const {
  throw InputError(what, location());
}

void JsonReader::fail_at(std::size_t offset, const std::string& what) const {
  // Strings and numbers hold no newline: `offset` is on the current line.
  throw InputError(what, location(JsonPosition{offset, line_, line_start_}));
}

void JsonReader::unexpected(const std::string& what) const {
  if (pos_ >= text_.size())
    fail_at(pos_, "invalid JSON: expected " + what + ", got the end of the text");
  if (text_[pos_] == '\0')
    fail_at(pos_, "binary data (a NUL byte): expected a text file");
  if (decode_utf8(text_, pos_).length == 0) fail_at(pos_, "invalid UTF-8");
  fail_at(pos_,
          "invalid JSON: expected " + what + ", got '" + character_at(text_, pos_) + "'");
}

std::string JsonReader::describe(JsonToken token) {
  switch (token) {
    case JsonToken::begin_object:
      return "an object";
    case JsonToken::end_object:
      return "'}'";
    case JsonToken::begin_array:
      return "a list";
    case JsonToken::end_array:
      return "']'";
    case JsonToken::key:
      return "a key";
    case JsonToken::string:
      return "a string";
    case JsonToken::number:
      return "a number";
    case JsonToken::true_value:
      return "true";
    case JsonToken::false_value:
      return "false";
    case JsonToken::null_value:
      return "null";
    case JsonToken::end:
      return "the end of the value";
  }
  return "a token";
}

void JsonReader::skip_space() { skip_space(text_, pos_, line_, line_start_); }

void JsonReader::skip_space(std::string_view text, std::size_t& pos, std::size_t& line,
                            std::size_t& line_start) {
  while (pos < text.size()) {
    char c = text[pos];
    if (c == '\n') {
      line_start = ++pos;
      ++line;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++pos;
    } else {
      return;
    }
  }
}

void JsonReader::mark_token() { token_at_ = JsonPosition{pos_, line_, line_start_}; }

JsonToken JsonReader::peek() {
  if (!peeked_) {
    token_ = read_token();
    peeked_ = true;
  }
  return token_;
}

JsonToken JsonReader::next() {
  JsonToken token = peek();
  peeked_ = false;
  return token;
}

void JsonReader::skip_value() {
  std::size_t depth = 0;
  do {
    JsonToken token = next();
    if (token == JsonToken::begin_object || token == JsonToken::begin_array) ++depth;
    if (token == JsonToken::end_object || token == JsonToken::end_array) --depth;
    if (token == JsonToken::end) fail("expected a value");
  } while (depth > 0);
}

void JsonReader::read_plain_strings(std::vector<std::string_view>& out) {
  if (peeked_ || open_.empty() || open_.back() != '[') return;
  if (expect_ != Expect::value_or_end && expect_ != Expect::separator_or_end) return;
  std::size_t pos = pos_;
  std::size_t line = line_;
  std::size_t line_start = line_start_;
  auto skip = [&] { skip_space(text_, pos, line, line_start); };
  bool first = expect_ == Expect::value_or_end;
  while (true) {
    if (!first) {
      if (pos >= text_.size() || text_[pos] != ',') {
        skip();
        if (pos >= text_.size() || text_[pos] != ',') return;
      }
      ++pos;
    }
    // A model file's layout first (a newline, then spaces), then any.
    if (pos < text_.size() && text_[pos] == '\n') {
      line_start = ++pos;
      ++line;
    }
    while (pos < text_.size() && text_[pos] == ' ') ++pos;
    skip();
    if (pos >= text_.size() || text_[pos] != '"') return;
    const std::size_t begin = pos + 1;
    const std::size_t end = plain_string_end(text_, begin);
    if (end == std::string_view::npos) return;
    out.push_back(text_.substr(begin, end - begin));
    // As next() leaves it after the string.
    token_at_ = JsonPosition{pos, line, line_start};
    raw_ = out.back();
    escaped_ = false;
    pos_ = token_end_ = pos = end + 1;
    line_ = line;
    line_start_ = line_start;
    expect_ = Expect::separator_or_end;
    first = false;
  }
}

JsonToken JsonReader::read_token() {
  escaped_ = false;
  raw_ = {};
  skip_space();
  mark_token();
  switch (expect_) {
    case Expect::value:
      return read_value_token();
    case Expect::value_or_end:
      if (pos_ < text_.size() && text_[pos_] == ']') return close(JsonToken::end_array);
      return read_value_token();
    case Expect::key_or_end:
      if (pos_ < text_.size() && text_[pos_] == '}') return close(JsonToken::end_object);
      return read_key_token();
    case Expect::key:
      return read_key_token();
    case Expect::separator_or_end:
      return read_separator_or_end();
    case Expect::done:
      if (!one_value_ && pos_ < text_.size())
        unexpected("the end of the text after the JSON value");
      token_end_ = pos_;
      return JsonToken::end;
  }
  return JsonToken::end;
}

JsonToken JsonReader::read_value_token() {
  if (pos_ >= text_.size()) unexpected("a value");
  switch (text_[pos_]) {
    case '{':
      return open('{', JsonToken::begin_object);
    case '[':
      return open('[', JsonToken::begin_array);
    case '"':
      read_string();
      after_value();
      return JsonToken::string;
    case 't':
      read_literal("true");
      return JsonToken::true_value;
    case 'f':
      read_literal("false");
      return JsonToken::false_value;
    case 'n':
      read_literal("null");
      return JsonToken::null_value;
    default:
      if (text_[pos_] == '-' || json_is_digit(text_[pos_])) {
        read_number();
        after_value();
        return JsonToken::number;
      }
      unexpected(expect_ == Expect::value_or_end ? "a value or ']'" : "a value");
  }
}

JsonToken JsonReader::read_key_token() {
  if (pos_ >= text_.size() || text_[pos_] != '"')
    unexpected(expect_ == Expect::key_or_end ? "a key (a string) or '}'"
                                             : "a key (a string)");
  read_string();
  std::size_t end = token_end_;
  skip_space();
  if (pos_ >= text_.size() || text_[pos_] != ':') unexpected("':' after the key");
  ++pos_;
  token_end_ = end;
  expect_ = Expect::value;
  return JsonToken::key;
}

JsonToken JsonReader::read_separator_or_end() {
  bool in_object = open_.back() == '{';
  char closing = in_object ? '}' : ']';
  if (pos_ < text_.size() && text_[pos_] == closing)
    return close(in_object ? JsonToken::end_object : JsonToken::end_array);
  if (pos_ >= text_.size() || text_[pos_] != ',')
    unexpected(in_object ? "',' or '}'" : "',' or ']'");
  ++pos_;
  expect_ = in_object ? Expect::key : Expect::value;
  // A closing bracket right after the comma is a trailing comma: the next
  // token's read refuses it, as "expected a value" or "expected a key".
  return read_token();
}

JsonToken JsonReader::open(char bracket, JsonToken token) {
  if (open_.size() >= kMaxDepth)
    fail_at(pos_, "nested too deeply (more than " + std::to_string(kMaxDepth) +
                      " levels of brackets)");
  open_.push_back(bracket);
  ++pos_;
  token_end_ = pos_;
  expect_ = bracket == '{' ? Expect::key_or_end : Expect::value_or_end;
  return token;
}

JsonToken JsonReader::close(JsonToken token) {
  open_.pop_back();
  ++pos_;
  token_end_ = pos_;
  after_value();
  return token;
}

void JsonReader::after_value() {
  expect_ = open_.empty() ? Expect::done : Expect::separator_or_end;
}

void JsonReader::read_literal(std::string_view word) {
  if (text_.substr(pos_, word.size()) != word) unexpected("a value");
  pos_ += word.size();
  token_end_ = pos_;
  after_value();
}

void JsonReader::read_number() {
  std::size_t begin = pos_;
  std::size_t i = pos_;
  auto digits = [&](const char* after) {
    if (i >= text_.size() || !json_is_digit(text_[i])) {
      pos_ = i;
      unexpected(std::string("a digit ") + after);
    }
    while (i < text_.size() && json_is_digit(text_[i])) ++i;
  };
  if (text_[i] == '-') ++i;
  bool fraction_or_exponent = false;
  if (i < text_.size() && text_[i] == '0') {
    ++i;  // a leading 0 stands alone: "01" is 0, then an unexpected 1
  } else {
    digits("after '-'");
  }
  if (i < text_.size() && text_[i] == '.') {
    ++i;
    digits("after '.'");
    fraction_or_exponent = true;
  }
  if (i < text_.size() && (text_[i] == 'e' || text_[i] == 'E')) {
    ++i;
    if (i < text_.size() && (text_[i] == '+' || text_[i] == '-')) ++i;
    digits("in the exponent");
    fraction_or_exponent = true;
  }
  raw_ = text_.substr(begin, i - begin);
  // Integers of up to 19 digits always fit; anything else must fit a
  // double (RFC 8259 section 6 lets a reader limit the range).
  if (fraction_or_exponent || raw_.size() > 19) {
    std::string copy(raw_);
    if (!std::isfinite(std::strtod(copy.c_str(), nullptr)))
      fail_at(begin, "invalid JSON: number out of range (beyond 1.8e308): " +
                         printable(raw_.substr(0, 40)));
  }
  pos_ = i;
  token_end_ = i;
}

unsigned JsonReader::read_hex4(std::size_t i) {
  unsigned value = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    int digit = i + k < text_.size() ? json_hex_value(text_[i + k]) : -1;
    if (digit < 0) {
      pos_ = std::min(i + k, text_.size());
      unexpected("4 hexadecimal digits after \\u");
    }
    value = value * 16 + static_cast<unsigned>(digit);
  }
  return value;
}

// The escape at text_[i] (a backslash); moves i past it.
void JsonReader::read_escape(std::size_t& i) {
  escaped_ = true;
  char c = i + 1 < text_.size() ? text_[i + 1] : '\0';
  if (std::string_view("\"\\/bfnrt").find(c) != std::string_view::npos && c != '\0') {
    i += 2;
    return;
  }
  if (c != 'u') {
    pos_ = i + 1;
    unexpected("an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t or \\uXXXX)");
  }
  unsigned code = read_hex4(i + 2);
  std::size_t start = i;
  i += 6;
  if (code >= 0xDC00 && code <= 0xDFFF)
    fail_at(start, "invalid JSON: \\u" + std::string(text_.substr(start + 2, 4)) +
                       " is the second half of a surrogate pair, without the first");
  if (code >= 0xD800 && code <= 0xDBFF) {
    if (text_.substr(i, 2) != "\\u")
      fail_at(start,
              "invalid JSON: \\u" + std::string(text_.substr(start + 2, 4)) +
                  " starts a surrogate pair: expected \\uDC00 to \\uDFFF after it");
    unsigned low = read_hex4(i + 2);
    if (low < 0xDC00 || low > 0xDFFF)
      fail_at(i, "invalid JSON: expected \\uDC00 to \\uDFFF after \\u" +
                     std::string(text_.substr(start + 2, 4)));
    i += 6;
  }
}

void JsonReader::read_string() {
  std::size_t begin = pos_ + 1;
  // Most strings have no escape and are ASCII: the closing quote and the
  // bytes before it checked in one pass.
  if (const std::size_t end = plain_string_end(text_, begin);
      end != std::string_view::npos) {
    raw_ = text_.substr(begin, end - begin);
    pos_ = token_end_ = end + 1;
    return;
  }
  std::size_t i = begin;
  while (i < text_.size()) {
    auto c = static_cast<unsigned char>(text_[i]);
    if (c == '"') {
      raw_ = text_.substr(begin, i - begin);
      pos_ = token_end_ = i + 1;
      return;
    }
    if (c == '\\') {
      read_escape(i);
    } else if (c < 0x20) {
      pos_ = i;
      if (c == 0) unexpected("");
      fail_at(i,
              "invalid JSON: a control character in a string: expected it escaped "
              "(\\n, \\t, \\u0001, ...)");
    } else if (c < 0x80) {
      ++i;
    } else {
      std::size_t length = decode_utf8(text_, i).length;
      if (length == 0) fail_at(i, "invalid UTF-8");
      i += length;
    }
  }
  pos_ = i;
  fail_at(begin - 1, "invalid JSON: a string without its closing '\"'");
}

std::string_view JsonReader::text(std::string& scratch) const {
  if (!escaped_) return raw_;
  scratch.clear();
  decode(raw_, scratch);
  return scratch;
}

void JsonReader::decode(std::string_view raw, std::string& out) {
  auto hex4 = [&](std::size_t i) {
    unsigned value = 0;
    for (std::size_t k = 0; k < 4; ++k)
      value = value * 16 + static_cast<unsigned>(json_hex_value(raw[i + k]));
    return value;
  };
  for (std::size_t i = 0; i < raw.size();) {
    if (raw[i] != '\\') {
      std::size_t next = raw.find('\\', i);
      if (next == std::string_view::npos) next = raw.size();
      out.append(raw.substr(i, next - i));
      i = next;
      continue;
    }
    char c = raw[i + 1];
    if (c != 'u') {
      constexpr std::string_view kFrom = "\"\\/bfnrt";
      constexpr std::string_view kTo = "\"\\/\b\f\n\r\t";
      out += kTo[kFrom.find(c)];
      i += 2;
      continue;
    }
    char32_t code = hex4(i + 2);
    i += 6;
    if (code >= 0xD800 && code <= 0xDBFF) {
      code = 0x10000 + ((code - 0xD800) << 10) + (hex4(i + 2) - 0xDC00);
      i += 6;
    }
    append_utf8(out, code);
  }
}

}  // namespace precon::detail
