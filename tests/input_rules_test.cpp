// Consistent input rules and bounded cost on hostile input (issue 20, items
// 6, 7 and 14): what `learn` writes loads; YAML aliases are bounded; a BOM,
// CR line ends, duplicate keys and second documents are handled alike
// everywhere; model files are checked as strictly as task files; messages
// show whole characters and no raw control characters.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "formats/model_file/model_file_detail.hpp"
#include "formats/task_file/yaml_checks.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "task/segment.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

// The message of the InputError `f` throws, "FILE:LINE:COL: message".
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The attack of issue 20: one long demonstration, then aliases of it. 20 KB
// of text were 4 million steps (580 MB, 6 s) before the bound.
TEST(YamlAliases, AliasesOfALongDemonstrationAreRejectedAtTheAliasPastTheBudget) {
  std::string demo;
  for (int i = 0; i < 1000; ++i) demo += "F(1) ";
  std::string text = "demonstrations:\n  - &d \"" + demo + "\"\n";
  for (int i = 0; i < 4000; ++i) text += "  - *d\n";
  std::string message = error_of([&] { (void)parse_task_yaml(text, "laughs.yaml"); });
  // Each alias adds 5,000 bytes: the budget (16 MiB and the file's own
  // size) is passed at the 3,362nd, on line 3,364.
  std::size_t budget = detail::kMaxAliasBytes + text.size();
  std::size_t alias = budget / demo.size() + 1;
  EXPECT_EQ(message, "laughs.yaml:" + std::to_string(alias + 2) +
                         ":5: YAML aliases expand to more than 100000 nodes or 16 MiB "
                         "beyond the file itself; write the content out instead of "
                         "repeating it with aliases");
}

// Nested aliases: ten of the one before, nine deep (10^9 nodes).
TEST(YamlAliases, ABillionLaughsIsRejected) {
  std::string text = "demonstrations:\n  - &l0 F(1)\n";
  for (int i = 1; i <= 9; ++i) {
    text += "  - &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k)
      text += std::string(k ? ", " : "") + "*l" + std::to_string(i - 1);
    text += "]\n";
  }
  std::string message = error_of([&] { (void)parse_task_yaml(text, "laughs.yaml"); });
  // On the line of l5, whose aliases pass 100,000 nodes.
  EXPECT_EQ(message.rfind("laughs.yaml:7:", 0), 0U) << message;
  EXPECT_NE(message.find("YAML aliases expand to more than"), std::string::npos)
      << message;
}

TEST(YamlAliases, AFewAliasesStillWork) {
  Task task = parse_task_yaml("demonstrations: [&d \"F(1) S(1)\", *d, \"S(1) F(1)\"]\n",
                              "a.yaml");
  ASSERT_EQ(task.demonstrations.size(), 3U);
  EXPECT_EQ(format_steps(task.demonstrations[1].steps), "F(1) S(1)");
}

TEST(YamlStructure, ADuplicateKeyIsRejectedWhereItIsRepeated) {
  EXPECT_EQ(error_of([] {
              (void)parse_task_yaml("threshold: 0.5\ndemonstrations: [F]\nthreshold: 1\n",
                                    "dup.yaml");
            }),
            "dup.yaml:3:1: duplicate key 'threshold' in this mapping");
  EXPECT_EQ(error_of([] {
              (void)parse_task_yaml(
                  "behaviors:\n  F: {name: a, name: b}\ndemonstrations: [F]\n",
                  "dup.yaml");
            }),
            "dup.yaml:2:16: duplicate key 'name' in this mapping");
}

TEST(YamlStructure, ASecondDocumentIsRejected) {
  std::string message = error_of([] {
    (void)parse_task_yaml("demonstrations: [F]\n---\ndemonstrations: [G]\n", "two.yaml");
  });
  EXPECT_EQ(message.rfind("two.yaml:2:1: a second YAML document", 0), 0U) << message;
}

TEST(YamlStructure, AScalarAmountsIsRejectedAsNotAList) {
  EXPECT_EQ(error_of([] {
              (void)parse_task_yaml(
                  "behaviors:\n  F: {amounts: 1}\ndemonstrations: [F]\n", "a.yaml");
            }),
            "a.yaml:2:16: expected a non-empty list of amounts, such as [0.5, 1, 2]");
}

TEST(TextRules, AByteOrderMarkIsAcceptedInPlainTextAndYaml) {
  Task text = parse_task_text(
      "\xEF\xBB\xBF"
      "F G\nG F\n",
      "bom.txt");
  EXPECT_EQ(format_steps(text.demonstrations[0].steps), "F(1) G(1)");
  Task yaml = parse_task_yaml(
      "\xEF\xBB\xBF"
      "demonstrations: [F G]\n",
      "bom.yaml");
  EXPECT_EQ(yaml.demonstrations.size(), 1U);
  // And in a model file.
  std::string saved = save_model(Model::learn(text));
  Model loaded = load_model("\xEF\xBB\xBF" + saved, "bom.json");
  EXPECT_EQ(save_model(loaded), saved);
}

TEST(TextRules, ACarriageReturnAloneEndsALine) {
  Task task = parse_task_text("F G\rG F\rF F\r", "cr.txt");
  ASSERT_EQ(task.demonstrations.size(), 3U);
  EXPECT_EQ(task.demonstrations[2].where.line, 3);
  // And errors count such lines.
  EXPECT_EQ(error_of([] {
              (void)parse_task_text("F G\rG )\r", "cr.txt");
            }).rfind("cr.txt:2:", 0),
            0U);
  Task crlf = parse_task_text("F G\r\nG F\r\n", "crlf.txt");
  EXPECT_EQ(crlf.demonstrations.size(), 2U);
}

TEST(TextRules, ATrackingLogTakesABomAndCrLineEndsToo) {
  auto frames = read_track("\xEF\xBB\xBFt,x,y\r0,0,0\r0.1,0,0\r", "bom.csv");
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(error_of([] {
              (void)read_track("t,x,y\r0,0,0\r0.1,0,nan\r", "cr.csv");
            }).rfind("cr.csv:3:", 0),
            0U);
}

// Issue 35, item 16: the 1 MiB line limit counts bytes, not characters (a
// line of 4-byte characters passed at 4 MiB): a line of exactly 1 MiB
// passes, one byte more is refused at the column of the character past it,
// which counts characters.
TEST(TextRules, TheLineLimitCountsBytesNotCharacters) {
  const std::string message =
      ": line longer than 1 MiB: expected one demonstration or setting per line";
  std::string ascii(detail::kMaxLineBytes, 'F');
  EXPECT_EQ(detail::check_text(ascii + "\nG\n", "a.txt"), 3U);
  EXPECT_EQ(error_of([&] { (void)detail::check_text(ascii + "F\n", "a.txt"); }),
            "a.txt:1:" + std::to_string(detail::kMaxLineBytes + 1) + message);
  for (std::string character : {"\xC3\xA9", "\xE6\x97\xA5", "\xF0\x9F\x8D\xB0"}) {
    std::string line;
    const std::size_t fit = detail::kMaxLineBytes / character.size();
    for (std::size_t i = 0; i < fit; ++i) line += character;
    EXPECT_NO_THROW((void)detail::check_text("G\n" + line + "\nG", "u.txt"));
    line += character;
    EXPECT_EQ(error_of([&] { (void)detail::check_text("G\n" + line, "u.txt"); }),
              "u.txt:2:" + std::to_string(fit + 1) + message)
        << character.size() << " bytes a character";
  }
  // As a task: the demonstration's line.
  std::string steps = "F ";
  while (steps.size() <= detail::kMaxLineBytes) steps += "\xC3\xA9\xC3\xA9 ";
  EXPECT_NE(error_of([&] { (void)parse_task_text(steps, "t.txt"); }).find(message),
            std::string::npos);
}

TEST(Messages, AWholeCharacterIsShownNotItsFirstByte) {
  std::string message = error_of([] { (void)parse_task_text("F é\n", "u.txt"); });
  EXPECT_NE(message.find("found 'é'"), std::string::npos) << message;
  EXPECT_EQ(message.find("\\303"), std::string::npos) << message;
}

TEST(Messages, AControlCharacterIsEscaped) {
  std::string message = error_of([] { (void)parse_task_text("F \x01\n", "c.txt"); });
  EXPECT_NE(message.find("found '\\x01'"), std::string::npos) << message;
  for (char c : message) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << message;
}

TEST(Messages, PrintableKeepsUtf8AndEscapesTheRest) {
  EXPECT_EQ(printable("a\xC3\xA9z"), "a\xC3\xA9z");
  EXPECT_EQ(printable("a\x1B[1m"), "a\\x1B[1m");
  EXPECT_EQ(printable("\x7F\xC3"), "\\x7F\\xC3");
  EXPECT_EQ(printable("\xC2\x85"), "\\xC2\\x85");  // U+0085, a C1 control
}

// Where `needle` first is in `text`, as "LINE:COLUMN".
std::string position_in(const std::string& text, const std::string& needle) {
  std::size_t at = text.find(needle);
  if (at == std::string::npos) return "(" + needle + " not found)";
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

// A model file as `learn` writes it, with one field's text replaced.
std::string edited_model(const std::string& from, const std::string& to) {
  std::string saved = save_model(Model::learn(parse_task_text("F G\nG F\n", "m.txt")));
  auto at = saved.find(from);
  if (at == std::string::npos) return "(" + from + " not found)";
  return saved.replace(at, from.size(), to);
}

TEST(ModelRules, AVersionThatIsNotAWholeNumberIsRejected) {
  std::string text = edited_model("\"version\": 6", "\"version\": 2.9");
  EXPECT_EQ(error_of([&] { (void)load_model(text, "v.json"); }),
            "v.json:" + position_in(text, "2.9") +
                ": model format version must be a whole number, got 2.9");
}

TEST(ModelRules, ACatalogueAmountOfZeroIsRejected) {
  std::string saved = save_model(Model::learn(parse_task_text("F G\nG F\n", "m.txt")));
  nlohmann::json j = nlohmann::json::parse(saved);
  j["behaviors"][0]["amounts"][0] = "0";
  j["checksum"] = detail::model_checksum(j.dump());  // resealed: only the 0 is wrong
  std::string text = j.dump(2);
  std::string message = error_of([&] { (void)load_model(text, "z.json"); });
  EXPECT_EQ(message,
            "z.json:" + position_in(text, "\"0\"") +
                ": behavior 'F': an allowed amount must be greater than 0, got 0");
}

// The model file's text with its checksum made again for it.
std::string resealed(std::string text) {
  const std::string key = "\"checksum\": \"";
  const std::size_t at = text.find(key) + key.size();
  text.replace(at, text.find('"', at) - at, detail::model_checksum(text));
  return text;
}

// Issue 35, item 15: a version past 2^32 is not the version it would wrap
// to (4294967298 was read as 2), nor, past 2^64, a fraction; resealed, so
// that only the version is wrong.
TEST(ModelRules, AVersionPastAnyIntIsNewerNotWrapped) {
  for (std::string version : {"4294967298", "4294967299", "18446744073709551618"}) {
    std::string text =
        resealed(edited_model("\"version\": 6", "\"version\": " + version));
    EXPECT_EQ(error_of([&] { (void)load_model(text, "v.json"); }),
              "v.json:" + position_in(text, version) + ": model format version " +
                  version + " is newer than this precon reads (" +
                  std::to_string(kModelFormatVersion) + "); upgrade precon");
  }
}

// Issue 35, item 15: a behavior's amounts are a list of at least one amount;
// an empty list or a lone amount is refused where it stands.
TEST(ModelRules, ABehaviorsAmountsMustBeANonEmptyList) {
  std::string saved = save_model(Model::learn(parse_task_text("F G\nG F\n", "m.txt")));
  struct Case {
    nlohmann::json amounts;
    std::string at;
    std::string message;
  };
  for (const Case& c : {Case{nlohmann::json::array(), "[]",
                             "behavior 'F': \"amounts\" is empty: expected at least "
                             "one allowed amount"},
                        Case{"1", "\"1\"",
                             "malformed model file: \"behaviors\": \"amounts\": "
                             "expected a list, got a string"}}) {
    nlohmann::json j = nlohmann::json::parse(saved);
    j["behaviors"][0]["amounts"] = c.amounts;
    j["checksum"] = detail::model_checksum(j.dump());
    std::string text = j.dump(2);
    // The value's place: past the key, on the key's line.
    const std::string key = "\"amounts\": ";
    std::string where = position_in(text, key + c.at);
    std::size_t colon = where.find(':');
    std::string value_at =
        where.substr(0, colon + 1) +
        std::to_string(std::stoul(where.substr(colon + 1)) + key.size());
    EXPECT_EQ(error_of([&] { (void)load_model(text, "a.json"); }),
              "a.json:" + value_at + ": " + c.message)
        << c.at;
  }
}

// Item 6: a demonstration longer than the text line limit, learned from
// YAML (a list of steps over many lines), is written on one line of the
// model file, and that file loads.
TEST(WhatLearnWritesLoads, ADemonstrationLongerThanOneMebibyte) {
  std::string yaml = "demonstrations:\n  - [";
  for (int i = 0; i < 300'000; ++i) yaml += i ? ",\n     F(1)" : "F(1)";
  yaml += ", G]\n";
  Model model = Model::learn(parse_task_yaml(yaml, "long.yaml"));
  std::string saved = save_model(model);
  ASSERT_GT(saved.size(), std::size_t{1} << 20);
  EXPECT_EQ(save_model(load_model(saved, "long.json")), saved);
}

// Found by the property below: 2^59 / 5^4 is the decimal
// 922337203685477.5808, whose 19 digits parse() cannot hold; it is written
// as the fraction instead.
TEST(WhatLearnWritesLoads, AnAmountIsWrittenSoThatItReadsBack) {
  Amount amount(576460752303423488, 625);
  EXPECT_EQ(amount.to_string(), "576460752303423488/625");
  EXPECT_EQ(Amount::parse(amount.to_string()), amount);
  EXPECT_EQ(Amount(5, 2).to_string(), "2.5");
}

// An ID as the step notation allows: a letter, then letters, digits, '_'.
rc::Gen<std::string> behavior_id() {
  return rc::gen::apply(
      [](char first, std::vector<char> rest) {
        return std::string(1, first) + std::string(rest.begin(), rest.end());
      },
      rc::gen::elementOf(std::string("aZqB")),
      rc::gen::container<std::vector<char>>(rc::gen::elementOf(std::string("a0_9Z"))));
}

rc::Gen<Amount> big_amount() {
  return rc::gen::apply(
      [](std::int64_t num, std::int64_t den) { return Amount(num, den); },
      rc::gen::oneOf(rc::gen::inRange<std::int64_t>(1, 10),
                     rc::gen::inRange<std::int64_t>(1, 999'999'999'999'999'999)),
      rc::gen::oneOf(rc::gen::just<std::int64_t>(1),
                     rc::gen::inRange<std::int64_t>(1, 1'000'000)));
}

// Anything `learn` writes loads, and loads as what was written.
RC_GTEST_PROP(WhatLearnWritesLoads, AnyLearnedTask, ()) {
  auto ids = *rc::gen::nonEmpty(
      rc::gen::container<std::vector<std::string>>(rc::gen::resize(6, behavior_id())));
  auto amounts = *rc::gen::nonEmpty(
      rc::gen::container<std::vector<Amount>>(rc::gen::resize(3, big_amount())));
  std::size_t count = *rc::gen::inRange<std::size_t>(1, 6);
  Task task;
  task.source = "p.txt";
  for (std::size_t d = 0; d < count; ++d) {
    // Now and then a long one: a repeat of thousands of steps.
    std::size_t length = *rc::gen::oneOf(rc::gen::inRange<std::size_t>(1, 12),
                                         rc::gen::inRange<std::size_t>(1000, 5000));
    Demonstration demo;
    for (std::size_t s = 0; s < length; ++s) {
      std::size_t i = length > 100 ? 0 : *rc::gen::inRange<std::size_t>(0, ids.size());
      demo.steps.push_back(Step{ids[i], amounts[s % amounts.size()], {}});
    }
    task.demonstrations.push_back(std::move(demo));
  }
  std::optional<Model> model;
  try {
    validate(task);
    model = Model::learn(task);
  } catch (const InputError&) {
    RC_DISCARD("not a task learn accepts");  // e.g. totals too large to add
  }
  std::string saved = save_model(*model);
  RC_ASSERT(save_model(load_model(saved, "p.json")) == saved);
}

}  // namespace
}  // namespace precon
