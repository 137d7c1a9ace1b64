// Long repeats are linear (issue 20, item 8): a session asks only for the
// first step of a plan (first_part), never for the whole list of a long
// repeat's steps. Same steps as before, checked against decompose().
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>

#include "precon/exec/policy_factory.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/model.hpp"
#include "task/decompose.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

RC_GTEST_PROP(FirstPart, IsTheFirstOfTheDecomposition, ()) {
  auto allowed =
      *rc::gen::nonEmpty(rc::gen::container<std::vector<Amount>>(rc::gen::resize(
          4, rc::gen::apply([](int n, int d) { return Amount(n, d); },
                            rc::gen::inRange(1, 9), rc::gen::inRange(1, 5)))));
  // Targets far beyond the table's window too (the bulk of the plan).
  Amount target(*rc::gen::oneOf(rc::gen::inRange<std::int64_t>(0, 200),
                                rc::gen::inRange<std::int64_t>(10'000, 400'000)),
                *rc::gen::inRange<std::int64_t>(1, 5));
  Decomposition plan = decompose(target, allowed);
  auto first = first_part(target, allowed);
  RC_ASSERT(first.has_value() == !plan.parts.empty());
  if (first) RC_ASSERT(*first == plan.parts.front());
  Amount sum;
  for (const auto& part : plan.parts) sum += part;
  RC_ASSERT(sum == plan.total);
}

TEST(LongRepeat, RunDoesEveryStepOfAFiftyThousandStepRepeat) {
  std::string line = "a";
  for (int i = 0; i < 50'000; ++i) line += " b";
  line += " c\n";
  auto model = test::learn_text(line);
  SessionState state = execute(model, make_policy(Mode::imitate, model), 0, {});
  EXPECT_EQ(state.outcome, Outcome::done);
  ASSERT_EQ(state.steps.size(), 50'002U);
  EXPECT_EQ(format_execution(state.steps, false), format_steps(parse_steps(line, {})));
}

}  // namespace
}  // namespace precon
