// The prefix index (include/precon/prefix_index.hpp) against the
// demonstrations themselves: every answer it gives about a history is the
// one a scan of every normalized demonstration gives.
#include "learn/prefix_index.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "learn/unit_log.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "tests/random_text.hpp"
#include "tools/generate.hpp"

namespace precon {
namespace {

std::vector<UnitId> units_of(const UnitLog& log, std::size_t d) {
  std::vector<UnitId> out;
  for (std::uint32_t s : log.demonstration(d)) out.push_back(log.unit_of(s));
  return out;
}

bool starts_with(const std::vector<UnitId>& sequence, const std::vector<UnitId>& prefix) {
  return sequence.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), sequence.begin());
}

// The unit step most of `steps` are; a tie goes to the one used first.
std::uint32_t most_common(const std::vector<std::uint32_t>& steps) {
  std::map<std::uint32_t, std::size_t> count;
  for (std::uint32_t s : steps) ++count[s];
  std::uint32_t best = steps.front();
  for (std::uint32_t s : steps) {
    if (count[s] > count[best]) best = s;
  }
  return best;
}

// Checks find, next (units, counts and most common steps), ends,
// demonstrations_from, count and first_demonstrations after `history` against a scan of
// `demos`, the units of the demonstrations in `log`.
void expect_index_answers(const PrefixIndex& index, const UnitLog& log,
                          const std::vector<std::vector<UnitId>>& demos,
                          const std::vector<UnitId>& history) {
  std::vector<std::size_t> starting;
  std::size_t ending = 0;
  std::map<UnitId, std::vector<std::uint32_t>> following;  // their steps in order
  for (std::size_t d = 0; d < demos.size(); ++d) {
    if (!starts_with(demos[d], history)) continue;
    starting.push_back(d);
    if (demos[d].size() == history.size()) {
      ++ending;
    } else {
      following[demos[d][history.size()]].push_back(log.demonstration(d)[history.size()]);
    }
  }
  auto at = index.find(history);
  RC_ASSERT(at.has_value() == !starting.empty());
  if (!at) return;
  RC_ASSERT(index.demonstrations_from(*at) == starting);
  // The count and the first few, found without listing them all.
  RC_ASSERT(index.count(*at) == starting.size());
  for (std::size_t limit : {std::size_t{0}, std::size_t{1}, std::size_t{2},
                            std::size_t{5}, starting.size(), starting.size() + 1}) {
    std::vector<std::size_t> first(
        starting.begin(),
        starting.begin() + static_cast<std::ptrdiff_t>(std::min(limit, starting.size())));
    RC_ASSERT(index.first_demonstrations(*at, limit) == first);
  }
  RC_ASSERT(index.ends(*at) == ending);
  std::vector<PrefixEdge> next = index.next(*at);
  RC_ASSERT(next.size() == following.size());
  auto expected = following.begin();
  for (const PrefixEdge& e : next) {
    RC_ASSERT(e.unit == expected->first);
    RC_ASSERT(e.count == expected->second.size());
    RC_ASSERT(e.step == most_common(expected->second));
    ++expected;
  }
}

rc::Gen<std::string> demonstrations() {
  // Small random logs, and generated ones large enough that a prefix is
  // shared by many demonstrations (both ways of listing them).
  return rc::gen::oneOf(
      test::random_demonstrations({.behaviors = 4, .demonstrations = 12, .length = 6}),
      rc::gen::exec([] {
        GenerateOptions options;
        options.behaviors = *rc::gen::inRange<std::size_t>(2, 8);
        options.demonstrations = *rc::gen::inRange<std::size_t>(1, 400);
        options.seed = *rc::gen::arbitrary<std::uint64_t>();
        return generated_text(TaskGenerator(options));
      }));
}

RC_GTEST_PROP(PrefixIndex, AnswersAsAScanOfTheDemonstrations, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  const PrefixIndex& index = model.prefix_index();
  const UnitLog& log = model.unit_log();
  std::vector<std::vector<UnitId>> demos;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    demos.push_back(units_of(log, d));
  // Every prefix of a few demonstrations, and each of them with a unit that
  // may or may not follow it.
  auto picks = *rc::gen::container<std::vector<std::size_t>>(
      3, rc::gen::inRange<std::size_t>(0, demos.size()));
  for (std::size_t d : picks) {
    for (std::size_t length = 0; length <= demos[d].size(); ++length) {
      std::vector<UnitId> history(demos[d].begin(),
                                  demos[d].begin() + static_cast<std::ptrdiff_t>(length));
      expect_index_answers(index, log, demos, history);
      history.push_back(*rc::gen::inRange<UnitId>(0, static_cast<UnitId>(model.units().size())));
      expect_index_answers(index, log, demos, history);
    }
  }
}

// The tree has a node for the empty history and for each history that two or
// more demonstrations begin with, and no other.
RC_GTEST_PROP(PrefixIndex, HasANodePerSharedPrefix, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  const UnitLog& log = model.unit_log();
  std::map<std::vector<UnitId>, std::size_t> sharing;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    std::vector<UnitId> demo = units_of(log, d);
    for (std::size_t length = 1; length <= demo.size(); ++length) {
      ++sharing[std::vector<UnitId>(demo.begin(),
                                    demo.begin() + static_cast<std::ptrdiff_t>(length))];
    }
  }
  std::size_t shared = 0;
  for (const auto& [prefix, count] : sharing) shared += count >= 2 ? 1 : 0;
  RC_ASSERT(model.prefix_index().node_count() == shared + 1);
}

// Stepping one unit at a time reaches the same place as finding the whole
// history, through nodes and single-demonstration tails alike.
RC_GTEST_PROP(PrefixIndex, StepsAsItFinds, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  const PrefixIndex& index = model.prefix_index();
  const UnitLog& log = model.unit_log();
  std::vector<UnitId> demo =
      units_of(log, *rc::gen::inRange<std::size_t>(0, log.demonstration_count()));
  auto at = std::optional<PrefixIndex::Cursor>(PrefixIndex::root());
  for (std::size_t i = 0; i < demo.size(); ++i) {
    at = index.step(*at, demo[i]);
    RC_ASSERT(at.has_value());
    auto found = index.find(std::span<const UnitId>(demo.data(), i + 1));
    RC_ASSERT(found.has_value());
    RC_ASSERT(index.demonstrations_from(*at) == index.demonstrations_from(*found));
    RC_ASSERT(index.ends(*at) == index.ends(*found));
  }
}

// A subset's demonstrations as a unit log of their own, symbols numbered
// in order of first use, as normalizing them alone numbers them.
std::shared_ptr<const UnitLog> kept_log(const UnitLog& log, PrefixIndex::Subset subset) {
  auto out = std::make_shared<UnitLog>();
  for (std::uint32_t d = 0; d < log.demonstration_count(); ++d) {
    if (!subset.keeps(d)) continue;
    for (std::uint32_t s : log.demonstration(d)) out->push(out->intern(log.symbol(s)));
    out->end_demonstration();
  }
  return out;
}

void expect_same_arrays(const PrefixIndex& got, const PrefixIndex& expected) {
  const PrefixIndex::Stored a = got.stored();
  const PrefixIndex::Stored b = expected.stored();
  RC_ASSERT(a.depth == b.depth);
  RC_ASSERT(a.first == b.first);
  RC_ASSERT(a.first_end == b.first_end);
  RC_ASSERT(a.ending == b.ending);
  RC_ASSERT(a.first_edge == b.first_edge);
  RC_ASSERT(a.edges == b.edges);
}

// eval's folds (all but one demonstration, the first few) take their index
// from the whole log's: the same index, array for array, as building it
// from the fold's demonstrations.
RC_GTEST_PROP(PrefixIndex, RestrictedIsBuildingTheSubsetsIndex, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  const PrefixIndex& index = model.prefix_index();
  const UnitLog& log = model.unit_log();
  const std::size_t n = log.demonstration_count();
  const PrefixIndex::EdgeSteps steps = index.edge_steps();
  const bool without = n >= 2 && *rc::gen::arbitrary<bool>();
  const PrefixIndex::Subset subset =
      without ? PrefixIndex::Subset::without(*rc::gen::inRange<std::size_t>(0, n))
              : PrefixIndex::Subset::first(*rc::gen::inRange<std::size_t>(1, n + 1));
  std::shared_ptr<const UnitLog> kept = kept_log(log, subset);
  expect_same_arrays(index.restricted(steps, subset, kept), PrefixIndex(kept));
}

// Many demonstrations of one unit with different amounts: the most common
// step of an edge changes with the subset (a tie broken by the earliest).
RC_GTEST_PROP(PrefixIndex, RestrictedNamesTheSubsetsMostCommonStep, ()) {
  const auto amounts = *rc::gen::container<std::vector<int>>(
      *rc::gen::inRange<std::size_t>(2, 30), rc::gen::inRange(1, 4));
  std::string text;
  for (int a : amounts) text += "a(" + std::to_string(a) + ") b\n";
  Model model = Model::learn(parse_task_text(text, "log.txt"));
  const PrefixIndex& index = model.prefix_index();
  const UnitLog& log = model.unit_log();
  const std::size_t n = log.demonstration_count();
  const PrefixIndex::EdgeSteps steps = index.edge_steps();
  for (std::size_t d = 0; d < n; ++d) {
    for (PrefixIndex::Subset subset :
         {PrefixIndex::Subset::without(d), PrefixIndex::Subset::first(d + 1)}) {
      std::shared_ptr<const UnitLog> kept = kept_log(log, subset);
      expect_same_arrays(index.restricted(steps, subset, kept), PrefixIndex(kept));
    }
  }
}

}  // namespace
}  // namespace precon
