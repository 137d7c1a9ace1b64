// The simulated kitchen: sensing by comparing bowls, the helper model, and the
// statistics of `precon simulate`.
#include "tools/kitchen.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "precon/exec/policy.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/learn/model.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

SimulationReport simulate_example(const std::string& id, SimulationOptions options) {
  auto model = test::load_example(id);
  return simulate(model, make_policy("imitate", model), options);
}

TEST(Kitchen, SensingFindsWhatWasAddedInCatalogueOrder) {
  auto model = test::load_example("sim-1");
  Bowl before{{"F", Amount(2)}, {"E", Amount(1)}};
  Bowl after{{"F", Amount(2)}, {"E", Amount(2)}, {"Su", Amount(1, 2)}};
  std::vector<Step> sensed = sense(*model, before, after);
  // The catalogue declares Su before E.
  EXPECT_EQ(format_steps(sensed), "Su(0.5) E(1)");
  EXPECT_TRUE(sense(*model, after, after).empty());
  EXPECT_THROW((void)sense(*model, after, before), Error);
}

TEST(Kitchen, DemonstratedBowlsSumEachDemonstrationsAmountsStirsIncluded) {
  auto model = test::load_example("sim-7a");
  auto bowls = demonstrated_bowls(*model);
  ASSERT_EQ(bowls.size(), model->demonstration_count());
  EXPECT_EQ(bowls[0].at("St"), Amount(10));  // stirred five times, twice
  EXPECT_EQ(bowl_deviation(*model, bowls[0], bowls[0]), Amount{});
  Bowl less = bowls[0];
  less["St"] = Amount(7);
  EXPECT_EQ(bowl_deviation(*model, bowls[0], less), Amount(3));
  EXPECT_EQ(bowl_deviation(*model, less, bowls[0]), Amount(3));
}

TEST(Kitchen, ProbabilitiesAreComparedExactly) {
  EXPECT_FALSE(draw_below(0, Amount(0)));
  EXPECT_TRUE(draw_below(~0ULL, Amount(1)));
  EXPECT_TRUE(draw_below((1ULL << 63) - 1, Amount(1, 2)));
  EXPECT_FALSE(draw_below(1ULL << 63, Amount(1, 2)));
  // 2^64 / 3 = 6148914691236517205.33...
  EXPECT_TRUE(draw_below(6148914691236517205ULL, Amount(1, 3)));
  EXPECT_FALSE(draw_below(6148914691236517206ULL, Amount(1, 3)));
}

TEST(Kitchen, ProbabilitiesParseAsExactAmountsFromZeroToOne) {
  EXPECT_EQ(parse_probability("1/3", "--helper-rate"), Amount(1, 3));
  EXPECT_EQ(parse_probability("0.25", "--helper-rate"), Amount(1, 4));
  EXPECT_EQ(parse_probability("1", "--helper-rate"), Amount(1));
  for (const char* bad : {"1.5", "-0.1", "x", "", "4/3", "nan"})
    EXPECT_THROW((void)parse_probability(bad, "--helper-rate"), Error) << bad;
}

TEST(Kitchen, WithoutAHelperEveryTrialIsDoneWithADemonstratedBowl) {
  SimulationOptions options;
  options.trials = 20;
  options.helper_rate = Amount(0);
  for (const auto& id : test::example_ids()) {
    SimulationReport report = simulate_example(id, options);
    EXPECT_EQ(report.done, options.trials) << id;
    EXPECT_EQ(report.matching_bowls, options.trials) << id;
    EXPECT_EQ(report.helper_steps, 0u) << id;
    EXPECT_GT(report.robot_steps, 0u) << id;
  }
}

TEST(Kitchen, AHelperWhoOnlyDoesTheRobotsStepNeverBreaksTheTask) {
  SimulationOptions options;
  options.trials = 20;
  options.helper_choice = HelperChoice::robot;
  for (const Amount& rate : {Amount(1, 3), Amount(1)}) {
    options.helper_rate = rate;
    for (const auto& id : test::example_ids()) {
      SimulationReport report = simulate_example(id, options);
      EXPECT_EQ(report.done, options.trials) << id << " rate " << rate.to_string();
      EXPECT_GT(report.helper_steps, 0u) << id;
      if (rate == Amount(1)) {
        EXPECT_EQ(report.robot_steps, 0u) << id;
      }
    }
  }
}

TEST(Kitchen, AHelperWhoDoesAnythingCanMakeAnOrderedTaskDiverge) {
  SimulationOptions options;
  options.trials = 50;
  options.helper_rate = Amount(1, 2);
  SimulationReport report = simulate_example("sim-1", options);  // one fixed order
  EXPECT_GT(report.diverged, 0u);
  ASSERT_TRUE(report.worst.has_value());
  EXPECT_EQ(report.worst->state.outcome, Outcome::diverged);
  EXPECT_TRUE(report.worst->state.divergence.has_value());
  EXPECT_EQ(report.done + report.diverged + report.stuck + report.unfinished,
            report.trials);
}

TEST(Kitchen, StatisticsAreDeterministicForASeed) {
  SimulationOptions options;
  options.trials = 30;
  options.seed = 11;
  options.helper_rate = Amount(2, 5);
  auto model = test::load_example("sim-7a");
  auto once = simulation_json(*model, simulate_example("sim-7a", options));
  auto again = simulation_json(*model, simulate_example("sim-7a", options));
  EXPECT_EQ(once, again);
  EXPECT_EQ(simulation_text(*model, simulate_example("sim-7a", options)),
            simulation_text(*model, simulate_example("sim-7a", options)));
  // Trial i uses seed + i: a one-trial run from seed 12 is the second trial.
  Trial second = run_trial(model, make_policy("imitate", model), options, 12);
  SimulationOptions one = options;
  one.seed = 12;
  one.trials = 1;
  SimulationReport single = simulate_example("sim-7a", one);
  EXPECT_EQ(single.robot_steps, second.robot_steps);
  EXPECT_EQ(single.helper_steps, second.helper_steps);
}

// A task's name is the task file's: its control characters (a terminal's
// escapes, which could retitle or clear it) are shown as \xNN (issue 35).
TEST(Kitchen, TheReportShowsNoControlCharacterOfTheTaskRaw) {
  auto model = std::make_shared<const Model>(Model::learn(parse_task_yaml(
      "name: \"evil \\e[31mred\\e]0;title\\a\"\n"
      "behaviors:\n  A: {name: A, amounts: [1]}\n  B: {name: B, amounts: [1]}\n"
      "demonstrations:\n  - A(1) B(1)\n  - B(1) A(1)\n",
      "evil.yaml")));
  SimulationOptions options;
  options.trials = 3;
  std::string text =
      simulation_text(*model, simulate(model, make_policy("imitate", model), options));
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  EXPECT_EQ(text.find('\a'), std::string::npos) << text;
  EXPECT_EQ(text.rfind("simulate: evil \\x1B[31mred\\x1B]0;title\\x07\n", 0), 0u) << text;
}

TEST(Kitchen, TheWorstCaseRanksOutcomeThenDeviation) {
  Trial done;
  done.state.outcome = Outcome::done;
  Trial diverged;
  diverged.state.outcome = Outcome::diverged;
  Trial far = done;
  far.deviation = Amount(3);
  EXPECT_TRUE(worse_than(diverged, far));
  EXPECT_TRUE(worse_than(far, done));
  EXPECT_FALSE(worse_than(done, done));
  Trial cut = done;
  cut.unfinished = true;
  EXPECT_TRUE(worse_than(cut, diverged));
}

// The session hears only what sensing tells it, and sensing misses nothing:
// the recorded steps add up to the final bowl, and the counts agree.
RC_GTEST_PROP(KitchenProperty, RecordedStepsAddUpToTheBowl,
              (std::uint64_t seed, unsigned rate_num, unsigned partial_num)) {
  static const std::vector<std::string> ids = test::example_ids();
  const std::string& id = ids[seed % ids.size()];
  auto model = test::load_example(id);
  SimulationOptions options;
  options.helper_rate = Amount(rate_num % 11, 10);
  options.partial_rate = Amount(partial_num % 5, 4);
  options.helper_choice = seed % 2 == 0 ? HelperChoice::any : HelperChoice::robot;
  Trial trial = run_trial(model, make_policy("imitate", model), options, seed);
  Kitchen replay;
  for (const auto& step : trial.state.steps)
    replay.act(Step{step.behavior, step.amount, {}});
  RC_ASSERT(replay.bowl() == trial.bowl);
  RC_ASSERT(trial.robot_steps + trial.helper_steps == trial.state.steps.size());
  RC_ASSERT(!trial.unfinished);
  if (options.helper_choice == HelperChoice::robot)
    RC_ASSERT(trial.state.outcome == Outcome::done);
}

}  // namespace
}  // namespace precon
