#include "precon/task/demonstration.hpp"

#include <gtest/gtest.h>

namespace precon {
namespace {

TEST(StepNotation, ReadsEveryForm) {
  auto steps = parse_steps("F(2) Sa (1) St St(1/4)  BSo( 0.5 )");
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_EQ(steps[0], (Step{"F", Amount(2), {}}));
  EXPECT_EQ(steps[1], (Step{"Sa", Amount(1), {}}));
  EXPECT_EQ(steps[2], (Step{"St", Amount(1), {}}));
  EXPECT_EQ(steps[3], (Step{"St", Amount(1, 4), {}}));
  EXPECT_EQ(steps[4], (Step{"BSo", Amount(1, 2), {}}));
}

TEST(StepNotation, StepsNeedNoSpaceBetweenThem) {
  EXPECT_EQ(format_steps(parse_steps("F(2)Sa(1)")), "F(2) Sa(1)");
}

TEST(StepNotation, IdsAreLettersDigitsUnderscoreStartingWithALetter) {
  EXPECT_TRUE(is_valid_behavior_id("add_flour2"));
  EXPECT_FALSE(is_valid_behavior_id("2F"));
  EXPECT_FALSE(is_valid_behavior_id("_F"));
  EXPECT_FALSE(is_valid_behavior_id("B+E"));
  EXPECT_FALSE(is_valid_behavior_id(""));
}

struct BadStep {
  const char* text;
  int column;
  const char* message_part;
};

void PrintTo(const BadStep& bad, std::ostream* os) { *os << bad.text; }

class StepErrors : public ::testing::TestWithParam<BadStep> {};

TEST_P(StepErrors, NameTheColumnAndWhatWasExpected) {
  const BadStep& bad = GetParam();
  try {
    (void)parse_steps(bad.text, Location{"demo.txt", 3, 1});
    FAIL() << "accepted " << bad.text;
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "demo.txt");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, bad.column) << e.what();
    EXPECT_NE(std::string(e.what()).find(bad.message_part), std::string::npos)
        << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, StepErrors,
    ::testing::Values(BadStep{"F(2", 4, "')'"}, BadStep{"F(2) (1)", 6, "behavior ID"},
                      BadStep{"F(0)", 3, "greater than 0"},
                      BadStep{"F(-1)", 3, "invalid amount"},
                      BadStep{"F(nan)", 3, "invalid amount"}, BadStep{"F()", 3, "amount"},
                      BadStep{"B+E", 2, "reserved"},
                      BadStep{"F(1/0)", 3, "invalid amount"},
                      BadStep{"F(1e400)", 3, "invalid amount"},
                      BadStep{"2F", 1, "behavior ID"}, BadStep{"F)", 2, "'('"}));

TEST(StepNotation, ParseStepWantsExactlyOne) {
  EXPECT_EQ(parse_step("E(1)").behavior, "E");
  EXPECT_THROW((void)parse_step("E(1) F(2)"), Error);
  EXPECT_THROW((void)parse_step(""), Error);
}

}  // namespace
}  // namespace precon
