// The simulated kitchen: sensing by comparing bowls, the helper model, and the
// statistics of `precon simulate`.
#include "tools/kitchen.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"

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

// The old path, kept as the oracle: every demonstration's bowl from the
// task's steps, and the first nearest by scanning them all.
std::vector<Bowl> bowls_by_steps(const Model& model) {
  std::vector<Bowl> bowls;
  for (const auto& demonstration : model.build_task().demonstrations) {
    Kitchen kitchen;
    for (const auto& step : demonstration.steps) kitchen.act(step);
    bowls.push_back(kitchen.bowl());
  }
  return bowls;
}

DemonstratedBowls::Nearest nearest_by_scan(const Model& model,
                                           const std::vector<Bowl>& bowls,
                                           const Bowl& bowl) {
  DemonstratedBowls::Nearest best;
  for (std::size_t i = 0; i < bowls.size(); ++i) {
    Amount deviation = bowl_deviation(model, bowl, bowls[i]);
    if (i == 0 || deviation < best.deviation) best = {i, deviation};
  }
  return best;
}

std::shared_ptr<const Model> generated_model(std::uint64_t seed, std::size_t behaviors,
                                             std::size_t demonstrations) {
  GenerateOptions options;
  options.seed = seed;
  options.behaviors = behaviors;
  options.demonstrations = demonstrations;
  options.optional_percent = 40;
  options.repeat_percent = 40;
  TaskGenerator generator(options);
  std::string text;
  for (std::size_t d = 0; d < demonstrations; ++d) {
    generator.append_demonstration(d, text);
    text += "\n";
  }
  return test::learn(text);
}

TEST(Kitchen, ADemonstrationsBowlFromTheLogIsTheSumOfItsSteps) {
  for (const auto& id : test::example_ids()) {
    auto model = test::load_example(id);
    EXPECT_EQ(demonstrated_bowls(*model), bowls_by_steps(*model)) << id;
  }
}

// A bowl near a demonstrated one: some behaviors changed by an amount the
// model allows, or (odd) by a third, which no generated amount divides.
Bowl perturbed(const Model& model, Bowl bowl, std::uint64_t seed) {
  Draws draws(seed);
  const auto& behaviors = model.catalogue().behaviors();
  for (std::size_t changes = draws.below(4); changes > 0; --changes) {
    const std::string& id = behaviors[draws.below(behaviors.size())].id;
    const auto& allowed = model.allowed_amounts(id);
    Amount by =
        draws.chance(Amount(1, 5)) ? Amount(1, 3) : allowed[draws.below(allowed.size())];
    Amount& have = bowl[id];
    have = draws.chance(Amount(1, 2)) || have < by ? have + by : have - by;
  }
  if (draws.chance(Amount(1, 10))) bowl["never-demonstrated"] = Amount(2);
  return bowl;
}

// The distinct bowls, the exact match, the cut-off sums and the integer
// table give what scanning every demonstration gives: the first nearest
// and its deviation.
RC_GTEST_PROP(KitchenProperty, NearestBowlIsTheFirstNearestOfAllDemonstrations,
              (std::uint64_t seed)) {
  auto model = generated_model(seed, 3 + seed % 10, 1 + seed % 60);
  const std::vector<Bowl> bowls = bowls_by_steps(*model);
  const DemonstratedBowls distinct(*model);
  RC_ASSERT(distinct.size() == bowls.size());
  for (std::uint64_t probe = 0; probe < 20; ++probe) {
    const Bowl& from = bowls[Draws(seed + probe).below(bowls.size())];
    Bowl bowl = probe == 0 ? from : perturbed(*model, from, seed * 31 + probe);
    auto expected = nearest_by_scan(*model, bowls, bowl);
    auto found = distinct.nearest(bowl);
    RC_ASSERT(found.demonstration == expected.demonstration);
    RC_ASSERT(found.deviation == expected.deviation);
  }
  RC_ASSERT(distinct.bowl(bowls.size() - 1) == bowls.back());
}

// One Simulation serves every trial: each is the trial a fresh run_trial
// gives, with the recipe and the nearest bowl of the old per-trial scan.
TEST(Kitchen, TrialsOfOneSimulationAreTheTrialsOfTheOldPath) {
  SimulationOptions options;
  options.helper_rate = Amount(2, 5);
  for (const auto& id : test::example_ids()) {
    auto model = test::load_example(id);
    auto policy = make_policy("imitate", model);
    const Simulation simulation(model, policy);
    const std::vector<Bowl> bowls = bowls_by_steps(*model);
    for (std::uint64_t seed = 0; seed < 12; ++seed) {
      Trial trial = simulation.run_trial(options, seed);
      Trial fresh = run_trial(model, policy, options, seed);
      EXPECT_EQ(trial.state.steps.size(), fresh.state.steps.size()) << id;
      EXPECT_EQ(trial.bowl, fresh.bowl) << id << " seed " << seed;
      EXPECT_EQ(trial.recipe, Draws(seed).below(bowls.size())) << id;
      auto expected = nearest_by_scan(*model, bowls, trial.bowl);
      EXPECT_EQ(trial.nearest, expected.demonstration) << id << " seed " << seed;
      EXPECT_EQ(trial.deviation, expected.deviation) << id << " seed " << seed;
    }
  }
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
