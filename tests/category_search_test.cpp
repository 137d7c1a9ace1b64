// The category search (learn/category_search.hpp; docs/parameters.md, "An
// object parameter: the category"): random universes and hidden categories,
// the evidence drawn from them as demonstrations would show it. Always: the
// category learned admits every value seen and no object known outside.
// Where the evidence determines the category (the condition each property
// states), the category learned has the hidden one's members.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "learn/category_search.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"
#include "tests/parameters_support.hpp"

namespace precon::detail {
namespace {

const std::vector<std::string> kKinds{"toy", "cup"};
const std::vector<std::string> kColors{"blue", "green", "red", "yellow"};
const std::vector<std::string> kSizes{"big", "medium", "small"};
const std::vector<std::string> kShapes{"flat", "round"};
const std::vector<std::string> kVarying{"color", "size", "shape"};

const std::vector<std::string>& values_of(const std::string& attribute) {
  if (attribute == "color") return kColors;
  if (attribute == "size") return kSizes;
  return kShapes;
}

std::string name_of(std::size_t i) { return "item_" + std::to_string(i); }

// From 4 to 14 objects with a kind, a color, a size and a shape.
CategoryObjects random_objects() {
  const auto n = *rc::gen::inRange<std::size_t>(4, 15);
  CategoryObjects objects;
  for (std::size_t i = 0; i < n; ++i) {
    objects[name_of(i)] = {{"kind", *rc::gen::elementOf(kKinds)},
                           {"color", *rc::gen::elementOf(kColors)},
                           {"size", *rc::gen::elementOf(kSizes)},
                           {"shape", *rc::gen::elementOf(kShapes)}};
  }
  return objects;
}

// Toys, or toys whose attribute (color, size or shape) is one of two
// values or more (fewer than all).
Category random_category() {
  Category hidden{{{"kind", "toy"}}, {}, {}, {}};
  if (*rc::gen::arbitrary<bool>()) return hidden;
  hidden.varying = *rc::gen::elementOf(kVarying);
  const auto& values = values_of(hidden.varying);
  if (values.size() < 3) return Category{{{"kind", "toy"}, {hidden.varying, values[0]}}, {}, {}, {}};
  const auto count = *rc::gen::inRange<std::size_t>(2, values.size());
  hidden.values = *rc::gen::unique<std::vector<std::string>>(count, rc::gen::elementOf(values));
  std::sort(hidden.values.begin(), hidden.values.end());
  return hidden;
}

std::vector<std::string> members(const CategoryObjects& objects, const Category& c) {
  std::vector<std::string> out;
  for (const auto& [name, attributes] : objects) {
    if (in_category(attributes, c)) out.push_back(name);
  }
  return out;
}

bool same_members(const CategoryObjects& objects, const Category& a, const Category& b) {
  return members(objects, a) == members(objects, b);
}

// A random subset of the objects, holding `one` (a member) at least.
std::vector<std::string_view> random_world(const CategoryObjects& objects,
                                           const std::string& one) {
  std::vector<std::string_view> present;
  for (const auto& entry : objects) {
    if (entry.first == one || *rc::gen::arbitrary<bool>()) present.push_back(entry.first);
  }
  return present;
}

void add_seen(CategoryEvidence& evidence, const std::string& value) {
  if (std::find(evidence.seen.begin(), evidence.seen.end(), value) == evidence.seen.end())
    evidence.seen.push_back(value);
}

void assert_consistent(const CategoryEvidence& evidence, const CategoryObjects& objects,
                       const Category& learned) {
  for (const auto& value : evidence.seen) RC_ASSERT(in_category(objects.at(value), learned));
  for (std::string_view name : evidence.outside)
    RC_ASSERT(!in_category(objects.find(name)->second, learned));
}

// "Every": each scene a random subset, every member present done, the
// others outside. Determined when every object was in some scene (each is
// then known to be in or out).
RC_GTEST_PROP(CategorySearch, EveryIsConsistentAndExactWhereEveryObjectWasSeen, ()) {
  const CategoryObjects objects = random_objects();
  const Category hidden = random_category();
  const std::vector<std::string> inside = members(objects, hidden);
  RC_PRE(!inside.empty());
  CategoryEvidence evidence;
  evidence.every = true;
  std::set<std::string_view> shown;
  const auto scenes = *rc::gen::inRange<std::size_t>(1, 7);
  for (std::size_t s = 0; s < scenes; ++s) {
    for (std::string_view name : random_world(objects, *rc::gen::elementOf(inside))) {
      shown.insert(name);
      if (in_category(objects.find(name)->second, hidden)) {
        add_seen(evidence, std::string(name));
      } else {
        evidence.outside.push_back(name);
      }
    }
  }
  const CategorySearch found = search_category(evidence, objects);
  assert_consistent(evidence, objects, found.category);
  const bool determined = shown.size() == objects.size();
  RC_TAG(determined);
  if (determined) {
    RC_ASSERT(same_members(objects, found.category, hidden));
    RC_ASSERT(found.alternatives == 0u);
  }
}

// One to eight choices, each at random among the members (`inside`)
// present: in worlds of every object (`whole`) or of a random few.
struct RandomChoices {
  CategoryEvidence evidence;
  bool whole = false;
};

RandomChoices random_choices(const CategoryObjects& objects,
                             const std::vector<std::string>& inside) {
  RandomChoices out;
  out.whole = *rc::gen::arbitrary<bool>();
  CategoryEvidence& evidence = out.evidence;
  const auto steps = *rc::gen::inRange<std::size_t>(1, 9);
  for (std::size_t s = 0; s < steps; ++s) {
    const std::string taken = *rc::gen::elementOf(inside);
    std::vector<std::string_view> world;
    if (out.whole) {
      for (const auto& entry : objects) world.push_back(entry.first);
    } else {
      world = random_world(objects, taken);
    }
    evidence.worlds.push_back(std::move(world));
    add_seen(evidence, taken);
    const auto index = static_cast<std::size_t>(
        std::find(evidence.seen.begin(), evidence.seen.end(), taken) - evidence.seen.begin());
    evidence.draws.emplace_back(s, index);
  }
  return out;
}

// One choice a step, at random among the members present. Determined when
// every world holds every object (no recorded state), every member was
// seen, and no attribute but the hidden one, narrowed to its values seen,
// leaves out an object with the attributes the values seen share.
RC_GTEST_PROP(CategorySearch, ChoicesAreConsistentAndExactWhereDetermined, ()) {
  const CategoryObjects objects = random_objects();
  const Category hidden = random_category();
  const std::vector<std::string> inside = members(objects, hidden);
  RC_PRE(!inside.empty());
  RandomChoices choices = random_choices(objects, inside);
  CategoryEvidence& evidence = choices.evidence;
  const bool whole = choices.whole;
  const CategorySearch found = search_category(evidence, objects);
  assert_consistent(evidence, objects, found.category);
  // Never narrower than the values seen: every hypothesis keeps them all;
  // and an alternative, when one is said, keeps them too.
  if (found.alternative) assert_consistent(evidence, objects, *found.alternative);

  std::vector<std::string> seen = evidence.seen;
  std::sort(seen.begin(), seen.end());
  Attributes shared = objects.at(seen.front());
  for (const auto& name : seen) {
    const Attributes& a = objects.at(name);
    for (auto it = shared.begin(); it != shared.end();)
      it = a.count(it->first) && a.at(it->first) == it->second ? std::next(it) : shared.erase(it);
  }
  bool others_cover = true;
  for (const auto& attribute : kVarying) {
    if (attribute == hidden.varying || shared.count(attribute)) continue;
    std::set<std::string> values;
    for (const auto& name : seen) values.insert(objects.at(name).at(attribute));
    for (const auto& [name, attributes] : objects) {
      if (matches(attributes, shared) && !values.count(attributes.at(attribute)))
        others_cover = false;
    }
  }
  const bool determined = whole && seen == inside && others_cover;
  RC_TAG(determined);
  if (determined) RC_ASSERT(same_members(objects, found.category, hidden));
}

// The hypotheses as docs/parameters.md states them, over the values that
// must be in: the attributes they all share alone, or with one more that
// each has, narrowed to their values of it.
std::vector<Category> stated_hypotheses(const CategoryObjects& objects,
                                        const std::vector<std::string>& in) {
  Attributes shared = objects.at(in.front());
  for (const auto& name : in) {
    const Attributes& a = objects.at(name);
    for (auto it = shared.begin(); it != shared.end();)
      it = a.count(it->first) && a.at(it->first) == it->second ? std::next(it) : shared.erase(it);
  }
  std::vector<Category> out{Category{shared, {}, {}, {}}};
  if (in.size() < 2) return out;
  for (const auto& [key, value] : objects.at(in.front())) {
    if (shared.count(key)) continue;
    std::set<std::string> values;
    for (const auto& name : in) values.insert(objects.at(name).at(key));
    out.push_back(Category{shared, key, {values.begin(), values.end()}, {}});
  }
  return out;
}

// The stated hypotheses and their widenings by one step, counted as
// docs/parameters.md ("Asking the teacher") states them: a narrowed
// attribute taken to one more of the objects' values of it; an attribute of
// `shared` taken to its value and one more (when none is narrowed yet), or
// dropped.
std::size_t with_widenings(const CategoryObjects& objects,
                           const std::vector<Category>& hypotheses) {
  auto values_of_key = [&](const std::string& key) {
    std::set<std::string> values;
    for (const auto& entry : objects) {
      if (entry.second.count(key)) values.insert(entry.second.at(key));
    }
    return values;
  };
  std::size_t count = 0;
  for (const Category& h : hypotheses) {
    ++count;
    if (!h.varying.empty()) count += values_of_key(h.varying).size() - h.values.size();
    for (const auto& entry : h.shared)
      count += 1 + (h.varying.empty() ? values_of_key(entry.first).size() - 1 : 0);
  }
  return count;
}

using test::widened_by_one_step;

// The attributes every one of `names` has alike.
Attributes shared_of(const CategoryObjects& objects,
                     const std::vector<std::string>& names) {
  Attributes shared = objects.at(names.front());
  for (const auto& name : names) {
    const Attributes& a = objects.at(name);
    for (auto it = shared.begin(); it != shared.end();)
      it = a.count(it->first) && a.at(it->first) == it->second ? std::next(it)
                                                               : shared.erase(it);
  }
  return shared;
}

// The teacher answers every question asked from the hidden category, and
// the search runs again after each answer (as precon ask does). Always: the
// category learned never contradicts an answer, and an object told is not
// asked again. Where the hidden category is one of the hypotheses the
// values seen leave (by its members), it is the one learned at the end,
// within as many questions as there were hypotheses.
RC_GTEST_PROP(CategorySearch, AnsweringTheQuestionsEndsAtTheHiddenCategory, ()) {
  const CategoryObjects objects = random_objects();
  const Category hidden = random_category();
  const std::vector<std::string> inside = members(objects, hidden);
  RC_PRE(!inside.empty());
  CategoryEvidence evidence = random_choices(objects, inside).evidence;
  const std::vector<Category> hypotheses = stated_hypotheses(objects, evidence.seen);
  const bool reachable =
      std::any_of(hypotheses.begin(), hypotheses.end(),
                  [&](const Category& h) { return members(objects, h) == inside; });
  RC_TAG(reachable);
  CategorySearch found = search_category(evidence, objects);
  std::set<std::string> told;
  std::size_t asked = 0;
  while (found.ask) {
    const CategoryAsk& ask = *found.ask;
    RC_ASSERT(ask.yes > 0.0);
    RC_ASSERT(ask.yes < 1.0);
    RC_ASSERT(ask.hypotheses.size() >= 2u);
    RC_ASSERT(told.insert(ask.object).second);  // never asked twice
    RC_ASSERT(asked < objects.size());          // ends
    ++asked;
    if (in_category(objects.at(ask.object), hidden)) {
      evidence.fits.push_back(objects.find(ask.object)->first);
    } else {
      evidence.outside.push_back(objects.find(ask.object)->first);
    }
    found = search_category(evidence, objects);
    for (std::string_view fit : evidence.fits)
      RC_ASSERT(in_category(objects.find(fit)->second, found.category));
    for (std::string_view out : evidence.outside)
      RC_ASSERT(!in_category(objects.find(out)->second, found.category));
  }
  if (reachable) {
    RC_ASSERT(members(objects, found.category) == inside);
    RC_ASSERT(asked <= with_widenings(objects, hypotheses));
  }
}

// An attribute the values seen share by chance (tagged): a member of the
// hidden category does not have it, so no hypothesis the values seen leave
// takes that member in. The questions weigh the hypotheses widened by one
// step too (docs/parameters.md, "Asking the teacher"), so a teacher
// answering every question from the hidden category reaches it, or the
// answers say why not: every widening by one step of the category learned
// that takes in a member still left out takes in an object told not to fit
// as well (checked wherever two values or more were seen: one is a
// constant, never asked about). Always: a told fit is in the category
// learned, a told "does not fit" out, no object is asked about twice.
RC_GTEST_PROP(CategorySearch, AnAttributeSharedByChanceIsAskedAbout, ()) {
  const CategoryObjects objects = random_objects();
  const Category hidden = random_category();
  const std::vector<std::string> inside = members(objects, hidden);
  RC_PRE(!inside.empty());
  CategoryEvidence evidence = random_choices(objects, inside).evidence;
  const Attributes shared = shared_of(objects, evidence.seen);
  const bool by_chance =
      evidence.seen.size() >= 2u &&  // one value: a constant, never asked
      std::any_of(inside.begin(), inside.end(), [&](const std::string& name) {
        return !matches(objects.at(name), shared);
      });
  RC_TAG(by_chance ? "shared by chance" : "no attribute shared by chance");
  CategorySearch found = search_category(evidence, objects);
  std::set<std::string> told;
  while (found.ask) {
    const std::string object = found.ask->object;
    RC_ASSERT(found.ask->yes > 0.0);
    RC_ASSERT(found.ask->yes < 1.0);
    RC_ASSERT(told.insert(object).second);  // never asked twice, so it ends
    if (in_category(objects.at(object), hidden)) {
      evidence.fits.push_back(objects.find(object)->first);
    } else {
      evidence.outside.push_back(objects.find(object)->first);
    }
    found = search_category(evidence, objects);
    for (std::string_view fit : evidence.fits)
      RC_ASSERT(in_category(objects.find(fit)->second, found.category));
    for (std::string_view out : evidence.outside)
      RC_ASSERT(!in_category(objects.find(out)->second, found.category));
  }
  const std::vector<std::string> learned = members(objects, found.category);
  const bool reached = learned == inside;
  RC_TAG(reached ? "reached" : "why not said");
  if (reached || evidence.seen.size() < 2u) return;
  // Nothing outside the hidden category is taken in: each was asked about.
  for (const auto& name : learned) RC_ASSERT(in_category(objects.at(name), hidden));
  // Why not: every widening of the category by one step that takes in a
  // member left out takes in an object told not to fit, too.
  auto told_out = [&](const Category& widened) {
    return std::any_of(evidence.outside.begin(), evidence.outside.end(),
                       [&](std::string_view out) {
                         return in_category(objects.find(out)->second, widened);
                       });
  };
  for (const auto& name : inside) {
    if (in_category(objects.at(name), found.category)) continue;
    const Attributes& a = objects.at(name);
    for (const Category& widened : widened_by_one_step(found.category, a)) {
      if (!in_category(a, widened)) continue;
      RC_LOG() << name << " is left out, and a widening that takes it in is not told out";
      RC_ASSERT(told_out(widened));
    }
  }
}

// Four toys, two big and two small, and the two small ones taken, each
// with all four present: "small" shared by chance if the rule is any toy.
const CategoryObjects& big_and_small_toys() {
  static const CategoryObjects objects{{"big_car", {{"kind", "toy"}, {"size", "big"}}},
                                       {"big_duck", {{"kind", "toy"}, {"size", "big"}}},
                                       {"small_car", {{"kind", "toy"}, {"size", "small"}}},
                                       {"small_duck", {{"kind", "toy"}, {"size", "small"}}}};
  return objects;
}

CategoryEvidence the_small_toys_taken() {
  CategoryEvidence evidence;
  evidence.seen = {"small_duck", "small_car"};
  evidence.worlds = {{"big_car", "big_duck", "small_car", "small_duck"}};
  evidence.draws = {{0, 0}, {0, 1}};
  return evidence;
}

// Values seen all small by chance, the hidden rule "any toy": the values
// seen leave one hypothesis (a small toy), so before the widened ones there
// was nothing to ask. Widened, "a toy that is big or small" (both sizes)
// weighs (1/4 · 1/4) against (1/2 · 1/2) for the small toys, two of four
// present at each of the two choices: yes = (1/16) / (1/4 + 1/16) = 1/5, and
// the first big toy by name is asked about. Told it fits, the category is
// any toy, and nothing is left to ask.
TEST(CategorySearch, AnAttributeSharedByChanceIsTheFirstQuestion) {
  const CategoryObjects& objects = big_and_small_toys();
  CategoryEvidence evidence = the_small_toys_taken();
  CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}, {"size", "small"}}, {}, {}, {}}));
  EXPECT_EQ(found.alternatives, 0u);
  ASSERT_TRUE(found.ask);
  EXPECT_EQ(found.ask->object, "big_car");
  EXPECT_NEAR(found.ask->yes, 1.0 / 5, 1e-12);
  ASSERT_EQ(found.ask->hypotheses.size(), 2u);
  EXPECT_EQ(found.ask->hypotheses.back(),
            (Category{{{"kind", "toy"}}, "size", {"big", "small"}, {}}));
  evidence.fits = {"big_car"};
  found = search_category(evidence, objects);
  EXPECT_EQ(members(objects, found.category),
            (std::vector<std::string>{"big_car", "big_duck", "small_car", "small_duck"}));
  EXPECT_FALSE(found.ask);
}

// Told does not fit, the widened hypothesis is out, and the category stays
// the small toys, with nothing left to ask.
TEST(CategorySearch, AWidenedHypothesisToldOutIsNotAskedAgain) {
  const CategoryObjects& objects = big_and_small_toys();
  CategoryEvidence evidence = the_small_toys_taken();
  evidence.outside = {"big_car"};
  const CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}, {"size", "small"}}, {}, {}, {}}));
  EXPECT_FALSE(found.ask);
}

// Choices a preference explains (no draws left to weigh): nothing weighs a
// widened hypothesis, so none is asked about.
TEST(CategorySearch, WithoutDrawsNothingIsWidened) {
  const CategoryObjects objects{{"big_car", {{"kind", "toy"}, {"size", "big"}}},
                                {"small_car", {{"kind", "toy"}, {"size", "small"}}},
                                {"small_duck", {{"kind", "toy"}, {"size", "small"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"small_duck", "small_car"};
  const CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}, {"size", "small"}}, {}, {}, {}}));
  EXPECT_FALSE(found.ask);
}

// Equally likely hypotheses: the question splits them evenly, about the
// first object by name they disagree on.
TEST(CategorySearch, TheQuestionSplitsATie) {
  const CategoryObjects objects{
      {"blue_small", {{"kind", "toy"}, {"color", "blue"}, {"size", "small"}}},
      {"yellow_big", {{"kind", "toy"}, {"color", "yellow"}, {"size", "big"}}},
      {"red_small", {{"kind", "toy"}, {"color", "red"}, {"size", "small"}}},
      {"blue_medium", {{"kind", "toy"}, {"color", "blue"}, {"size", "medium"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"blue_small", "yellow_big"};
  evidence.worlds = {{"blue_small", "yellow_big", "red_small", "blue_medium"}};
  evidence.draws = {{0, 0}, {0, 1}};
  const CategorySearch found = search_category(evidence, objects);
  ASSERT_TRUE(found.ask);
  // Three hypotheses: any toy (product 4 x 4), blue or yellow (3 x 3), big
  // or small (3 x 3): weights 1/16, 1/9, 1/9 normalized.
  ASSERT_EQ(found.ask->hypotheses.size(), 3u);
  const double any = (1.0 / 16) / (1.0 / 16 + 2.0 / 9);
  EXPECT_NEAR(found.ask->weights.back(), any, 1e-12);
  // blue_medium: in "any" and "blue or yellow": 1 - any / 2 ... each object
  // in two of three: red_small (any, big or small), blue_medium (any, blue or
  // yellow), both (1/16 + 1/9) / total; the first by name is asked.
  EXPECT_EQ(found.ask->object, "blue_medium");
  EXPECT_NEAR(found.ask->yes, (1.0 / 16 + 1.0 / 9) / (1.0 / 16 + 2.0 / 9), 1e-12);
}

// Told: a fit widens the hypotheses as a value seen does, and a told "does
// not fit" rules out the hypotheses that take it in.
TEST(CategorySearch, ToldObjectsDecide) {
  const CategoryObjects objects{
      {"blue_small", {{"kind", "toy"}, {"color", "blue"}, {"size", "small"}}},
      {"yellow_big", {{"kind", "toy"}, {"color", "yellow"}, {"size", "big"}}},
      {"red_small", {{"kind", "toy"}, {"color", "red"}, {"size", "small"}}},
      {"blue_medium", {{"kind", "toy"}, {"color", "blue"}, {"size", "medium"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"blue_small", "yellow_big"};
  evidence.worlds = {{"blue_small", "yellow_big", "red_small", "blue_medium"}};
  evidence.draws = {{0, 0}, {0, 1}};
  evidence.outside = {"red_small"};
  CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}}));
  EXPECT_EQ(found.alternatives, 0u);
  EXPECT_FALSE(found.ask);  // only "blue or yellow" is left
  evidence.outside.clear();
  evidence.fits = {"red_small"};
  found = search_category(evidence, objects);
  // Blue, yellow or red; any toy; big or small: the narrowing on color now
  // takes red in, and "big or small" leaves out blue_medium.
  EXPECT_TRUE(in_category(objects.at("red_small"), found.category));
  ASSERT_TRUE(found.ask);
  EXPECT_EQ(found.ask->object, "blue_medium");
}

// Two narrowings that leave out one object each: the evidence does not say
// which; the first by attribute name is taken, and the other is said.
TEST(CategorySearch, ATieIsSaid) {
  const CategoryObjects objects{
      {"blue_small", {{"kind", "toy"}, {"color", "blue"}, {"size", "small"}}},
      {"yellow_big", {{"kind", "toy"}, {"color", "yellow"}, {"size", "big"}}},
      {"red_small", {{"kind", "toy"}, {"color", "red"}, {"size", "small"}}},
      {"blue_medium", {{"kind", "toy"}, {"color", "blue"}, {"size", "medium"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"blue_small", "yellow_big"};
  evidence.worlds = {{"blue_small", "yellow_big", "red_small", "blue_medium"}};
  evidence.draws = {{0, 0}, {0, 1}};
  const CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}}));
  EXPECT_EQ(found.alternatives, 1u);
  ASSERT_TRUE(found.alternative);
  EXPECT_EQ(*found.alternative, (Category{{{"kind", "toy"}}, "size", {"big", "small"}, {}}));
}

// The narrowing that leaves out more of the objects present where the
// choices were made is the likelier: no tie.
TEST(CategorySearch, TheLikelierNarrowingWins) {
  const CategoryObjects objects{
      {"blue_small", {{"kind", "toy"}, {"color", "blue"}, {"size", "small"}}},
      {"yellow_big", {{"kind", "toy"}, {"color", "yellow"}, {"size", "big"}}},
      {"red_small", {{"kind", "toy"}, {"color", "red"}, {"size", "small"}}},
      {"red_big", {{"kind", "toy"}, {"color", "red"}, {"size", "big"}}},
      {"blue_medium", {{"kind", "toy"}, {"color", "blue"}, {"size", "medium"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"blue_small", "yellow_big"};
  evidence.worlds = {{"blue_small", "yellow_big", "red_small", "red_big", "blue_medium"}};
  evidence.draws = {{0, 0}, {0, 1}};
  const CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}}, "color", {"blue", "yellow"}, {}}));
  EXPECT_EQ(found.alternatives, 0u);
}

// An object never present where a choice was made is no evidence: the
// category is not narrowed to leave it out, and the narrowing is said.
TEST(CategorySearch, AnObjectNeverPresentIsNoEvidence) {
  const CategoryObjects objects{{"blue", {{"kind", "toy"}, {"color", "blue"}}},
                                {"yellow", {{"kind", "toy"}, {"color", "yellow"}}},
                                {"red", {{"kind", "toy"}, {"color", "red"}}}};
  CategoryEvidence evidence;
  evidence.seen = {"blue", "yellow"};
  evidence.worlds = {{"blue"}, {"yellow"}};
  evidence.draws = {{0, 0}, {1, 1}};
  const CategorySearch found = search_category(evidence, objects);
  EXPECT_EQ(found.category, (Category{{{"kind", "toy"}}, {}, {}, {}}));
  EXPECT_EQ(found.alternatives, 1u);
}

// In words: explain says that the demonstrations fit another category too.
TEST(CategorySearch, ExplainSaysNotDetermined) {
  Task task;
  task.name = "test";
  task.catalogue.add(test::behavior("Clean", {test::object_parameter("toy")}));
  task.catalogue_given = true;
  task.objects = {
      test::object("blue_small", {{"kind", "toy"}, {"color", "blue"}, {"size", "small"}}),
      test::object("yellow_big", {{"kind", "toy"}, {"color", "yellow"}, {"size", "big"}}),
      test::object("red_small", {{"kind", "toy"}, {"color", "red"}, {"size", "small"}}),
      test::object("blue_medium", {{"kind", "toy"}, {"color", "blue"}, {"size", "medium"}})};
  for (const char* toy : {"blue_small", "yellow_big"}) {
    Demonstration d;
    Step s;
    s.behavior = "Clean";
    s.arguments.push_back(Argument{"toy", toy, {}, {}});
    d.steps.push_back(s);
    task.demonstrations.push_back(d);
  }
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* toy = model.find("Clean", "toy");
  ASSERT_NE(toy, nullptr);
  EXPECT_EQ(toy->alternatives, 1u);
  const std::vector<std::string> lines = describe_parameters(model, task);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(),
            "Clean's toy: a toy that is blue or yellow (2 of 4 toys seen, in 2 steps; not "
            "determined: also fits a toy that is big or small)");
}

// The nearest empty bowl taken in three scenes: the green bowl, present in
// each, was never the nearest empty one, and never taken. The object
// choice explains that among every bowl, so the green bowl is no evidence
// of "a bowl that is blue or red": the category stays "bowl", with the
// choice, and the narrowing is said as an alternative.
TEST(CategorySearch, ChoicesAPreferenceExplainsDoNotNarrow) {
  Task task;
  task.name = "test";
  task.catalogue.add(test::behavior("Take", {test::object_parameter("bowl")}));
  task.catalogue_given = true;
  for (const char* color : {"blue", "green", "red"})
    task.objects.push_back(
        test::object(std::string("bowl_") + color, {{"kind", "bowl"}, {"color", color}}));
  struct Seen {
    const char* taken;
    const char* empty[3];     // blue, green, red
    const char* distance[3];  // blue, green, red
  };
  const Seen scenes[] = {{"bowl_blue", {"true", "false", "true"}, {"10", "5", "20"}},
                         {"bowl_red", {"false", "true", "true"}, {"10", "30", "20"}},
                         {"bowl_blue", {"true", "true", "false"}, {"4", "9", "1"}}};
  for (const Seen& seen : scenes) {
    Demonstration d;
    StepState state;
    state.step = 0;
    const char* const names[3] = {"bowl_blue", "bowl_green", "bowl_red"};
    for (std::size_t b = 0; b < 3; ++b) {
      state.objects.push_back(ObjectState{
          names[b], {{"empty", seen.empty[b]}, {"distance", seen.distance[b]}}, {}});
    }
    d.states.push_back(state);
    Step step;
    step.behavior = "Take";
    step.arguments.push_back(Argument{"bowl", seen.taken, {}, {}});
    d.steps.push_back(step);
    task.demonstrations.push_back(d);
  }
  const ParameterModel model = learn_parameters(task);
  const LearnedParameter* bowl = model.find("Take", "bowl");
  ASSERT_NE(bowl, nullptr);
  EXPECT_EQ(bowl->category, (Category{{{"kind", "bowl"}}, {}, {}, {}}));
  ASSERT_TRUE(bowl->choice);
  EXPECT_EQ(bowl->choice->prefer,
            (std::vector<AttributeTest>{AttributeTest{"", "empty", "true", false}}));
  EXPECT_EQ(bowl->choice->order_by, "distance");
  EXPECT_FALSE(bowl->choice->descending);
  EXPECT_EQ(bowl->alternatives, 1u);
  ASSERT_TRUE(bowl->alternative);
  EXPECT_EQ(*bowl->alternative, (Category{{{"kind", "bowl"}}, "color", {"blue", "red"}, {}}));
}

// The worlds given as numbers among the objects (CategoryEvidence::
// world_numbers, as learn_parameters gives them), an object present that is
// not among them numbered SIZE_MAX, are the same evidence as their names:
// the same category, alternatives and question.
RC_GTEST_PROP(CategorySearch, NumberedWorldsAreTheirNames, ()) {
  const CategoryObjects objects = random_objects();
  const Category hidden = random_category();
  const std::vector<std::string> inside = members(objects, hidden);
  RC_PRE(!inside.empty());
  CategoryEvidence named = random_choices(objects, inside).evidence;
  const std::string stranger = "stranger";  // present, not among the objects
  for (auto& world : named.worlds) {
    if (*rc::gen::arbitrary<bool>()) world.push_back(stranger);
  }
  CategoryEvidence numbered = named;
  numbered.worlds.clear();
  for (const auto& world : named.worlds) {
    auto& numbers = numbered.world_numbers.emplace_back();
    for (std::string_view name : world) {
      const auto it = objects.find(name);
      numbers.push_back(it == objects.end() ? static_cast<std::size_t>(-1)
                                            : static_cast<std::size_t>(
                                                  std::distance(objects.begin(), it)));
    }
  }
  const CategorySearch by_names = search_category(named, objects);
  const CategorySearch by_numbers = search_category(numbered, objects);
  RC_ASSERT(by_numbers.category == by_names.category);
  RC_ASSERT(by_numbers.alternatives == by_names.alternatives);
  RC_ASSERT(by_numbers.alternative == by_names.alternative);
  RC_ASSERT(by_numbers.ask == by_names.ask);
}

}  // namespace
}  // namespace precon::detail
