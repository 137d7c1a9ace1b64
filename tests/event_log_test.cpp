// The event-log reader (parse_logged_text) against the step reader
// (parse_task_text): on any text, the same task or the same error, and
// models learned either way are the same model.
#include "precon/task/event_log.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <optional>
#include <string>

#include "formats/json/json.hpp"
#include "formats/model_file/model_file_detail.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "task/step_text_table.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

// Text built from pieces that make valid steps, odd but valid spacing, and
// mistakes, so that both readers meet every path of theirs.
rc::Gen<std::string> gen_log_text(bool with_mistakes) {
  std::vector<std::string> pieces = {
      "F", "F(2)", "Sa(1)", "St(1/2)", "St (1)", "B_2(0.5)", "F(1)", "St", " ", "\t",
      "\n", "\n", "# c", "\r\n", "Sa( 2 )",
      // Step texts of 8 to 16 bytes and longer ones
      // that differ only in the middle.
      "Abcdefgh", "Abcdefghijklm(2)", "Abcdefghijklmn(2)", "LongBehaviorName_1(3/4)",
      "LongBehaviorName_2(3/4)"};
  if (with_mistakes) {
    for (const char* bad : {"(", ")", "F(", "F()", "F(0)", "F(-1)", "A+B", "2x", "F(1/0)",
                            "F)", "\xff", "St(1", "F(2)G",
                            // After a bare ID and blanks, one step with it
                            // ("F (2)"); after any other step, an error.
                            "(2)", "(1/2)"}) {
      pieces.emplace_back(bad);
    }
  }
  return rc::gen::map(
      rc::gen::container<std::vector<std::string>>(rc::gen::elementOf(pieces)),
      [](const std::vector<std::string>& parts) {
        std::string text;
        for (const auto& p : parts) text += p + (p == "\t" ? "" : " ");
        return text;
      });
}

struct ReadOutcome {
  std::optional<Task> task;
  std::string error;
  Location where;
};

template <typename Parse>
ReadOutcome outcome_of(Parse parse) {
  ReadOutcome out;
  try {
    out.task = parse();
  } catch (const Error& e) {
    out.error = e.message();
    out.where = e.where();
  }
  return out;
}

void expect_same_task(const Task& logged, const Task& stepped) {
  ASSERT_EQ(logged.demonstrations.size(), stepped.demonstrations.size());
  for (std::size_t d = 0; d < logged.demonstrations.size(); ++d) {
    RC_ASSERT(logged.demonstrations[d].steps == stepped.demonstrations[d].steps);
    RC_ASSERT(logged.demonstrations[d].where.line ==
              stepped.demonstrations[d].where.line);
  }
  const auto& a = logged.catalogue.behaviors();
  const auto& b = stepped.catalogue.behaviors();
  RC_ASSERT(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    RC_ASSERT(a[i].id == b[i].id);
    RC_ASSERT(a[i].amounts == b[i].amounts);
  }
}

RC_GTEST_PROP(EventLog, ReadsAnyTextAsTheStepReaderDoes, ()) {
  std::string text = *gen_log_text(*rc::gen::arbitrary<bool>());
  ReadOutcome logged = outcome_of([&] {
    LoggedTask t = parse_logged_text(text, "log.txt");
    return task_of(t.header, t.log);
  });
  ReadOutcome stepped = outcome_of([&] { return parse_task_text(text, "log.txt"); });
  RC_ASSERT(logged.error == stepped.error);
  RC_ASSERT(logged.where.line == stepped.where.line);
  RC_ASSERT(logged.where.column == stepped.where.column);
  RC_ASSERT(logged.task.has_value() == stepped.task.has_value());
  if (logged.task) expect_same_task(*logged.task, *stepped.task);
}

RC_GTEST_PROP(EventLog, LearnsTheSameModelAsFromSteps, ()) {
  GenerateOptions options;
  options.behaviors = *rc::gen::inRange<std::size_t>(2, 12);
  options.demonstrations = *rc::gen::inRange<std::size_t>(1, 40);
  options.seed = *rc::gen::arbitrary<std::uint64_t>();
  std::string text = generated_text(TaskGenerator(options));
  Model logged = Model::learn(parse_logged_text(text, "log.txt"));
  Model stepped = Model::learn(parse_task_text(text, "log.txt"));
  RC_ASSERT(save_model(logged) == save_model(stepped));
}

// Every text of every length finds what was inserted for it, and only that.
TEST(StepTextTable, FindsEachTextInsertedAndNoOther) {
  detail::StepTextTable table;
  std::vector<std::string> texts;
  for (int length = 1; length <= 40; ++length) {
    for (char differing : {'a', 'b', 'c'}) {
      for (int at : {0, length / 2, length - 1}) {
        std::string text(static_cast<std::size_t>(length), 'x');
        text[static_cast<std::size_t>(at)] = differing;
        if (std::find(texts.begin(), texts.end(), text) == texts.end())
          texts.push_back(text);
      }
    }
  }
  for (std::size_t i = 0; i < texts.size(); i += 2) {
    table.insert(texts[i], static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::uint32_t* found = table.find(texts[i]);
    if (i % 2 == 0) {
      ASSERT_NE(found, nullptr) << texts[i];
      EXPECT_EQ(*found, i) << texts[i];
    } else {
      EXPECT_EQ(found, nullptr) << texts[i];
    }
  }
}

// A reader that loaded a text's first 16 bytes (from a padded line) makes
// the key key_of makes from the text alone: the two find the same slot.
RC_GTEST_PROP(StepTextTable, AKeyFromWordsIsTheKeyOfTheText, ()) {
  auto text = *rc::gen::container<std::string>(
      *rc::gen::inRange<std::size_t>(0, detail::StepTextTable::kInline + 1),
      rc::gen::arbitrary<char>());
  std::string padded =
      text + *rc::gen::container<std::string>(16, rc::gen::arbitrary<char>());
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  std::memcpy(&a, padded.data(), 8);
  std::memcpy(&b, padded.data() + 8, 8);
  if constexpr (std::endian::native == std::endian::little) {
    detail::StepTextTable table;
    table.insert(text, 7);
    const std::uint32_t* found =
        table.find(text, detail::StepTextTable::key_of_words(a, b, text.size()));
    RC_ASSERT(found != nullptr);
    RC_ASSERT(*found == 7u);
  }
}

TEST(EventLog, InternsEachDistinctStepOnce) {
  LoggedTask t =
      parse_logged_text("F(2) F(2) St St(1) St(1/2)\nF(2.0) St(0.5)\n", "log.txt");
  EXPECT_EQ(t.log.demonstration_count(), 2u);
  EXPECT_EQ(t.log.step_count(), 7u);
  // F(2), St(1) and St(1/2), however they are written.
  EXPECT_EQ(t.log.symbol_count(), 3u);
  EXPECT_EQ(t.log.line(1), 2);
  auto second = t.log.demonstration(1);
  EXPECT_EQ(second[0], t.log.demonstration(0)[0]);
  EXPECT_EQ(t.log.symbol(second[1]).amount, Amount(1, 2));
}

TEST(EventLog, NamesTheFileLineAndColumnOfABadStep) {
  try {
    (void)parse_logged_text("F(1) Sa(1)\nF(1) Sa(x)\n", "log.txt");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "log.txt");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.where().column, 9);
    EXPECT_NE(e.message().find("invalid amount 'x'"), std::string::npos) << e.message();
  }
}

// save_model writes the file by hand around the demonstrations; it must be
// exactly what nlohmann::json writes for the same content, or the checksum
// that load_model recomputes from the parsed file would not match.
TEST(ModelFile, IsWrittenExactlyAsJsonWritesIt) {
  for (const char* text : {
           "name: \"quote \\\" tab \\t caf\u00e9 \\u0001\"\n"
           "behaviors:\n"
           "  F: {name: \"Add \\\"flour\\\"\\nnow\", amounts: [0.5, 1, 2], unit: "
           "\"cup\u00e9\"}\n"
           "  St: {amounts: [1, 2]}\n"
           "demonstrations:\n  - F(2) St(1)\n  - St(2) F(1/2)\n",
           "demonstrations:\n  - X\n",
       }) {
    Model model = Model::learn(parse_task_yaml(text, "odd.yaml"));
    std::string saved = save_model(model);
    EXPECT_EQ(saved, nlohmann::json::parse(saved).dump(2) + "\n");
    EXPECT_EQ(save_model(load_model(saved, "odd.json")), saved);
  }
}

// Version 1 model files listed every graph branch under "learned"; they
// still load, and what they say was learned is still checked.
TEST(ModelFile, ReadsVersionOneFiles) {
  Model model = Model::learn(
      parse_task_text("F(2) St(1)\nSt(1) F(2)\nF(2) St(1) St(1)\n", "t.txt"));
  auto v1 = nlohmann::json::parse(save_model(model));
  EXPECT_EQ(v1["version"], kModelFormatVersion);
  EXPECT_FALSE(v1["learned"]["units"][0].contains("branches"));
  v1["version"] = 1;
  v1["learned"] = graph_json(model);
  v1["checksum"] = detail::model_checksum(v1.dump());
  Model loaded = load_model(v1.dump(), "old.json");
  EXPECT_EQ(save_model(loaded), save_model(model));

  v1["learned"]["units"][0]["branches"][0]["count"] = 99;
  v1["checksum"] = detail::model_checksum(v1.dump());
  try {
    (void)load_model(v1.dump(), "old.json");
    FAIL() << "expected an inconsistent model";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("inconsistent"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace precon
