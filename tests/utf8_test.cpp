// The one UTF-8 validator (src/util/utf8.hpp) against the specification:
// Unicode's table of well-formed byte sequences (Table 3-7), written out
// here as byte ranges, and the encoding of a code point by RFC 3629's table.
#include "util/utf8.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "precon/util/error.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

struct ByteRange {
  unsigned char low;
  unsigned char high;
};
using Row = std::vector<ByteRange>;

// Unicode 15, Table 3-7, "Well-Formed UTF-8 Byte Sequences".
const std::vector<Row>& well_formed_rows() {
  static const std::vector<Row> rows = {
      {{0x00, 0x7F}},
      {{0xC2, 0xDF}, {0x80, 0xBF}},
      {{0xE0, 0xE0}, {0xA0, 0xBF}, {0x80, 0xBF}},
      {{0xE1, 0xEC}, {0x80, 0xBF}, {0x80, 0xBF}},
      {{0xED, 0xED}, {0x80, 0x9F}, {0x80, 0xBF}},
      {{0xEE, 0xEF}, {0x80, 0xBF}, {0x80, 0xBF}},
      {{0xF0, 0xF0}, {0x90, 0xBF}, {0x80, 0xBF}, {0x80, 0xBF}},
      {{0xF1, 0xF3}, {0x80, 0xBF}, {0x80, 0xBF}, {0x80, 0xBF}},
      {{0xF4, 0xF4}, {0x80, 0x8F}, {0x80, 0xBF}, {0x80, 0xBF}},
  };
  return rows;
}

// Length of the well-formed sequence at text[i] by the table, 0 if none.
std::size_t table_length(const std::string& text, std::size_t i) {
  for (const Row& row : well_formed_rows()) {
    if (i + row.size() > text.size()) continue;
    bool match = true;
    for (std::size_t k = 0; k < row.size() && match; ++k) {
      auto b = static_cast<unsigned char>(text[i + k]);
      match = b >= row[k].low && b <= row[k].high;
    }
    if (match) return row.size();
  }
  return 0;
}

bool table_valid(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    std::size_t length = table_length(text, i);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

// RFC 3629, section 3: the bit patterns of one to four bytes.
std::string rfc_encode(char32_t code) {
  std::string out;
  auto push = [&](unsigned int b) { out += static_cast<char>(b); };
  if (code <= 0x7F) {
    push(code);
  } else if (code <= 0x7FF) {
    push(0xC0 | (code >> 6));
    push(0x80 | (code & 0x3F));
  } else if (code <= 0xFFFF) {
    push(0xE0 | (code >> 12));
    push(0x80 | ((code >> 6) & 0x3F));
    push(0x80 | (code & 0x3F));
  } else {
    push(0xF0 | (code >> 18));
    push(0x80 | ((code >> 12) & 0x3F));
    push(0x80 | ((code >> 6) & 0x3F));
    push(0x80 | (code & 0x3F));
  }
  return out;
}

// Bytes biased towards the interesting ones: lead and continuation bytes.
rc::Gen<std::string> utf8ish_text() {
  return rc::gen::container<std::string>(
      rc::gen::oneOf(rc::gen::inRange<char>(0x20, 0x7F),
                     rc::gen::map(rc::gen::inRange<int>(0x80, 0xC0),
                                  [](int b) { return static_cast<char>(b); }),
                     rc::gen::map(rc::gen::inRange<int>(0xC0, 0x100),
                                  [](int b) { return static_cast<char>(b); })));
}

// Whether a valid text holds U+0080..U+009F (C2 80..C2 9F).
bool has_c1_control(const std::string& text) {
  for (std::size_t i = 0; i + 1 < text.size(); ++i) {
    auto second = static_cast<unsigned char>(text[i + 1]);
    if (static_cast<unsigned char>(text[i]) == 0xC2 && second < 0xA0) return true;
  }
  return false;
}

RC_GTEST_PROP(Utf8, ValidExactlyWhenTheTableSaysSo, ()) {
  std::string text = *utf8ish_text();
  RC_ASSERT(detail::valid_utf8(text) == table_valid(text));
}

RC_GTEST_PROP(Utf8, DecodesWhatTheRfcEncodes, ()) {
  auto code =
      *rc::gen::suchThat(rc::gen::inRange<std::uint32_t>(0, 0x110000),
                         [](std::uint32_t c) { return c < 0xD800 || c > 0xDFFF; });
  std::string text = rfc_encode(code);
  detail::Utf8Char c = detail::decode_utf8(text, 0);
  RC_ASSERT(c.length == text.size());
  RC_ASSERT(static_cast<std::uint32_t>(c.code) == code);
  std::string appended;
  detail::append_utf8(appended, code);
  RC_ASSERT(appended == text);
}

TEST(Utf8, RejectsSurrogatesOverlongFormsAndPastTheLastCodePoint) {
  EXPECT_FALSE(detail::valid_utf8("\xED\xA0\x80"));      // U+D800
  EXPECT_FALSE(detail::valid_utf8("\xC0\xAF"));          // overlong '/'
  EXPECT_FALSE(detail::valid_utf8("\xE0\x80\xAF"));      // overlong '/'
  EXPECT_FALSE(detail::valid_utf8("\xF4\x90\x80\x80"));  // U+110000
  EXPECT_FALSE(detail::valid_utf8("\xE2\x82"));          // truncated
  EXPECT_FALSE(detail::valid_utf8("\x80"));              // a continuation alone
  EXPECT_TRUE(detail::valid_utf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x8D\xAA"));
}

// Every caller reads UTF-8 through the one validator: the text checks and
// the messages' printable() agree with the table on where a text is broken.
RC_GTEST_PROP(Utf8, TextChecksAndPrintableAgreeWithTheTable, ()) {
  std::string text = *utf8ish_text();
  bool threw = false;
  try {
    detail::check_text(text, "t.txt", detail::kUnlimitedLine);
  } catch (const InputError&) {
    threw = true;
  }
  RC_ASSERT(threw == !table_valid(text));
  // printable() keeps a text of whole characters that are not controls as
  // it is, and escapes a text that is not UTF-8.
  if (!table_valid(text)) {
    RC_ASSERT(printable(text).find("\\x") != std::string::npos);
  } else if (!has_c1_control(text)) {
    RC_ASSERT(printable(text) == text);
  }
}

}  // namespace
}  // namespace precon
