// A strict streaming JSON reader (RFC 8259): a pull tokenizer over the text,
// one token at a time, each with its line and column, and no value built.
// It checks the grammar as it goes (no trailing comma, no comment, no
// leading zero, strings valid UTF-8 with their escapes and surrogate pairs),
// so that a reader written on it sees only well-formed tokens and says what
// is wrong at file:line:column. Its cost is bounded: nesting deeper than
// kMaxDepth and numbers beyond a double's range are errors (the limits RFC
// 8259 section 9 allows); nothing else is kept per token. Private to the
// formats layer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "precon/util/error.hpp"

namespace precon::detail {

enum class JsonToken : std::uint8_t {
  begin_object,
  end_object,
  begin_array,
  end_array,
  key,  // an object's member name (the ':' after it is read with it)
  string,
  number,
  true_value,
  false_value,
  null_value,
  end,  // past the value: the end of the text, or of the part being read
};

// Where a token starts: its byte offset, and its line (from 1) with the
// offset that line starts at (columns count bytes from 1).
struct JsonPosition {
  std::size_t offset = 0;
  std::size_t line = 1;
  std::size_t line_start = 0;
};

// `at` in `file` as a Location (columns past INT_MAX stay at INT_MAX).
[[nodiscard]] Location json_location(const std::string& file, JsonPosition at);

// Printable ASCII without '"' or '\\': what a JSON string holds as it is,
// and what nlohmann::json writes unchanged.
[[nodiscard]] bool json_plain_text(std::string_view text);
// The same or UTF-8 beyond ASCII (a "→" of a strict sequence), still
// without a control byte, '"' or '\\': what nlohmann::json also writes
// unchanged (it escapes no other byte, and refuses text that is not UTF-8).
[[nodiscard]] bool json_as_is(std::string_view text);

class JsonReader {
 public:
  static constexpr std::size_t kMaxDepth = 200;

  // Reads `text` as one JSON value (after a UTF-8 byte-order mark) and the
  // end of the text after it.
  JsonReader(std::string_view text, std::string file);
  // Reads the one value that starts at `value` in `text`, a text a reader
  // already read to its end (to look at one part of it again).
  JsonReader(std::string_view text, std::string file, JsonPosition value);

  // The next token, read but not consumed.
  JsonToken peek();
  // The next token, consumed: raw(), text() and position() describe it.
  JsonToken next();
  // Consumes the next value, whatever it holds.
  void skip_value();
  // Inside an array (after its '[' or an element, nothing peeked): consumes
  // its elements while each is a string of printable ASCII without an
  // escape, appending their bytes between the quotes to `out`, and stops
  // before anything else (a ']', another value, an error), which next()
  // then reads. What next() would read of them, without a token each: a
  // model file's demonstrations are such strings.
  void read_plain_strings(std::vector<std::string_view>& out);

  // A string's or key's bytes between its quotes, or a number's text.
  [[nodiscard]] std::string_view raw() const { return raw_; }
  // Whether raw() holds an escape (a backslash): text() then differs.
  [[nodiscard]] bool escaped() const { return escaped_; }
  // The string or key decoded: raw() when it has no escape, else the
  // decoded text, kept in `scratch`.
  [[nodiscard]] std::string_view text(std::string& scratch) const;
  // Where the last token read (by next() or peek()) starts.
  [[nodiscard]] JsonPosition position() const { return token_at_; }
  // The byte offset just past the last token consumed.
  [[nodiscard]] std::size_t end_offset() const { return token_end_; }
  [[nodiscard]] Location location(JsonPosition at) const {
    return json_location(file_, at);
  }
  [[nodiscard]] Location location() const { return location(token_at_); }
  [[nodiscard]] const std::string& file() const { return file_; }
  // An InputError at the last token.
  [[noreturn]] void fail(const std::string& what) const;

  // What a token is, for messages: "a string", "'{'", "the end of the text".
  [[nodiscard]] static std::string describe(JsonToken token);
  // The decoded form of a JSON string's bytes between its quotes, which
  // the reader has checked.
  static void decode(std::string_view raw, std::string& out);

 private:
  enum class Expect : std::uint8_t {
    value,             // a value (at the start, after ':', after ',' in an array)
    value_or_end,      // after '[': a value or ']'
    key_or_end,        // after '{': a key or '}'
    key,               // after ',' in an object
    separator_or_end,  // after a member or element: ',' or its closing bracket
    done,              // after the whole value
  };

  JsonToken read_token();
  JsonToken read_value_token();
  JsonToken read_key_token();
  JsonToken read_separator_or_end();
  JsonToken open(char bracket, JsonToken token);
  JsonToken close(JsonToken token);
  void after_value();
  void read_string();
  void read_escape(std::size_t& i);
  unsigned read_hex4(std::size_t i);
  void read_number();
  void read_literal(std::string_view word);
  void skip_space();
  // Past spaces, tabs, carriage returns and newlines from `pos`, counting
  // the lines.
  static void skip_space(std::string_view text, std::size_t& pos, std::size_t& line,
                         std::size_t& line_start);
  void mark_token();
  [[noreturn]] void fail_at(std::size_t offset, const std::string& what) const;
  // "expected `what`, got" what is at pos_ (a character, or the end).
  [[noreturn]] void unexpected(const std::string& what) const;

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t line_start_ = 0;
  std::vector<char> open_;  // the brackets open, '{' or '['
  Expect expect_ = Expect::value;
  bool one_value_ = false;  // read one value of a larger text: stop after it
  bool peeked_ = false;
  JsonToken token_ = JsonToken::end;
  JsonPosition token_at_;
  std::size_t token_end_ = 0;
  std::string_view raw_;
  bool escaped_ = false;
};

}  // namespace precon::detail
