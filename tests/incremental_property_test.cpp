// Incremental learning and merging are exact: learning all at once, adding
// demonstrations in any split, and merging any split give the same saved
// model file byte for byte.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <sstream>

#include "learn/merge.hpp"
#include "learn/normalize.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "tests/corpus_support.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

using test::Corpus;
using test::random_corpus;
using test::random_split;

std::string saved(const Model& model) { return save_model(model); }

RC_GTEST_PROP(Incremental, AddingInAnySplitEqualsLearningAtOnce, ()) {
  Corpus corpus = random_corpus(2, 25, false);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::string at_once = saved(Model::learn(corpus.slice(0, n)));
  auto cuts = random_split(n);
  Model model = Model::learn(corpus.slice(cuts[0], cuts[1]));
  for (std::size_t i = 1; i + 1 < cuts.size(); ++i) {
    model = add_demonstrations(model, corpus.slice(cuts[i], cuts[i + 1]).demonstrations);
    // Through the file, as `precon learn MODEL.json --add` does.
    model = load_model(saved(model), "step.json");
  }
  RC_ASSERT(saved(model) == at_once);
}

RC_GTEST_PROP(Incremental, MergingAnySplitEqualsLearningAtOnce, ()) {
  Corpus corpus = random_corpus(2, 25, false);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::string at_once = saved(Model::learn(corpus.slice(0, n)));
  auto cuts = random_split(n);
  std::vector<Model> shards;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    shards.push_back(load_model(saved(Model::learn(corpus.slice(cuts[i], cuts[i + 1]))),
                                "shard.json"));
  // Left to right, and as a balanced tree: merging is associative.
  Model left = shards.front();
  for (std::size_t i = 1; i < shards.size(); ++i) left = merge_models(left, shards[i]);
  RC_ASSERT(saved(left) == at_once);
  std::vector<Model> level = shards;
  while (level.size() > 1) {
    std::vector<Model> up;
    for (std::size_t i = 0; i < level.size(); i += 2) {
      up.push_back(i + 1 < level.size() ? merge_models(level[i], level[i + 1])
                                        : level[i]);
    }
    level = std::move(up);
  }
  RC_ASSERT(saved(level.front()) == at_once);
}

RC_GTEST_PROP(Incremental, MergeOrderIsTheOrderOfTheDemonstrations, ()) {
  Corpus corpus = random_corpus(2, 25, false);
  const std::size_t n = corpus.generator.options().demonstrations;
  std::size_t cut = *rc::gen::inRange<std::size_t>(1, n);
  Task first = corpus.slice(0, cut);
  Task second = corpus.slice(cut, n);
  // B then A is learning B's demonstrations followed by A's.
  Task reordered = second;
  for (const auto& d : first.demonstrations) reordered.demonstrations.push_back(d);
  if (!reordered.catalogue_given) reordered.catalogue = Catalogue{};
  validate(reordered);
  RC_ASSERT(saved(merge_models(Model::learn(second), Model::learn(first))) ==
            saved(Model::learn(reordered)));
}

Task text_task(const std::string& text) { return parse_task_text(text, "t.txt"); }
Task yaml_task(const std::string& text) { return parse_task_yaml(text, "t.yaml"); }

TEST(Merge, DifferentThresholdsAreAnError) {
  Task a = yaml_task("threshold: 1/2\ndemonstrations: [\"a b\"]\n");
  Task b = yaml_task("threshold: 3/4\ndemonstrations: [\"a b\"]\n");
  try {
    (void)merge_models(Model::learn(a), Model::learn(b));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("thresholds differ (0.5 and 0.75)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Merge, DifferentCataloguesAreAnError) {
  Task a = yaml_task(
      "behaviors: {a: {amounts: [1]}, b: {amounts: [1]}}\ndemonstrations: [\"a b\"]\n");
  Task b = yaml_task(
      "behaviors: {a: {amounts: [1, 2]}, b: {amounts: [1]}}\ndemonstrations: [\"a "
      "b\"]\n");
  Task c = yaml_task(
      "behaviors: {a: {amounts: [1]}, b: {amounts: [1]}, x: {amounts: "
      "[1]}}\ndemonstrations: [\"a b\"]\n");
  EXPECT_THROW((void)combine_tasks(a, b), Error);
  EXPECT_THROW((void)combine_tasks(a, c), Error);
  try {
    (void)combine_tasks(a, b);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'a' allows [1] in one and [1, 2] in the other"),
              std::string::npos)
        << e.what();
  }
}

TEST(Merge, ACatalogueAndNoneAreAnError) {
  Task a = yaml_task("behaviors: {a: , b: }\ndemonstrations: [\"a b\"]\n");
  Task b = text_task("a b\n");
  EXPECT_THROW((void)combine_tasks(a, b), Error);
  EXPECT_THROW((void)combine_tasks(b, a), Error);
}

TEST(Merge, WithoutCataloguesTheCatalogueIsRebuiltFromAll) {
  Model merged =
      merge_models(Model::learn(text_task("a b\n")), Model::learn(text_task("a(2) c\n")));
  ASSERT_EQ(merged.catalogue().behaviors().size(), 3U);
  EXPECT_EQ(merged.catalogue().behaviors()[0].amounts,
            (std::vector<Amount>{Amount(1), Amount(2)}));
  EXPECT_EQ(save_model(merged), save_model(Model::learn(text_task("a b\na(2) c\n"))));
}

TEST(Merge, AddedStepsAreCheckedAgainstTheModelsCatalogue) {
  Model model =
      Model::learn(yaml_task("behaviors: {a: , b: }\ndemonstrations: [\"a b\"]\n"));
  EXPECT_THROW((void)add_demonstrations(model, text_task("a z\n").demonstrations), Error);
  EXPECT_THROW((void)add_demonstrations(model, text_task("a(2) b\n").demonstrations),
               Error);
  Model more = add_demonstrations(model, text_task("b a\n").demonstrations);
  EXPECT_EQ(more.demonstration_count(), 2U);
}

TEST(Merge, RelevanceDependsOnTheWholeSet) {
  // c is in 1 of 1 demonstrations of the first shard, 1 of 3 overall: removed.
  Model first = Model::learn(text_task("a c b\n"));
  Model second = Model::learn(text_task("a b\nb a\n"));
  EXPECT_EQ(first.removal("c"), nullptr);
  Model merged = merge_models(first, second);
  ASSERT_NE(merged.removal("c"), nullptr);
  EXPECT_EQ(merged.removal("c")->of, 3U);
}

}  // namespace
}  // namespace precon
