// The escapers (util/markup.hpp) against their languages: what they write
// reads back, by each language's rules written out here, to the text given.
#include "util/markup.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <optional>
#include <string>

namespace precon {
namespace {

// What an attribute value in either quote reads as, by one language's
// rules: its named references, decimal character references (of the
// characters below U+0080), and the raw characters it does not allow.
// nullopt: the value is not well-formed.
struct MarkupRules {
  bool apos_entity;        // XML has &apos;, HTML 4 does not
  bool raw_whitespace_ok;  // XML's attribute-value normalization (3.3.3)
                           // would turn a raw tab or newline into a space
};

std::optional<std::string> read_attribute(const std::string& value, MarkupRules rules) {
  std::string out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    char c = value[i];
    if (c == '<' || c == '"' || c == '\'') return std::nullopt;
    if (!rules.raw_whitespace_ok && (c == '\t' || c == '\n' || c == '\r'))
      return std::nullopt;
    if (c != '&') {
      out += c;
      continue;
    }
    std::size_t semi = value.find(';', i);
    if (semi == std::string::npos) return std::nullopt;
    std::string ref = value.substr(i + 1, semi - i - 1);
    if (ref == "amp")
      out += '&';
    else if (ref == "lt")
      out += '<';
    else if (ref == "gt")
      out += '>';
    else if (ref == "quot")
      out += '"';
    else if (ref == "apos" && rules.apos_entity)
      out += '\'';
    else if (ref.size() > 1 && ref[0] == '#' && ref[1] != 'x')
      out += static_cast<char>(std::stoi(ref.substr(1)));
    else
      return std::nullopt;
    i = semi;
  }
  return out;
}

// XML 1.0: the five predefined entities (section 4.6) and decimal character
// references (section 4.1); a raw tab or newline is not kept.
std::optional<std::string> read_xml_attribute(const std::string& value) {
  return read_attribute(value,
                        MarkupRules{.apos_entity = true, .raw_whitespace_ok = false});
}

// HTML 4: amp, lt, gt, quot and numeric references; `'` and `"` raw would
// end an attribute value, `<` and `&` may open markup.
std::optional<std::string> read_html(const std::string& value) {
  return read_attribute(value,
                        MarkupRules{.apos_entity = false, .raw_whitespace_ok = true});
}

// Printable ASCII with the markup characters and whitespace, often.
rc::Gen<std::string> markup_text() {
  return rc::gen::container<std::string>(rc::gen::oneOf(
      rc::gen::element('&', '<', '>', '"', '\'', '\t', '\n', '\r', ';', '#'),
      rc::gen::inRange<char>(0x20, 0x7F)));
}

RC_GTEST_PROP(Markup, XmlEscapedTextReadsBackAsAnAttributeValue, ()) {
  std::string text = *markup_text();
  RC_ASSERT(read_xml_attribute(xml_escape(text)) == std::optional<std::string>(text));
}

RC_GTEST_PROP(Markup, HtmlEscapedTextReadsBack, ()) {
  std::string text = *markup_text();
  RC_ASSERT(read_html(html_escape(text)) == std::optional<std::string>(text));
}

TEST(Markup, EachLanguageWritesTheApostropheItsOwnWay) {
  EXPECT_EQ(xml_escape("a'b\"c<d>&e"), "a&apos;b&quot;c&lt;d&gt;&amp;e");
  EXPECT_EQ(html_escape("a'b\"c<d>&e"), "a&#39;b&quot;c&lt;d&gt;&amp;e");
  // XML 1.0 cannot write the other C0 controls: U+FFFD instead.
  EXPECT_EQ(xml_escape(std::string("a\x01z")), "a\xEF\xBF\xBDz");
  EXPECT_EQ(html_escape("line\nbreak\ttab"), "line\nbreak\ttab");
  EXPECT_EQ(xml_escape("caf\xC3\xA9"), "caf\xC3\xA9");
}

}  // namespace
}  // namespace precon
