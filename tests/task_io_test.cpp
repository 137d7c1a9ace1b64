#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <functional>
#include <optional>
#include <string>

#include "precon/formats/task_file.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

constexpr const char* kTask = R"(name: cookie dough, scenario 4
threshold: 0.5
behaviors:
  F:  {name: Add Flour, amounts: [0.5, 1, 2], unit: cup}
  St: {name: Stir, amounts: [1, 2, 3, 4], unit: time}
demonstrations:
  - F(2) St(1) St(2)
  - St(3) F(1) F(1)
)";

TEST(TaskYaml, ReadsTheDocumentedFormat) {
  Task task = parse_task_yaml(kTask, "task.yaml");
  EXPECT_EQ(task.name, "cookie dough, scenario 4");
  EXPECT_EQ(task.threshold, Amount(1, 2));
  ASSERT_TRUE(task.catalogue_given);
  ASSERT_EQ(task.catalogue.behaviors().size(), 2u);
  EXPECT_EQ(task.catalogue.find("F")->name, "Add Flour");
  EXPECT_EQ(task.catalogue.find("F")->unit, "cup");
  EXPECT_EQ(task.catalogue.find("St")->amounts.size(), 4u);
  ASSERT_EQ(task.demonstrations.size(), 2u);
  EXPECT_EQ(format_steps(task.demonstrations[1].steps), "St(3) F(1) F(1)");
  EXPECT_EQ(task.demonstrations[1].steps[1].where.line, 8);
  EXPECT_EQ(task.demonstrations[1].steps[1].where.column, 11);
}

TEST(TaskYaml, DemonstrationsMayBeListsOfSteps) {
  Task task = parse_task_yaml("demonstrations:\n  - [F(2), St]\n", "t.yaml");
  EXPECT_EQ(format_steps(task.demonstrations[0].steps), "F(2) St(1)");
}

TEST(TaskYaml, WithoutCatalogueEveryBehaviorSeenIsDeclaredWithItsAmounts) {
  Task task = parse_task_yaml("demonstrations:\n  - F(2) St(1) St(2)\n  - St(3) F(1)\n",
                              "t.yaml");
  EXPECT_FALSE(task.catalogue_given);
  ASSERT_NE(task.catalogue.find("St"), nullptr);
  EXPECT_EQ(task.catalogue.find("St")->amounts,
            (std::vector<Amount>{Amount(1), Amount(2), Amount(3)}));
  EXPECT_EQ(task.catalogue.find("F")->amounts,
            (std::vector<Amount>{Amount(1), Amount(2)}));
  EXPECT_EQ(task.threshold, Amount(1, 2));
}

struct BadTask {
  const char* name;
  const char* text;
  int line;
  int column;
  const char* message_part;
};

void PrintTo(const BadTask& bad, std::ostream* os) { *os << bad.name; }

class TaskErrors : public ::testing::TestWithParam<BadTask> {};

TEST_P(TaskErrors, NameFileLineColumnAndWhatWasExpected) {
  const BadTask& bad = GetParam();
  try {
    (void)parse_task_yaml(bad.text, "bad.yaml");
    FAIL() << "accepted " << bad.name;
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "bad.yaml") << e.what();
    EXPECT_EQ(e.where().line, bad.line) << e.what();
    if (bad.column > 0) {
      EXPECT_EQ(e.where().column, bad.column) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(bad.message_part), std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, TaskErrors,
    ::testing::Values(
        BadTask{"empty", "", 1, 1, "expected a task"},
        BadTask{"no demonstrations", "name: x\n", 1, 1, "no 'demonstrations'"},
        BadTask{"empty list", "demonstrations: []\n", 1, 17, "non-empty list"},
        BadTask{"empty demonstration", "demonstrations:\n  - ''\n", 2, 5,
                "empty demonstration"},
        BadTask{"unknown behavior",
                "behaviors:\n  F: {amounts: [1]}\ndemonstrations:\n  - F(1) X(1)\n", 4,
                10, "unknown behavior 'X'"},
        BadTask{"amount not allowed",
                "behaviors:\n  F: {amounts: [0.5, 1]}\ndemonstrations:\n  - F(2)\n", 4, 5,
                "cannot do 2 in one step (allowed: 0.5, 1)"},
        BadTask{"duplicate id", "behaviors:\n  F: {}\n  F: {}\ndemonstrations:\n  - F\n",
                3, 3, "declared twice"},
        BadTask{"threshold above 1", "threshold: 1.5\ndemonstrations:\n  - F\n", 1, 12,
                "threshold must be a number from 0 to 1"},
        BadTask{"negative threshold", "threshold: -0.1\ndemonstrations:\n  - F\n", 1, 12,
                "threshold"},
        BadTask{"unknown key", "demos:\n  - F\n", 1, 1, "unknown key 'demos'"},
        BadTask{"bad step", "demonstrations:\n  - F(2) St(\n", 2, 13, "')'"},
        BadTask{"quoted step column", "demonstrations:\n  - \"F(2) S+t\"\n", 2, 12,
                "reserved"},
        BadTask{"bad amount in catalogue",
                "behaviors:\n  F: {amounts: [0.5, nan]}\ndemonstrations:\n  - F\n", 2, 22,
                "invalid amount"},
        BadTask{"invalid yaml", "demonstrations: [F\n", 2, 0, "invalid YAML"},
        // Indentation mistakes, at the line and column that has them (issue
        // 34, item 10): a list item indented into the one above it is more
        // of that demonstration; a key indented more than the line above it.
        BadTask{"list item indented into the one above",
                "demonstrations:\n  - A B\n   - B A\n", 3, 4,
                "(line 3 goes on with the demonstration of line 2"},
        BadTask{"continued demonstration after a blank line",
                "demonstrations:\n  - A B\n\n     C(x\n", 4, 9, "')'"},
        BadTask{"unknown behavior on a continued line",
                "behaviors:\n  A: {}\ndemonstrations:\n  - A   \n      A Q\n", 5, 9,
                "unknown behavior 'Q'"},
        BadTask{"key indented more than the line above",
                "name: x\n   demonstrations:\n  - A B\n", 2, 4,
                "'demonstrations:' is indented more than line 1"},
        BadTask{"mapping entry out of its column",
                "behaviors:\n  A: {}\n   B: {}\ndemonstrations:\n  - A B\n", 3, 4,
                "not in the column of the entries before it"},
        BadTask{"flow nesting",
                "demonstrations: "
                "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["
                "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["
                "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["
                "[[[[[[[[[[[[[\n",
                1, 0, "nested too deeply"}));

// A demonstration that goes on over several lines (a plain scalar YAML
// folds) has each step at its own line and column.
TEST(TaskYaml, AFoldedDemonstrationHasEachStepWhereItIs) {
  Task task = parse_task_yaml("demonstrations:\n  - A B(2)  \n\n     C\n  - B\n", "t.yaml");
  ASSERT_EQ(task.demonstrations.size(), 2u);
  const auto& steps = task.demonstrations[0].steps;
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[0].where.to_string(), "t.yaml:2:5");
  EXPECT_EQ(steps[1].where.to_string(), "t.yaml:2:7");
  EXPECT_EQ(steps[2].where.to_string(), "t.yaml:4:6");
}

// validate_step: with a catalogue, an error at the step; without one, a note
// for an amount never demonstrated, nothing for an unknown behavior (the
// check and the session note that themselves).
TEST(TaskValidateStep, ErrorWithACatalogueNoteWithout) {
  Task given = parse_task_yaml(
      "behaviors:\n  Ch: {amounts: [1, 2]}\ndemonstrations:\n  - Ch\n", "t.yaml");
  const Location at{"STEPS", 1, 4};
  EXPECT_EQ(validate_step(given, Step{"Ch", Amount(2), at}), std::nullopt);
  try {
    (void)validate_step(given, Step{"Ch", Amount(3), at});
    FAIL() << "Ch(3) accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "STEPS:1:4: behavior 'Ch' cannot do 3 in one step (allowed: 1, 2)");
  }
  EXPECT_THROW((void)validate_step(given, Step{"Qq", Amount(1), at}), InputError);
  Task seen = parse_task_text("Ch Ch(2)\n", "t.txt");
  EXPECT_EQ(validate_step(seen, Step{"Qq", Amount(1), at}), std::nullopt);
  EXPECT_EQ(validate_step(seen, Step{"Ch", Amount(2), at}), std::nullopt);
  EXPECT_EQ(validate_step(seen, Step{"Ch", Amount(3), at}),
            "Ch(3): the demonstrations did Ch only in steps of 1, 2; the task declares no "
            "catalogue (behaviors:), so Ch(3) is taken as given");
}

TEST(TaskYaml, DeepNestingIsRejectedBeforeTheParserRecurses) {
  std::string deep(100000, '[');
  EXPECT_THROW((void)parse_task_yaml(deep, "deep.yaml"), Error);
  std::string block;
  for (int i = 0; i < 3000; ++i) block += std::string(i, ' ') + "-\n";
  EXPECT_THROW((void)parse_task_yaml(block, "deep.yaml"), Error);
}

TEST(TaskText, OneDemonstrationPerLineWithComments) {
  Task task = parse_task_text(
      "# two demonstrations\nF(2) St  # flour first\n\nSt(3) F(1)\n", "demos.txt");
  ASSERT_EQ(task.demonstrations.size(), 2u);
  EXPECT_EQ(format_steps(task.demonstrations[0].steps), "F(2) St(1)");
  EXPECT_EQ(task.demonstrations[1].where.line, 4);
}

TEST(TaskText, ErrorsPointAtTheLineAndColumn) {
  try {
    (void)parse_task_text("F(2)\nSt(1) F(x)\n", "demos.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("demos.txt:2:9: ", 0), 0u) << e.what();
  }
}

TEST(TaskText, RejectsBinaryAndInvalidUtf8) {
  EXPECT_THROW((void)parse_task_text(std::string("F(1)\0\x01", 6), "bin.txt"), Error);
  EXPECT_THROW((void)parse_task_text("F(1) \xff\xfe", "bad.txt"), Error);
  EXPECT_THROW((void)parse_task_text("# nothing\n\n", "empty.txt"), Error);
}

// check_nesting read a character at a time, as it was before it skipped
// quoted strings and comments in one search: the oracle for those skips.
void nesting_a_character_at_a_time(std::string_view text) {
  int line = 1;
  std::size_t line_start = 0;
  int depth = 0;
  std::size_t indent = 0;
  bool at_line_start = true;
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      indent = 0;
      at_line_start = true;
      quote = 0;
      continue;
    }
    if (at_line_start) {
      if (c == ' ' || c == '-') {
        if (++indent > 2000) throw InputError("indent", Location{"t", line, int(indent)});
        continue;
      }
      at_line_start = false;
    }
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '[' || c == '{') {
      if (++depth > 200)
        throw InputError("depth", Location{"t", line, int(i - line_start + 1)});
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// Where a nesting check stops: "" when it passes, else the line and column.
std::string nesting_stop(const std::function<void()>& check) {
  try {
    check();
    return "";
  } catch (const Error& e) {
    return std::to_string(e.where().line) + ":" + std::to_string(e.where().column);
  }
}

RC_GTEST_PROP(TextChecks, NestingStopsWhereACharacterAtATimeStops, ()) {
  const std::vector<std::string> pieces = {"[", "]",  "{", "}", "\"", "'",
                                           "#", "\n", "a", " ", "-",  "x\"y"};
  std::string text;
  int count = *rc::gen::inRange(0, 60);
  for (int k = 0; k < count; ++k) {
    std::string piece = pieces[*rc::gen::inRange<std::size_t>(0, pieces.size())];
    int repeat = *rc::gen::inRange(1, 800);
    for (int r = 0; r < repeat; ++r) text += piece;
  }
  RC_ASSERT(nesting_stop([&] { detail::check_nesting(text, "t"); }) ==
            nesting_stop([&] { nesting_a_character_at_a_time(text); }));
}

}  // namespace
}  // namespace precon
