// Importing event logs (issue 18, "Import"): XES (plain, gzipped,
// namespaced or not), CSV with PM4Py's columns, interval annotations, the
// activity-name mapping, and the errors of each, in the library and through
// the command line (exit 2, FILE:LINE:COL, nothing written).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <zlib.h>

#include <filesystem>
#include <fstream>

#include "formats/csv/csv_log.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/event_log/iso8601.hpp"
#include "formats/intervals/intervals.hpp"
#include "formats/xes/xes_reader.hpp"
#include "learn/merge.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/cli_support.hpp"
#include "util/files.hpp"

namespace precon {
namespace log_import_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

// The demonstrations as step notation, one a line ("F(2) St(1)").
std::string demos(const LoggedTask& logged) {
  std::string out;
  const auto& behaviors = logged.header.catalogue.behaviors();
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      out += behaviors[symbol.behavior].id + "(" + symbol.amount.to_string() + ") ";
    }
    out.back() = '\n';
  }
  return out;
}

std::string event(const std::string& name, const std::string& extra = "") {
  return "<event><string key=\"concept:name\" value=\"" + name + "\"/>" + extra +
         "</event>";
}

std::string xes(const std::string& traces, bool namespaced = true) {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<log "
             "xes.version=\"1849-2016\"") +
         (namespaced ? " xmlns=\"http://www.xes-standard.org/\"" : "") +
         ">\n<string key=\"concept:name\" value=\"dough\"/>\n" + traces + "</log>\n";
}

LogReadOptions options() { return LogReadOptions{}; }

TEST(XesImport, OneTraceIsOneDemonstrationNamespacedOrNot) {
  std::string traces = "<trace>" + event("F") + event("St") + "</trace>\n<trace>" +
                       event("St") + event("F") + "</trace>\n";
  LoggedTask a = parse_xes(xes(traces, true), "a.xes", options());
  LoggedTask b = parse_xes(xes(traces, false), "b.xes", options());
  EXPECT_EQ(demos(a), "F(1) St(1)\nSt(1) F(1)\n");
  EXPECT_EQ(demos(b), demos(a));
  EXPECT_EQ(a.header.name, "dough");
  EXPECT_EQ(a.log.line(1), 5);
}

TEST(XesImport, GlobalsAndTraceAttributesAreNoSteps) {
  std::string text = xes("<global scope=\"event\">" + event("X") +
                         "<string key=\"concept:name\" value=\"X\"/></global>"
                         "<trace><string key=\"concept:name\" value=\"case 1\"/>" +
                         event("F") + "</trace>");
  EXPECT_EQ(demos(parse_xes(text, "g.xes", options())), "F(1)\n");
}

TEST(XesImport, GzippedReadsAsPlain) {
  std::string plain = xes("<trace>" + event("F") + event("St") + "</trace>");
  std::string path = (std::filesystem::temp_directory_path() /
                      ("precon_gz_" + std::to_string(::getpid()) + ".xes.gz"))
                         .string();
  gzFile gz = gzopen(path.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  // Twice, as two gzip members: concatenated files are one stream.
  ASSERT_EQ(gzwrite(gz, plain.data(), static_cast<unsigned>(plain.size() / 2)),
            static_cast<int>(plain.size() / 2));
  gzclose(gz);
  gz = gzopen(path.c_str(), "ab");
  std::string rest = plain.substr(plain.size() / 2);
  ASSERT_EQ(gzwrite(gz, rest.data(), static_cast<unsigned>(rest.size())),
            static_cast<int>(rest.size()));
  gzclose(gz);
  LoggedTask from_file = read_xes_file(path, options());
  std::string bytes = test::read_text(path);
  std::filesystem::remove(path);
  EXPECT_EQ(demos(from_file), "F(1) St(1)\n");
  EXPECT_EQ(demos(parse_xes(bytes, "x.xes.gz", options())), "F(1) St(1)\n");
  EXPECT_THROW(
      (void)parse_xes(bytes.substr(0, bytes.size() - 12), "cut.xes.gz", options()),
      InputError);
}

TEST(XesImport, LifecycleChoosesTheEvents) {
  auto life = [](const std::string& name, const std::string& t) {
    return event(name, "<string key=\"lifecycle:transition\" value=\"" + t + "\"/>");
  };
  std::string text = xes("<trace>" + life("F", "start") + life("F", "complete") +
                         life("St", "START") + event("St") + "</trace>");
  LogReadOptions o;
  EXPECT_EQ(demos(parse_xes(text, "l.xes", o)), "F(1) St(1)\n");
  o.lifecycle = Lifecycle::start;
  EXPECT_EQ(demos(parse_xes(text, "l.xes", o)), "F(1) St(1)\n");
  o.lifecycle = Lifecycle::all;
  EXPECT_EQ(demos(parse_xes(text, "l.xes", o)), "F(1) F(1) St(1) St(1)\n");
  std::string starts_only = xes("<trace>" + life("F", "start") + "</trace>");
  o.lifecycle = Lifecycle::start;
  EXPECT_EQ(demos(parse_xes(starts_only, "s.xes", o)), "F(1)\n");
  o.lifecycle = Lifecycle::complete;
  EXPECT_THROW((void)parse_xes(starts_only, "s.xes", o), InputError);
}

TEST(XesImport, AmountKeyIsReadExactly) {
  std::string text = xes("<trace>" + event("F", "<float key=\"cups\" value=\"0.1\"/>") +
                         event("St", "<int key=\"cups\" value=\"3\"/>") + "</trace>");
  LogReadOptions o;
  EXPECT_EQ(demos(parse_xes(text, "a.xes", o)), "F(1) St(1)\n");
  o.amount_key = "cups";
  LoggedTask logged = parse_xes(text, "a.xes", o);
  EXPECT_EQ(demos(logged), "F(0.1) St(3)\n");
  EXPECT_EQ(logged.log.symbol(logged.log.demonstration(0)[0]).amount, Amount(1, 10));
  o.amount_key = "litres";
  try {
    (void)parse_xes(text, "a.xes", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "a.xes:4:8");
    EXPECT_NE(e.message().find("'litres'"), std::string::npos);
  }
}

// The library names the option an error is about as a field ("amount
// key"), as data, and never a front end's flag; a front end respells it.
TEST(LogOptions, ErrorsNameTheFieldNotAFlag) {
  LogReadOptions o;
  o.amount_key = "litres";
  std::string text = xes("<trace>" + event("F") + "</trace>");
  try {
    (void)parse_xes(text, "a.xes", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "amount key");
    EXPECT_EQ(parse_log_option(e.field()), LogOption::amount_key);
    EXPECT_EQ(e.message(), "an event without the amount attribute 'litres' (amount key)");
    InputError cli = e.respelled("--amount-key");
    EXPECT_EQ(cli.message(),
              "an event without the amount attribute 'litres' (--amount-key)");
    EXPECT_EQ(std::string(cli.what()), "a.xes:4:8: " + cli.message());
    EXPECT_EQ(cli.field(), "amount key");
    EXPECT_EQ(cli.respelled("amount_key=").message(),
              "an event without the amount attribute 'litres' (amount_key=)");
  }
  o = LogReadOptions{};
  o.sort_by_time = true;
  try {
    (void)parse_xes(text, "a.xes", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "sort by time");
    EXPECT_EQ(e.message(), "an event without time:timestamp, with sort by time");
  }
  try {
    (void)parse_csv_log("case,activity\n1,F\n", "c.csv", LogReadOptions{});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "case column");
    EXPECT_EQ(e.where().to_string(), "c.csv:1:1");
  }
  for (LogOption option :
       {LogOption::input_format, LogOption::amount_key, LogOption::sort_by_time,
        LogOption::lifecycle, LogOption::case_column, LogOption::activity_column,
        LogOption::timestamp_column, LogOption::amount_column, LogOption::actor_column}) {
    EXPECT_EQ(parse_log_option(log_option_name(option)), option);
    EXPECT_EQ(std::string(log_option_name(option)).find("--"), std::string::npos);
  }
  EXPECT_EQ(InputError("plain").respelled("--x").message(), "plain");
}

TEST(XesImport, SortByTimeIsStable) {
  auto at = [](const std::string& name, const std::string& time) {
    return event(name, "<date key=\"time:timestamp\" value=\"" + time + "\"/>");
  };
  std::string text =
      xes("<trace>" + at("C", "2024-01-01T10:00:00.000+01:00") +
          at("A", "2024-01-01T09:30:00Z") + at("B", "2024-01-01T09:00:00Z") +
          at("D", "2024-01-01T09:30:00.000Z") + "</trace>");
  LogReadOptions o;
  EXPECT_EQ(demos(parse_xes(text, "t.xes", o)), "C(1) A(1) B(1) D(1)\n");
  o.sort_by_time = true;
  // C is 09:00Z too: C, B, A, D (equal times keep the file's order).
  EXPECT_EQ(demos(parse_xes(text, "t.xes", o)), "C(1) B(1) A(1) D(1)\n");
}

TEST(XesImport, ErrorsNameTheElement) {
  auto error_at = [](const std::string& text) {
    try {
      (void)parse_xes(text, "e.xes", options());
    } catch (const InputError& e) {
      return e.where().to_string() + ": " + e.message();
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      error_at(
          "<log>\n<trace>\n  <event><int key=\"n\" value=\"1\"/></event></trace></log>")
          .substr(0, 11),
      "e.xes:3:3: ");
  EXPECT_EQ(error_at("<log><trace><event>").substr(0, 34),
            "e.xes:1:20: malformed XML: no elem");
  EXPECT_EQ(error_at("<xml/>").substr(0, 10), "e.xes:1:1:");
  EXPECT_NE(error_at("<!DOCTYPE log [<!ENTITY a \"b\">]><log/>").find("DOCTYPE"),
            std::string::npos);
  EXPECT_NE(error_at(xes("")).find("no demonstrations"), std::string::npos);
}

// XML 1.0's well-formedness, case by case (the rules of the specification;
// tests/xes_wellformed_property_test.cpp checks them over random documents):
// what is read, or the error's place and the start of its message. Among
// them the texts fuzzing found when the reader had two parsers.
// "ok " and the demonstrations' activities ("[a][b]", one a line), or the
// error; `read` reads the log.
template <typename Read>
std::string outcome_of(Read read) {
  try {
    LoggedTask logged = read();
    std::string out = "ok ";
    const auto& behaviors = logged.header.catalogue.behaviors();
    for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
      for (std::uint32_t s : logged.log.demonstration(d))
        out += "[" + activity_of(behaviors[logged.log.symbol(s).behavior]) + "]";
      out += "\n";
    }
    out.pop_back();
    return out;
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string outcome_of(const std::string& text) {
  return outcome_of([&] { return parse_xes(text, "d.xes", LogReadOptions{}); });
}

std::vector<std::pair<std::string, std::string>> xml_cases() {
  auto log = [](const std::string& inner) {
    return "<log><trace>" + inner + "</trace></log>";
  };
  const std::string a = event("a");
  // A log of one event `a` after the XML declaration <?xml DECLARATION?>.
  auto declared = [&](const std::string& declaration) {
    return "<?xml " + declaration + "?>" + log(a);
  };
  return {
      {"\xEF\xBB\xBF<?xml version='1.0' encoding='utf-8'?>\n<!-- a comment -->\n<xes:log "
       "xmlns:xes=\"http://www.xes-standard.org/\"><xes:trace>\n<xes:event><xes:string "
       "key='concept:name' value='caf&#xE9; &#233; "
       "&lt;&gt;&quot;&apos;'/></xes:event></xes:trace></xes:log>\n",
       "ok [caf\xC3\xA9 \xC3\xA9 <>\"']"},
      {log("<event><string key=\"concept:name\" value=\"line&#10;two\"/></event>"),
       "ok [line\ntwo]"},
      {log("<event><string key=\"concept:name\" "
           "value=\"tab\there\r\nand\rthere\"/></event>"),
       "ok [tab here and there]"},
      {log("<event><string key=\"concept:name\" value=\"a\"/><![CDATA[x]]>text &amp; "
           "more</event>"),
       "ok [a]"},
      {log("<event><string key=\"concept:name\" value=\"a\"></string></event>"),
       "ok [a]"},
      {"<?xml version=\"1.1\" standalone=\"no\"?><?pi data?><log><?pi?><trace>" + a +
           "</trace></log><!-- end --><?x?>\n",
       "ok [a]"},
      {"<?xml version=\"1.0\" encoding=\"utf-8\" standalone='yes' ?><log><trace>" + a +
           "</trace></log>",
       "ok [a]"},
      {log("<event><string key=\"concept:name\" value=\"&#0000065;&#x00042;\"/></event>"),
       "ok [AB]"},
      {"<\xC3\xA9l><trace>" + a + "</trace></\xC3\xA9l>",
       "d.xes:1:1: expected an XES log: the root element must be <log>, got <\xC3\xA9"},
      {log("<event><string key=\"concept:name\" value=\"\xF0\x9F\x98\x80\"/></event>"),
       "ok [\xF0\x9F\x98\x80]"},
      {log("<event><string key=\"concept:name\" value=\"x\" value=\"y\"/></event>"),
       "d.xes:1:57: malformed XML: the attribute 'value' twice in <string>: an"},
      {log(a) + "<log/>",
       "d.xes:1:80: malformed XML: a second root element <log>: an XML documen"},
      {log("<event><string key=\"concept:name\" value=\"&bogus;\"/></event>"),
       "d.xes:1:54: malformed XML: the entity &bogus; is not defined: XML defi"},
      {log("<event><string key=\"concept:name\" value=\"&#0;\"/></event>"),
       "d.xes:1:54: malformed XML: a character reference to U+0000, which is n"},
      {log("<event><string key=\"concept:name\" value=\"&#xD800;\"/></event>"),
       "d.xes:1:54: malformed XML: a character reference to U+D800, which is n"},
      {log("<event><string key=\"concept:name\" value=\"a & b\"/></event>"),
       "d.xes:1:56: malformed XML: '&' begins a reference (&amp; &lt; &gt; &qu"},
      {log("<event><string key=\"concept:name\" value=\"a<b\"/></event>"),
       "d.xes:1:55: malformed XML: '<' in the value of attribute 'value' (writ"},
      {log("<event><string key=\"concept:name\" value=\"\xC3\x28\"/></event>"),
       "d.xes:1:54: malformed XML: invalid UTF-8 (byte 0xC3): XES is UTF-8"},
      {log("<event><string key=\"concept:name\" value=\"\xEF\xBF\xBF\"/></event>"),
       "d.xes:1:54: malformed XML: U+FFFF is not a character XML 1.0 allows"},
      {log("<event><string key=\"concept:name\" value=\"\x01\"/></event>"),
       "d.xes:1:54: malformed XML: the control character U+0001 in the value o"},
      {log("<event><string key=\"concept:name\" value='a\"/></event>"),
       "d.xes:1:58: malformed XML: '<' in the value of attribute 'value' (writ"},
      {log("<event><string key=concept:name/></event>"),
       "d.xes:1:32: malformed XML: expected the value of attribute 'key' in qu"},
      {log("<event><string key=\"concept:name\"value=\"a\"/></event>"),
       "d.xes:1:46: malformed XML: expected white space, '>' or '/>' in <strin"},
      {declared("version=\"1.0\" encoding=\"ISO-8859-1\""),
       "d.xes:1:21: malformed XML: encoding 'ISO-8859-1': precon reads XES in "},
      {declared("version=\"2.0\""),
       "d.xes:1:7: malformed XML: XML version '2.0': precon reads XML 1.0 (ver"},
      {declared("encoding=\"UTF-8\""),
       "d.xes:1:7: malformed XML: the XML declaration begins with the version:"},
      {declared("version=\"1.0\" encoding</trace><trace>=\"UTF-8\""),
       "d.xes:1:29: malformed XML: expected '=' after encoding in the XML decl"},
      {declared("version=\"1.0\" standalone=\"YES\""),
       "d.xes:1:21: malformed XML: standalone is 'yes' or 'no', got 'YES'"},
      {declared("version=\"1.0\" standalone=\"no\" encoding=\"UTF-8\""),
       "d.xes:1:37: malformed XML: expected encoding, standalone (in that orde"},
      {" <?xml version=\"1.0\"?><log/>",
       "d.xes:1:2: malformed XML: an XML declaration here: it may only begin t"},
      {"<log><?xml version=\"1.0\"?></log>",
       "d.xes:1:6: malformed XML: an XML declaration here: it may only begin t"},
      {"<log><?XML x?></log>",
       "d.xes:1:8: malformed XML: the processing instruction target 'XML' is r"},
      {"\xFF\xFE<\0l\0o\0g\0>\0",
       "d.xes:1:1: UTF-16 text (its byte-order mark): precon reads XES in UTF-"},
      {"<!DOCTYPE log [<!ENTITY a \"b\">]><log/>",
       "d.xes:1:1: a DOCTYPE in an XES file: XES has none, and precon reads no"},
      {"<log>\n<trace>" + a + "</trace></lg>",
       "d.xes:2:71: malformed XML: mismatched tag: expected </log> (opened at "},
      {"<log><trace>" + a + "</log>",
       "d.xes:1:68: malformed XML: mismatched tag: expected </trace> (opened a"},
      {"</log>", "d.xes:1:3: malformed XML: </log> ends no element"},
      {"<log/></log>",
       "d.xes:1:9: malformed XML: </log> ends no element: the root element end"},
      {"text<log/>",
       "d.xes:1:1: malformed XML: text before the root element: expected '<' ("},
      {"<log/>text",
       "d.xes:1:7: malformed XML: text after the root element ended: only whit"},
      {"<![CDATA[x]]><log/>",
       "d.xes:1:1: malformed XML: a CDATA section outside the root element"},
      {"<log>]]></log>",
       "d.xes:1:6: malformed XML: ']]>' in text: it may only end a CDATA secti"},
      {"<log><!-- -- --></log>",
       "d.xes:1:11: malformed XML: '--' inside a comment: a comment ends at it"},
      {"<log><!-- x ---></log>",
       "d.xes:1:13: malformed XML: '--' inside a comment: a comment ends at it"},
      {"<log><!BOGUS></log>",
       "d.xes:1:6: malformed XML: expected '<!--' (a comment) or '<![CDATA[' a"},
      {"<log><trace><event>",
       "d.xes:1:20: malformed XML: no element end: the text ends inside <event"},
      {"<log><trace><event><string key=\"concept:name\" value=\"a",
       "d.xes:1:20: malformed XML: the text ends inside the start tag <string>"},
      {"<log><trace><!-- open",
       "d.xes:1:13: malformed XML: the text ends inside a comment"},
      {"< log/>",
       "d.xes:1:2: malformed XML: expected an element name after '<' (write a "},
      {"<log><1trace/></log>",
       "d.xes:1:7: malformed XML: expected an element name after '<' (write a "},
      {"", "d.xes:1:1: empty XES file: expected a <log> element"},
      {"  \n<!-- only -->\n",
       "d.xes:3:1: no root element: expected a <log> element after the comment"},
      {"<log x='1' x='2'/>",
       "d.xes:1:12: malformed XML: the attribute 'x' twice in <log>: an elemen"},
      {"<log>&#x1F;</log>",
       "d.xes:1:6: malformed XML: a character reference to U+001F, which is no"},
      // A character cut by the end of a chunk, in a message (found by fuzzing).
      {"\xC4\xA8",
       "d.xes:1:1: malformed XML: text before the root element: expected '<'"},
  };
}

TEST(XesImport, WellFormedXmlAsTheSpecificationSays) {
  for (const auto& [text, expected] : xml_cases()) {
    std::string got = outcome_of(text);
    if (expected.starts_with("ok "))
      EXPECT_EQ(got, expected) << text;
    else
      EXPECT_EQ(got.substr(0, expected.size()), expected) << text;
  }
}

// The text in two chunks, cut anywhere: what reading it at once gives, the
// log or the same error at the same place.
TEST(XesImport, TwoChunksCutAnywhereReadAsTheWholeText) {
  for (const auto& xml_case : xml_cases()) {
    // A name of its own: clang 14 cannot capture a structured binding (P1091).
    const std::string& text = xml_case.first;
    std::string whole = outcome_of(text);
    for (std::size_t cut = 0; cut <= text.size(); ++cut) {
      std::string parts = outcome_of([&] {
        XesReader reader("d.xes", LogReadOptions{});
        reader.feed(std::string_view(text).substr(0, cut));
        reader.feed(std::string_view(text).substr(cut));
        return reader.finish();
      });
      EXPECT_EQ(parts, whole) << text << " cut at " << cut;
    }
  }
}

// One construct longer than the markup limit (issue 35, item 8: a small
// .xes.gz held one 64 MB attribute and took 17 s and 651 MB): an error at
// its start, the same whether the text came whole or in parts, before the
// reader holds more than about the limit of it; within the limit, read.
TEST(XesImport, AConstructPastTheMarkupLimitIsAnErrorAtItsStart) {
  const MarkupLimit saved = markup_limit();
  set_default_markup_limit(MarkupLimit{128, "--max-markup-size"});
  const std::string fits(30, 'v');
  const std::string long_value(200, 'v');
  struct Case {
    std::string text;
    std::string where;
  };
  const std::vector<Case> cases = {
      {xes("<trace>" + event("F", "<string key=\"note\" value=\"" + long_value + "\"/>") +
           "</trace>"),
       "d.xes:4:53: "},
      {xes("<trace><!--" + long_value + "-->" + event("F") + "</trace>"), "d.xes:4:8: "},
      {xes("<trace><![CDATA[" + long_value + "]]>" + event("F") + "</trace>"),
       "d.xes:4:8: "},
      {xes("<trace><?pi " + long_value + "?>" + event("F") + "</trace>"), "d.xes:4:8: "},
  };
  for (const Case& c : cases) {
    std::string whole = outcome_of([&] { return parse_xes(c.text, "d.xes", options()); });
    EXPECT_EQ(whole.find(c.where), 0u) << whole;
    EXPECT_NE(whole.find("longer than the markup limit of 128 bytes (raise it with "
                         "--max-markup-size)"),
              std::string::npos)
        << whole;
    for (std::size_t cut = 0; cut <= c.text.size(); cut += 7) {
      std::string parts = outcome_of([&] {
        XesReader reader("d.xes", LogReadOptions{});
        reader.feed(std::string_view(c.text).substr(0, cut));
        reader.feed(std::string_view(c.text).substr(cut));
        return reader.finish();
      });
      EXPECT_EQ(parts, whole) << c.text << " cut at " << cut;
    }
  }
  EXPECT_EQ(demos(parse_xes(
                xes("<trace><!--" + fits + "-->" +
                    event("F", "<string key=\"n\" value=\"" + fits + "\"/>") + "</trace>"),
                "d.xes", options())),
            "F(1)\n");
  set_default_markup_limit(saved);
}

// The texts fuzzing found when the reader had two parsers, with the options
// they were found with: XML declarations, and precon:behavior's checks.
TEST(XesImport, DeclarationsAndBehaviorIdsFoundByFuzzing) {
  const char* kBehaviorF = "<string key=\"precon:behavior\" value=\"F\"/>";
  LogReadOptions o;
  o.amount_key = "n";
  auto error_of = [&](const std::string& text) {
    try {
      (void)parse_xes(text, "d.xes", o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      error_of("<?xml version=\"1.0\" encoding</trace><trace>=\"UTF-8\"?><log><trace>" +
               event("a") + "</trace></log>"),
      "d.xes:1:29: malformed XML: expected '=' after encoding in the XML declaration, "
      "got '<'");
  EXPECT_EQ(
      error_of(
          "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?><log><trace><event><string "
          "key=\"concept:name\" value=\"\xE9\"/><int key=\"n\" "
          "value=\"1\"/></event></trace></log>")
          .substr(0, 69),
      "d.xes:1:21: malformed XML: encoding 'ISO-8859-1': precon reads XES in");
  EXPECT_EQ(
      error_of(
          "<log><trace><event><string key=\"concept:name\" value=\"a\"/><int key=\"n\" "
          "value=\"0\"/></event></trace></log>"),
      "d.xes:1:13: amount must be greater than 0, got 0");
  EXPECT_EQ(
      error_of(xes("<trace>" +
                   event("Add Flour", "<string key='precon:behavior' value='1F'/>") +
                   "</trace>")),
      "d.xes:4:61: precon:behavior: expected a behavior ID (a letter, then letters, "
      "digits or '_'), got '1F'");
  EXPECT_EQ(
      error_of(xes("<trace>" + event("Add Flour", "<string key=\"precon:behavior\"/>") +
                   "</trace>")),
      "d.xes:4:61: precon:behavior: expected a behavior ID (a letter, then letters, "
      "digits or '_'), got ''");
  o.amount_key.clear();
  EXPECT_EQ(
      error_of(xes("<trace>" + event("Add Flour", kBehaviorF) +
                   event("Add Flour", "<string key=\"precon:behavior\" value=\"G\"/>") +
                   "</trace>"))
          .substr(0, 64),
      "d.xes:4:163: activity name 'Add Flour' names two behaviors, 'F' ");
  o.sort_by_time = true;
  EXPECT_EQ(error_of(xes("<trace>" + event("F") + "</trace>")),
            "d.xes:4:8: an event without time:timestamp, with sort by time");
}

TEST(CsvImport, QuotingFollowsRfc4180) {
  std::string text =
      "case:concept:name,concept:name,time:timestamp\r\n"
      "1,\"Stir, gently\",2024-01-01T10:00:00Z\r\n"
      "1,\"Say \"\"hi\"\"\",2024-01-01T10:01:00Z\r\n"
      "1,\"two\nlines\",2024-01-01T10:02:00Z\r\n";
  LoggedTask logged = parse_csv_log(text, "q.csv", options());
  const auto& behaviors = logged.header.catalogue.behaviors();
  ASSERT_EQ(behaviors.size(), 3u);
  EXPECT_EQ(behaviors[0].name, "Stir, gently");
  EXPECT_EQ(behaviors[1].name, "Say \"hi\"");
  EXPECT_EQ(behaviors[2].name, "two\nlines");
  EXPECT_EQ(behaviors[0].id, "Stir_2C_20gently");
  EXPECT_THROW((void)parse_csv_log("case:concept:name,concept:name\n1,\"open\n", "u.csv",
                                   options()),
               InputError);
}

TEST(CsvImport, RowsAreSortedByCaseThenTimeThenRow) {
  std::string sorted =
      "case:concept:name,concept:name,time:timestamp\n"
      "2,a,2024-01-01T10:00:00Z\n"
      "2,b,2024-01-01T10:00:00Z\n"
      "2,c,2024-01-01T11:00:00Z\n"
      "10,c,2024-01-01T09:00:00Z\n"
      "10,a,2024-01-01T10:00:00Z\n"
      "x,b,2024-01-01T10:00:00Z\n";
  std::string shuffled =
      "case:concept:name,concept:name,time:timestamp\n"
      "x,b,2024-01-01T10:00:00Z\n"
      "10,a,2024-01-01T10:00:00Z\n"
      "2,c,2024-01-01T11:00:00Z\n"
      "2,a,2024-01-01T10:00:00Z\n"
      "10,c,2024-01-01T09:00:00Z\n"
      "2,b,2024-01-01T10:00:00Z\n";
  EXPECT_EQ(demos(parse_csv_log(sorted, "s.csv", options())),
            "a(1) b(1) c(1)\nc(1) a(1)\nb(1)\n");
  // The same steps, and the same catalogue: the model sorted rows give.
  LoggedTask a = parse_csv_log(sorted, "s.csv", options());
  LoggedTask b = parse_csv_log(shuffled, "u.csv", options());
  EXPECT_EQ(demos(a), demos(b));
  EXPECT_EQ(save_model(Model::learn(std::move(a))),
            save_model(Model::learn(std::move(b))));
}

TEST(CsvImport, WithoutTimestampsRowOrderDecides) {
  std::string text = "case:concept:name,concept:name\n1,b\n1,a\n2,a\n1,c\n";
  EXPECT_EQ(demos(parse_csv_log(text, "n.csv", options())), "b(1) a(1) c(1)\na(1)\n");
}

TEST(CsvImport, ZonesGiveOneInstant) {
  // 10:00+01:00 is 09:00Z: before 09:30Z; equal to 09:00Z (then row order).
  std::string text =
      "case:concept:name,concept:name,time:timestamp\n"
      "1,late,2024-01-01T09:30:00Z\n"
      "1,early,2024-01-01T10:00:00+01:00\n"
      "1,same,2024-01-01 09:00:00\n"
      "1,first,2023-12-31T23:59:59.999999999-09:00\n";
  EXPECT_EQ(demos(parse_csv_log(text, "z.csv", options())),
            "first(1) early(1) same(1) late(1)\n");
}

TEST(CsvImport, ColumnsCanBeRenamed) {
  std::string text =
      "trace;x,step,when,qty,who\nr1,F,2024-01-02,2,robot\nr1,St,2024-01-01,0.5,helper\n";
  LogReadOptions o;
  o.case_column = "trace;x";
  o.activity_column = "step";
  o.timestamp_column = "when";
  o.amount_column = "qty";
  o.actor_column = "who";
  EXPECT_EQ(demos(parse_csv_log(text, "c.csv", o)), "St(0.5) F(2)\n");
  o.actor_column = "resource";
  try {
    (void)parse_csv_log(text, "c.csv", o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "c.csv:1:1");
    // The library names the field; the CLI says --actor (cli tests).
    EXPECT_EQ(e.field(), "actor column");
    EXPECT_TRUE(e.message().ends_with("name the column with actor column"));
  }
}

TEST(CsvImport, ErrorsNameTheField) {
  auto error_at = [](const std::string& text) {
    try {
      (void)parse_csv_log(text, "e.csv", options());
    } catch (const InputError& e) {
      return e.where().to_string();
    }
    return std::string("no error");
  };
  const std::string header = "case:concept:name,concept:name,time:timestamp\n";
  EXPECT_EQ(error_at(header + "1,a,2024-01-01\n1,b,yesterday\n"), "e.csv:3:5");
  EXPECT_EQ(error_at(header + "1,a,2024-02-30\n"), "e.csv:2:5");
  EXPECT_EQ(error_at(header + "1,,2024-01-01\n"), "e.csv:2:3");
  EXPECT_EQ(error_at(header + "1,a\n"), "e.csv:2:1");
  EXPECT_EQ(error_at(header + "1,a\"b,2024-01-01\n"), "e.csv:2:4");
  EXPECT_EQ(error_at(header), "e.csv:2:1");
  EXPECT_EQ(error_at(""), "e.csv:1:1");
}

TEST(Iso8601, InstantsAreExact) {
  using detail::Instant;
  using detail::parse_iso8601;
  EXPECT_EQ(parse_iso8601("1970-01-01"), (Instant{0, 0}));
  EXPECT_EQ(parse_iso8601("1970-01-01T00:00:01.5Z"), (Instant{1, 500000000}));
  EXPECT_EQ(parse_iso8601("2000-03-01T00:00:00+0100"), (Instant{951865200, 0}));
  EXPECT_EQ(parse_iso8601("2024-02-29T12:00"), (Instant{1709208000, 0}));
  EXPECT_EQ(parse_iso8601("1969-12-31T23:59:59.000000001Z"), (Instant{-1, 1}));
  EXPECT_EQ(parse_iso8601("2024-01-01T00:00:00-05"),
            parse_iso8601("2024-01-01T05:00:00Z"));
  for (const char* bad : {"", "2024", "2023-02-29", "2024-13-01", "2024-01-01T25:00",
                          "2024-01-01T10:00:00.1234567891", "2024-01-01T10:00:00+1",
                          "2024-01-01T10:00:00 Z", "2024-01-01T10:00:00.", "1.5"}) {
    EXPECT_FALSE(parse_iso8601(bad).has_value()) << bad;
  }
}

TEST(IntervalImport, SkippedStepsLeftOutOverlapsReported) {
  std::string text =
      "recording,step,start,end\n"
      "r1,pour milk,10,20\n"
      "r1,crack egg,0,12\n"
      "r1,stir,,\n"
      "r2,crack egg,0,5\n"
      "r2,pour milk,5,9.5\n";
  std::vector<LogWarning> warnings;
  LoggedTask logged = parse_intervals(text, "i.csv", options(), &warnings);
  EXPECT_EQ(demos(logged),
            "crack_20egg(1) pour_20milk(1)\ncrack_20egg(1) pour_20milk(1)\n");
  ASSERT_EQ(warnings.size(), 1u);  // 5-9.5 after 0-5 touches, does not overlap
  EXPECT_EQ(warnings[0].where.to_string(), "i.csv:2:1");
  EXPECT_NE(warnings[0].message.find("overlaps step 'crack egg'"), std::string::npos);
  // The stir was skipped: no behavior for it.
  EXPECT_EQ(logged.header.catalogue.behaviors().size(), 2u);
}

TEST(IntervalImport, JsonIsReadLikeCsv) {
  std::string json =
      "[\n {\"recording\": \"r1\", \"step\": \"b\", \"start\": 2, \"end\": 3},\n"
      " {\"recording\": \"r1\", \"step\": \"a\", \"start\": 0.5, \"end\": 1},\n"
      " {\"recording\": \"r2\", \"step\": \"c\", \"start\": null, \"end\": null},\n"
      " {\"recording\": \"r2\", \"step\": \"a\", \"start\": 0, \"end\": 1}\n]\n";
  std::vector<LogWarning> warnings;
  EXPECT_EQ(demos(parse_intervals(json, "i.json", options(), &warnings)),
            "a(1) b(1)\na(1)\n");
  EXPECT_TRUE(warnings.empty());
  try {
    (void)parse_intervals(
        "[\n {\"recording\": \"r\", \"step\": \"a\", \"start\": 3, \"end\": 1}]",
        "i.json", options());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "i.json:2:2");
  }
}

TEST(ActivityNames, MappingIsStableAndReversible) {
  EXPECT_EQ(activity_id("F"), "F");
  EXPECT_EQ(activity_id("Add_Flour"), "Add_Flour");
  EXPECT_EQ(activity_id("Add flour"), "Add_20flour");
  EXPECT_EQ(activity_id("Café"), "Caf_C3_A9");
  EXPECT_EQ(activity_id("1st"), "x__1st");
  EXPECT_EQ(activity_id("_a"), "x___5Fa");
  EXPECT_THROW((void)activity_id(""), InputError);
  for (const char* name :
       {"Add flour", "Café", "1st", "_a", "a-b", "x  y", "F", "ä", "12"}) {
    std::string id = activity_id(name);
    EXPECT_TRUE(is_valid_behavior_id(id)) << id;
    EXPECT_EQ(activity_name_of(id), std::string(name)) << id;
  }
  EXPECT_TRUE(is_mapped_activity_id("Add_20flour"));
  EXPECT_FALSE(is_mapped_activity_id("Add_Flour"));
  EXPECT_FALSE(is_mapped_activity_id("a_5Fb"));  // "a_b" is its own ID
}

TEST(ActivityNames, TwoNamesForOneIdAreAnError) {
  std::string text = "case:concept:name,concept:name\n1,Add flour\n1,Add_20flour\n";
  try {
    (void)parse_csv_log(text, "c.csv", options());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().to_string(), "c.csv:3:3");
    EXPECT_NE(e.message().find("both map"), std::string::npos);
  }
}

TEST(LogFormats, ChosenByNameOrOption) {
  LogReadOptions o;
  EXPECT_EQ(resolve_input_format("a.xes", o), InputFormat::xes);
  EXPECT_EQ(resolve_input_format("a.XES.GZ", o), InputFormat::xes);
  EXPECT_EQ(resolve_input_format("a.csv", o), InputFormat::csv);
  EXPECT_EQ(resolve_input_format("a.yml", o), InputFormat::yaml);
  EXPECT_EQ(resolve_input_format("a.txt", o), InputFormat::text);
  o.format = InputFormat::intervals;
  EXPECT_EQ(resolve_input_format("a.csv", o), InputFormat::intervals);
  for (const auto& name : input_format_names())
    EXPECT_EQ(input_format_name(*parse_input_format(name)), name);
  EXPECT_FALSE(parse_input_format("json").has_value());
}

// Names survive learning, saving and loading, and adding more of a log.
TEST(LogFormats, NamesAreKeptInModels) {
  LoggedTask logged = parse_csv_log("case:concept:name,concept:name\n1,Add flour\n1,b\n",
                                    "n.csv", options());
  Model model = Model::learn(std::move(logged));
  Model again = load_model(save_model(model), "m.json");
  ASSERT_NE(again.catalogue().find("Add_20flour"), nullptr);
  EXPECT_EQ(again.catalogue().find("Add_20flour")->name, "Add flour");
  Model merged = merge_models(again, model);
  EXPECT_EQ(merged.catalogue().find("Add_20flour")->name, "Add flour");
  EXPECT_EQ(merged.demonstration_count(), 2u);
}

using test::CliResult;
class LogImportCli : public test::CliTest {};

TEST_F(LogImportCli, EveryFormatThroughTheCommands) {
  write("a.csv",
        "case:concept:name,concept:name,time:timestamp\n"
        "1,Add flour,2024-01-01T10:00:00Z\n1,Stir,2024-01-01T10:01:00Z\n");
  write("b.xes", xes("<trace>" + event("Add flour") + event("Stir") + "</trace>"));
  write("c.txt", "recording,step,start,end\nv,Add flour,0,1\nv,Stir,1,2\n");
  for (const std::string& args : {std::string("run a.csv"), std::string("run b.xes"),
                                  std::string("run c.txt --input-format intervals"),
                                  std::string("run - --input-format csv <a.csv")}) {
    std::string command = "cd " + dir_.string() + " && " + PRECON_BINARY + " " + args;
    std::string out = path("o.txt");
    int status = std::system((command + " >" + out + " 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 0) << args;
    EXPECT_EQ(test::read_text(out).substr(0, 22), "Add_20flour(1) Stir(1)") << args;
  }
  CliResult learned = run("learn " + path("a.csv") + " -o " + path("m.json") + " --add " +
                          path("b.xes") + " --quiet");
  ASSERT_EQ(learned.exit_code, 0) << learned.err;
  EXPECT_NE(test::read_text(path("m.json")).find("\"name\": \"Add flour\""),
            std::string::npos);
  EXPECT_NE(learned.out.find("from 2 demonstrations"), std::string::npos);
  CliResult merged =
      run("merge " + path("a.csv") + " " + path("b.xes") + " -o " + path("n.json"));
  EXPECT_EQ(merged.exit_code, 0) << merged.err;
  CliResult explained = run("explain " + path("b.xes") + " --format json");
  EXPECT_EQ(explained.exit_code, 0) << explained.err;
  // check --file LOG: each demonstration of the log, under its case and line.
  write("d.csv",
        "case:concept:name,concept:name\n1,Add flour\n1,Stir\nc2,Stir\nc2,Add flour\n");
  CliResult checked = run("check " + path("a.csv") + " --file " + path("d.csv"));
  EXPECT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_EQ(checked.out.substr(0, 69),
            "case \"1\" (line 2): imitate check of 2 steps: consistent and complete\n");
  EXPECT_NE(checked.out.find("case \"c2\" (line 4): imitate check of 2 steps: inconsistent"),
            std::string::npos)
      << checked.out;
  CliResult json =
      run("check " + path("a.csv") + " --file " + path("d.csv") + " --format json");
  EXPECT_EQ(json.exit_code, 0) << json.err;
  auto reports = nlohmann::json::parse(json.out);
  ASSERT_EQ(reports.size(), 2u) << json.out;
  EXPECT_EQ(reports[0]["case"], "1");
  EXPECT_EQ(reports[0]["line"], 2);
  EXPECT_EQ(reports[1]["case"], "c2");
}

// serve and web read TASK in their own way (serve: once, for a scene); a log
// still goes through the log readers (serve once read b.xes as step text).
TEST_F(LogImportCli, ServeReadsALog) {
  write("b.xes", xes("<trace>" + event("Add flour") + event("Stir") + "</trace>"));
  write("requests.txt", "{\"op\": \"next\"}\n");
  std::string command = "cd " + dir_.string() + " && " + PRECON_BINARY +
                        " serve b.xes <requests.txt >reply.txt 2>&1";
  int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_NE(test::read_text(path("reply.txt")).find("\"behavior\":\"Add_20flour\""),
            std::string::npos)
      << test::read_text(path("reply.txt"));
}

TEST_F(LogImportCli, OverlapsAreWarnedOnStderr) {
  write("v.csv", "recording,step,start,end\nv,a,0,2\nv,b,1,3\n");
  CliResult r = run("run " + path("v.csv") + " --input-format intervals");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("precon run: warning: " + path("v.csv") + ":3:1: recording 'v'"),
            std::string::npos)
      << r.err;
}

// A small .xes.gz that inflates to one value past the markup limit: exit 2
// at the value's tag, nothing written; raised with the flag, it loads.
TEST_F(LogImportCli, AHugeValueEndsAtTheMarkupLimit) {
  std::string text = xes("<trace>" +
                         event("F", "<string key=\"note\" value=\"" +
                                        std::string((std::size_t{3} << 20), 'v') + "\"/>") +
                         "</trace>");
  const std::string gz = path("huge.xes.gz");
  gzFile out = gzopen(gz.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(gzwrite(out, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(out), Z_OK);
  CliResult r = run("learn " + gz + " -o " + path("huge.json"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(gz + ":4:53: a tag, comment, CDATA section or processing "
                            "instruction longer than the markup limit of 1 MiB (raise it "
                            "with --max-markup-size)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("huge.json")));
  r = run("--max-markup-size 4M learn " + gz + " -o " + path("huge.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(run("--max-markup-size 1X learn " + gz + " -o " + path("huge.json")).exit_code,
            2);
}

TEST_F(LogImportCli, ErrorsExit2AndWriteNothing) {
  write("bad.xes",
        "<log>\n <trace>\n  <event><string key=\"x\" "
        "value=\"1\"/></event>\n</trace></log>\n");
  write("bad.csv", "case:concept:name,concept:name,time:timestamp\n1,a,noon\n");
  write("bad.txt", "recording,step,start,end\nv,a,2,1\n");
  struct Case {
    std::string args;
    std::string where;
  };
  for (const Case& c :
       {Case{"bad.xes", "bad.xes:3:3: "}, Case{"bad.csv", "bad.csv:2:5: "},
        Case{"bad.txt --input-format intervals", "bad.txt:2:1: "},
        Case{"bad.csv --lifecycle sometimes", "--lifecycle"},
        Case{"bad.csv --input-format json", "--input-format"}}) {
    CliResult r = run("learn " + path(c.args.substr(0, c.args.find(' '))) +
                      c.args.substr(std::min(c.args.find(' '), c.args.size())) + " -o " +
                      path("out.json"));
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(std::filesystem::exists(path("out.json"))) << c.args;
  }
}

}  // namespace
}  // namespace log_import_test
}  // namespace precon
