// precon eval, run as the precon program: the text and JSON outputs, and
// the exit code of too few demonstrations.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using Result = test::CliResult;

class EvalCli : public test::CliTest {};

TEST_F(EvalCli, TextSummarizesLeaveOneOutTheCurveAndAVerdict) {
  Result r = run("eval " + example("sim-5b"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("leave-one-out over 3 demonstrations: generalize accepts "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("learning curve (learned from the first n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\nverdict: "), std::string::npos) << r.out;
  // Not a terminal: no progress line.
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(EvalCli, TextNamesWhatRejectedAHeldOutDemonstration) {
  std::string task = write("t.txt",
                           "a(1) b(1) c(1)\na(1) b(1) c(1)\na(1) b(1) c(1)\n"
                           "a(1) x(1) b(1) c(1)\n");
  Result r = run("eval " + task);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("generalize accepts 3 of 4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  extra x: rejected 1 held-out demonstration (4)\n"),
            std::string::npos)
      << r.out;
  // The curve falls (67%, 50%, 0%), and the verdict says so.
  EXPECT_NE(r.out.find("verdict: more of the same will not settle it: 1 of 4 held-out "
                       "demonstrations is not what the others taught (demonstration "
                       "4 does x), but generalize acceptance falls along the curve "
                       "(50% learned from the first 2, 0% from the first 3)"),
            std::string::npos)
      << r.out;
}

// Issue 34, item 8: the verdict said "0% learned from the first 1, 67% from
// all but one" over a curve whose rows read 0% then 100%.
TEST_F(EvalCli, TheVerdictQuotesTheCurveItPrints) {
  std::string task =
      write("demos.txt", "F(2) St(1)\nF(2) St(1) CC(2)\nSt(1) F(2) CC(2)\n");
  Result r = run("eval " + task);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  1  1/2 50%  0/2 0%      2\n  2  0/1 0%   1/1 100%    2\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(demonstration 1 does no CC); generalize acceptance still "
                       "rises along the curve (0% learned from the first 1, 100% "
                       "from the first 2)"),
            std::string::npos)
      << r.out;
  auto j = nlohmann::json::parse(run("eval " + task + " --format json").out);
  EXPECT_EQ(j["trend"], "rises");
  EXPECT_EQ(j["held_out"][0]["generalize"]["reasons"][0]["did"], "does no CC");
}

TEST_F(EvalCli, JsonHasTheDocumentedKeys) {
  Result r = run("eval " + example("sim-5b") + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["demonstrations"], 3);
  EXPECT_EQ(j["sampled"], false);
  ASSERT_EQ(j["held_out"].size(), 3u);
  EXPECT_EQ(j["held_out"][0]["index"], 1);
  for (const char* mode : {"imitate", "generalize"}) {
    EXPECT_TRUE(j["held_out"][0][mode]["accepted"].is_boolean());
    EXPECT_TRUE(j["held_out"][0][mode]["reasons"].is_array());
    EXPECT_EQ(j["modes"][mode]["of"], 3);
    EXPECT_TRUE(j["modes"][mode]["accepted"].is_number_unsigned());
    EXPECT_TRUE(j["modes"][mode]["rejected_by"].is_array());
  }
  ASSERT_EQ(j["learning_curve"].size(), 2u);
  EXPECT_EQ(j["learning_curve"][0]["demonstrations"], 1);
  EXPECT_EQ(j["learning_curve"][0]["checked"], (nlohmann::json{2, 3}));
  EXPECT_EQ(j["learning_curve"][0]["generalize"]["of"], 2);
  EXPECT_EQ(j["learning_curve"][1]["demonstrations"], 2);
  EXPECT_TRUE(j["learning_curve"][1]["constraints"].is_number_unsigned());
  EXPECT_TRUE(j["learning_curve"][1]["constraint_details"].contains("precedence"));
  EXPECT_TRUE(j["constraints"].is_number_unsigned());
  EXPECT_TRUE(j["verdict"] == "enough" || j["verdict"] == "show_more") << j["verdict"];
  EXPECT_TRUE(j["advice"].is_string());
}

TEST_F(EvalCli, JsonListsEachRejectingReasonWithItsDemonstrations) {
  std::string task = write("t.txt",
                           "a(1) b(1) c(1)\na(1) b(1) c(1)\na(1) b(1) c(1)\n"
                           "a(1) x(1) b(1) c(1)\n");
  auto j = nlohmann::json::parse(run("eval " + task + " --format json").out);
  bool found = false;
  for (const auto& reason : j["modes"]["generalize"]["rejected_by"]) {
    if (reason["kind"] == "extra" && reason["constraint"] == "x") {
      found = true;
      EXPECT_EQ(reason["demonstrations"], (nlohmann::json{4}));
    }
  }
  EXPECT_TRUE(found) << j["modes"].dump();
  EXPECT_EQ(j["held_out"][3]["generalize"]["accepted"], false);
  EXPECT_EQ(j["held_out"][3]["generalize"]["first_error"], 2);
  EXPECT_EQ(j["trend"], "falls");
  EXPECT_EQ(j["verdict"], "plateau");
}

TEST_F(EvalCli, FewerThanTwoDemonstrationsIsBadInput) {
  std::string task = write("one.txt", "a(1) b(1)\n");
  Result r = run("eval " + task);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("eval needs at least 2 demonstrations"), std::string::npos)
      << r.err;
  r = run("eval " + example("sim-5b") + " --order-support 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace precon
