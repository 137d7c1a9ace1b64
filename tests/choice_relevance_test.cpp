// Issue 34, items 1 and 7: relevance judges an exclusive choice's options
// together, and what the model says of a habit agrees with its other
// constraints (a fixed first position implies the order) and says why a
// habit kept every time is still weak. The tasks are tests/data/sandwich.yaml
// (Ham in 4 of 6 demonstrations, Tuna in the other 2) and tests/data/tea.yaml.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "learn/order_evidence.hpp"
#include "learn/shard.hpp"
#include "precon/exec/check.hpp"
#include "present/check_output.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/event_log.hpp"
#include "tests/test_support.hpp"

namespace precon::choice_relevance_test {
namespace {

Task data_task(const std::string& name) {
  return load_task(test::source_dir() + "/tests/data/" + name);
}

std::shared_ptr<const Model> learned(const std::string& name) {
  return std::make_shared<const Model>(Model::learn(data_task(name)));
}

std::vector<std::string> removed_ids(const Model& model) {
  std::vector<std::string> out;
  for (const auto& r : model.removed()) out.push_back(r.behavior);
  return out;
}

std::optional<InstanceId> instance_named(const Constraints& c, const std::string& id) {
  for (InstanceId i = 0; i < c.instances().size(); ++i) {
    if (c.instance(i).id == id) return i;
  }
  return std::nullopt;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Item 1: Tuna (2 of 6) is the other option of the filling; the choice is
// made in 6 of 6, so both options are relevant. Salt (1 of 6, no choice)
// is still dropped.
TEST(ChoiceRelevance, TheRareOptionOfAChoiceIsKept) {
  auto model = learned("sandwich.yaml");
  EXPECT_EQ(removed_ids(*model), std::vector<std::string>{"Sa"});
  ASSERT_TRUE(model->locate("Tu").has_value());
  const Constraints c = Constraints::learn(*model);
  ASSERT_EQ(c.choices().size(), 1u);
  EXPECT_EQ(c.describe(c.choices()[0]), "Ha or Tu");
  EXPECT_TRUE(c.choices()[0].required);
}

// The helper's choice of the other option satisfies the choice: no ham on
// a tuna sandwich.
TEST(ChoiceRelevance, AHelpersOtherOptionSatisfiesTheChoice) {
  auto model = learned("sandwich.yaml");
  for (const char* helper : {"1: Tu", "2: Tu"}) {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      const std::string run = test::run_sequence(model, seed, {helper});
      EXPECT_TRUE(contains(run, "Tu(1)")) << run;
      EXPECT_FALSE(contains(run, "Ha")) << helper << ", seed " << seed << ": " << run;
    }
  }
  LearnedTask task(model);
  auto policy = task.policy(Mode::generalize);
  const SessionState state =
      execute(model, policy, 0, {parse_helper_event("1: Tu")});
  const std::string run = format_execution(state.steps, false);
  EXPECT_FALSE(contains(run, "Ha")) << run;
}

// A sandwich without any filling makes no choice: it is not what was shown.
TEST(ChoiceRelevance, MakingNoChoiceIsNotDone) {
  auto model = learned("sandwich.yaml");
  const Constraints c = Constraints::learn(*model);
  const auto steps = parse_steps("Br Ch Le To Br Cu");
  const CheckReport none = check_generalize(*model, c, steps);
  EXPECT_FALSE(none.consistent && none.complete) << check_text(none);
  EXPECT_FALSE(check_imitate(model, steps).consistent);
  const CheckReport tuna = check_generalize(*model, c, parse_steps("Br Tu Ch Le To Br Cu"));
  EXPECT_TRUE(tuna.consistent && tuna.complete) << check_text(tuna);
}

// The choice is judged by the demonstrations that make it: two options in
// 1 of 6 each are 2 of 6, below the threshold, and both are dropped.
TEST(ChoiceRelevance, AChoiceMadeTooRarelyIsDropped) {
  Task task = parse_task_yaml(R"(threshold: 0.5
demonstrations:
  - a x b
  - a y b
  - a b
  - a b
  - a b
  - a b
)",
                              "rare.yaml");
  EXPECT_EQ(removed_ids(Model::learn(task)), (std::vector<std::string>{"x", "y"}));
}

// Steps of its own at the end of every other demonstration, a different one
// each time, are noise, not a choice made in 4 of 8: no option recurs.
TEST(ChoiceRelevance, OneOffStepsAtOnePlaceAreNoChoice) {
  Task task = parse_task_yaml(R"(threshold: 0.5
demonstrations:
  - a b
  - a b x1
  - a b
  - a b x3
  - a b
  - a b x5
  - a b
  - a b x7
)",
                              "noise.yaml");
  EXPECT_EQ(removed_ids(Model::learn(task)),
            (std::vector<std::string>{"x1", "x3", "x5", "x7"}));
}

// Only options that fill the same place make a choice: x and y never
// together but with different neighbours are judged each on its own.
TEST(ChoiceRelevance, OptionsInDifferentPlacesAreNoChoice) {
  Task task = parse_task_yaml(R"(threshold: 0.5
demonstrations:
  - a x b c
  - a x b c
  - a b y c
  - a b y c
  - a b c
)",
                              "places.yaml");
  EXPECT_EQ(removed_ids(Model::learn(task)), (std::vector<std::string>{"x", "y"}));
}

// Sharded learning decides the same from the shards' evidence, however the
// demonstrations are split (a shard whose every demonstration has Tu too).
TEST(ChoiceRelevance, ShardsDecideAsLearningAtOnce) {
  const Task task = data_task("sandwich.yaml");
  const std::string at_once = save_model(Model::learn(task));
  for (const std::vector<std::size_t>& cuts :
       std::vector<std::vector<std::size_t>>{{0, 2, 6}, {0, 3, 6}, {0, 2, 4, 6},
                                              {0, 1, 2, 3, 4, 5, 6}}) {
    std::vector<LoggedTask> shards;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      Task part = task;
      part.demonstrations.assign(
          task.demonstrations.begin() + static_cast<std::ptrdiff_t>(cuts[i]),
          task.demonstrations.begin() + static_cast<std::ptrdiff_t>(cuts[i + 1]));
      shards.push_back(LoggedTask{header_of(part), event_log_of(part)});
    }
    EXPECT_EQ(save_model(learn_sharded(shards)), at_once) << cuts.size() - 1 << " shards";
  }
}

// Random tasks full of choices (a skeleton with rare options between its
// steps) learn the same model sharded, split anywhere.
TEST(ChoiceRelevance, RandomChoicesShardAsLearningAtOnce) {
  std::mt19937 random(34);
  const std::vector<std::string> skeleton{"a", "b", "c"};
  const std::vector<std::string> options{"x", "y", "z", "w"};
  std::size_t kept_by_choice = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::string text = "threshold: 0.5\ndemonstrations:\n";
    const std::size_t demos = 2 + random() % 7;
    for (std::size_t d = 0; d < demos; ++d) {
      text += "  -";
      for (const auto& step : skeleton) {
        text += " " + step;
        if (random() % 2 == 0) text += " " + options[random() % options.size()];
      }
      text += "\n";
    }
    const Task task = parse_task_yaml(text, "random.yaml");
    const Model at_once = Model::learn(task);
    for (const auto& r : at_once.removed()) {
      if (Amount(static_cast<std::int64_t>(r.demonstrations),
                 static_cast<std::int64_t>(r.of)) >= task.threshold)
        ADD_FAILURE() << "removed though common: " << r.behavior;
    }
    for (const auto& id : options) {
      std::size_t containing = 0;
      for (const auto& demo : task.demonstrations) {
        containing += std::any_of(demo.steps.begin(), demo.steps.end(),
                                  [&](const Step& st) { return st.behavior == id; });
      }
      if (containing > 0 && 2 * containing < demos && !at_once.removal(id))
        ++kept_by_choice;
    }
    const std::size_t cut = 1 + random() % (demos - 1);
    std::vector<LoggedTask> shards;
    for (auto [begin, end] : {std::pair<std::size_t, std::size_t>{0, cut}, {cut, demos}}) {
      Task part = task;
      part.demonstrations.assign(
          task.demonstrations.begin() + static_cast<std::ptrdiff_t>(begin),
          task.demonstrations.begin() + static_cast<std::ptrdiff_t>(end));
      shards.push_back(LoggedTask{header_of(part), event_log_of(part)});
    }
    ASSERT_EQ(save_model(learn_sharded(shards)), save_model(at_once)) << text;
  }
  // The tasks exercised the rule.
  EXPECT_GT(kept_by_choice, 10u);
}

// Item 7: Br#1 starts every demonstration and is fixed 1st, so it comes
// before everything: those orders are as strong as the fixed position,
// required, and never advice to demonstrate otherwise.
TEST(HabitAdvice, AFixedFirstPositionImpliesTheOrders) {
  auto model = learned("sandwich.yaml");
  const Constraints c = Constraints::learn(*model);
  const auto br = instance_named(c, "Br#1");
  const auto ha = instance_named(c, "Ha");
  ASSERT_TRUE(br && ha);
  ASSERT_EQ(c.fixed_position(*br), 1u);
  EXPECT_TRUE(c.precedes(*br, *ha));
  EXPECT_TRUE(c.pair(*br, *ha).by_position);
  EXPECT_GE(c.pair(*br, *ha).strength, c.fixed_strength());
  for (const auto& p : c.habitual()) EXPECT_NE(p.before, *br) << c.describe(p);
  const std::string text = explain_text(*model, c);
  const std::string least_sure = text.substr(text.find("least sure:"));
  EXPECT_FALSE(contains(least_sure.substr(0, least_sure.find("or ask")), "Br#1"))
      << text;
  EXPECT_TRUE(contains(text, "Br#1 always before Ha (4 of 4), immediately before in 2: "
                             "likely required (0.87, Br#1 always 1st)"))
      << text;
}

// A habit kept by all 5 demonstrations says why that is still weak: the
// other orders make it likely by chance, and how many more would settle it.
TEST(HabitAdvice, AHabitKeptEveryTimeSaysWhyItIsWeak) {
  auto model = learned("tea.yaml");
  const Constraints c = Constraints::learn(*model);
  const auto bo = instance_named(c, "Bo");
  const auto pwr = instance_named(c, "P+W+R");
  ASSERT_TRUE(bo && pwr);
  const Precedence& p = c.pair(*bo, *pwr);
  ASSERT_FALSE(c.precedes(*bo, *pwr));
  ASSERT_TRUE(p.chance.has_value());
  EXPECT_NEAR(*p.chance, 2.0 / 3, 1e-9);
  // One more demonstration keeping it would reach the confidence; none fewer.
  ASSERT_EQ(c.more_to_require(p), 1u);
  EXPECT_GE(detail::order_strength(6, 0, *p.chance, Amount(1)),
            c.confidence().to_double());
  const CheckReport r = check_generalize(*model, c, parse_steps("T P W(2) W(1) R Bo M Su"));
  std::string note;
  for (const auto& n : r.notes) {
    if (contains(n, "Bo before P+W+R")) note = n;
  }
  EXPECT_EQ(note,
            "step 2: breaks Bo before P+W+R, a habit, not a mistake: kept in 5 of 5, but "
            "the other orders alone put Bo first 67% of the time, so 5 are too few to "
            "call it required (strength 0.75 < 0.76; 1 more keeping it would be enough)");
}

// An implied habit names the orders it follows from, whose strength it has.
TEST(HabitAdvice, AnImpliedHabitNamesWhatImpliesIt) {
  auto model = learned("tea.yaml");
  const Constraints c = Constraints::learn(*model);
  const auto bo = instance_named(c, "Bo");
  const auto m = instance_named(c, "M");
  ASSERT_TRUE(bo && m);
  const Precedence& p = c.pair(*bo, *m);
  EXPECT_FALSE(p.chance.has_value());
  EXPECT_EQ(c.why_habit(p),
            "kept in 3 of 3, but it follows from Bo before P+W+R and P+W+R before M, "
            "and is no surer than the weaker of them (strength 0.65 < 0.76)");
}

}  // namespace
}  // namespace precon::choice_relevance_test
