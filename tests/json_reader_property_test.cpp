// The JSON reader (src/formats/json/json_reader.hpp) accepts exactly the
// texts RFC 8259 says are JSON. The oracle is the RFC's grammar written out
// here as a recognizer (section 2 to 7, with UTF-8 per RFC 3629 section 4
// and the limits section 9 lets a reader set, which the reader documents:
// nesting depth and a number's range), not another parser. Random valid
// documents are accepted with the tokens they were written with, and every
// single-byte change of them is accepted or refused as the grammar says,
// refusals at a line and column.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "formats/json/json_reader.hpp"
#include "precon/util/error.hpp"

namespace precon::json_reader_test {
namespace {

using detail::JsonReader;
using detail::JsonToken;

// RFC 8259 as a recognizer over bytes. Each function takes a position and
// returns the position past what it matched, or npos.
class Grammar {
 public:
  static constexpr std::size_t npos = std::string::npos;
  explicit Grammar(std::string_view text) : s_(text) {}

  // JSON-text = ws value ws (section 2), after an optional byte-order mark
  // (section 8.1: a reader MAY ignore one).
  bool accepts() {
    std::size_t i = s_.starts_with("\xEF\xBB\xBF") ? 3 : 0;
    i = value(ws(i), 0);
    return i != npos && ws(i) == s_.size();
  }

 private:
  // ws = *( %x20 / %x09 / %x0A / %x0D )
  std::size_t ws(std::size_t i) const {
    while (i < s_.size() &&
           (s_[i] == ' ' || s_[i] == '\t' || s_[i] == '\n' || s_[i] == '\r'))
      ++i;
    return i;
  }
  bool at(std::size_t i, char c) const { return i < s_.size() && s_[i] == c; }
  bool digit(std::size_t i) const {
    return i < s_.size() && s_[i] >= '0' && s_[i] <= '9';
  }

  // value = false / null / true / object / array / number / string
  std::size_t value(std::size_t i, std::size_t depth) {
    if (i >= s_.size()) return npos;
    for (std::string_view literal : {"false", "null", "true"})
      if (s_.substr(i, literal.size()) == literal) return i + literal.size();
    if (s_[i] == '{' || s_[i] == '[') {
      if (depth == JsonReader::kMaxDepth) return npos;  // the depth limit (section 9)
      return s_[i] == '{' ? object(i, depth + 1) : array(i, depth + 1);
    }
    if (s_[i] == '"') return string(i);
    return number(i);
  }

  // object = begin-object [ member *( value-separator member ) ] end-object
  // member = string name-separator value
  std::size_t object(std::size_t i, std::size_t depth) {
    i = ws(i + 1);
    if (at(i, '}')) return i + 1;
    while (true) {
      i = string(i);
      if (i == npos) return npos;
      i = ws(i);
      if (!at(i, ':')) return npos;
      i = value(ws(i + 1), depth);
      if (i == npos) return npos;
      i = ws(i);
      if (at(i, '}')) return i + 1;
      if (!at(i, ',')) return npos;
      i = ws(i + 1);
    }
  }

  // array = begin-array [ value *( value-separator value ) ] end-array
  std::size_t array(std::size_t i, std::size_t depth) {
    i = ws(i + 1);
    if (at(i, ']')) return i + 1;
    while (true) {
      i = value(i, depth);
      if (i == npos) return npos;
      i = ws(i);
      if (at(i, ']')) return i + 1;
      if (!at(i, ',')) return npos;
      i = ws(i + 1);
    }
  }

  // number = [ minus ] int [ frac ] [ exp ]; int = zero / ( digit1-9 *DIGIT );
  // frac = decimal-point 1*DIGIT; exp = e [ minus / plus ] 1*DIGIT. Its value
  // must be within a double's range (section 9 lets a reader refuse it).
  std::size_t number(std::size_t begin) {
    std::size_t i = begin;
    if (at(i, '-')) ++i;
    if (at(i, '0')) {
      ++i;
    } else if (digit(i)) {
      while (digit(i)) ++i;
    } else {
      return npos;
    }
    if (at(i, '.')) {
      if (!digit(++i)) return npos;
      while (digit(i)) ++i;
    }
    if (at(i, 'e') || at(i, 'E')) {
      ++i;
      if (at(i, '-') || at(i, '+')) ++i;
      if (!digit(i)) return npos;
      while (digit(i)) ++i;
    }
    std::string copy(s_.substr(begin, i - begin));
    if (!std::isfinite(std::strtod(copy.c_str(), nullptr))) return npos;
    return i;
  }

  // string = quotation-mark *char quotation-mark; char = unescaped / escape
  // ( %x22 / %x5C / %x2F / %x62 / %x66 / %x6E / %x72 / %x74 / %x75 4HEXDIG );
  // unescaped = %x20-21 / %x23-5B / %x5D-10FFFF, as UTF-8 (section 8.1).
  // Section 8.2: a \u escape of a surrogate stands for a character only as
  // a high one followed by a low one; the reader refuses the others.
  std::size_t string(std::size_t i) {
    if (!at(i, '"')) return npos;
    ++i;
    while (i < s_.size()) {
      auto c = static_cast<unsigned char>(s_[i]);
      if (c == '"') return i + 1;
      if (c == '\\') {
        if (i + 1 >= s_.size()) return npos;
        char e = s_[i + 1];
        if (std::string_view("\"\\/bfnrt").find(e) != std::string_view::npos) {
          i += 2;
          continue;
        }
        if (e != 'u') return npos;
        long code = hex4(i + 2);
        if (code < 0) return npos;
        i += 6;
        if (code >= 0xDC00 && code <= 0xDFFF) return npos;
        if (code >= 0xD800 && code <= 0xDBFF) {
          if (!at(i, '\\') || !at(i + 1, 'u')) return npos;
          long low = hex4(i + 2);
          if (low < 0xDC00 || low > 0xDFFF) return npos;
          i += 6;
        }
        continue;
      }
      if (c < 0x20) return npos;
      std::size_t length = utf8_length(i);
      if (length == 0) return npos;
      i += length;
    }
    return npos;
  }

  long hex4(std::size_t i) const {
    if (i + 4 > s_.size()) return -1;
    long value = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      char h = s_[i + k];
      int v = h >= '0' && h <= '9'   ? h - '0'
              : h >= 'a' && h <= 'f' ? h - 'a' + 10
              : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                     : -1;
      if (v < 0) return -1;
      value = value * 16 + v;
    }
    return value;
  }

  // RFC 3629 section 4, UTF8-char, as its byte ranges; 0 when not one.
  std::size_t utf8_length(std::size_t i) const {
    auto b = [&](std::size_t k) {
      return i + k < s_.size() ? static_cast<unsigned char>(s_[i + k]) : 0x100u;
    };
    auto tail = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
      return b(k) >= lo && b(k) <= hi;
    };
    unsigned lead = b(0);
    if (lead <= 0x7F) return 1;
    if (lead >= 0xC2 && lead <= 0xDF) return tail(1) ? 2 : 0;
    if (lead == 0xE0) return tail(1, 0xA0, 0xBF) && tail(2) ? 3 : 0;
    if ((lead >= 0xE1 && lead <= 0xEC) || lead == 0xEE || lead == 0xEF)
      return tail(1) && tail(2) ? 3 : 0;
    if (lead == 0xED) return tail(1, 0x80, 0x9F) && tail(2) ? 3 : 0;
    if (lead == 0xF0) return tail(1, 0x90, 0xBF) && tail(2) && tail(3) ? 4 : 0;
    if (lead >= 0xF1 && lead <= 0xF3) return tail(1) && tail(2) && tail(3) ? 4 : 0;
    if (lead == 0xF4) return tail(1, 0x80, 0x8F) && tail(2) && tail(3) ? 4 : 0;
    return 0;
  }

  std::string_view s_;
};

// A random document and the tokens it was written with ("{", "k:name",
// "s:text", "n:12", "t", "f", "z" for null, "}", "[", "]"), strings decoded.
struct Document {
  std::string text;
  std::vector<std::string> tokens;
};

// Characters a string may hold, raw or escaped, and what each stands for.
struct Piece {
  std::string written;
  std::string decoded;
};
const std::vector<Piece>& pieces() {
  static const std::vector<Piece> list = {{"a", "a"},
                                          {"Z", "Z"},
                                          {" ", " "},
                                          {"\\\"", "\""},
                                          {"\\\\", "\\"},
                                          {"\\/", "/"},
                                          {"\\b", "\b"},
                                          {"\\f", "\f"},
                                          {"\\n", "\n"},
                                          {"\\r", "\r"},
                                          {"\\t", "\t"},
                                          {"\\u0041", "A"},
                                          {"\\u00e9", "\xC3\xA9"},
                                          {"\\u20AC", "\xE2\x82\xAC"},
                                          {"\\uD83D\\uDE00", "\xF0\x9F\x98\x80"},
                                          {"\xC3\xA9", "\xC3\xA9"},
                                          {"\xE2\x82\xAC", "\xE2\x82\xAC"},
                                          {"\xF0\x9F\x98\x80", "\xF0\x9F\x98\x80"},
                                          {"\x7F", "\x7F"},
                                          {"/", "/"}};
  return list;
}

rc::Gen<std::string> whitespace() {
  return rc::gen::map(rc::gen::container<std::vector<int>>(*rc::gen::inRange(0, 3),
                                                           rc::gen::inRange(0, 4)),
                      [](const std::vector<int>& picks) {
                        std::string out;
                        for (int p : picks) out += " \t\n\r"[p];
                        return out;
                      });
}

void write_string(Document& doc, const std::string& kind) {
  int length = *rc::gen::inRange(0, 6);
  std::string written;
  std::string decoded;
  for (int k = 0; k < length; ++k) {
    const Piece& piece = *rc::gen::elementOf(pieces());
    written += piece.written;
    decoded += piece.decoded;
  }
  doc.text += "\"" + written + "\"";
  doc.tokens.push_back(kind + decoded);
}

void write_number(Document& doc) {
  std::string number = *rc::gen::element<std::string>("0", "-0", "7", "-12", "305");
  if (*rc::gen::inRange(0, 3) == 0)
    number += "." + *rc::gen::element<std::string>("0", "5", "25", "000123");
  if (*rc::gen::inRange(0, 3) == 0)
    number += *rc::gen::element<std::string>("e", "E", "e+", "E-", "e-") +
              *rc::gen::element<std::string>("0", "3", "12", "300");
  doc.text += number;
  doc.tokens.push_back("n:" + number);
}

void write_value(Document& doc, int depth) {
  int kind =
      depth == 0 ? *rc::gen::inRange(5, 7) : *rc::gen::inRange(0, depth < 4 ? 7 : 5);
  switch (kind) {
    case 0:
      write_string(doc, "s:");
      break;
    case 1:
      write_number(doc);
      break;
    case 2: {
      int which = *rc::gen::inRange(0, 3);
      doc.text += std::string(which == 0 ? "true" : which == 1 ? "false" : "null");
      doc.tokens.push_back(which == 0 ? "t" : which == 1 ? "f" : "z");
      break;
    }
    case 3:
    case 4:
      write_number(doc);
      break;
    case 5:
    case 6: {
      bool object = kind == 5;
      doc.text += object ? "{" : "[";
      doc.tokens.push_back(object ? "{" : "[");
      int count = depth == 0 ? *rc::gen::inRange(1, 6) : *rc::gen::inRange(0, 5);
      for (int m = 0; m < count; ++m) {
        if (m > 0) doc.text += ",";
        doc.text += *whitespace();
        if (object) {
          write_string(doc, "k:");
          doc.text += *whitespace() + ":" + *whitespace();
        }
        write_value(doc, depth + 1);
        doc.text += *whitespace();
      }
      doc.text += object ? "}" : "]";
      doc.tokens.push_back(object ? "}" : "]");
    }
  }
}

Document random_document() {
  Document doc;
  doc.text = *whitespace();
  write_value(doc, 0);
  doc.text += *whitespace();
  return doc;
}

// The reader's tokens of `text` (as Document writes them), or nothing and
// `error` set. With `plain`, the strings read_plain_strings takes before
// each token (the positions of the tokens after them noted, as an error's
// place depends on them).
std::vector<std::string> read_tokens(std::string_view text, std::string& error,
                                     bool plain = false) {
  std::vector<std::string> out;
  try {
    JsonReader reader(text, "t.json");
    std::string scratch;
    std::vector<std::string_view> strings;
    while (true) {
      if (plain) {
        strings.clear();
        reader.read_plain_strings(strings);
        for (std::string_view s : strings) out.push_back("s:" + std::string(s));
      }
      JsonToken token = reader.next();
      switch (token) {
        case JsonToken::begin_object:
          out.push_back("{");
          break;
        case JsonToken::end_object:
          out.push_back("}");
          break;
        case JsonToken::begin_array:
          out.push_back("[");
          break;
        case JsonToken::end_array:
          out.push_back("]");
          break;
        case JsonToken::key:
          out.push_back("k:" + std::string(reader.text(scratch)));
          break;
        case JsonToken::string:
          out.push_back("s:" + std::string(reader.text(scratch)));
          break;
        case JsonToken::number:
          out.push_back("n:" + std::string(reader.raw()));
          break;
        case JsonToken::true_value:
          out.push_back("t");
          break;
        case JsonToken::false_value:
          out.push_back("f");
          break;
        case JsonToken::null_value:
          out.push_back("z");
          break;
        case JsonToken::end:
          return out;
      }
    }
  } catch (const InputError& e) {
    RC_ASSERT(e.where().line > 0);
    RC_ASSERT(e.where().column > 0);
    error = e.what();
    return {};
  }
}

RC_GTEST_PROP(JsonReader, AcceptsRandomDocumentsWithTheirTokens, ()) {
  Document doc = random_document();
  RC_CLASSIFY(doc.tokens.size() > 4, "more than 4 tokens");
  RC_ASSERT(Grammar(doc.text).accepts());
  std::string error;
  RC_ASSERT(read_tokens(doc.text, error) == doc.tokens);
  RC_ASSERT(error.empty());
}

RC_GTEST_PROP(JsonReader, AcceptsAChangedDocumentExactlyWhenTheGrammarDoes, ()) {
  std::string text = random_document().text;
  std::size_t at = *rc::gen::inRange<std::size_t>(0, text.size() + 1);
  char byte = *rc::gen::oneOf(
      rc::gen::element('{', '}', '[', ']', ',', ':', '"', '\\', '/', '*', ' ', '\n',
                       '\x0B', '\0', '\x1F', '-', '+', '.', 'e', 'E', '0', '1', 'u', 'D',
                       'x', 't', 'n', '\x80', '\xBF', '\xC0', '\xC3', '\xED', '\xF0',
                       '\xF4', '\xFF'),
      rc::gen::arbitrary<char>());
  switch (*rc::gen::inRange(0, 3)) {
    case 0:
      text.insert(at, 1, byte);
      break;
    case 1:
      if (at < text.size()) text.erase(at, 1);
      break;
    default:
      if (at < text.size()) text[at] = byte;
  }
  std::string error;
  const std::vector<std::string> tokens = read_tokens(text, error);
  RC_CLASSIFY(error.empty(), "still JSON");
  RC_ASSERT(error.empty() == Grammar(text).accepts());
  // Strings taken many at a time are the tokens, and the same error.
  std::string plain_error;
  RC_ASSERT(read_tokens(text, plain_error, true) == tokens);
  RC_ASSERT(plain_error == error);
}

// Arrays of plain strings read many at a time: the tokens one at a time
// give, an error at the same place.
RC_GTEST_PROP(JsonReader, PlainStringsReadManyAtATimeAreTheTokens, ()) {
  std::string text = "[";
  const std::size_t n = *rc::gen::inRange<std::size_t>(0, 12);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) text += *rc::gen::element<std::string>(",", ", ", ",\n    ", " ,\n");
    text += "\"" +
            *rc::gen::container<std::string>(rc::gen::element(
                'a', 'b', '(', ')', ' ', '1', '\\', '"', '\xC3', '\n', '/', '.')) +
            "\"";
  }
  text += *rc::gen::element<std::string>("]", "\n]", ",]", "", "]]", " 1]");
  std::string error;
  const std::vector<std::string> tokens = read_tokens(text, error);
  std::string plain_error;
  RC_ASSERT(read_tokens(text, plain_error, true) == tokens);
  RC_ASSERT(plain_error == error);
}

// What the grammar leaves to the reader: its limits and its messages.
std::string error_of(std::string_view text) {
  std::string error;
  read_tokens(text, error);
  return error;
}

TEST(JsonReaderErrors, SayWhereAndWhatWasExpected) {
  EXPECT_EQ(error_of("[1,]"), "t.json:1:4: invalid JSON: expected a value, got ']'");
  EXPECT_EQ(error_of("{\"a\": 1,}"),
            "t.json:1:9: invalid JSON: expected a key (a string), got '}'");
  EXPECT_EQ(error_of("{\"a\" 1}"),
            "t.json:1:6: invalid JSON: expected ':' after the key, got '1'");
  EXPECT_EQ(error_of("[1 2]"), "t.json:1:4: invalid JSON: expected ',' or ']', got '2'");
  EXPECT_EQ(
      error_of("\n  01"),
      "t.json:2:4: invalid JSON: expected the end of the text after the JSON value, "
      "got '1'");
  EXPECT_EQ(error_of("// c\n1"), "t.json:1:1: invalid JSON: expected a value, got '/'");
  EXPECT_EQ(error_of("\"\\ud800\""),
            "t.json:1:2: invalid JSON: \\ud800 starts a surrogate pair: expected \\uDC00 "
            "to \\uDFFF after it");
  EXPECT_EQ(error_of("\"\\udc00\""),
            "t.json:1:2: invalid JSON: \\udc00 is the second half of a surrogate pair, "
            "without the first");
  EXPECT_EQ(error_of("\"a\xC3\""), "t.json:1:3: invalid UTF-8");
  EXPECT_EQ(error_of("\"a\tb\""),
            "t.json:1:3: invalid JSON: a control character in a string: expected it "
            "escaped (\\n, \\t, \\u0001, ...)");
  EXPECT_EQ(error_of("[\"abc"),
            "t.json:1:2: invalid JSON: a string without its closing '\"'");
  EXPECT_EQ(error_of(std::string_view("[1\0]", 4)),
            "t.json:1:3: binary data (a NUL byte): expected a text file");
  EXPECT_EQ(error_of("[1e400]"),
            "t.json:1:2: invalid JSON: number out of range (beyond 1.8e308): 1e400");
  EXPECT_EQ(error_of("[-]"),
            "t.json:1:3: invalid JSON: expected a digit after '-', got ']'");
  EXPECT_EQ(error_of("tru"), "t.json:1:1: invalid JSON: expected a value, got 't'");
  EXPECT_EQ(error_of(""),
            "t.json:1:1: invalid JSON: expected a value, got the end of the text");
}

TEST(JsonReaderErrors, NestingIsBounded) {
  std::string deep(JsonReader::kMaxDepth, '[');
  deep += std::string(JsonReader::kMaxDepth, ']');
  EXPECT_EQ(error_of(deep), "");
  std::string deeper(JsonReader::kMaxDepth + 1, '[');
  EXPECT_EQ(error_of(deeper), "t.json:1:" + std::to_string(JsonReader::kMaxDepth + 1) +
                                  ": nested too deeply (more than " +
                                  std::to_string(JsonReader::kMaxDepth) +
                                  " levels of brackets)");
}

// A part of a text read again on its own: one value, positions as in the
// whole text.
TEST(JsonReader, ReadsOnePartAgainWithItsPositions) {
  std::string text = "{\"a\": [1,\n  2], \"b\": x}";
  JsonReader reader(text, "t.json", detail::JsonPosition{6, 1, 0});
  EXPECT_EQ(reader.next(), JsonToken::begin_array);
  EXPECT_EQ(reader.next(), JsonToken::number);
  EXPECT_EQ(reader.next(), JsonToken::number);
  EXPECT_EQ(reader.location().to_string(), "t.json:2:3");
  EXPECT_EQ(reader.next(), JsonToken::end_array);
  EXPECT_EQ(reader.next(), JsonToken::end);
}

// Text json_plain_text or json_as_is calls writable as it is: nlohmann
// writes exactly its bytes between quotes; for any other text it writes
// something else or refuses it (oracle: nlohmann::json's own dump, what
// check's JSON writer must equal).
RC_GTEST_PROP(JsonText, WhatIsWrittenAsItIsIsWhatNlohmannWritesUnchanged, ()) {
  const std::string text = *rc::gen::oneOf(
      rc::gen::container<std::string>(
          rc::gen::element<char>('a', ' ', '~', '"', '\\', '\x01', '\x1f', '\x7f', '\xe2',
                                 '\x86', '\x92', '\xc3', '\xa9', '\xff')),
      rc::gen::map(
          rc::gen::container<std::vector<std::string>>(rc::gen::element<std::string>(
              "b19", " \xe2\x86\x92 ", "caf\xc3\xa9", " ", "\"", "\\", "\n")),
          [](const std::vector<std::string>& parts) {
            std::string out;
            for (const auto& p : parts) out += p;
            return out;
          }));
  std::optional<std::string> dumped;
  try {
    dumped = nlohmann::json(text).dump();
  } catch (const nlohmann::json::exception&) {
  }
  const bool unchanged = dumped && *dumped == "\"" + text + "\"";
  RC_ASSERT(detail::json_as_is(text) == unchanged);
  if (detail::json_plain_text(text)) RC_ASSERT(unchanged);
}

}  // namespace
}  // namespace precon::json_reader_test
