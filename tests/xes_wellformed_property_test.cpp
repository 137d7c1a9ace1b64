// The XES reader's XML, checked against the XML 1.0 specification rather than
// against a second parser (issue 30, "one tokenizer"). A generator writes
// random well-formed XES documents from XML's grammar (a byte-order mark, the
// XML declaration, comments, processing instructions, CDATA sections,
// character data, white space wherever S may be, attributes in ' or " with
// their characters written literally, as the five entities or as decimal and
// hexadecimal character references, names with or without a prefix) and
// knows the traces each must give; the reader must give exactly them, read
// whole, in chunks of any size or gzipped. Then one rule of well-formedness
// is broken at a place the generator knows (an end tag that does not match,
// an attribute twice, a bad reference, '<' in a value, bytes that are not
// UTF-8 or not XML characters, text or a second root outside the root, '--'
// in a comment, the text cut short): the reader must throw an InputError at
// that line and column, whatever the chunks, and nothing else.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "formats/event_log/activity_names.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/util/error.hpp"
#include "tests/gzip_support.hpp"
#include "util/utf8.hpp"

namespace precon {
namespace xes_wellformed_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

// Activity names: punctuation, XML's five special characters, white space
// (which an attribute value normalizes when written literally), Unicode.
const std::vector<std::string> kNames = {
    "Add flour",   "stir, twice", "say \"hi\"",
    "Caf\xC3\xA9", "1st step",    "b_c",
    "pour\nmilk",  "tab\there",   "x",
    "a-b",         "&lt;tag&gt;", "\xE6\x97\xA5\xE6\x9C\xAC",
    "a<b>c",       "it's",        "\xF0\x9F\x98\x80",
    "q&a",         "cr\r\nlf",    "F"};

// Text for comments, PIs, CDATA and character data: no '-', '?', ']', '/'
// or '=', so none of them ends early, and the places recorded stay unique.
const std::vector<std::string> kFiller = {
    "a", "Zz", "0", " ", "\n", "\t",  "\xC3\xA9", "\xE6\x97\xA5", "\xF0\x9F\x98\x80",
    "&", "<",  ">", "'", "\"", "x y", "\xC2\x85"};

// The character at text[i] (valid UTF-8), i moved past it.
std::uint32_t decode(const std::string& text, std::size_t& i) {
  detail::Utf8Char c = detail::decode_utf8(text, i);
  i += c.length;
  return c.code;
}

std::string hex(std::uint32_t cp, bool upper) {
  const char* digits = upper ? "0123456789ABCDEF" : "0123456789abcdef";
  std::string out;
  do {
    out.insert(out.begin(), digits[cp % 16]);
    cp /= 16;
  } while (cp != 0);
  return out;
}

// A document being written, what it must give, and places to break it.
struct Doc {
  std::string text;
  std::string expected;               // as outcome() writes a log
  std::vector<std::size_t> values;    // just inside an event name's value
  std::vector<std::size_t> end_tags;  // the '<' of an end tag in the root
  std::vector<std::size_t>
      attributes;              // after the last attribute of an attribute element
  std::size_t root_start = 0;  // the root's '<'
  std::size_t root_end = 0;    // just after the root's end tag
};

class Generator {
 public:
  Doc make() {
    prefix_ = *rc::gen::element(std::string(), std::string("xes:"));
    if (*rc::gen::inRange(0, 4) == 0) put("\xEF\xBB\xBF");
    if (*rc::gen::inRange(0, 2) == 0) declaration();
    misc();
    doc_.root_start = doc_.text.size();
    put("<" + prefix_ + "log");
    if (*rc::gen::inRange(0, 2) == 0) attribute("xes.version", "1849-2016");
    if (!prefix_.empty())
      attribute("xmlns:xes", "http://www.xes-standard.org/");
    else if (*rc::gen::inRange(0, 2) == 0)
      attribute("xmlns", "http://www.xes-standard.org/");
    put(space(false) + ">");
    content();
    std::string log_name;
    if (*rc::gen::inRange(0, 2) == 0) {
      log_name = *rc::gen::elementOf(kNames);
      log_name = attribute_element("string", "concept:name", log_name, false);
      content();
    }
    std::string traces;
    int count = *rc::gen::inRange(1, 5);
    for (int t = 0; t < count; ++t) traces += trace();
    end("log");
    doc_.root_end = doc_.text.size();
    misc();
    doc_.expected = log_name + "\n" + traces;
    return doc_;
  }

 private:
  void put(const std::string& s) { doc_.text += s; }
  [[nodiscard]] int line() const {
    return 1 + static_cast<int>(std::count(doc_.text.begin(), doc_.text.end(), '\n'));
  }

  // XML's S, or nothing when not required.
  static std::string space(bool required) {
    static const std::vector<std::string> kSpaces = {" ",  "\n",   "\t",
                                                     "  ", "\r\n", "\n  "};
    std::string out;
    int n = *rc::gen::inRange(required ? 1 : 0, 3);
    for (int i = 0; i < n; ++i) out += *rc::gen::elementOf(kSpaces);
    return out;
  }
  static std::string eq() { return space(false) + "=" + space(false); }
  static std::string filler() {
    std::string out;
    int n = *rc::gen::inRange(0, 5);
    for (int i = 0; i < n; ++i) out += *rc::gen::elementOf(kFiller);
    return out;
  }
  static char quote() { return *rc::gen::element('"', '\''); }

  void declaration() {
    char q = quote();
    put("<?xml" + space(true) + "version" + eq() + q + "1.0" + q);
    if (*rc::gen::inRange(0, 2) == 0) {
      q = quote();
      put(space(true) + "encoding" + eq() + q +
          *rc::gen::element(std::string("UTF-8"), std::string("utf-8"),
                            std::string("Utf-8")) +
          q);
    }
    if (*rc::gen::inRange(0, 2) == 0) {
      q = quote();
      put(space(true) + "standalone" + eq() + q +
          *rc::gen::element(std::string("yes"), std::string("no")) + q);
    }
    put(space(false) + "?>");
  }

  void comment() { put("<!--" + filler() + "-->"); }
  void instruction() {
    std::string target =
        *rc::gen::element(std::string("pi"), std::string("xml-stylesheet"),
                          std::string("t_1"), std::string("\xC3\xA9t\xC3\xA9"));
    put("<?" + target + (*rc::gen::inRange(0, 2) == 0 ? space(true) + filler() : "") +
        "?>");
  }
  // Comments, PIs and white space: what may come before and after the root.
  void misc() { pieces(false); }
  // What may come between elements: misc, CDATA, character data.
  void content() { pieces(true); }
  // Up to two pieces of misc, or of content when `in_element`.
  void pieces(bool in_element) {
    int n = *rc::gen::inRange(0, 3);
    for (int i = 0; i < n; ++i) {
      int kind = *rc::gen::inRange(0, in_element ? 6 : 3);
      if (kind == 0) {
        comment();
      } else if (kind == 1) {
        instruction();
      } else if (in_element && kind == 2) {
        put("<![CDATA[" + filler() + "]]>");
      } else if (in_element && kind == 3) {
        put(text(filler()));
      } else {
        put(space(true));
      }
    }
  }

  // `value` as XML text: '<' and '&' escaped, other characters perhaps as
  // references.
  static std::string text(const std::string& value) {
    std::string out;
    for (std::size_t i = 0; i < value.size();) {
      std::size_t from = i;
      std::uint32_t cp = decode(value, i);
      int how = *rc::gen::inRange(0, 4);
      if (cp == '<' || cp == '&' || how == 3)
        out += "&#" + std::to_string(cp) + ";";
      else
        out += value.substr(from, i - from);
    }
    return out;
  }

  // `value` in an attribute quoted by `q`; `expected` gets what XML reads.
  static std::string encoded(const std::string& value, char q, std::string& expected) {
    std::string out;
    bool after_cr = false;  // a literal CR just written
    for (std::size_t i = 0; i < value.size();) {
      std::size_t from = i;
      std::uint32_t cp = decode(value, i);
      std::string literal = value.substr(from, i - from);
      int how = *rc::gen::inRange(0, 6);
      bool special = cp == '<' || cp == '&' || cp == static_cast<std::uint32_t>(q);
      bool white = cp == '\t' || cp == '\n' || cp == '\r';
      if (how <= 2 && !special) {
        out += literal;
        // White space is normalized: each a space, CR LF one.
        if (white) {
          if (!(cp == '\n' && after_cr)) expected += ' ';
        } else {
          expected += literal;
        }
        after_cr = cp == '\r';
        continue;
      }
      after_cr = false;
      expected += literal;
      const char* entity = cp == '&'    ? "&amp;"
                           : cp == '<'  ? "&lt;"
                           : cp == '>'  ? "&gt;"
                           : cp == '"'  ? "&quot;"
                           : cp == '\'' ? "&apos;"
                                        : nullptr;
      if (how == 3 && entity != nullptr) {
        out += entity;
      } else if (how == 4 || (how == 3 && entity == nullptr)) {
        out += "&#" +
               std::string(static_cast<std::size_t>(*rc::gen::inRange(0, 3)), '0') +
               std::to_string(cp) + ";";
      } else {
        out += "&#x" +
               std::string(static_cast<std::size_t>(*rc::gen::inRange(0, 2)), '0') +
               hex(cp, *rc::gen::arbitrary<bool>()) + ";";
      }
    }
    return out;
  }

  // ` name = "value"`; the value's first byte when `record`.
  void attribute(const std::string& name, const std::string& value, bool record = false) {
    std::string ignored;
    char q = quote();
    put(space(true) + name + eq() + q);
    if (record) doc_.values.push_back(doc_.text.size());
    put(encoded(value, q, ignored) + q);
  }

  // <TYPE key="KEY" value="VALUE"/> in either order, perhaps with an end tag;
  // the value as read.
  std::string attribute_element(const std::string& type, const std::string& key,
                                const std::string& value, bool record) {
    put("<" + prefix_ + type);
    std::string expected;
    char q = quote();
    std::string value_text = space(true) + "value" + eq() + q;
    bool value_first = *rc::gen::arbitrary<bool>();
    if (value_first) {
      put(value_text);
      if (record) doc_.values.push_back(doc_.text.size());
      put(encoded(value, q, expected) + q);
      attribute("key", key);
    } else {
      attribute("key", key);
      put(value_text);
      if (record) doc_.values.push_back(doc_.text.size());
      put(encoded(value, q, expected) + q);
    }
    if (record) doc_.attributes.push_back(doc_.text.size());
    if (*rc::gen::inRange(0, 3) == 0) {
      put(space(false) + ">");
      content();
      end(type);
    } else {
      put(space(false) + "/>");
    }
    return expected;
  }

  void end(const std::string& name) {
    doc_.end_tags.push_back(doc_.text.size());
    put("</" + prefix_ + name + space(false) + ">");
  }

  // A trace of events, as outcome() writes it.
  std::string trace() {
    int at = line();
    put("<" + prefix_ + "trace" + space(false) + ">");
    content();
    if (*rc::gen::inRange(0, 2) == 0) {
      (void)attribute_element("string", "concept:name", "case", false);
      content();
    }
    std::string out = std::to_string(at) + ":";
    int events = *rc::gen::inRange(1, 5);
    for (int e = 0; e < events; ++e) {
      put("<" + prefix_ + "event" + space(false) + ">");
      content();
      out += " " + attribute_element("string", "concept:name",
                                     *rc::gen::elementOf(kNames), true);
      content();
      if (*rc::gen::inRange(0, 3) == 0) {
        (void)attribute_element("int", "n", "3", false);
        content();
      }
      end("event");
      content();
    }
    end("trace");
    content();
    return out + "\n";
  }

  std::string prefix_;
  Doc doc_;
};

// The log read: its name, then each demonstration's line and activities.
std::string outcome(const LoggedTask& logged) {
  std::string out = logged.header.name + "\n";
  const auto& behaviors = logged.header.catalogue.behaviors();
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    out += std::to_string(logged.log.line(d)) + ":";
    for (std::uint32_t s : logged.log.demonstration(d))
      out += " " + activity_of(behaviors[logged.log.symbol(s).behavior]);
    out += "\n";
  }
  return out;
}

// The text read whole, or in chunks of `chunk` bytes: the log or the error.
std::string read(const std::string& text, std::size_t chunk = 0) {
  try {
    if (chunk == 0) return outcome(parse_xes(text, "g.xes", LogReadOptions{}));
    XesReader reader("g.xes", LogReadOptions{});
    for (std::size_t at = 0; at < text.size(); at += chunk)
      reader.feed(std::string_view(text).substr(at, chunk));
    return outcome(reader.finish());
  } catch (const InputError& e) {
    return std::string("error ") + e.what();
  }
}

rc::Gen<Doc> documents() {
  return rc::gen::exec([] { return Generator().make(); });
}

RC_GTEST_PROP(XesWellFormed, AWellFormedDocumentGivesTheTracesItWasWrittenWith, ()) {
  Doc doc = *documents();
  RC_ASSERT(read(doc.text) == doc.expected);
  auto chunk = static_cast<std::size_t>(*rc::gen::inRange(1, 40));
  RC_ASSERT(read(doc.text, chunk) == doc.expected);
  RC_ASSERT(read(test::gzipped(doc.text)) == doc.expected);
}

// The line and column (in characters) of text[at].
std::pair<int, int> place_of(const std::string& text, std::size_t at) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return {line, column};
}

RC_GTEST_PROP(XesWellFormed, OneBrokenRuleIsAnInputErrorAtItsPlace, ()) {
  Doc doc = *documents();
  std::string text = doc.text;
  std::size_t at = 0;  // where the error must be; npos: anywhere
  int kind = *rc::gen::inRange(0, 11);
  auto insert = [&](std::size_t where, const std::string& what, std::size_t error) {
    text.insert(where, what);
    at = where + error;
  };
  switch (kind) {
    case 0: {  // an end tag that does not match the element open
      std::size_t end = *rc::gen::elementOf(doc.end_tags);
      insert(end + 2, "x", 0);
      break;
    }
    case 1:  // an attribute twice in one element
      insert(*rc::gen::elementOf(doc.attributes), " key=\"dup\"", 1);
      break;
    case 2:  // a reference that is not one, or to a character XML does not allow
      insert(*rc::gen::elementOf(doc.values),
             *rc::gen::elementOf(std::vector<std::string>{
                 "&bogus;", "&#0;", "&#xD800;", "&#x110000;", "&;", "& ", "&#;", "&#x;",
                 "&#65a;", "&#xFFFE;", "&#99999999999;", "&amp", "&#8;"}),
             0);
      break;
    case 3:  // '<' in an attribute value
      insert(*rc::gen::elementOf(doc.values), "<", 0);
      break;
    case 4:  // bytes that are not UTF-8, or not characters XML allows
      insert(*rc::gen::elementOf(doc.values),
             *rc::gen::elementOf(std::vector<std::string>{
                 "\xFF", "\xC3\x28", "\xED\xA0\x80", "\xEF\xBF\xBE", "\xC0\xAF",
                 "\xF4\x90\x80\x80", "\x80", "\x01", "\xE2\x82"}),
             0);
      break;
    case 5:  // text before the root
      insert(doc.root_start, "x", 0);
      break;
    case 6:  // text, a CDATA section or a second root after it
      insert(doc.root_end,
             *rc::gen::elementOf(
                 std::vector<std::string>{"x", "<![CDATA[x]]>", "<log/>", "&amp;"}),
             0);
      break;
    case 7:  // '--' in a comment
      insert(doc.root_end, "<!-- a -- b -->", 7);
      break;
    case 8:  // a DOCTYPE
      insert(doc.root_start, "<!DOCTYPE log>", 0);
      break;
    case 9: {  // an XML declaration that is not first
      std::string before = doc.text.substr(0, doc.root_start);
      if (before.empty() || before == "\xEF\xBB\xBF") return;  // there it is first
      insert(doc.root_start, "<?xml version=\"1.0\"?>", 0);
      break;
    }
    default: {  // the text cut before the root ends
      auto cut = static_cast<std::size_t>(
          *rc::gen::inRange<std::size_t>(doc.root_start, doc.root_end - 1));
      text.resize(cut);
      at = std::string::npos;
    }
  }
  RC_TAG(kind);
  std::string whole;
  try {
    (void)parse_xes(text, "g.xes", LogReadOptions{});
    RC_FAIL("no error for kind " + std::to_string(kind));
  } catch (const InputError& e) {
    whole = std::string("error ") + e.what();
    RC_ASSERT(e.where().file == "g.xes");
    RC_ASSERT(e.where().line >= 1);
    RC_ASSERT(e.where().column >= 1);
    if (at != std::string::npos) {
      auto [line, column] = place_of(text, at);
      RC_ASSERT(e.where().line == line);
      RC_ASSERT(e.where().column == column);
    }
  }
  auto chunk = static_cast<std::size_t>(*rc::gen::inRange(1, 40));
  RC_ASSERT(read(text, chunk) == whole);
}

}  // namespace
}  // namespace xes_wellformed_test
}  // namespace precon
