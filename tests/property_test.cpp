// The thesis's guarantee, over random demonstrations: the robot never
// produces an execution inconsistent with the demonstrations.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "formats/json/json.hpp"
#include "learn/normalize.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

// Random demonstrations over a few behaviors, with repeats and amounts.
rc::Gen<std::string> demonstrations_text() {
  return test::random_demonstrations(
      {.behaviors = 7, .demonstrations = 7, .length = 10, .amount = 4});
}

bool is_demonstrated(const Model& model, const std::vector<UnitId>& history) {
  for (const auto& demo : model.normalized().demonstrations) {
    if (demo.size() != history.size()) continue;
    bool same = true;
    for (std::size_t i = 0; i < demo.size() && same; ++i)
      same = demo[i].unit == history[i];
    if (same) return true;
  }
  return false;
}

using test::learn;

RC_GTEST_PROP(Guarantee, EveryExecutionIsADemonstrationReadAsUnits, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  auto state = execute(model, make_policy("imitate", model), seed);
  RC_ASSERT(state.outcome == Outcome::done);
  RC_ASSERT(is_demonstrated(*model, state.history));
  RC_ASSERT(state.warnings.empty());
}

RC_GTEST_PROP(Guarantee, EveryStepReachesAnAmountADemonstrationUsedThere, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  auto state = execute(model, make_policy("imitate", model), seed);
  std::vector<Step> executed;
  for (const auto& s : state.steps) executed.push_back(Step{s.behavior, s.amount, {}});
  auto totals = aggregate_repeats(executed);
  for (std::size_t i = 0; i < totals.size(); ++i) {
    bool used = false;
    for (const auto& demo : model->normalized().aggregated) {
      if (demo.size() <= i || demo[i].amount != totals[i].amount) continue;
      bool same_prefix = true;
      for (std::size_t k = 0; k <= i && same_prefix; ++k) {
        same_prefix = demo[k].behavior == totals[k].behavior;
      }
      used = used || same_prefix;
    }
    RC_ASSERT(used);
  }
}

RC_GTEST_PROP(Guarantee, TheLiteralSectionThreeFourProcedureChoosesIdentically, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  auto fast = execute(model, make_policy("imitate", model), seed);
  auto literal = execute(model, std::make_shared<LiteralImitatePolicy>(model), seed);
  RC_ASSERT(fast.history == literal.history);
  RC_ASSERT(fast.outcome == literal.outcome);
  // And at every prefix of the way, the same applicable units and counts.
  ImitatePolicy imitate(model);
  LiteralImitatePolicy scan(model);
  PolicyCursor at_imitate = imitate.start();
  PolicyCursor at_scan = scan.start();
  for (UnitId u : fast.history) {
    auto a = at_imitate.options();
    auto b = at_scan.options();
    RC_ASSERT(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      RC_ASSERT(a[i].unit == b[i].unit);
      RC_ASSERT(a[i].weight == b[i].weight);
    }
    at_imitate.advance(u);
    at_scan.advance(u);
  }
}

RC_GTEST_PROP(Guarantee, SameSeedSameOutput, ()) {
  std::string text = *demonstrations_text();
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  auto a = learn(text);
  auto b = learn(text);
  RC_ASSERT(test::run_sequence(a, seed) == test::run_sequence(b, seed));
}

RC_GTEST_PROP(Guarantee, AHelperDoingPartOfTheRobotsStepKeepsTheExecutionConsistent, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  Session session(model, make_policy("imitate", model), seed);
  while (auto proposal = session.next()) {
    bool helps = *rc::gen::inRange(0, 3) == 0;
    session.record(proposal->step, helps ? Actor::helper : Actor::robot);
  }
  RC_ASSERT(session.outcome() == Outcome::done);
  RC_ASSERT(is_demonstrated(*model, session.state().history));
}

RC_GTEST_PROP(Guarantee, AnyHelperStepEndsDoneOrDivergedNeverInconsistent, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  Session session(model, make_policy("imitate", model), seed);
  const auto& behaviors = model->catalogue().behaviors();
  for (int i = 0; i < 40 && session.outcome() == Outcome::in_progress; ++i) {
    if (*rc::gen::inRange(0, 4) == 0) {
      const auto& spec = behaviors[*rc::gen::inRange<std::size_t>(0, behaviors.size())];
      session.record(Step{spec.id, spec.amounts.front(), {}}, Actor::helper);
    } else if (auto p = session.next()) {
      session.record(p->step, Actor::robot);
    }
  }
  auto outcome = session.outcome();
  RC_ASSERT(outcome != Outcome::stuck);
  if (outcome == Outcome::done)
    RC_ASSERT(is_demonstrated(*model, session.state().history));
  if (outcome == Outcome::diverged) RC_ASSERT(session.state().divergence.has_value());
}

RC_GTEST_PROP(ModelFile, RoundTripGivesTheSameModelAndRuns, ()) {
  auto model = learn(*demonstrations_text());
  auto seed = *rc::gen::arbitrary<std::uint64_t>();
  std::string saved = save_model(*model);
  auto loaded = std::make_shared<const Model>(load_model(saved, "model.json"));
  RC_ASSERT(graph_json(*loaded) == graph_json(*model));
  RC_ASSERT(save_model(*loaded) == saved);
  RC_ASSERT(test::run_sequence(loaded, seed) == test::run_sequence(model, seed));
}

}  // namespace
}  // namespace precon
