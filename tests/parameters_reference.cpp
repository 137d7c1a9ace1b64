// The learner of parameters as it was before its worlds were numbered
// (stop 44; src/learn/parameters.cpp at main 70c93c9, with the category
// search of the same stop, learn/category_search.hpp): worlds as maps of
// strings. Kept only here, as the reference the numbered learner must equal
// on every task (tests/parameters_speed_test.cpp); not built into precon.
#include "tests/parameters_reference.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>

#include "learn/category_search.hpp"
#include "precon/util/error.hpp"

namespace precon::reference {
namespace {

using ObjectTable = std::map<std::string, Attributes, std::less<>>;

const Argument* argument_of(const Step& step, std::string_view name) {
  for (const auto& argument : step.arguments) {
    if (argument.name == name) return &argument;
  }
  return nullptr;
}

// The worlds before the steps (as state_before() computes them), made once
// for every learner: one world a stretch of steps between two recorded
// states, so a world is copied only where a state is recorded. Memory: the
// scenes and the states, as objects x attributes.
class Worlds {
 public:
  explicit Worlds(const Task& task) {
    // Every demonstration that records no state has the same world: every
    // declared object, made once.
    std::optional<std::size_t> unrecorded;
    for (const auto& demo : task.demonstrations) {
      offsets_.push_back(at_.size());
      if (demo.states.empty()) {
        if (!unrecorded) {
          unrecorded = worlds_.size();
          worlds_.push_back(initial_state(task.objects, demo.states));
        }
        scenes_.push_back(*unrecorded);
        at_.insert(at_.end(), demo.steps.size(), *unrecorded);
        continue;
      }
      scenes_.push_back(worlds_.size());
      worlds_.push_back(initial_state(task.objects, demo.states));
      std::size_t next = 0;
      for (std::size_t i = 0; i < demo.steps.size(); ++i) {
        bool copied = false;
        while (next < demo.states.size() && demo.states[next].step <= i) {
          if (demo.states[next].step != 0) {
            if (!copied) {
              WorldState copy = worlds_.back();
              worlds_.push_back(std::move(copy));
              copied = true;
            }
            apply_state(worlds_.back(), task.objects, demo.states[next]);
          }
          ++next;
        }
        at_.push_back(worlds_.size() - 1);
      }
    }
  }
  // The number of the world before step `step` of demonstration `demo`.
  [[nodiscard]] std::size_t index(std::size_t demo, std::size_t step) const {
    return at_[offsets_[demo] + step];
  }
  [[nodiscard]] const WorldState& world(std::size_t index) const {
    return worlds_[index];
  }
  [[nodiscard]] const WorldState& scene(std::size_t demo) const {
    return worlds_[scenes_[demo]];
  }
  [[nodiscard]] std::size_t size() const { return worlds_.size(); }

  // The facts of world `index` ("bowl_2's empty is true"), numbered in the
  // stated order of tests (object, attribute, value) over every world: made
  // once, the first time a learner tests the world.
  [[nodiscard]] const std::vector<std::uint32_t>& facts(std::size_t index) const {
    if (fact_tests_.empty() && !worlds_.empty()) number_facts();
    return facts_[index];
  }
  [[nodiscard]] const std::vector<AttributeTest>& fact_tests() const {
    if (fact_tests_.empty() && !worlds_.empty()) number_facts();
    return fact_tests_;
  }

 private:
  void number_facts() const {
    using Fact = std::tuple<std::string_view, std::string_view, std::string_view>;
    std::map<Fact, std::uint32_t> ids;
    facts_.assign(worlds_.size(), {});
    for (std::size_t w = 0; w < worlds_.size(); ++w) {
      for (const auto& [object, attributes] : worlds_[w]) {
        for (const auto& [key, value] : attributes) {
          auto it = ids.try_emplace(Fact{object, key, value},
                                    static_cast<std::uint32_t>(ids.size()));
          facts_[w].push_back(it.first->second);
        }
      }
    }
    std::vector<std::uint32_t> rank(ids.size());
    for (const auto& [fact, id] : ids) {
      rank[id] = static_cast<std::uint32_t>(fact_tests_.size());
      fact_tests_.push_back(AttributeTest{std::string(std::get<0>(fact)),
                                          std::string(std::get<1>(fact)),
                                          std::string(std::get<2>(fact)), false});
    }
    for (auto& facts : facts_) {
      for (auto& id : facts) id = rank[id];
      std::sort(facts.begin(), facts.end());
    }
  }

  std::vector<WorldState> worlds_;
  mutable std::vector<std::vector<std::uint32_t>> facts_;
  mutable std::vector<AttributeTest> fact_tests_;
  std::vector<std::size_t> scenes_;   // by demonstration
  std::vector<std::size_t> offsets_;  // by demonstration, into at_
  std::vector<std::size_t> at_;       // by step
};

bool has_states(const Task& task) {
  return std::any_of(task.demonstrations.begin(), task.demonstrations.end(),
                     [](const Demonstration& d) { return !d.states.empty(); });
}

// The objects a category is judged against: the task's declared ones, or,
// without a declaration, every object of the scenes and recorded states
// (with the attributes first recorded for it).
ObjectTable universe_of(const Task& task) {
  ObjectTable table;
  if (!task.objects.empty()) {
    for (const auto& object : task.objects) table.emplace(object.name, object.attributes);
    return table;
  }
  for (const auto& demo : task.demonstrations) {
    for (const auto& state : demo.states) {
      for (const auto& recorded : state.objects)
        table.emplace(recorded.object, recorded.attributes);
    }
  }
  // An object only named by a step: no attribute known.
  for (const auto& behavior : task.catalogue.behaviors()) {
    for (const auto& spec : behavior.parameters) {
      if (spec.kind != ParameterKind::object) continue;
      for (const auto& demo : task.demonstrations) {
        for (const auto& step : demo.steps) {
          if (step.behavior != behavior.id) continue;
          if (const Argument* given = argument_of(step, spec.name))
            table.try_emplace(given->value);
        }
      }
    }
  }
  return table;
}

// ---------------------------------------------------------------------------
// Categories: searched among the hypotheses the demonstrations leave
// (learn/category_search.hpp), from the values given, the objects present
// where each was given, and, for "every", the objects of a scene not done.

detail::CategoryEvidence category_evidence(const Task& task, const Worlds& worlds,
                                           std::string_view behavior,
                                           std::string_view name, bool every) {
  detail::CategoryEvidence evidence;
  evidence.every = every;
  std::map<std::string_view, std::size_t, std::less<>> known;  // -> evidence.seen
  std::map<std::size_t, std::size_t> numbered;  // a world's index -> evidence.worlds
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const auto& steps = task.demonstrations[d].steps;
    std::set<std::string_view, std::less<>> done;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Argument* given =
          steps[i].behavior == behavior ? argument_of(steps[i], name) : nullptr;
      if (!given) continue;
      auto [value, added] = known.try_emplace(given->value, evidence.seen.size());
      if (added) evidence.seen.push_back(given->value);
      if (every) {
        done.insert(given->value);
        continue;
      }
      auto [at, fresh] = numbered.try_emplace(worlds.index(d, i), evidence.worlds.size());
      if (fresh) {
        evidence.worlds.emplace_back().reserve(worlds.world(at->first).size());
        for (const auto& entry : worlds.world(at->first))
          evidence.worlds.back().push_back(entry.first);
      }
      evidence.draws.emplace_back(at->second, value->second);
    }
    if (!every) continue;
    for (const auto& entry : worlds.scene(d)) {
      if (!done.contains(entry.first)) evidence.outside.push_back(entry.first);
    }
  }
  return evidence;
}

std::size_t count_in(const ObjectTable& universe, const Category& category) {
  return static_cast<std::size_t>(std::count_if(
      universe.begin(), universe.end(),
      [&](const auto& entry) { return in_category(entry.second, category); }));
}

// ---------------------------------------------------------------------------
// Decision lists, over tests numbered in the order docs/parameters.md states:
// tests of the step's own arguments (TestTable) before tests of the world
// (Worlds::facts), each by subject, attribute and value.

constexpr std::size_t kNoWorld = std::numeric_limits<std::size_t>::max();

class TestTable;

// One decision: the tests true of its own step (`holds`), those of its
// world (Worlds::facts of world `world`, shared by the decisions made in
// it), and the value chosen.
struct Decision {
  std::vector<std::uint32_t> holds;  // ascending
  std::size_t world = kNoWorld;
  std::uint32_t target = 0;
};

// The tests are the argument tests, then the world's facts (numbered from
// `offset` on: the stated order puts the world after the arguments).
struct Decisions {
  std::vector<Decision> items;
  const Worlds* worlds = nullptr;
  std::uint32_t offset = 0;
};

class TestTable {
 public:
  std::uint32_t id(std::string_view subject, std::string_view attribute,
                   std::string_view value) {
    const std::tuple<std::string_view, std::string_view, std::string_view> wanted{
        subject, attribute, value};
    auto it = ids_.find(wanted);
    if (it != ids_.end()) return it->second;
    const auto id = static_cast<std::uint32_t>(ids_.size());
    ids_.emplace(Key{std::string(subject), std::string(attribute), std::string(value)},
                 id);
    return id;
  }
  // Renumbers every decision's tests by the stated order; the tests, in it.
  std::vector<AttributeTest> order(Decisions& decisions) const {
    std::vector<std::uint32_t> rank(ids_.size());
    std::vector<AttributeTest> tests;
    tests.reserve(ids_.size());
    for (const auto& [key, id] : ids_) {
      rank[id] = static_cast<std::uint32_t>(tests.size());
      tests.push_back(
          AttributeTest{std::get<0>(key), std::get<1>(key), std::get<2>(key), false});
    }
    auto renumber = [&](std::vector<std::uint32_t>& holds) {
      for (auto& test : holds) test = rank[test];
      std::sort(holds.begin(), holds.end());
      holds.erase(std::unique(holds.begin(), holds.end()), holds.end());
    };
    for (auto& decision : decisions.items) renumber(decision.holds);
    return tests;
  }

 private:
  using Key = std::tuple<std::string, std::string, std::string>;
  using View = std::tuple<std::string_view, std::string_view, std::string_view>;
  // Keys and views compared as views: the same order, and a lookup by view
  // without a string made (std::less<> would compare a tuple of strings with
  // one of views, which clang's libstdc++ tuple comparison does not take).
  struct KeyLess {
    using is_transparent = void;
    static View view(const Key& k) { return {std::get<0>(k), std::get<1>(k), std::get<2>(k)}; }
    static const View& view(const View& v) { return v; }
    template <typename A, typename B>
    bool operator()(const A& a, const B& b) const {
      return view(a) < view(b);
    }
  };
  std::map<Key, std::uint32_t, KeyLess> ids_;
};

// The tests of `decisions`, in the stated order: its argument tests (of
// `table`), then, when it tests the world, every world fact.
std::vector<AttributeTest> tests_of(Decisions& decisions, const TestTable& table) {
  std::vector<AttributeTest> tests = table.order(decisions);
  decisions.offset = static_cast<std::uint32_t>(tests.size());
  if (decisions.worlds) {
    const auto& facts = decisions.worlds->fact_tests();
    tests.insert(tests.end(), facts.begin(), facts.end());
  }
  return tests;
}

// Targets numbered by first appearance.
class Targets {
 public:
  std::uint32_t id(const std::string& value) {
    auto [it, added] = ids_.try_emplace(value, static_cast<std::uint32_t>(names_.size()));
    if (added) names_.push_back(value);
    return it->second;
  }
  [[nodiscard]] const std::string& name(std::uint32_t id) const { return names_[id]; }
  [[nodiscard]] std::size_t size() const { return names_.size(); }

 private:
  std::map<std::string, std::uint32_t, std::less<>> ids_;
  std::vector<std::string> names_;
};

// Greedy, a case at a time, each case one test: the first test (in the
// stated order) whose decisions all have one target and whose removal leaves
// one target for the rest (the list ends there: `otherwise`); else the test
// with one target covering the most decisions. Kept only when it reproduces
// every decision, has fewer cases than targets, and has fewer entries (cases
// and `otherwise`) than decisions: simpler than listing them. Cost: at most
// targets - 1 rounds, each O(tests true over the decisions left + tests).
std::optional<DecisionList> learn_list(const Decisions& all,
                                       const std::vector<AttributeTest>& tests,
                                       const Targets& targets) {
  const std::vector<Decision>& decisions = all.items;
  static const std::vector<std::uint32_t> kNone;
  auto world_of = [&](const Decision& d) -> const std::vector<std::uint32_t>& {
    return d.world == kNoWorld ? kNone : all.worlds->facts(d.world);
  };
  if (decisions.size() < 3 || targets.size() < 2) return std::nullopt;
  constexpr std::uint32_t kMixed = std::numeric_limits<std::uint32_t>::max();
  constexpr std::uint32_t kNoTarget = kMixed - 1;
  std::vector<char> alive(decisions.size(), 1);
  std::vector<std::size_t> left(targets.size(), 0);
  for (const auto& d : decisions) ++left[d.target];
  DecisionList list;
  list.decisions = decisions.size();
  std::vector<std::size_t> covered(tests.size());
  std::vector<std::uint32_t> target_of(tests.size());
  while (true) {
    const auto remaining = static_cast<std::size_t>(
        std::count_if(left.begin(), left.end(), [](std::size_t n) { return n > 0; }));
    if (remaining == 1) {
      const auto last = static_cast<std::size_t>(
          std::find_if(left.begin(), left.end(), [](std::size_t n) { return n > 0; }) -
          left.begin());
      list.otherwise = targets.name(static_cast<std::uint32_t>(last));
      break;
    }
    if (list.cases.size() + 1 >= targets.size()) return std::nullopt;
    std::fill(covered.begin(), covered.end(), 0);
    std::fill(target_of.begin(), target_of.end(), kNoTarget);
    for (std::size_t i = 0; i < decisions.size(); ++i) {
      if (!alive[i]) continue;
      auto count = [&](std::uint32_t t) {
        ++covered[t];
        if (target_of[t] == kNoTarget) {
          target_of[t] = decisions[i].target;
        } else if (target_of[t] != decisions[i].target) {
          target_of[t] = kMixed;
        }
      };
      for (std::uint32_t t : decisions[i].holds) count(t);
      for (std::uint32_t t : world_of(decisions[i])) count(all.offset + t);
    }
    std::optional<std::uint32_t> best;
    for (std::uint32_t t = 0; t < tests.size(); ++t) {
      if (covered[t] == 0 || target_of[t] >= kNoTarget) continue;
      const bool finishes = remaining == 2 && covered[t] == left[target_of[t]];
      if (finishes) {
        best = t;
        break;
      }
      if (!best || covered[t] > covered[*best]) best = t;
    }
    if (!best) return std::nullopt;
    const std::uint32_t chosen = *best;
    list.cases.push_back(
        DecisionCase{{tests[chosen]}, targets.name(target_of[chosen]), covered[chosen]});
    for (std::size_t i = 0; i < decisions.size(); ++i) {
      if (!alive[i]) continue;
      const auto& own = decisions[i].holds;
      const auto& world = world_of(decisions[i]);
      if (chosen < all.offset
              ? std::binary_search(own.begin(), own.end(), chosen)
              : std::binary_search(world.begin(), world.end(), chosen - all.offset)) {
        alive[i] = 0;
        --left[decisions[i].target];
      }
    }
  }
  if (list.cases.size() + 1 >= decisions.size()) return std::nullopt;
  list.correct = decisions.size();
  return list;
}

// ---------------------------------------------------------------------------
// One behavior's parameter: its uses across the demonstrations.

struct Use {
  std::size_t demo = 0;
  std::size_t step = 0;
  std::string value;
};

std::vector<Use> uses_of(const Task& task, std::string_view behavior,
                         std::string_view name) {
  std::vector<Use> uses;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const auto& steps = task.demonstrations[d].steps;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].behavior != behavior) continue;
      if (const Argument* argument = argument_of(steps[i], name)) {
        uses.push_back(Use{d, i, argument->value});
      }
    }
  }
  return uses;
}

std::vector<std::string> distinct_in_order(const std::vector<Use>& uses) {
  std::vector<std::string> seen;
  std::set<std::string, std::less<>> known;
  for (const auto& use : uses) {
    if (known.insert(use.value).second) seen.push_back(use.value);
  }
  return seen;
}

void learn_number(LearnedParameter& learned, const std::vector<Use>& uses,
                  const ParameterSpec& spec) {
  learned.unit = spec.unit;
  Amount sum;
  std::int64_t count = 0;
  for (const auto& use : uses) {
    std::optional<Amount> value = attribute_number(use.value);
    if (!value) continue;  // validate() rejects it; nothing to learn of it
    if (!learned.low || *value < *learned.low) learned.low = *value;
    if (!learned.high || *value > *learned.high) learned.high = *value;
    sum += *value;
    ++count;
  }
  if (count == 0) return;
  // The mean, exactly: sum / count.
  const std::int64_t g = std::gcd(sum.num(), count);
  std::int64_t den = 0;
  if (__builtin_mul_overflow(sum.den(), count / g, &den)) {
    throw InputError("the mean of the numbers given to " + learned.behavior + "'s " +
                     learned.name + " does not fit 64 bits");
  }
  learned.target = Amount(sum.num() / g, den);
}

// The decisions of one object or number parameter for a rule: the tests
// true at each step (of the arguments declared before it, and, with
// `world`, of every object present) and the value given.
Decisions rule_decisions(const Task& task, const Worlds& worlds,
                         const BehaviorSpec& behavior, std::size_t parameter, bool world,
                         TestTable& tests, Targets& targets) {
  Decisions decisions;
  if (world) decisions.worlds = &worlds;
  const std::string& name = behavior.parameters[parameter].name;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const auto& steps = task.demonstrations[d].steps;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Step& step = steps[i];
      if (step.behavior != behavior.id) continue;
      const Argument* given = argument_of(step, name);
      if (!given) continue;
      const std::size_t index = worlds.index(d, i);
      const WorldState& state = worlds.world(index);
      Decision decision;
      decision.target = targets.id(given->value);
      for (std::size_t q = 0; q < parameter; ++q) {
        const ParameterSpec& earlier = behavior.parameters[q];
        if (earlier.kind != ParameterKind::object) continue;
        const Argument* other = argument_of(step, earlier.name);
        if (!other) continue;
        auto object = state.find(other->value);
        if (object == state.end()) continue;
        for (const auto& [key, value] : object->second) {
          decision.holds.push_back(tests.id(earlier.name, key, value));
        }
      }
      if (world) decision.world = index;
      decisions.items.push_back(std::move(decision));
    }
  }
  return decisions;
}

std::optional<DecisionList> learn_rule(const Task& task, const Worlds& worlds,
                                       const BehaviorSpec& behavior,
                                       std::size_t parameter, bool world) {
  TestTable table;
  Targets targets;
  Decisions decisions =
      rule_decisions(task, worlds, behavior, parameter, world, table, targets);
  const std::vector<AttributeTest> tests = tests_of(decisions, table);
  return learn_list(decisions, tests, targets);
}

// ---------------------------------------------------------------------------
// Object choices: which of the objects of the category present the teacher
// took, where two or more were.

struct ChoiceDecision {
  // The candidates' attributes, by name (in Worlds, which outlive them).
  std::vector<const Attributes*> copies;
  std::size_t chosen = 0;  // index in copies
  std::size_t first_not_used = 0;
};

struct Preference {
  std::optional<std::pair<std::string, std::string>> prefer;
  std::string order_by;
  bool descending = false;
  [[nodiscard]] int parts() const {
    return (prefer ? 1 : 0) + (order_by.empty() ? 0 : 1);
  }
};

// The candidate `preference` takes, or nullopt when it takes none for
// certain: none meets the test, several are left with no order, an order
// attribute missing or not a number, or a tie. (So a learned choice never
// relies on a tie-break.)
std::optional<std::size_t> predict(const ChoiceDecision& decision,
                                   const Preference& preference) {
  std::optional<std::size_t> best;
  std::optional<Amount> best_key;
  std::size_t left = 0;
  bool tie = false;
  for (std::size_t c = 0; c < decision.copies.size(); ++c) {
    const Attributes& attributes = *decision.copies[c];
    if (preference.prefer) {
      auto it = attributes.find(preference.prefer->first);
      if (it == attributes.end() || it->second != preference.prefer->second) continue;
    }
    ++left;
    if (preference.order_by.empty()) {
      best = c;
      continue;
    }
    auto it = attributes.find(preference.order_by);
    if (it == attributes.end()) return std::nullopt;
    std::optional<Amount> key = attribute_number(it->second);
    if (!key) return std::nullopt;
    if (!best_key || (preference.descending ? *key > *best_key : *key < *best_key)) {
      best = c;
      best_key = key;
      tie = false;
    } else if (*key == *best_key) {
      tie = true;
    }
  }
  if (left == 0 || tie || (preference.order_by.empty() && left != 1)) return std::nullopt;
  return best;
}

std::vector<ChoiceDecision> choice_decisions(const Task& task, const Worlds& worlds,
                                             const std::string& behavior,
                                             const std::string& name,
                                             const Category& category, bool quantified) {
  std::vector<ChoiceDecision> decisions;
  // The objects of the category in a world, found once for the steps that
  // share the world (a stretch between two recorded states; every
  // demonstration that records none).
  std::size_t members_of = kNoWorld;
  std::vector<const WorldState::value_type*> members;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const auto& steps = task.demonstrations[d].steps;
    std::set<std::string_view, std::less<>> used;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Step& step = steps[i];
      if (step.behavior != behavior) continue;
      const Argument* given = argument_of(step, name);
      if (!given) continue;
      if (const std::size_t index = worlds.index(d, i); index != members_of) {
        members.clear();
        for (const auto& entry : worlds.world(index)) {
          if (in_category(entry.second, category)) members.push_back(&entry);
        }
        members_of = index;
      }
      ChoiceDecision decision;
      std::optional<std::size_t> chosen;
      std::optional<std::size_t> first_not_used;
      for (const auto* member : members) {
        const auto& [object, attributes] = *member;
        if (quantified && used.contains(object) && object != given->value) continue;
        if (object == given->value) chosen = decision.copies.size();
        if (!first_not_used && !used.contains(object))
          first_not_used = decision.copies.size();
        decision.copies.push_back(&attributes);
      }
      used.insert(given->value);
      if (!chosen || decision.copies.size() < 2) continue;
      decision.chosen = *chosen;
      decision.first_not_used = first_not_used.value_or(0);
      decisions.push_back(std::move(decision));
    }
  }
  return decisions;
}

// The simplest preference (fewest parts; then the stated order: no test
// before a test, tests by attribute and value, then the order attribute by
// name, least before most) that reproduces every choice, kept when it
// reproduces more than taking the first object not used (by name) does.
// Search: (1 + tests on the candidates' non-number attributes) x (1 + 2 x
// their number attributes) preferences, each over every decision's
// candidates.
std::optional<ObjectChoice> learn_choice(const Task& task, const Worlds& worlds,
                                         const std::string& behavior,
                                         const std::string& name,
                                         const Category& category, bool quantified) {
  const std::vector<ChoiceDecision> decisions =
      choice_decisions(task, worlds, behavior, name, category, quantified);
  if (decisions.empty()) return std::nullopt;
  std::set<std::pair<std::string, std::string>> tests;
  std::set<std::string> orders;
  std::set<const Attributes*> read;  // candidates shared by the steps of one world
  for (const auto& decision : decisions) {
    for (const Attributes* attributes : decision.copies) {
      if (!read.insert(attributes).second) continue;
      for (const auto& [key, value] : *attributes) {
        if (attribute_number(value)) {
          orders.insert(key);
        } else if (!category.shared.contains(key)) {
          tests.emplace(key, value);
        }
      }
    }
  }
  std::vector<Preference> preferences;
  std::vector<std::optional<std::pair<std::string, std::string>>> prefers{std::nullopt};
  for (const auto& test : tests) prefers.emplace_back(test);
  for (const auto& prefer : prefers) {
    if (prefer) preferences.push_back(Preference{prefer, "", false});
    for (const auto& order : orders) {
      preferences.push_back(Preference{prefer, order, false});
      preferences.push_back(Preference{prefer, order, true});
    }
  }
  std::stable_sort(
      preferences.begin(), preferences.end(),
      [](const Preference& a, const Preference& b) { return a.parts() < b.parts(); });
  std::size_t baseline = 0;
  for (const auto& decision : decisions) {
    if (decision.first_not_used == decision.chosen) ++baseline;
  }
  if (baseline == decisions.size()) return std::nullopt;
  for (const auto& preference : preferences) {
    const bool all = std::all_of(
        decisions.begin(), decisions.end(),
        [&](const ChoiceDecision& d) { return predict(d, preference) == d.chosen; });
    if (!all) continue;
    ObjectChoice choice;
    if (preference.prefer) {
      choice.prefer.push_back(
          AttributeTest{"", preference.prefer->first, preference.prefer->second, false});
    }
    choice.order_by = preference.order_by;
    choice.descending = preference.descending;
    choice.correct = decisions.size();
    choice.decisions = decisions.size();
    return choice;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Quantifiers: in every demonstration the behavior was done once for each
// object of a category present in its scene, and for no other.

// "the others": a category narrowed to several values of its varying
// attribute, where one other value exists among the objects with its shared
// attributes, reads shorter as excluding that one.
Category as_exclusion(Category category, const ObjectTable& universe) {
  if (category.varying.empty() || category.values.size() < 2) return category;
  std::set<std::string> others;
  for (const auto& [name, attributes] : universe) {
    if (!matches(attributes, category.shared)) continue;
    auto it = attributes.find(category.varying);
    if (it == attributes.end()) return category;  // "not yellow" would take it in
    if (std::find(category.values.begin(), category.values.end(), it->second) ==
        category.values.end()) {
      others.insert(it->second);
    }
  }
  if (others.size() != 1) return category;
  category.excluded.emplace(category.varying, *others.begin());
  category.varying.clear();
  category.values.clear();
  return category;
}

std::optional<Quantifier> learn_quantifier(const Task& task, const Worlds& worlds,
                                           const std::string& behavior,
                                           const std::string& name,
                                           const ObjectTable& universe) {
  std::vector<std::set<std::string_view, std::less<>>> done(task.demonstrations.size());
  std::vector<std::string> seen;
  std::set<std::string, std::less<>> known;
  std::size_t showing = 0;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    for (const auto& step : task.demonstrations[d].steps) {
      if (step.behavior != behavior) continue;
      const Argument* given = argument_of(step, name);
      if (!given || !done[d].insert(given->value).second) return std::nullopt;  // twice
      if (known.insert(given->value).second) seen.push_back(given->value);
    }
    if (!done[d].empty()) ++showing;
  }
  if (showing < 2 || seen.size() < 2) return std::nullopt;
  // Judged against the universe, which holds every object of the scenes.
  Category category = as_exclusion(
      detail::search_category(category_evidence(task, worlds, behavior, name, true), universe)
          .category,
      universe);
  Quantifier quantifier{behavior, name, category, task.demonstrations.size(), {}};
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    std::size_t present = 0;
    for (const auto& [object, attributes] : worlds.scene(d)) {
      if (!in_category(attributes, category)) continue;
      if (!done[d].contains(object)) return std::nullopt;  // one left out
      ++present;
    }
    if (present != done[d].size())
      return std::nullopt;  // one not of the category, or absent
    quantifier.counts.push_back(present);
  }
  return quantifier;
}

// ---------------------------------------------------------------------------
// Behavior choices: behaviors never done in the same demonstration, chosen
// by the world before the first step of the one done.

std::vector<std::vector<std::string>> exclusive_groups(const Task& task) {
  const auto& behaviors = task.catalogue.behaviors();
  const std::size_t n = behaviors.size();
  std::vector<char> together(n * n, 0);
  std::vector<char> occurs(n, 0);
  std::vector<std::size_t> present;
  for (const auto& demo : task.demonstrations) {
    std::set<std::size_t> in_demo;
    for (const auto& step : demo.steps) {
      if (auto index = task.catalogue.index_of(step.behavior)) in_demo.insert(*index);
    }
    present.assign(in_demo.begin(), in_demo.end());
    for (std::size_t a : present) {
      occurs[a] = 1;
      for (std::size_t b : present) together[a * n + b] = 1;
    }
  }
  // Greedy in catalogue order: a behavior joins the first group none of
  // whose members it was ever done with.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t a = 0; a < n; ++a) {
    if (!occurs[a]) continue;
    bool placed = false;
    for (auto& group : groups) {
      if (std::none_of(group.begin(), group.end(),
                       [&](std::size_t b) { return together[a * n + b]; })) {
        group.push_back(a);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({a});
  }
  std::vector<std::vector<std::string>> named;
  for (const auto& group : groups) {
    if (group.size() < 2) continue;
    std::vector<std::string> ids;
    for (std::size_t b : group) ids.push_back(behaviors[b].id);
    named.push_back(std::move(ids));
  }
  return named;
}

std::optional<BehaviorChoice> learn_behavior_choice(
    const Task& task, const Worlds& worlds, const std::vector<std::string>& options) {
  TestTable table;
  Targets targets;
  Decisions decisions;
  decisions.worlds = &worlds;
  for (std::size_t d = 0; d < task.demonstrations.size(); ++d) {
    const auto& steps = task.demonstrations[d].steps;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::string& behavior = steps[i].behavior;
      if (std::find(options.begin(), options.end(), behavior) == options.end()) continue;
      Decision decision;
      decision.target = targets.id(behavior);
      decision.world = worlds.index(d, i);
      decisions.items.push_back(std::move(decision));
      break;  // the first step of the one done
    }
  }
  const std::vector<AttributeTest> tests = tests_of(decisions, table);
  std::optional<DecisionList> rule = learn_list(decisions, tests, targets);
  if (!rule) return std::nullopt;
  return BehaviorChoice{options, *rule};
}

// ---------------------------------------------------------------------------

void set_category(LearnedParameter& learned, detail::CategorySearch search) {
  learned.category = std::move(search.category);
  learned.alternatives = search.alternatives;
  learned.alternative = std::move(search.alternative);
  learned.ask = learned.constant ? std::nullopt : std::move(search.ask);
}

LearnedParameter learn_one(const Task& task, const Worlds& worlds,
                           const BehaviorSpec& behavior, std::size_t parameter,
                           const std::vector<Use>& uses, const ObjectTable& universe,
                           const Quantifier* quantifier) {
  const ParameterSpec& spec = behavior.parameters[parameter];
  LearnedParameter learned;
  learned.behavior = behavior.id;
  learned.name = spec.name;
  learned.kind = spec.kind;
  learned.uses = uses.size();
  learned.seen = distinct_in_order(uses);
  if (learned.seen.size() == 1) learned.constant = learned.seen.front();
  if (spec.kind == ParameterKind::number) {
    learn_number(learned, uses, spec);
    if (!learned.constant)
      learned.rule = learn_rule(task, worlds, behavior, parameter, false);
    if (!learned.constant && !learned.rule) {
      learned.rule = learn_rule(task, worlds, behavior, parameter, true);
    }
    return learned;
  }
  detail::CategoryEvidence evidence =
      category_evidence(task, worlds, behavior.id, spec.name, quantifier != nullptr);
  set_category(learned, detail::search_category(evidence, universe));
  // Evidence: how many of the objects with the shared attributes were seen.
  learned.available = count_in(universe, Category{learned.category.shared, {}, {}, {}});
  learned.any = learned.available == learned.seen.size();
  if (learned.constant) return learned;
  // What the step itself says (an earlier argument), then which of the
  // qualifying objects, then the world naming the value; a quantified
  // parameter's value is "each one": no rule names it.
  learned.rule = learn_rule(task, worlds, behavior, parameter, false);
  if (!learned.rule) {
    learned.choice = learn_choice(task, worlds, behavior.id, spec.name, learned.category,
                                  quantifier != nullptr);
    // Choices a preference explains were not made at random among the
    // category's objects: the objects not taken are then no evidence of a
    // narrower category, when the preference explains the choices among
    // every object with the shared attributes too (docs/parameters.md).
    const Category broad{learned.category.shared, {}, {}, {}};
    if (learned.choice && !quantifier && learned.category != broad) {
      if (auto explained = learn_choice(task, worlds, behavior.id, spec.name, broad, false)) {
        evidence.draws.clear();
        set_category(learned, detail::search_category(evidence, universe));
        learned.choice = std::move(explained);
      }
    }
  }
  if (!learned.rule && !learned.choice && !quantifier) {
    learned.rule = learn_rule(task, worlds, behavior, parameter, true);
  }
  return learned;
}

ParameterModel learn(const Task& task) {
  ParameterModel model;
  const bool any_parameter =
      std::any_of(task.catalogue.behaviors().begin(), task.catalogue.behaviors().end(),
                  [](const BehaviorSpec& b) { return !b.parameters.empty(); });
  const bool states = has_states(task);
  if (!any_parameter && !states) return model;
  const Worlds worlds(task);
  if (any_parameter) {
    const ObjectTable universe = universe_of(task);
    for (const auto& behavior : task.catalogue.behaviors()) {
      for (const auto& spec : behavior.parameters) {
        if (spec.kind != ParameterKind::object) continue;
        if (auto q = learn_quantifier(task, worlds, behavior.id, spec.name, universe)) {
          model.quantifiers.push_back(std::move(*q));
          break;  // one quantifier a behavior
        }
      }
      for (std::size_t p = 0; p < behavior.parameters.size(); ++p) {
        std::vector<Use> uses = uses_of(task, behavior.id, behavior.parameters[p].name);
        if (uses.empty()) continue;
        const Quantifier* q = model.quantifier(behavior.id);
        if (q && q->parameter != behavior.parameters[p].name) q = nullptr;
        model.parameters.push_back(
            learn_one(task, worlds, behavior, p, uses, universe, q));
      }
    }
  }
  if (states) {
    for (const auto& options : exclusive_groups(task)) {
      if (auto choice = learn_behavior_choice(task, worlds, options)) {
        model.choices.push_back(std::move(*choice));
      }
    }
  }
  return model;
}

}  // namespace

ParameterModel learn_parameters(const Task& task) { return learn(task); }

}  // namespace precon::reference
