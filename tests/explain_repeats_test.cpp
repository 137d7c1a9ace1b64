// explain's section 3 (repeated steps, Section 3.2's generalization 3): every
// back-to-back repeat and every total, inside generalized behaviors too
// (issue 20, item 16).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace explain_repeats_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

bool has_line(const std::string& text, const std::string& line) {
  return text.find("  " + line + "\n") != std::string::npos;
}

// The lines of section 3, up to the next heading.
std::string repeats_section(const std::string& text) {
  std::size_t begin = text.find("3 repeated steps:\n");
  if (begin == std::string::npos) return "";
  std::size_t end = begin + 18;
  while (end < text.size() && text.compare(end, 2, "  ") == 0)
    end = text.find('\n', end) + 1;
  return text.substr(begin, end - begin);
}

nlohmann::json repeat_of(const nlohmann::json& explain, const std::string& behavior) {
  for (const auto& r : explain.at("repeats")) {
    if (r.at("behavior") == behavior) return r;
  }
  return nullptr;
}

TEST(ExplainRepeats, Robot7StirsFourTimesInsideSugarAndStir) {
  // "stir 4 times" (Section 4.2.6): St is inside the generalized behavior
  // Su+St, and each demonstration stirs four times in a row.
  auto model = test::load_example("robot-7");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  std::string section = repeats_section(text);
  EXPECT_EQ(section.find("  none\n"), std::string::npos) << text;
  EXPECT_TRUE(
      has_line(text, "St (in Su+St) done once, 4 times in total: executed as St(4)"))
      << text;
  EXPECT_TRUE(has_line(text,
                       "St repeated back to back in 3 of 3 demonstrations (4 steps in a "
                       "row): each run is one step, its amounts added"))
      << text;
  // Su is done once with the same total everywhere: nothing to say.
  EXPECT_EQ(section.find("Su (in"), std::string::npos) << text;

  nlohmann::json j = explain_json(*model, c);
  nlohmann::json stir = repeat_of(j, "St");
  ASSERT_FALSE(stir.is_null()) << j.dump(2);
  EXPECT_EQ(stir["unit"], "Su+St");
  EXPECT_EQ(stir["demonstrations"], 3);
  EXPECT_EQ(stir["min_run"], 4);
  EXPECT_EQ(stir["max_run"], 4);
  EXPECT_TRUE(repeat_of(j, "Su").is_null());
}

TEST(ExplainRepeats, ABehaviorDoneOnceWhoseTotalVariesSaysWhyItIsListed) {
  // b is done once in every demonstration, as two steps in a row in one:
  // its total is 1 or 2.
  auto model = test::learn_text("a b c\na b b c\nb a c\n");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  EXPECT_TRUE(has_line(text, "b done once, 1 in total: executed as b(1) (seen 1 to 2)"))
      << text;
  EXPECT_TRUE(has_line(text,
                       "b repeated back to back in 1 of 3 demonstrations (2 steps in a "
                       "row): each run is one step, its amounts added"))
      << text;
  std::string section = repeats_section(text);
  EXPECT_EQ(section.find("  a "), std::string::npos) << text;
  EXPECT_EQ(section.find("  c "), std::string::npos) << text;
}

TEST(ExplainRepeats, ATotalThatVariesWithoutRepeatsIsReportedToo) {
  auto model = test::learn_text("a(1) b\na(2) b\na(1) b\n");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  // a and b always consecutive: one generalized behavior a+b.
  EXPECT_TRUE(
      has_line(text, "a (in a+b) done once, 1 in total: executed as a(1) (seen 1 to 2)"))
      << text;
  EXPECT_TRUE(repeat_of(explain_json(*model, c), "a").is_null());
}

TEST(ExplainRepeats, AUnitDoneAVaryingNumberOfTimesSaysSo) {
  // a twice in one demonstration (not in a row), once in the others.
  auto model = test::learn_text("a b a c\na b c\nb a c\n");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  EXPECT_NE(
      repeats_section(text).find("  a done once (the demonstrations do it 1 to 2 times)"),
      std::string::npos)
      << text;
}

TEST(ExplainRepeats, TheThesisLinesStayAsTheyWere) {
  auto model = test::load_example("sim-7a");
  auto c = Constraints::learn(*model, test::always_before());
  std::string text = explain_text(*model, c);
  EXPECT_TRUE(has_line(text, "St done twice, 5 times each: executed as St(4) St(1)"))
      << text;
  EXPECT_NE(text.find("  St repeated back to back in 3 of 3 demonstrations"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace explain_repeats_test
}  // namespace precon
