// The prefix index (include/precon/prefix_index.hpp) against the
// demonstrations themselves: every answer it gives about a history is the
// one a scan of every normalized demonstration gives.
#include "learn/prefix_index.hpp"

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <memory>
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
      history.push_back(
          *rc::gen::inRange<UnitId>(0, static_cast<UnitId>(model.units().size())));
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

// The arrays a binary model file stores (docs/formats.md), from their
// definition: the nodes in preorder, children in unit order; per node its
// depth, its smallest demonstration, the demonstrations ending there
// (ascending) and per unit that follows an edge: the demonstrations through
// it, their most common step (a tie: the one used first), and the child
// node, or the demonstration when it is one. Large generated logs have many
// prefixes that only two demonstrations share (built apart, add_pair).
class StoredOracle {
 public:
  explicit StoredOracle(const UnitLog& log) : log_(log) {
    std::vector<std::uint32_t> all(log.demonstration_count());
    for (std::uint32_t d = 0; d < all.size(); ++d) all[d] = d;
    out_.first_edge.push_back(0);
    out_.first_end.push_back(0);
    visit(all, 0);
  }
  [[nodiscard]] const PrefixIndex::Stored& stored() const { return out_; }

 private:
  void visit(const std::vector<std::uint32_t>& through, std::uint32_t depth) {
    out_.depth.push_back(depth);
    out_.first.push_back(through.empty() ? 0xFFFFFFFFu : through.front());
    std::map<UnitId, std::vector<std::uint32_t>> next;  // ascending demonstrations
    for (std::uint32_t d : through) {
      auto steps = log_.demonstration(d);
      if (steps.size() == depth) {
        out_.ending.push_back(d);
      } else {
        next[log_.unit_of(steps[depth])].push_back(d);
      }
    }
    out_.first_end.push_back(static_cast<std::uint32_t>(out_.ending.size()));
    std::vector<std::size_t> to_child;  // the "to" word of each edge to a node
    for (const auto& [unit, demos] : next) {
      std::vector<std::uint32_t> steps;
      for (std::uint32_t d : demos) steps.push_back(log_.demonstration(d)[depth]);
      const auto count = static_cast<std::uint32_t>(demos.size());
      out_.edges.insert(out_.edges.end(),
                        {unit, count, most_common(steps), demos.front()});
      if (count >= 2) to_child.push_back(out_.edges.size() - 1);
    }
    out_.first_edge.push_back(static_cast<std::uint32_t>(out_.edges.size() / 4));
    std::size_t child = 0;
    for (const auto& [unit, demos] : next) {
      if (demos.size() < 2) continue;
      out_.edges[to_child[child++]] = static_cast<std::uint32_t>(out_.depth.size());
      visit(demos, depth + 1);
    }
  }

  const UnitLog& log_;
  PrefixIndex::Stored out_;
};

RC_GTEST_PROP(PrefixIndex, StoresItsArraysAsDefined, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  const PrefixIndex::Stored got = model.prefix_index().stored();
  const StoredOracle oracle(model.unit_log());
  const PrefixIndex::Stored& expected = oracle.stored();
  RC_ASSERT(got.depth == expected.depth);
  RC_ASSERT(got.first == expected.first);
  RC_ASSERT(got.first_end == expected.first_end);
  RC_ASSERT(got.ending == expected.ending);
  RC_ASSERT(got.first_edge == expected.first_edge);
  RC_ASSERT(got.edges == expected.edges);
}

// Built by two threads (from 2 demonstrations on, so that a small log
// takes the way a large one does), every array is the one thread's and
// the definition's.
RC_GTEST_PROP(PrefixIndex, BuiltByTwoThreadsIsBuiltByOne, ()) {
  Model model = Model::learn(parse_task_text(*demonstrations(), "log.txt"));
  auto log = std::make_shared<const UnitLog>(model.unit_log());
  const std::size_t before = PrefixIndex::builds_in_two();
  const PrefixIndex::Stored two = PrefixIndex(log, 2).stored();
  RC_CLASSIFY(PrefixIndex::builds_in_two() > before, "split between two threads");
  const PrefixIndex::Stored one =
      PrefixIndex(log, std::numeric_limits<std::size_t>::max()).stored();
  const StoredOracle oracle(*log);
  for (const PrefixIndex::Stored* expected : {&one, &oracle.stored()}) {
    RC_ASSERT(two.depth == expected->depth);
    RC_ASSERT(two.first == expected->first);
    RC_ASSERT(two.first_end == expected->first_end);
    RC_ASSERT(two.ending == expected->ending);
    RC_ASSERT(two.first_edge == expected->first_edge);
    RC_ASSERT(two.edges == expected->edges);
  }
}

// A log whose demonstrations part at the root in four ways is split.
TEST(PrefixIndex, ALogThatPartsAtTheRootIsBuiltByTwoThreads) {
  std::string text;
  for (int d = 0; d < 40; ++d)
    text += std::string(1, static_cast<char>('A' + d % 4)) + "(1) E(1) F(1)\n";
  Model model = Model::learn(parse_task_text(text, "log.txt"));
  auto log = std::make_shared<const UnitLog>(model.unit_log());
  const std::size_t before = PrefixIndex::builds_in_two();
  const PrefixIndex::Stored two = PrefixIndex(log, 2).stored();
  EXPECT_EQ(PrefixIndex::builds_in_two(), before + 1);
  EXPECT_EQ(two.edges, model.prefix_index().stored().edges);
  EXPECT_EQ(two.first_edge, model.prefix_index().stored().first_edge);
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

// The index's arrays of `got` over `got_log` and `expected` over
// `expected_log`, whose symbols may be numbered apart: an edge's step is
// compared as the unit step it names.
void expect_same_index(const PrefixIndex& got, const UnitLog& got_log,
                       const PrefixIndex& expected, const UnitLog& expected_log) {
  PrefixIndex::Stored a = got.stored();
  PrefixIndex::Stored b = expected.stored();
  RC_ASSERT(a.depth == b.depth);
  RC_ASSERT(a.first == b.first);
  RC_ASSERT(a.first_end == b.first_end);
  RC_ASSERT(a.ending == b.ending);
  RC_ASSERT(a.first_edge == b.first_edge);
  RC_ASSERT(a.edges.size() == b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); i += 4) {
    RC_ASSERT(a.edges[i] == b.edges[i]);          // unit
    RC_ASSERT(a.edges[i + 1] == b.edges[i + 1]);  // count
    RC_ASSERT(got_log.symbol(a.edges[i + 2]) == expected_log.symbol(b.edges[i + 2]));
    RC_ASSERT(a.edges[i + 3] == b.edges[i + 3]);  // to
  }
}

// The units of each of `log`'s demonstrations.
std::vector<std::vector<UnitId>> all_units(const UnitLog& log) {
  std::vector<std::vector<UnitId>> out;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    out.push_back(units_of(log, d));
  return out;
}

// The whole model's index with demonstration `left_out` subtracted (a view)
// against the index built from the other demonstrations: array for array
// (a step by what it names), and every answer after every prefix of `picks`
// (demonstrations of the whole log: the one left out among them, so that
// its own path is walked), and each prefix with one more unit.
void expect_subtracted_is_the_others(const std::shared_ptr<const Model>& whole,
                                     std::uint32_t left_out,
                                     const std::vector<std::size_t>& picks) {
  const std::size_t n = whole->demonstration_count();
  const std::shared_ptr<const UnitLog> whole_log(whole, &whole->unit_log());
  const std::shared_ptr<const PrefixIndex> whole_index(whole, &whole->prefix_index());
  const std::shared_ptr<const UnitLog> view = UnitLog::view(whole_log, n - 1, left_out);
  const PrefixIndex subtracted =
      PrefixIndex::subtracted(whole_index, whole_index->edge_steps(), left_out, view);
  const std::shared_ptr<const UnitLog> others =
      kept_log(*whole_log, PrefixIndex::Subset::without(left_out));
  const PrefixIndex built(others);
  RC_ASSERT(subtracted.node_count() == built.node_count());
  RC_ASSERT(&subtracted.demonstrations() == view.get());
  expect_same_index(subtracted, *view, built, *others);
  const std::vector<std::vector<UnitId>> demos = all_units(*view);
  const std::vector<std::vector<UnitId>> every = all_units(*whole_log);
  const auto units = static_cast<UnitId>(whole->units().size());
  for (std::size_t d : picks) {
    for (std::size_t length = 0; length <= every[d].size(); ++length) {
      std::vector<UnitId> history(every[d].begin(),
                                  every[d].begin() + static_cast<std::ptrdiff_t>(length));
      expect_index_answers(subtracted, *view, demos, history);
      history.push_back(*rc::gen::inRange<UnitId>(0, units));
      expect_index_answers(subtracted, *view, demos, history);
    }
  }
  // Walking one unit at a time, through the view's nodes and tails.
  for (std::size_t d = 0; d < demos.size(); d += 1 + demos.size() / 8) {
    auto at = std::optional<PrefixIndex::Cursor>(PrefixIndex::root());
    for (UnitId unit : demos[d]) {
      at = subtracted.step(*at, unit);
      RC_ASSERT(at.has_value());
    }
    RC_ASSERT(subtracted.ends(*at) >= 1);
    RC_ASSERT(subtracted.demonstrations_from(*at) ==
              built.demonstrations_from(*built.find(demos[d])));
  }
  // A view read as a plain index: restricted further, its edge steps.
  const std::size_t first = *rc::gen::inRange<std::size_t>(1, n);
  expect_same_arrays(
      subtracted.restricted(subtracted.edge_steps(), PrefixIndex::Subset::first(first),
                            kept_log(*view, PrefixIndex::Subset::first(first))),
      PrefixIndex(kept_log(*others, PrefixIndex::Subset::first(first))));
}

// eval's leave-one-out folds take the whole index with the left-out
// demonstration's path subtracted, as a view: it answers every question
// as the index of the other demonstrations does.
RC_GTEST_PROP(PrefixIndex, ASubtractedViewAnswersAsTheIndexOfTheOthers, ()) {
  const auto whole = std::make_shared<const Model>(
      Model::learn(parse_task_text(*demonstrations(), "log.txt")));
  const std::size_t n = whole->demonstration_count();
  RC_PRE(n >= 2);
  const auto left_out =
      *rc::gen::inRange<std::uint32_t>(0, static_cast<std::uint32_t>(n));
  std::vector<std::size_t> picks{left_out, left_out == 0 ? 1 : left_out - 1};
  if (left_out + 1 < n) picks.push_back(left_out + 1);
  picks.push_back(*rc::gen::inRange<std::size_t>(0, n));
  expect_subtracted_is_the_others(whole, left_out, picks);
}

// One unit at several amounts, 2 to 30 demonstrations of "a(k) b": the
// most common step of its edge depends on which demonstrations are counted.
std::shared_ptr<const Model> one_unit_at_several_amounts() {
  const auto amounts = *rc::gen::container<std::vector<int>>(
      *rc::gen::inRange<std::size_t>(2, 30), rc::gen::inRange(1, 4));
  std::string text;
  for (int a : amounts) text += "a(" + std::to_string(a) + ") b\n";
  return std::make_shared<const Model>(Model::learn(parse_task_text(text, "log.txt")));
}

// One unit at several amounts: the most common step of an edge on the
// subtracted path changes (a tie broken by the earliest), for every
// demonstration left out.
RC_GTEST_PROP(PrefixIndex, ASubtractedViewNamesTheOthersMostCommonStep, ()) {
  const auto whole = one_unit_at_several_amounts();
  const std::size_t n = whole->demonstration_count();
  for (std::uint32_t d = 0; d < n; ++d) expect_subtracted_is_the_others(whole, d, {d});
}

// eval's learning curve takes the index of the first few demonstrations as
// a view of the whole one, grown by adding them in order: at each size it
// answers as the index built from them, and reads as it array for array.
RC_GTEST_PROP(PrefixIndex, TheFirstFewAddedInOrderAnswerAsTheirIndex, ()) {
  const auto whole = std::make_shared<const Model>(
      Model::learn(parse_task_text(*demonstrations(), "log.txt")));
  const std::size_t n = whole->demonstration_count();
  const std::shared_ptr<const UnitLog> whole_log(whole, &whole->unit_log());
  const std::shared_ptr<const PrefixIndex> whole_index(whole, &whole->prefix_index());
  const auto steps =
      std::make_shared<const PrefixIndex::EdgeSteps>(whole_index->edge_steps());
  PrefixIndex::FirstFew first_few(whole_index, steps);
  auto sizes = *rc::gen::container<std::vector<std::size_t>>(
      *rc::gen::inRange<std::size_t>(1, 6), rc::gen::inRange<std::size_t>(1, n + 1));
  std::sort(sizes.begin(), sizes.end());
  const auto units = static_cast<UnitId>(whole->units().size());
  for (std::size_t count : sizes) {
    first_few.add_up_to(count);
    RC_ASSERT(first_few.added() == count);
    const std::shared_ptr<const UnitLog> view = UnitLog::view(whole_log, count, count);
    const PrefixIndex index = first_few.index(view);
    const std::shared_ptr<const UnitLog> kept =
        kept_log(*whole_log, PrefixIndex::Subset::first(count));
    const PrefixIndex built(kept);
    RC_ASSERT(index.node_count() == built.node_count());
    expect_same_index(index, *view, built, *kept);
    const std::vector<std::vector<UnitId>> demos = all_units(*view);
    const std::vector<std::vector<UnitId>> every = all_units(*whole_log);
    // Prefixes of kept demonstrations and of later ones (which may part
    // from every kept one anywhere).
    for (std::size_t d : {std::size_t{0}, count - 1, count < n ? count : count - 1,
                          *rc::gen::inRange<std::size_t>(0, n)}) {
      for (std::size_t length = 0; length <= every[d].size(); ++length) {
        std::vector<UnitId> history(
            every[d].begin(), every[d].begin() + static_cast<std::ptrdiff_t>(length));
        expect_index_answers(index, *view, demos, history);
        history.push_back(*rc::gen::inRange<UnitId>(0, units));
        expect_index_answers(index, *view, demos, history);
      }
    }
  }
}

// The same over one unit at several amounts, every size in turn: an edge's
// most common step among the first few changes as they grow.
RC_GTEST_PROP(PrefixIndex, TheFirstFewNameTheirMostCommonStep, ()) {
  const auto whole = one_unit_at_several_amounts();
  const std::shared_ptr<const UnitLog> whole_log(whole, &whole->unit_log());
  const std::shared_ptr<const PrefixIndex> whole_index(whole, &whole->prefix_index());
  PrefixIndex::FirstFew first_few(
      whole_index,
      std::make_shared<const PrefixIndex::EdgeSteps>(whole_index->edge_steps()));
  for (std::size_t count = 1; count <= whole->demonstration_count(); ++count) {
    first_few.add_up_to(count);
    const std::shared_ptr<const UnitLog> view = UnitLog::view(whole_log, count, count);
    const std::shared_ptr<const UnitLog> kept =
        kept_log(*whole_log, PrefixIndex::Subset::first(count));
    expect_same_index(first_few.index(view), *view, PrefixIndex(kept), *kept);
    const PrefixIndex index = first_few.index(view);
    expect_index_answers(index, *view, all_units(*view), {});
    expect_index_answers(index, *view, all_units(*view), units_of(*view, 0));
  }
}

// eval's fold as the whole model with demonstrations taken away (all but
// one, or the first few): its unit log a view of the whole one's, its index
// restricted over the view, its event log made when asked
// (Model::assemble with `events`). Where learning the fold's
// demonstrations alone finds the whole model's units and removals (when
// eval takes this path), every output is learning's: the units (their
// counts given), the demonstrations as unit steps, the index (array for
// array, a step by what it names) and its answers; the events are not made
// until asked.
RC_GTEST_PROP(PrefixIndex, AModelWithDemonstrationsTakenAwayIsLearningWithoutThem, ()) {
  const Task task = parse_task_text(*demonstrations(), "log.txt");
  const auto whole = std::make_shared<const Model>(Model::learn(task));
  const std::size_t n = whole->demonstration_count();
  const bool without = n >= 2 && *rc::gen::arbitrary<bool>();
  const std::size_t left_out = without ? *rc::gen::inRange<std::size_t>(0, n) : n;
  const std::size_t count = without ? n - 1 : *rc::gen::inRange<std::size_t>(1, n + 1);
  const PrefixIndex::Subset subset = without ? PrefixIndex::Subset::without(left_out)
                                             : PrefixIndex::Subset::first(count);
  std::vector<std::size_t> keep;
  for (std::size_t d = 0; d < n; ++d) {
    if (subset.keeps(static_cast<std::uint32_t>(d))) keep.push_back(d);
  }
  RC_ASSERT(keep.size() == count);
  Task kept = header_of(task);
  for (std::size_t d : keep) kept.demonstrations.push_back(task.demonstrations[d]);
  const Model learned = Model::learn(kept);

  // The view shows the kept demonstrations, and nothing is copied to show them.
  const std::shared_ptr<const UnitLog> whole_log(whole, &whole->unit_log());
  const std::shared_ptr<const UnitLog> view = UnitLog::view(whole_log, count, left_out);
  RC_ASSERT(view->demonstration_count() == count);
  std::size_t steps = 0;
  for (std::size_t i = 0; i < count; ++i) {
    RC_ASSERT(view->sequence(i) == whole_log->sequence(keep[i]));
    RC_ASSERT(view->demonstration(i).data() == whole_log->demonstration(keep[i]).data());
    steps += view->demonstration(i).size();
  }
  RC_ASSERT(view->step_count() == steps);

  auto same_units = [](const std::vector<Unit>& a, const std::vector<Unit>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                      [](const Unit& x, const Unit& y) {
                        return x.id == y.id && x.members == y.members;
                      });
  };
  auto removed = [](const Model& m) {
    std::vector<std::string> out;
    for (const auto& r : m.removed()) out.push_back(r.behavior);
    return out;
  };
  const bool same =
      same_units(learned.units(), whole->units()) && removed(learned) == removed(*whole);
  RC_CLASSIFY(same, "the whole model's units");
  if (!same) return;

  PrefixIndex index =
      whole->prefix_index().restricted(whole->prefix_index().edge_steps(), subset, view);
  bool made = false;
  auto events = [&] {
    made = true;
    return learned.event_log();
  };
  const Model fold = Model::assemble(whole->header(), events, learned.units(),
                                     learned.removed(), std::move(index));
  RC_ASSERT(fold.demonstration_count() == count);
  RC_ASSERT(!made);  // counted without the events
  for (std::size_t i = 0; i < count; ++i)
    RC_ASSERT(fold.unit_log().sequence(i) == learned.unit_log().sequence(i));
  expect_same_index(fold.prefix_index(), fold.unit_log(), learned.prefix_index(),
                    learned.unit_log());
  std::vector<std::vector<UnitId>> demos;
  for (std::size_t i = 0; i < count; ++i) demos.push_back(units_of(fold.unit_log(), i));
  const std::size_t d = *rc::gen::inRange<std::size_t>(0, count);
  for (std::size_t length = 0; length <= demos[d].size(); ++length) {
    const std::vector<UnitId> history(
        demos[d].begin(), demos[d].begin() + static_cast<std::ptrdiff_t>(length));
    expect_index_answers(fold.prefix_index(), fold.unit_log(), demos, history);
  }
  RC_ASSERT(fold.event_log().step_count() == learned.event_log().step_count());
  RC_ASSERT(made);
}

}  // namespace
}  // namespace precon
