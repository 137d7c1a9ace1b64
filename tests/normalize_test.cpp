#include "learn/normalize.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <random>
#include <set>

#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"
#include "tests/test_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

std::vector<std::string> unit_ids(const Normalized& n) {
  std::vector<std::string> ids;
  for (const auto& u : n.units) ids.push_back(u.id);
  return ids;
}

TEST(Repeats, ConsecutiveStepsOfOneBehaviorBecomeTheirTotal) {
  auto steps = aggregate_repeats(parse_steps("St(1) St(2) St(1) St(1) F(1) St(3)"));
  EXPECT_EQ(format_steps(steps), "St(5) F(1) St(3)");
}

TEST(Relevance, BelowTheThresholdIsRemovedExactlyHalfIsKept) {
  Task third = parse_task_text("a N b\na b\nb a\n", "t.txt");
  auto removed = irrelevant_behaviors(third);
  ASSERT_EQ(removed.size(), 1u);
  EXPECT_EQ(removed[0].behavior, "N");
  EXPECT_EQ(removed[0].demonstrations, 1u);
  EXPECT_EQ(removed[0].of, 3u);

  Task half = parse_task_text("a N b\nb a\n", "t.txt");
  EXPECT_TRUE(irrelevant_behaviors(half).empty());

  Task two_thirds = parse_task_text("a N b\nN a b\na b\n", "t.txt");
  EXPECT_TRUE(irrelevant_behaviors(two_thirds).empty());
}

TEST(Relevance, RemovalMakesNeighboursConsecutiveAndTheyAreAggregatedAgain) {
  Normalized n = normalize(parse_task_text("St(1) N St(2) F\nF St(3)\nSt F\n", "t.txt"));
  ASSERT_EQ(n.removed.size(), 1u);
  EXPECT_EQ(format_steps(n.aggregated[0]), "St(3) F(1)");
}

TEST(GeneralizedBehaviors, FigureThreeFiveMergesAAndB) {
  Normalized n = normalize(parse_task_text("a b c d e\nc a b e d\ne c d a b\n", "t.txt"));
  EXPECT_EQ(unit_ids(n), (std::vector<std::string>{"a+b", "c", "d", "e"}));
  ASSERT_EQ(n.demonstrations[1].size(), 4u);
  EXPECT_EQ(n.demonstrations[1][1].amounts.size(), 2u);
}

TEST(GeneralizedBehaviors, ChainsAreMergedToTheirFullLength) {
  auto model = test::load_example("sim-4");
  std::vector<std::string> ids;
  for (const auto& u : model->units()) ids.push_back(u.id);
  EXPECT_NE(std::find(ids.begin(), ids.end(), "F+Sa+BSo+BSu"), ids.end());
  EXPECT_NE(std::find(ids.begin(), ids.end(), "B+E+V"), ids.end());
  EXPECT_EQ(ids.size(), 4u);
}

TEST(GeneralizedBehaviors, NeedBothHalvesOfTheRule) {
  // Every b is preceded by a, but one a is not followed by b: merging would
  // give the second demonstration a b it never had.
  Normalized n = normalize(parse_task_text("a b c\nc a\n", "t.txt"));
  EXPECT_EQ(unit_ids(n), (std::vector<std::string>{"a", "b", "c"}));
  // Every a is followed by b, but one b is not preceded by a.
  Normalized m = normalize(parse_task_text("a b c\nb c a b\n", "t.txt"));
  for (const auto& u : m.units) EXPECT_NE(u.id, "a+b");
}

TEST(GeneralizedBehaviors, AmountsOfEachMemberAreKept) {
  Normalized n = normalize(parse_task_text("a(2) b(3) c\nc a(1) b(1)\n", "t.txt"));
  ASSERT_EQ(n.units[0].id, "a+b");
  EXPECT_EQ(n.demonstrations[0][0].amounts, (std::vector<Amount>{Amount(2), Amount(3)}));
}

TEST(Normalize, RepeatsAreReportedWithTheirParts) {
  Normalized n =
      normalize(parse_task_text("F(1) F(1) F(0.5) S\nS F(2) F(0.5)\n", "t.txt"));
  ASSERT_EQ(n.repeats.size(), 2u);
  EXPECT_EQ(n.repeats[0].total, Amount(5, 2));
  EXPECT_EQ(n.repeats[0].parts.size(), 3u);
  EXPECT_EQ(n.repeats[1].demonstration, 1u);
}

// Chapter 3's normalization written plainly over Steps, as the thesis states
// it: the oracle for normalize_log's passes over symbols.
struct PlainNormalized {
  std::vector<std::string> units;  // ids, in catalogue order of their first member
  std::vector<std::size_t> unit_demonstrations;
  std::vector<std::vector<std::pair<std::string, std::vector<Amount>>>> demonstrations;
};

// The exclusive choices among behaviors, written plainly: behaviors some
// demonstration lacks, in one run wherever done, never together, with the
// same runs right before and after them ("" the start or end) in some
// demonstration of each; grouped greedily in catalogue order; a group of
// one-offs (each in one demonstration) is no choice.
std::vector<std::vector<std::string>> plain_choices(
    const Task& task, const std::map<std::string, std::size_t>& containing) {
  const std::size_t total = task.demonstrations.size();
  std::map<std::string, std::set<std::pair<std::string, std::string>>> places;
  std::set<std::string> repeated;
  std::set<std::pair<std::string, std::string>> together;
  for (const auto& demo : task.demonstrations) {
    std::vector<std::string> runs;
    for (const auto& step : demo.steps) {
      if (runs.empty() || runs.back() != step.behavior) runs.push_back(step.behavior);
    }
    std::map<std::string, int> times;
    for (std::size_t j = 0; j < runs.size(); ++j) {
      places[runs[j]].insert({j > 0 ? runs[j - 1] : "", j + 1 < runs.size() ? runs[j + 1] : ""});
      if (++times[runs[j]] > 1) repeated.insert(runs[j]);
    }
    for (auto a = times.begin(); a != times.end(); ++a) {
      for (auto b = times.begin(); b != times.end(); ++b) together.insert({a->first, b->first});
    }
  }
  auto candidate = [&](const std::string& b) {
    auto it = containing.find(b);
    return it != containing.end() && it->second > 0 && it->second < total &&
           repeated.count(b) == 0;
  };
  auto exclusive = [&](const std::string& a, const std::string& b) {
    if (together.count({a, b}) != 0) return false;
    for (const auto& place : places[a]) {
      if (places[b].count(place) != 0) return true;
    }
    return false;
  };
  std::vector<std::vector<std::string>> out;
  std::set<std::string> grouped;
  const auto& behaviors = task.catalogue.behaviors();
  for (std::size_t i = 0; i < behaviors.size(); ++i) {
    const std::string& b = behaviors[i].id;
    if (!candidate(b) || grouped.count(b) != 0) continue;
    std::vector<std::string> options{b};
    for (std::size_t k = i + 1; k < behaviors.size(); ++k) {
      const std::string& c = behaviors[k].id;
      if (!candidate(c) || grouped.count(c) != 0) continue;
      bool all = true;
      for (const auto& o : options) all = all && exclusive(o, c);
      if (all) options.push_back(c);
    }
    if (options.size() < 2) continue;
    grouped.insert(options.begin(), options.end());
    bool recurs = false;
    for (const auto& o : options) recurs = recurs || containing.at(o) >= 2;
    if (recurs) out.push_back(options);
  }
  return out;
}

PlainNormalized plain_normalize(const Task& task) {
  const std::size_t total = task.demonstrations.size();
  // Relevance: in fewer than the threshold's share of the demonstrations.
  std::map<std::string, std::size_t> containing;
  for (const auto& demo : task.demonstrations) {
    std::set<std::string> in;
    for (const auto& step : demo.steps) in.insert(step.behavior);
    for (const auto& b : in) ++containing[b];
  }
  // An option of an exclusive choice is judged by the demonstrations that
  // make the choice (docs/constraints.md, "Relevance and choices").
  std::map<std::string, std::size_t> judged = containing;
  for (const auto& options : plain_choices(task, containing)) {
    std::size_t made = 0;
    for (const auto& o : options) made += containing[o];
    for (const auto& o : options) judged[o] = made;
  }
  auto kept = [&](const std::string& b) {
    return !(Amount(static_cast<std::int64_t>(judged[b]),
                    static_cast<std::int64_t>(total)) < task.threshold);
  };
  // Repeats: consecutive kept steps of one behavior become their total.
  std::vector<std::vector<Step>> aggregated;
  for (const auto& demo : task.demonstrations) {
    aggregated.emplace_back();
    for (const auto& step : demo.steps) {
      if (!kept(step.behavior)) continue;
      if (!aggregated.back().empty() &&
          aggregated.back().back().behavior == step.behavior) {
        aggregated.back().back().amount += step.amount;
      } else {
        aggregated.back().push_back(step);
      }
    }
  }
  // Generalized behaviors: x -> y when every x is followed by y and every y
  // preceded by x ("" is a demonstration's start or end).
  std::map<std::string, std::set<std::string>> after;
  std::map<std::string, std::set<std::string>> before;
  for (const auto& demo : aggregated) {
    for (std::size_t i = 0; i < demo.size(); ++i) {
      after[demo[i].behavior].insert(i + 1 < demo.size() ? demo[i + 1].behavior : "");
      before[demo[i].behavior].insert(i > 0 ? demo[i - 1].behavior : "");
    }
  }
  std::map<std::string, std::string> link;
  std::set<std::string> linked_to;
  for (const auto& [x, ys] : after) {
    const std::string& y = *ys.begin();
    if (ys.size() == 1 && !y.empty() && y != x && before[y] == std::set<std::string>{x}) {
      link[x] = y;
      linked_to.insert(y);
    }
  }
  PlainNormalized out;
  std::map<std::string, std::vector<std::string>> unit_of_head;
  for (const auto& spec : task.catalogue.behaviors()) {
    const std::string& b = spec.id;
    if (after.count(b) == 0 || linked_to.count(b) != 0) continue;
    std::vector<std::string> members{b};
    for (auto it = link.find(b); it != link.end(); it = link.find(it->second))
      members.push_back(it->second);
    std::string id;
    for (const auto& m : members) id += (id.empty() ? "" : "+") + m;
    unit_of_head[b] = members;
    out.units.push_back(id);
  }
  std::map<std::string, std::size_t> unit_demos;
  for (const auto& demo : aggregated) {
    out.demonstrations.emplace_back();
    std::set<std::string> in;
    for (std::size_t i = 0; i < demo.size();) {
      const auto& members = unit_of_head.at(demo[i].behavior);
      std::string id;
      std::vector<Amount> amounts;
      for (const auto& m : members) {
        EXPECT_EQ(demo[i].behavior, m);
        id += (id.empty() ? "" : "+") + m;
        amounts.push_back(demo[i++].amount);
      }
      in.insert(id);
      out.demonstrations.back().emplace_back(id, amounts);
    }
    for (const auto& id : in) ++unit_demos[id];
  }
  for (const auto& id : out.units) out.unit_demonstrations.push_back(unit_demos[id]);
  return out;
}

PlainNormalized plain_form(const Normalized& n) {
  PlainNormalized out;
  for (const auto& unit : n.units) {
    out.units.push_back(unit.id);
    out.unit_demonstrations.push_back(unit.demonstrations);
  }
  for (const auto& demo : n.demonstrations) {
    out.demonstrations.emplace_back();
    for (const auto& step : demo)
      out.demonstrations.back().emplace_back(n.units[step.unit].id, step.amounts);
  }
  return out;
}

void expect_normalized_as_the_thesis_says(const Task& task) {
  PlainNormalized expected = plain_normalize(task);
  PlainNormalized got = plain_form(normalize(task));
  RC_ASSERT(got.units == expected.units);
  RC_ASSERT(got.unit_demonstrations == expected.unit_demonstrations);
  RC_ASSERT(got.demonstrations == expected.demonstrations);
}

RC_GTEST_PROP(Normalize, RandomStepsNormalizeAsTheThesisSays, ()) {
  std::string text = *test::random_demonstrations(
      {.behaviors = 6, .demonstrations = 8, .length = 10, .amount = 4});
  expect_normalized_as_the_thesis_says(parse_task_text(text, "random.txt"));
}

// Generated tasks have generalized behaviors, optional behaviors (some
// removed) and repeats with amounts in the same demonstration.
RC_GTEST_PROP(Normalize, GeneratedTasksNormalizeAsTheThesisSays, ()) {
  std::string text =
      generated_text(TaskGenerator(*test::random_generate_options(16, 12)));
  expect_normalized_as_the_thesis_says(parse_task_text(text, "generated.txt"));
}

// More distinct unit steps (runs of parts) than normalize_log remembers by
// their events: the rest are found by their amounts, to the same result.
TEST(Normalize, ManyDistinctRunsOfPartsNormalizeAsTheThesisSays) {
  std::mt19937 random(7);
  std::string text;
  for (int d = 0; d < 4000; ++d) {
    for (int run = 0; run < 10; ++run) {
      for (int part = 0; part < 5; ++part)
        text += "a(" + std::to_string(1 + random() % 20) + ") ";
      text += "b ";
    }
    text += "\n";
  }
  Task task = parse_task_text(text, "runs.txt");
  PlainNormalized expected = plain_normalize(task);
  PlainNormalized got = plain_form(normalize(task));
  EXPECT_EQ(got.units, expected.units);
  EXPECT_EQ(got.demonstrations, expected.demonstrations);
}

}  // namespace
}  // namespace precon
