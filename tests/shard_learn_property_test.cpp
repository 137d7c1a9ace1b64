// Sharded learning is exact (src/learn/shard.hpp): the rounds
// over any split into shards save the model file Model::learn saves for all
// demonstrations at once.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <sstream>

#include "learn/shard.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "tests/corpus_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

using test::Corpus;
using test::random_corpus;
using test::random_split;

LoggedTask logged(const Task& task) {
  return LoggedTask{header_of(task), event_log_of(task)};
}

std::vector<LoggedTask> shards_of(const Corpus& corpus,
                                  const std::vector<std::size_t>& cuts) {
  std::vector<LoggedTask> shards;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    shards.push_back(logged(corpus.slice(cuts[i], cuts[i + 1])));
  return shards;
}

RC_GTEST_PROP(ShardLearn, AnySplitSavesTheModelOfLearningAtOnce, ()) {
  Corpus corpus = random_corpus(1, 30, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::string at_once = save_model(Model::learn(corpus.slice(0, n)));
  std::vector<LoggedTask> shards = shards_of(corpus, random_split(n));
  RC_TAG(shards.size());
  RC_ASSERT(save_model(learn_sharded(shards)) == at_once);
}

RC_GTEST_PROP(ShardLearn, NeighbourTablesMergeInAnyOrder, ()) {
  Corpus corpus = random_corpus(1, 30, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::vector<LoggedTask> shards = shards_of(corpus, random_split(n));
  std::vector<ShardRelevance> relevance;
  for (const auto& shard : shards) relevance.push_back(relevance_of(shard));
  ShardPlan plan = plan_shards(relevance);
  std::vector<ShardNeighbours> tables;
  for (const auto& shard : shards) tables.push_back(neighbours_of(shard, plan));
  ShardNeighbours forward = tables.front();
  for (std::size_t i = 1; i < tables.size(); ++i) merge_neighbours(forward, tables[i]);
  const auto order = *rc::gen::unique<std::vector<std::size_t>>(
      tables.size(), rc::gen::inRange<std::size_t>(0, tables.size()));
  ShardNeighbours shuffled = tables[order.front()];
  for (std::size_t i = 1; i < order.size(); ++i)
    merge_neighbours(shuffled, tables[order[i]]);
  RC_ASSERT(shuffled.next == forward.next);
  RC_ASSERT(shuffled.prev == forward.prev);
  RC_ASSERT(shuffled.seen == forward.seen);
  // One table of everything is the merge of the shards' tables.
  ShardNeighbours whole = neighbours_of(logged(corpus.slice(0, n)), plan);
  RC_ASSERT(whole.next == forward.next);
  RC_ASSERT(whole.prev == forward.prev);
}

// unit_log_of counts, in its one pass, the demonstrations that have each
// behavior the plan removes: by definition, those among the task's
// demonstrations with a step of it (0 for the behaviors it keeps).
RC_GTEST_PROP(ShardLearn, AUnitLogCountsTheDemonstrationsOfEachRemovedBehavior, ()) {
  Corpus corpus = random_corpus(1, 30, true);
  const std::size_t n = corpus.generator.options().demonstrations;
  const Task task = corpus.slice(0, n);
  const LoggedTask shard = logged(task);
  const auto& behaviors = shard.header.catalogue.behaviors();
  ShardPlan plan{shard.header, {}, n};
  for (const auto& spec : behaviors) {
    if (*rc::gen::inRange(0, 3) == 0) plan.removed.push_back(Removal{spec.id, 0, n});
  }
  const std::vector<Unit> units = units_of(neighbours_of(shard, plan), plan);
  std::vector<std::size_t> removed_containing;
  (void)unit_log_of(shard, plan, units, &removed_containing);
  RC_ASSERT(removed_containing.size() == behaviors.size());
  for (std::size_t b = 0; b < behaviors.size(); ++b) {
    const bool removed =
        std::any_of(plan.removed.begin(), plan.removed.end(),
                    [&](const Removal& r) { return r.behavior == behaviors[b].id; });
    std::size_t with = 0;
    for (const auto& demo : task.demonstrations) {
      with += std::any_of(demo.steps.begin(), demo.steps.end(),
                          [&](const Step& s) { return s.behavior == behaviors[b].id; });
    }
    RC_ASSERT(removed_containing[b] == (removed ? with : 0));
  }
}

TEST(ShardLearn, RelevanceIsDecidedOverAllShards) {
  // c is in 1 of 1 demonstrations of the first shard, 1 of 3 overall.
  std::vector<LoggedTask> shards;
  shards.push_back(parse_logged_text("a c b\n", "one.txt"));
  shards.push_back(parse_logged_text("a b\nb a\n", "two.txt"));
  Model model = learn_sharded(shards);
  ASSERT_NE(model.removal("c"), nullptr);
  EXPECT_EQ(model.removal("c")->of, 3U);
  EXPECT_EQ(save_model(model),
            save_model(Model::learn(parse_logged_text("a c b\na b\nb a\n", "one.txt"))));
}

TEST(ShardLearn, DifferentTasksAreAnError) {
  std::vector<LoggedTask> shards;
  shards.push_back(LoggedTask{
      header_of(parse_task_yaml("threshold: 1/2\ndemonstrations: [\"a b\"]\n", "a.yaml")),
      {}});
  shards.push_back(LoggedTask{
      header_of(parse_task_yaml("threshold: 3/4\ndemonstrations: [\"a b\"]\n", "b.yaml")),
      {}});
  std::vector<ShardRelevance> relevance{relevance_of(shards[0]), relevance_of(shards[1])};
  EXPECT_THROW((void)plan_shards(relevance), InputError);
  EXPECT_THROW((void)plan_shards({}), InputError);
}

TEST(ShardLearn, UnitsOfAnotherPlanAreAnErrorNotACrash) {
  LoggedTask shard = parse_logged_text("a b\na b\n", "s.txt");
  std::vector<ShardRelevance> relevance{relevance_of(shard)};
  ShardPlan plan = plan_shards(relevance);
  std::vector<Unit> units;  // a and b are in none
  EXPECT_THROW((void)unit_log_of(shard, plan, units), InputError);
  ShardNeighbours table = neighbours_of(shard, plan);
  table.next.pop_back();
  EXPECT_THROW((void)units_of(table, plan), InputError);
}

}  // namespace
}  // namespace precon
