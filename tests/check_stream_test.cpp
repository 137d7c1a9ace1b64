// A Checker checks sequence after sequence (precon check --file): each
// report is the one checking that sequence alone gives, and the one the
// check before it streamed gave (tests/check_oracle.cpp); an imitate
// check counts the demonstrations it follows and names the first few.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/io/check_output.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/task/task_io.hpp"
#include "precon/tools/generate.hpp"
#include "tests/check_oracle.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

rc::Gen<std::string> demonstrations() {
  // Small random logs (anything goes), and generated ones with chains,
  // optional steps and repeats, large enough that a prefix is shared by
  // many demonstrations.
  return rc::gen::oneOf(
      test::random_demonstrations({.behaviors = 5, .demonstrations = 10, .length = 7}),
      rc::gen::exec([] {
        return generated_text(TaskGenerator(*test::random_generate_options(8, 200)));
      }));
}

std::shared_ptr<const Model> learn(const std::string& text) {
  return std::make_shared<const Model>(Model::learn(parse_task_text(text, "log.txt")));
}

// Sequences to check: demonstrations, their prefixes, and both with steps
// swapped, dropped, repeated or never demonstrated.
std::vector<std::vector<Step>> sequences_for(const Model& model) {
  const auto& demos = model.task().demonstrations;
  auto count = *rc::gen::inRange<std::size_t>(1, 12);
  std::vector<std::vector<Step>> out;
  for (std::size_t i = 0; i < count; ++i) {
    std::vector<Step> steps =
        demos[*rc::gen::inRange<std::size_t>(0, demos.size())].steps;
    switch (*rc::gen::inRange(0, 6)) {
      case 0:
        break;
      case 1:
        steps.resize(*rc::gen::inRange<std::size_t>(0, steps.size() + 1));
        break;
      case 2:
        if (steps.size() >= 2) {
          auto a = *rc::gen::inRange<std::size_t>(0, steps.size());
          auto b = *rc::gen::inRange<std::size_t>(0, steps.size());
          std::swap(steps[a], steps[b]);
        }
        break;
      case 3:
        if (!steps.empty())
          steps.erase(steps.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                          0, static_cast<std::ptrdiff_t>(steps.size())));
        break;
      case 4:
        if (!steps.empty())
          steps.push_back(steps[*rc::gen::inRange<std::size_t>(0, steps.size())]);
        break;
      default:
        steps.insert(
            steps.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                0, static_cast<std::ptrdiff_t>(steps.size()) + 1),
            Step{"zz", Amount(1), {}});
        break;
    }
    out.push_back(std::move(steps));
  }
  return out;
}

void assert_same(const CheckReport& a, const CheckReport& b) {
  RC_ASSERT(check_json(a).dump() == check_json(b).dump());
  RC_ASSERT(check_text(a) == check_text(b));
}

// One Checker for all the sequences, one per sequence, and the check before
// it streamed: the same reports, in both modes, at the default confidence
// and with every candidate order required.
RC_GTEST_PROP(CheckStream, ACheckerChecksEachSequenceAsAloneAndAsBefore, ()) {
  auto model = learn(*demonstrations());
  std::vector<std::vector<Step>> sequences = sequences_for(*model);
  for (const ConstraintOptions& options : {ConstraintOptions{}, test::always_before()}) {
    Constraints c = Constraints::learn(*model, options);
    for (Mode mode : {Mode::imitate, Mode::generalize}) {
      Checker checker(model, c, mode);
      for (const auto& steps : sequences) {
        CheckReport streamed = checker.check(steps);
        assert_same(streamed, check(model, c, steps, mode));
        assert_same(streamed, test::oracle_check(model, c, steps, mode));
      }
    }
  }
}

// Brute force over the normalized demonstrations: a sequence built from a
// demonstration's first units (then perhaps one unit more) follows exactly
// the demonstrations that begin with the units it followed; the report
// counts them and names the first ones, ascending, 1-based.
RC_GTEST_PROP(CheckStream, ImitateCountsTheDemonstrationsItFollowsAndNamesTheFirst, ()) {
  auto model = learn(*demonstrations());
  const UnitLog& log = model->unit_log();
  auto units_of = [&](std::size_t d) {
    std::vector<UnitId> out;
    for (std::uint32_t s : log.demonstration(d)) out.push_back(log.unit_of(s));
    return out;
  };
  auto begin_with = [&](const std::vector<UnitId>& history) {
    std::vector<std::size_t> out;
    for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
      std::vector<UnitId> units = units_of(d);
      if (units.size() >= history.size() &&
          std::equal(history.begin(), history.end(), units.begin()))
        out.push_back(d + 1);
    }
    return out;
  };
  std::vector<UnitId> demo =
      units_of(*rc::gen::inRange<std::size_t>(0, log.demonstration_count()));
  std::vector<UnitId> history(
      demo.begin(), demo.begin() + *rc::gen::inRange<std::ptrdiff_t>(
                                       0, static_cast<std::ptrdiff_t>(demo.size()) + 1));
  std::vector<Step> steps;
  auto add = [&](UnitId u) {
    for (const auto& member : model->unit(u).members)
      steps.push_back(Step{member, Amount(1), {}});
  };
  for (UnitId u : history) {
    // Two units in a row never end and start with one behavior (repeats
    // are aggregated first); if they did, the check would read a repeat.
    // (Computed first: RC_PRE's expression capture does not short-circuit.)
    bool apart = steps.empty() || steps.back().behavior != model->unit(u).members.front();
    RC_PRE(apart);
    add(u);
  }
  std::size_t followed = steps.size();
  if (*rc::gen::arbitrary<bool>()) {
    // One unit more, unless it would be read as a repeat of the last step.
    auto extra = *rc::gen::inRange<UnitId>(0, model->units().size());
    if (steps.empty() || steps.back().behavior != model->unit(extra).members.front()) {
      add(extra);
      history.push_back(extra);
      if (!begin_with(history).empty()) {
        followed = steps.size();
      } else {
        history.pop_back();
      }
    }
  }
  std::vector<std::size_t> expected = begin_with(history);
  CheckReport r = check_imitate(model, steps);
  RC_ASSERT(r.followed == followed);
  RC_ASSERT(r.demonstrations == expected.size());
  expected.resize(std::min(expected.size(), kFirstDemonstrations));
  RC_ASSERT(r.first_demonstrations == expected);
  nlohmann::json j = check_json(r)["demonstrations"];
  RC_ASSERT(j["count"] == r.demonstrations);
  RC_ASSERT(j["first"] == nlohmann::json(expected));
}

// sim-3 has 3 demonstrations: up to 5 the text names them as before; past
// that it counts the rest.
TEST(CheckStream, ImitateTextNamesTheFirstFewAndCountsTheRest) {
  auto model = test::load_example("sim-3");
  CheckReport r = check_imitate(model, {});
  EXPECT_EQ(r.demonstrations, 3u);
  EXPECT_EQ(r.first_demonstrations, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_NE(check_text(r).find("follows demonstrations 1, 2, 3 for 0 steps"),
            std::string::npos)
      << check_text(r);
  std::string text;
  for (int d = 0; d < 8; ++d) text += "a b c\n";
  text += "b a c\n";
  auto many = learn(text);
  CheckReport a = check_imitate(many, parse_steps("a"));
  EXPECT_EQ(a.demonstrations, 8u);
  EXPECT_EQ(a.first_demonstrations, (std::vector<std::size_t>{1, 2, 3, 4, 5}));
  EXPECT_NE(
      check_text(a).find("follows demonstrations 1, 2, 3, 4, 5 and 3 more for 1 steps"),
      std::string::npos)
      << check_text(a);
  EXPECT_EQ(check_json(a)["demonstrations"],
            (nlohmann::json{{"count", 8}, {"first", {1, 2, 3, 4, 5}}}));
  CheckReport b = check_imitate(many, parse_steps("b"));
  EXPECT_EQ(b.demonstrations, 1u);
  EXPECT_EQ(b.first_demonstrations, (std::vector<std::size_t>{9}));
}

}  // namespace
}  // namespace precon
