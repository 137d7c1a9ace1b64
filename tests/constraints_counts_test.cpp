// The one-pass counting of the constraint model (issue 16) against the
// counting it replaced (tests/constraints_oracle.cpp): instances, counts and
// ranges, choices, pair counts, fixed positions and the demonstrations as
// instances agree on random and generated tasks.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>
#include <vector>

#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "tests/constraints_oracle.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

void assert_counts_agree(const Model& model) {
  const Constraints c = Constraints::learn(model);
  const test::ConstraintCountsOracle o = test::count_constraints_oracle(model);
  RC_ASSERT(c.instances().size() == o.instances.size());
  for (InstanceId i = 0; i < o.instances.size(); ++i) {
    const Instance& a = c.instance(i);
    const Instance& b = o.instances[i];
    RC_ASSERT(a.id == b.id);
    RC_ASSERT(a.unit == b.unit);
    RC_ASSERT(a.occurrence == b.occurrence);
    RC_ASSERT(a.totals == b.totals);
    RC_ASSERT(a.lowest == b.lowest);
    RC_ASSERT(a.highest == b.highest);
    RC_ASSERT(a.demonstrations == b.demonstrations);
    RC_ASSERT(a.required == b.required);
    RC_ASSERT(a.planned == b.planned);
    RC_ASSERT(a.choice == b.choice);
  }
  for (UnitId u = 0; u < model.units().size(); ++u) {
    RC_ASSERT(c.count(u) == o.counts[u]);
    RC_ASSERT(c.min_count(u) == o.min_counts[u]);
    RC_ASSERT(c.max_count(u) == o.max_counts[u]);
  }
  RC_ASSERT(c.choices().size() == o.choices.size());
  for (std::size_t k = 0; k < o.choices.size(); ++k) {
    RC_ASSERT(c.choices()[k].options == o.choices[k].options);
    RC_ASSERT(c.choices()[k].demonstrations == o.choices[k].demonstrations);
    RC_ASSERT(c.choices()[k].required == o.choices[k].required);
  }
  for (InstanceId x = 0; x < o.instances.size(); ++x) {
    for (InstanceId y = 0; y < o.instances.size(); ++y) {
      const Precedence& p = c.pair(x, y);
      RC_ASSERT(p.holds == o.pairs[x][y].holds);
      RC_ASSERT(p.together == o.pairs[x][y].together);
      RC_ASSERT(p.adjacent == o.pairs[x][y].adjacent);
    }
  }
  RC_ASSERT(c.fixed_positions().size() == o.fixed.size());
  for (std::size_t k = 0; k < o.fixed.size(); ++k) {
    RC_ASSERT(c.fixed_positions()[k].instance == o.fixed[k].instance);
    RC_ASSERT(c.fixed_positions()[k].position == o.fixed[k].position);
  }
  RC_ASSERT(c.demonstrations().size() == o.demonstrations.size());
  for (std::size_t d = 0; d < o.demonstrations.size(); ++d) {
    auto demo = c.demonstrations()[d];
    RC_ASSERT(std::vector<InstanceId>(demo.begin(), demo.end()) == o.demonstrations[d]);
  }
}

RC_GTEST_PROP(ConstraintCounts, OnePassEqualsTheOracleOnRandomText, ()) {
  assert_counts_agree(test::learn_model(*test::random_demonstrations()));
}

RC_GTEST_PROP(ConstraintCounts, OnePassEqualsTheOracleOnGeneratedTasks, ()) {
  GenerateOptions options = *test::random_generate_options(9, 12);
  assert_counts_agree(test::learn_model(generated_text(TaskGenerator(options))));
}

TEST(ConstraintCounts, CountsAWorkedExample) {
  Model model = test::learn_model("a b c\na c b\na b c b\n");
  Constraints c = Constraints::learn(model);
  std::vector<std::string> ids;
  for (const auto& i : c.instances()) ids.push_back(i.id);
  ASSERT_EQ(ids, (std::vector<std::string>{"a", "b#1", "b#2", "c"}));
  UnitId b = c.instance(1).unit;
  EXPECT_EQ(c.count(b), 1u);
  EXPECT_EQ(c.min_count(b), 1u);
  EXPECT_EQ(c.max_count(b), 2u);
  EXPECT_TRUE(c.instance(1).required);
  EXPECT_FALSE(c.instance(2).required);
  EXPECT_EQ(c.instance(2).demonstrations, 1u);
  EXPECT_EQ(c.pair(0, 1).holds, 3u);
  EXPECT_EQ(c.pair(0, 1).together, 3u);
  EXPECT_EQ(c.pair(0, 1).adjacent, 2u);
  EXPECT_EQ(c.pair(1, 3).holds, 2u);
  EXPECT_EQ(c.pair(1, 3).together, 3u);
  EXPECT_EQ(c.pair(3, 1).holds, 1u);
  EXPECT_EQ(c.pair(3, 2).adjacent, 1u);
  ASSERT_EQ(c.fixed_positions().size(), 1u);
  EXPECT_EQ(c.fixed_positions()[0].instance, 0u);
  EXPECT_EQ(c.fixed_positions()[0].position, 1u);
  auto third = c.demonstrations()[2];
  EXPECT_EQ(std::vector<InstanceId>(third.begin(), third.end()),
            (std::vector<InstanceId>{0, 1, 3, 2}));
}

}  // namespace
}  // namespace precon
