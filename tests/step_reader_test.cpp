// check --file's step reader (src/exec/step_reader.hpp) reads each line as
// the step notation's reader (parse_steps) does, located as Checker::locate
// says, padded or not, and its errors are the same errors.
#include "exec/step_reader.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "tests/test_support.hpp"
#include "util/line_reader.hpp"

namespace precon {
namespace {

// A line of steps as people write them: plain, with amounts, spaces before
// a parenthesis, tabs and '\r', repeats, unknown behaviors, long names.
rc::Gen<std::string> step_line() {
  return rc::gen::map(
      rc::gen::container<std::vector<std::string>>(rc::gen::element<std::string>(
          "a", "b(2)", "c(1/2)", "a(0.5)", "St (1/4)", "b", "zz",
          "a_very_long_behavior_name(3)", "b(2)", "\t", " ", "\r", "c(1/2)", "q(7)")),
      [](const std::vector<std::string>& pieces) {
        std::string line;
        for (const auto& p : pieces) line += (line.empty() ? "" : " ") + p;
        return line;
      });
}

RC_GTEST_PROP(StepReader, ReadsEachLineAsTheStepNotationDoes, ()) {
  auto model = test::learn("a b(2) c(1/2)\nb(2) a St(1/4)\n");
  Checker checker(model);
  detail::LocatingStepReader reader("f.txt", checker);
  const auto lines = *rc::gen::container<std::vector<std::string>>(step_line());
  std::vector<LocatedStep> steps;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const bool padded = *rc::gen::arbitrary<bool>();
    std::string buffer = lines[n] + std::string(detail::kLineSlack, 'x');
    std::string_view line(buffer.data(), lines[n].size());
    reader.read(padded ? line : std::string_view(lines[n]), n + 1, steps, padded);
    std::vector<Step> expected = parse_steps(lines[n]);
    RC_ASSERT(steps.size() == expected.size());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      RC_ASSERT(steps[i].step->behavior == expected[i].behavior);
      RC_ASSERT(steps[i].step->amount == expected[i].amount);
      const auto want = checker.locate(expected[i].behavior);
      RC_ASSERT(steps[i].where.has_value() == want.has_value());
      if (want) {
        RC_ASSERT(steps[i].where->unit == want->unit);
        RC_ASSERT(steps[i].where->member == want->member);
      }
    }
  }
}

TEST(StepReader, AnErrorNamesTheFileLineAndColumn) {
  auto model = test::learn("a b\n");
  Checker checker(model);
  detail::LocatingStepReader reader("f.txt", checker);
  std::vector<LocatedStep> steps;
  reader.read("a b", 1, steps);
  try {
    reader.read("a b(x", 2, steps);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "f.txt");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_GT(e.where().column, 1);
  }
}

// Each distinct step is checked against the catalogue when first read: with
// one, a step it does not allow is an error at its place; without one, an
// amount never demonstrated is noted once, however often it comes.
TEST(StepReader, ChecksEachStepAgainstTheCatalogue) {
  auto given = std::make_shared<const Model>(Model::learn(parse_task_yaml(
      "behaviors:\n  a: {amounts: [1, 2]}\n  b: {}\ndemonstrations:\n  - a b\n",
      "t.yaml")));
  Checker strict(given);
  detail::LocatingStepReader reader("f.txt", strict);
  std::vector<LocatedStep> steps;
  reader.read("a(2) b", 1, steps);
  try {
    reader.read("b  a(3)", 2, steps);
    FAIL() << "a(3) accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "f.txt:2:4: behavior 'a' cannot do 3 in one step (allowed: 1, 2)");
  }
  Checker loose(test::learn("a b\na(2) b\n"));
  std::vector<std::string> notes;
  detail::LocatingStepReader noting("f.txt", loose,
                                    [&](const std::string& note) { notes.push_back(note); });
  noting.read("a(3) b a(3)", 1, steps);
  noting.read("b a(3) zz", 2, steps);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("f.txt:1:1: a(3): the demonstrations did a only in steps of 1, 2", 0),
            0u)
      << notes[0];
}

}  // namespace
}  // namespace precon
