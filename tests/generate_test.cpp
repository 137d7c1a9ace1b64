// The synthetic task generator: deterministic, valid, and what it claims.
#include "tools/generate.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <sstream>

#include "learn/normalize.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/util/error.hpp"
#include "tests/random_generate.hpp"
#include "tests/random_text.hpp"

namespace precon {
namespace {

GenerateOptions options(std::size_t a, std::size_t n, std::uint64_t seed) {
  GenerateOptions o;
  o.behaviors = a;
  o.demonstrations = n;
  o.seed = seed;
  return o;
}

std::size_t index_of(const std::string& id) { return std::stoul(id.substr(1)); }

// Checks every demonstration of the generator against its partial order:
// predecessors first, chained behaviors right after their predecessor, each
// behavior done once (or as one run of repeats) with allowed amounts.
void expect_valid(const TaskGenerator& generator) {
  const auto& behaviors = generator.behaviors();
  Catalogue catalogue = generator.catalogue();
  for (std::size_t d = 0; d < generator.options().demonstrations; ++d) {
    std::vector<Step> steps = parse_steps(generator.demonstration_text(d));
    ASSERT_FALSE(steps.empty());
    for (const auto& s : steps) {
      ASSERT_TRUE(catalogue.allows(s.behavior, s.amount))
          << format_step(s.behavior, s.amount);
    }
    std::vector<Step> runs = aggregate_repeats(steps);
    std::map<std::size_t, std::size_t> position;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      std::size_t b = index_of(runs[i].behavior);
      ASSERT_EQ(position.count(b), 0U) << "behavior done twice in demonstration " << d;
      position[b] = i;
      if (!behaviors[b].repeated) EXPECT_EQ(runs[i].amount, Amount(1));
      if (behaviors[b].repeated) {
        EXPECT_TRUE(runs[i].amount == Amount(1) || runs[i].amount == Amount(2) ||
                    runs[i].amount == Amount(3));
      }
    }
    if (runs.size() == 1 && position.count(0) == 1 && behaviors[0].presence < 100)
      continue;
    for (const auto& [b, at] : position) {
      for (std::size_t before : behaviors[b].after) {
        auto it = position.find(before);
        if (behaviors[b].chained) {
          ASSERT_NE(it, position.end()) << "chained member without its predecessor";
          EXPECT_EQ(it->second + 1, at) << "chain broken in demonstration " << d;
        } else if (it != position.end()) {
          EXPECT_LT(it->second, at)
              << behaviors[before].id << " after " << behaviors[b].id;
        }
      }
    }
  }
}

TEST(Generate, SameOptionsGiveTheSameText) {
  TaskGenerator a(options(20, 50, 7));
  TaskGenerator b(options(20, 50, 7));
  EXPECT_EQ(generated_text(a), generated_text(b));
  TaskGenerator c(options(20, 50, 8));
  EXPECT_NE(generated_text(a), generated_text(c));
}

TEST(Generate, DemonstrationsDoNotDependOnHowManyAreWritten) {
  std::string few = generated_text(TaskGenerator(options(15, 5, 3)));
  std::string many = generated_text(TaskGenerator(options(15, 10, 3)));
  // Past the first line (the options comment), the 5 are the start of the 10.
  std::string few_body = few.substr(few.find('\n') + 1);
  std::string many_body = many.substr(many.find('\n') + 1);
  EXPECT_EQ(many_body.substr(0, few_body.size()), few_body);
}

TEST(Generate, TextIsATaskWithOneDemonstrationPerLine) {
  TaskGenerator generator(options(30, 40, 11));
  Task task = parse_task_text(generated_text(generator), "generated.txt");
  ASSERT_EQ(task.demonstrations.size(), 40U);
  EXPECT_EQ(format_steps(task.demonstrations[3].steps),
            format_steps(parse_steps(generator.demonstration_text(3))));
  expect_valid(generator);
}

TEST(Generate, YamlCarriesTheCatalogueAndTheSameDemonstrations) {
  TaskGenerator generator(options(12, 9, 5));
  std::ostringstream yaml;
  write_generated_yaml(generator, yaml);
  Task task = parse_task_yaml(yaml.str(), "generated.yaml");
  EXPECT_TRUE(task.catalogue_given);
  ASSERT_EQ(task.catalogue.behaviors().size(), 12U);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(task.catalogue.behaviors()[i].id, generator.behaviors()[i].id);
    EXPECT_EQ(task.catalogue.behaviors()[i].amounts, generator.behaviors()[i].amounts);
  }
  ASSERT_EQ(task.demonstrations.size(), 9U);
  for (std::size_t d = 0; d < 9; ++d) {
    EXPECT_EQ(format_steps(task.demonstrations[d].steps),
              format_steps(parse_steps(generator.demonstration_text(d))));
  }
}

TEST(Generate, ProducesChainsOptionalAndRepeatedBehaviors) {
  GenerateOptions o = options(200, 200, 1);
  o.chain_percent = 30;
  o.optional_percent = 30;
  o.repeat_percent = 30;
  TaskGenerator generator(o);
  std::size_t chained = 0;
  std::size_t optional = 0;
  std::size_t repeated = 0;
  for (const auto& b : generator.behaviors()) {
    chained += b.chained ? 1 : 0;
    optional += b.presence < 100 && !b.chained ? 1 : 0;
    repeated += b.repeated ? 1 : 0;
  }
  EXPECT_GT(chained, 20U);
  EXPECT_GT(optional, 20U);
  EXPECT_GT(repeated, 20U);
  // Learning finds generalized behaviors and removes rare ones.
  Normalized n = normalize(parse_task_text(generated_text(generator), "g.txt"));
  bool merged = false;
  for (const auto& unit : n.units) merged = merged || unit.members.size() > 1;
  EXPECT_TRUE(merged);
  EXPECT_FALSE(n.removed.empty());
  EXPECT_FALSE(n.repeats.empty());
}

TEST(Generate, RejectsOptionsOutOfRange) {
  EXPECT_THROW(TaskGenerator(options(0, 5, 1)), Error);
  GenerateOptions o = options(5, 5, 1);
  o.optional_percent = 101;
  EXPECT_THROW(TaskGenerator{o}, Error);
}

RC_GTEST_PROP(GenerateProperty, EveryDemonstrationIsALinearExtension, ()) {
  TaskGenerator generator(*test::random_generate_options(40, 20));
  expect_valid(generator);
  RC_ASSERT(!::testing::Test::HasFailure());
}

}  // namespace
}  // namespace precon
