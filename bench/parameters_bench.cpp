// Learning the hidden rules of generated tasks (issue 36; docs/learning.md,
// "Parameters: how many demonstrations"): tasks of `precon generate
// --parameters` (tools/generate_parameters.hpp), learned by
// learn_parameters, compared with the rules they were made with.
//
//   precon_parameters_bench --accuracy
//       for 1 to 8 demonstrations, on a grid of items (8, 16, 32) and
//       attributes (2, 3, 4) with 3 values each: the share of tasks (seeds
//       1..T) whose learned rule equals the hidden one, for each rule, for
//       all five at once, and for all five giving the same answers on the
//       task's objects, what the demonstrations determine, and the
//       categories learned wrong without a word that they are not
//       determined; then the fewest demonstrations that reach 90%; then,
//       after 6 demonstrations, the same with 0 to 3 category questions
//       answered from the hidden rules.
//   precon_parameters_bench [Google Benchmark flags]
//       learning's speed per event on the generated logs (Model::learn and
//       learn_parameters), against the same logs without arguments, states
//       or objects: BM_LearnParameterized/N and BM_LearnWithoutArguments/N
//       (and BM_LearnParametersOnly/N, learn_parameters' share;
//       BM_ModelLearnParameterized/N, Model::learn's); and the whole path
//       from text, the task file read, Model::learn and learn_parameters:
//       BM_ReadAndLearnParameterized/N against
//       BM_ReadAndLearnWithoutArguments/N; and what bounds their ratio: a
//       minimal pass over each file's bytes, BM_MinimalPassParameterized/N
//       (with the worlds' facts per event) and
//       BM_MinimalPassWithoutArguments/N.
//
// PRECON_BENCH_SCALE=quick (the default; CI, seconds) has T = 10 and
// N = 1,000 demonstrations; PRECON_BENCH_SCALE=full, T = 100 and N up to
// 10,000. PRECON_BENCH_FIRST_SEED=F (default 1) makes the accuracy tables'
// tasks seeds F..F+T-1 (101 for the held-out range of docs/learning.md).
//
// "Equal" is equal in meaning over the attributes' values (the generator's
// vocabulary, the values the rules name, and none): a category that admits
// exactly the same attribute values, a decision list that gives the same
// answer for every item, a choice with the same tests and order, a number's
// range with the same ends.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/amount.hpp"
#include "tools/generate_parameters.hpp"

namespace {

using precon::Attributes;
using precon::AttributeTest;
using precon::Category;
using precon::DecisionList;
using precon::LearnedParameter;
using precon::ParameterGenerateOptions;
using precon::ParameterModel;
using precon::ParameterTaskGenerator;

bool full_scale() {
  const char* scale = std::getenv("PRECON_BENCH_SCALE");
  return scale != nullptr && std::strcmp(scale, "full") == 0;
}

// The accuracy tables' first seed (PRECON_BENCH_FIRST_SEED, default 1): the
// tasks are seeds F..F+T-1, so that another range checks held-out tasks.
std::size_t first_seed() {
  const char* text = std::getenv("PRECON_BENCH_FIRST_SEED");
  if (text == nullptr || *text == '\0') return 1;
  char* end = nullptr;
  const unsigned long long seed = std::strtoull(text, &end, 10);
  if (*end != '\0' || seed == 0) {
    std::fprintf(
        stderr, "PRECON_BENCH_FIRST_SEED: expected a positive integer, got '%s'\n", text);
    std::exit(2);
  }
  return static_cast<std::size_t>(seed);
}

// ----- Equal in meaning.

// The values each attribute may take in a comparison: the generator's
// vocabulary for it, the values either side names, and "" (absent).
using Space = std::map<std::string, std::vector<std::string>>;

void add_value(Space& space, const std::string& attribute, const std::string& value,
               std::size_t values) {
  auto [it, fresh] = space.try_emplace(attribute);
  if (fresh) {
    it->second.push_back("");
    for (std::size_t a = 0; a < precon::kMaxGeneratedAttributes; ++a) {
      if (precon::generated_attribute_name(a) != attribute) continue;
      for (const auto& v : precon::generated_attribute_values(a, values))
        it->second.push_back(v);
    }
  }
  if (std::find(it->second.begin(), it->second.end(), value) == it->second.end())
    it->second.push_back(value);
}

void add_category(Space& space, const Category& c, std::size_t values) {
  for (const auto& [key, value] : c.shared) add_value(space, key, value, values);
  for (const auto& [key, value] : c.excluded) add_value(space, key, value, values);
  for (const auto& value : c.values) add_value(space, c.varying, value, values);
}

// Calls `visit` with every combination of the space's values (absent ones
// left out of the attributes).
void for_each_combination(const Space& space,
                          const std::function<void(const Attributes&)>& visit) {
  std::vector<std::pair<std::string, std::vector<std::string>>> axes(space.begin(),
                                                                     space.end());
  std::vector<std::size_t> at(axes.size(), 0);
  while (true) {
    Attributes attributes;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::string& value = axes[i].second[at[i]];
      if (!value.empty()) attributes[axes[i].first] = value;
    }
    visit(attributes);
    std::size_t i = 0;
    while (i < axes.size() && ++at[i] == axes[i].second.size()) at[i++] = 0;
    if (i == axes.size()) return;
  }
}

bool same_category(const Category& a, const Category& b, std::size_t values) {
  if (a == b) return true;
  Space space;
  add_category(space, a, values);
  add_category(space, b, values);
  bool same = true;
  for_each_combination(space, [&](const Attributes& attributes) {
    same = same && precon::in_category(attributes, a) == precon::in_category(attributes, b);
  });
  return same;
}

bool test_holds(const AttributeTest& t, const Attributes& attributes) {
  auto it = attributes.find(t.attribute);
  return (it != attributes.end() && it->second == t.value) != t.negated;
}

// The answer of a decision list whose tests are all on the step's `item`.
std::string decide(const DecisionList& list, const Attributes& item) {
  for (const auto& c : list.cases) {
    bool all = true;
    for (const auto& t : c.when) all = all && test_holds(t, item);
    if (all) return c.then;
  }
  return list.otherwise;
}

bool same_decisions(const DecisionList& a, const DecisionList& b, std::size_t values) {
  Space space;
  for (const DecisionList* list : {&a, &b}) {
    for (const auto& c : list->cases) {
      for (const auto& t : c.when) {
        if (t.subject != "item") return false;  // the hidden rule reads the item only
        add_value(space, t.attribute, t.value, values);
      }
    }
  }
  bool same = true;
  for_each_combination(space, [&](const Attributes& item) {
    same = same && decide(a, item) == decide(b, item);
  });
  return same;
}

bool same_tests(std::vector<AttributeTest> a, std::vector<AttributeTest> b) {
  auto key = [](const AttributeTest& t) {
    return t.subject + '\n' + t.attribute + '\n' + t.value + (t.negated ? "!" : "");
  };
  auto order = [&](const AttributeTest& x, const AttributeTest& y) { return key(x) < key(y); };
  std::sort(a.begin(), a.end(), order);
  std::sort(b.begin(), b.end(), order);
  return a == b;
}

const LearnedParameter* find(const ParameterModel& model, const std::string& behavior,
                             const std::string& name) {
  for (const auto& p : model.parameters) {
    if (p.behavior == behavior && p.name == name) return &p;
  }
  return nullptr;
}

// The five hidden rules, in the order of the table's columns.
constexpr std::size_t kRules = 5;
const char* const kRuleNames[kRules] = {"choice", "category", "number", "quantifier",
                                        "argument"};

std::array<bool, kRules> rules_learned(const ParameterTaskGenerator& g,
                                       const ParameterModel& learned) {
  const ParameterModel& hidden = g.hidden();
  const std::size_t v = g.options().values;
  std::array<bool, kRules> out{};
  const LearnedParameter* take = find(learned, "Take", "item");
  const LearnedParameter* hidden_take = find(hidden, "Take", "item");
  out[0] = take != nullptr && take->choice && take->choice->order_by == hidden_take->choice->order_by &&
           take->choice->descending == hidden_take->choice->descending &&
           same_tests(take->choice->prefer, hidden_take->choice->prefer);
  const LearnedParameter* push = find(learned, "Push", "item");
  out[1] = push != nullptr &&
           same_category(push->category, find(hidden, "Push", "item")->category, v);
  const LearnedParameter* distance = find(learned, "Push", "distance");
  const LearnedParameter* hidden_distance = find(hidden, "Push", "distance");
  out[2] = distance != nullptr && distance->low == hidden_distance->low &&
           distance->high == hidden_distance->high;
  const precon::Quantifier* put = nullptr;
  for (const auto& q : learned.quantifiers) {
    if (q.behavior == "Put" && q.parameter == "item") put = &q;
  }
  out[3] = put != nullptr && same_category(put->category, hidden.quantifiers.at(0).category, v);
  const LearnedParameter* place = find(learned, "Sort", "place");
  out[4] = place != nullptr && place->rule &&
           same_decisions(*place->rule, *find(hidden, "Sort", "place")->rule, v);
  return out;
}

// Whether every rule gives the same answers on the task's own objects (its
// scenes are drawn from them): a learned category may name an attribute
// that the hidden one does not but that every object of it has.
bool same_on_objects(const ParameterTaskGenerator& g, const ParameterModel& learned,
                     const std::array<bool, kRules>& exact) {
  const ParameterModel& hidden = g.hidden();
  const auto& objects = g.header().objects;
  auto same_members = [&](const Category& a, const Category& b) {
    return std::all_of(objects.begin(), objects.end(), [&](const precon::WorldObject& o) {
      return precon::in_category(o.attributes, a) == precon::in_category(o.attributes, b);
    });
  };
  const LearnedParameter* push = find(learned, "Push", "item");
  bool category = exact[1] || (push != nullptr &&
                               same_members(push->category, find(hidden, "Push", "item")->category));
  bool quantifier = exact[3];
  for (const auto& q : learned.quantifiers) {
    if (q.behavior == "Put" && q.parameter == "item")
      quantifier = quantifier || same_members(q.category, hidden.quantifiers.at(0).category);
  }
  const LearnedParameter* place = find(learned, "Sort", "place");
  bool argument = exact[4];
  if (!argument && place != nullptr && place->rule) {
    const DecisionList& rule = *find(hidden, "Sort", "place")->rule;
    bool only_items = true;
    for (const auto& c : place->rule->cases) {
      for (const auto& t : c.when) only_items = only_items && t.subject == "item";
    }
    argument = only_items && std::all_of(objects.begin(), objects.end() - 2,
                                         [&](const precon::WorldObject& o) {
                                           return decide(*place->rule, o.attributes) ==
                                                  decide(rule, o.attributes);
                                         });
  }
  return exact[0] && category && exact[2] && quantifier && argument;
}

// ----- What the demonstrations determine: an upper bound for any learner.

Attributes common_attributes(const std::vector<const Attributes*>& objects) {
  if (objects.empty()) return {};
  Attributes common = *objects.front();
  for (const Attributes* o : objects) {
    for (auto it = common.begin(); it != common.end();) {
      auto found = o->find(it->first);
      it = found != o->end() && found->second == it->second ? std::next(it) : common.erase(it);
    }
  }
  return common;
}

const std::string& argument_value(const precon::Step& step, const std::string& name) {
  for (const auto& a : step.arguments) {
    if (a.name == name) return a.value;
  }
  static const std::string kNone;
  return kNone;
}

// Whether the demonstrations leave one rule of each kind (Push's category
// and Put's quantifier; all five): Push's items seen
// share exactly the category's attributes (and show its colors), both ends
// of the distance seen, Put's objects share exactly its category (and were
// done a different number of times in two demonstrations), a choice where the nearest candidate was not
// empty and one among two empty ones, and Sort's places told apart by the
// item's color and by no other single test.
// Whether an attribute other than the varying one describes Push's items
// seen as well: the values seen of it leave out every object of the shared
// attributes that the hidden category leaves out ("a ball that is large or
// small" as good as "a ball that is red or blue").
bool other_description(const precon::Task& task, const LearnedParameter& push,
                       const std::vector<const Attributes*>& seen) {
  std::vector<const Attributes*> outside;
  for (const auto& o : task.objects) {
    if (precon::matches(o.attributes, push.category.shared) &&
        !precon::in_category(o.attributes, push.category))
      outside.push_back(&o.attributes);
  }
  std::set<std::string> attributes;
  for (const Attributes* o : seen) {
    for (const auto& [key, value] : *o) attributes.insert(key);
  }
  for (const auto& a : attributes) {
    if (a == push.category.varying || push.category.shared.count(a) != 0) continue;
    std::set<std::string> values;
    for (const Attributes* o : seen) values.insert(o->count(a) != 0 ? o->at(a) : "");
    if (values.size() < 2) continue;
    const bool leaves_out = std::all_of(outside.begin(), outside.end(), [&](const Attributes* o) {
      return values.count(o->count(a) != 0 ? o->at(a) : "") == 0;
    });
    if (leaves_out) return true;
  }
  return false;
}

struct Determined {
  bool category_and_quantifier = false;
  bool all = false;
};

Determined determined(const ParameterTaskGenerator& g, const precon::Task& task) {
  const ParameterModel& hidden = g.hidden();
  std::map<std::string, const Attributes*> declared;
  for (const auto& o : task.objects) declared[o.name] = &o.attributes;
  std::vector<const Attributes*> pushed;
  std::vector<const Attributes*> put;
  std::set<std::size_t> put_counts;  // "every", not a count: counts that differ
  std::set<std::string> colors;
  std::set<precon::Amount> distances;
  bool needs_test = false;
  bool needs_order = false;
  std::vector<const Attributes*> boxed;
  std::vector<const Attributes*> shelved;
  for (const auto& demo : task.demonstrations) {
    std::size_t empty = 0;
    std::optional<precon::Amount> nearest;
    bool nearest_empty = false;
    for (const auto& o : demo.states.at(0).objects) {
      auto it = o.attributes.find("distance");
      if (it == o.attributes.end()) continue;
      const bool is_empty = o.attributes.at("empty") == "true";
      empty += is_empty ? 1 : 0;
      const precon::Amount d = *precon::attribute_number(it->second);
      if (!nearest || d < *nearest) {
        nearest = d;
        nearest_empty = is_empty;
      }
    }
    needs_test = needs_test || !nearest_empty;
    needs_order = needs_order || empty >= 2;
    put_counts.insert(static_cast<std::size_t>(
        std::count_if(demo.steps.begin(), demo.steps.end(),
                      [](const precon::Step& step) { return step.behavior == "Put"; })));
    for (const auto& step : demo.steps) {
      const Attributes* item = declared.at(argument_value(step, "item"));
      if (step.behavior == "Push") {
        pushed.push_back(item);
        colors.insert(item->at("color"));
        distances.insert(*step.arguments.at(1).number);
      } else if (step.behavior == "Put") {
        put.push_back(item);
      } else if (step.behavior == "Sort") {
        (argument_value(step, "place") == "box" ? boxed : shelved).push_back(item);
      }
    }
  }
  const LearnedParameter& push = *find(hidden, "Push", "item");
  const std::set<std::string> push_colors(push.category.values.begin(),
                                          push.category.values.end());
  const bool category = common_attributes(pushed) == push.category.shared &&
                        (push_colors.empty() || (colors == push_colors &&
                                                 !other_description(task, push, pushed)));
  const LearnedParameter& distance = *find(hidden, "Push", "distance");
  const bool number = *distances.begin() == *distance.low && *distances.rbegin() == *distance.high;
  const bool quantifier = put_counts.size() >= 2 &&
                          common_attributes(put) == hidden.quantifiers.at(0).category.shared;
  // One test "attribute = value" that holds for every object of `yes` and
  // none of `no`, other than the hidden one.
  const AttributeTest& color = find(hidden, "Sort", "place")->rule->cases.at(0).when.at(0);
  auto other_test = [&](const std::vector<const Attributes*>& yes,
                        const std::vector<const Attributes*>& no) {
    for (const auto& pair : common_attributes(yes)) {
      const std::string& key = pair.first;  // not a structured binding: clang < 16
      const std::string& value = pair.second;  // captures none
      if (key == color.attribute && value == color.value) continue;
      bool separates = std::none_of(no.begin(), no.end(), [&](const Attributes* o) {
        auto it = o->find(key);
        return it != o->end() && it->second == value;
      });
      if (separates) return true;
    }
    return false;
  };
  const bool argument = !boxed.empty() && !shelved.empty() && !other_test(boxed, shelved) &&
                        !other_test(shelved, boxed);
  return {category && quantifier,
          category && number && quantifier && needs_test && needs_order && argument};
}

// ----- The accuracy table.

// Its columns: the five rules, then Push's category and Put's quantifier
// together (issue 36's goal), all five, all five on the task's objects, and
// the tasks whose demonstrations determine the category and the quantifier,
// and all five (what any learner could reach); then the tasks whose Push
// category is learned wrong without saying that it is not determined
// (LearnedParameter::alternatives 0: wrong silently).
constexpr std::size_t kObjectRules = kRules;
constexpr std::size_t kAll = kRules + 1;
constexpr std::size_t kAllOnObjects = kRules + 2;
constexpr std::size_t kObjectRulesDetermined = kRules + 3;
constexpr std::size_t kAllDetermined = kRules + 4;
constexpr std::size_t kCategoryWrongUnsaid = kRules + 5;
constexpr std::size_t kColumns = kRules + 6;

// ----- Asking the teacher (docs/learning.md, "Parameters: asking the
// teacher"): after 6 demonstrations, a simulated teacher answers up to 3
// category questions ("Would X do as Push's item?") from the generator's
// hidden rules, the parameters learned again after each answer.

// The hidden category of a behavior's parameter: its LearnedParameter's, or
// the quantifier's for Put.
const Category* hidden_category(const ParameterModel& hidden, const std::string& behavior,
                                const std::string& parameter) {
  for (const auto& q : hidden.quantifiers)
    if (q.behavior == behavior && q.parameter == parameter) return &q.category;
  const LearnedParameter* p = find(hidden, behavior, parameter);
  return p == nullptr ? nullptr : &p->category;
}

// The question precon would ask first among the category questions (the
// highest doubt of its "yes" mass; ties: behavior, then parameter), that
// the hidden rules answer; nullptr when none is left.
const LearnedParameter* first_question(const ParameterModel& model,
                                       const ParameterModel& hidden) {
  const LearnedParameter* best = nullptr;
  double best_doubt = -1;
  for (const auto& p : model.parameters) {
    if (!p.ask || hidden_category(hidden, p.behavior, p.name) == nullptr) continue;
    const double doubt = 1 - std::abs(2 * p.ask->yes - 1);
    if (doubt > best_doubt) {
      best = &p;
      best_doubt = doubt;
    }
  }
  return best;
}

// The teacher's answer as a told fact of the task: the object into `fits`
// or `does_not_fit` of "BEHAVIOR.PARAMETER".
void tell(precon::Task& task, const LearnedParameter& asked, bool fits) {
  const std::string key = asked.behavior + "." + asked.name;
  auto& lists = fits ? task.told.fits : task.told.does_not_fit;
  std::vector<precon::ToldObjects> entries = lists.entries();
  auto it = std::find_if(entries.begin(), entries.end(),
                         [&](const precon::ToldObjects& o) { return o.parameter.id == key; });
  if (it == entries.end()) {
    entries.push_back(precon::ToldObjects{precon::ToldName{key, {}}, {}});
    it = entries.end() - 1;
  }
  it->objects.push_back(precon::ToldName{asked.ask->object, {}});
  lists = entries;
}

constexpr std::size_t kMaxAnswers = 3;
constexpr std::size_t kAskedAfter = 6;

int run_accuracy_with_answers(std::size_t tasks) {
  const std::size_t first = first_seed();
  const std::size_t objects[] = {8, 16, 32};
  const std::size_t attributes[] = {2, 3, 4};
  std::printf(
      "\nCategory and quantifier learned exactly after %zu demonstrations, %% of "
      "%zu tasks (seeds %zu..%zu), with 0 to %zu category questions answered by the "
      "hidden rules\n\n",
      kAskedAfter, tasks, first, first + tasks - 1, kMaxAnswers);
  std::printf("| items | attributes |");
  for (std::size_t a = 0; a <= kMaxAnswers; ++a) std::printf(" %zu answers |", a);
  std::printf(" questions asked (mean of 3 allowed) | wrong, nothing left to ask |\n|---|---|");
  for (std::size_t a = 0; a <= kMaxAnswers + 2; ++a) std::printf("---|");
  std::printf("\n");
  for (std::size_t n_objects : objects) {
    for (std::size_t n_attributes : attributes) {
      std::array<std::size_t, kMaxAnswers + 1> exact{};
      std::size_t asked_total = 0;
      std::size_t wrong_unasked = 0;  // wrong, and no question left
      for (std::size_t seed = first; seed < first + tasks; ++seed) {
        ParameterGenerateOptions o;
        o.objects = n_objects;
        o.attributes = n_attributes;
        o.values = 3;
        o.demonstrations = kAskedAfter;
        o.seed = seed;
        ParameterTaskGenerator g(o);
        precon::Task task = g.task();
        precon::validate(task);
        const ParameterModel& hidden = g.hidden();
        ParameterModel model = precon::learn_parameters(task);
        for (std::size_t answers = 0; answers <= kMaxAnswers; ++answers) {
          const auto learned = rules_learned(g, model);
          exact[answers] += learned[1] && learned[3] ? 1 : 0;
          if (answers == kMaxAnswers) break;
          const LearnedParameter* asked = first_question(model, hidden);
          if (asked == nullptr) {  // nothing left to ask: the same from here on
            for (std::size_t rest = answers + 1; rest <= kMaxAnswers; ++rest)
              exact[rest] += learned[1] && learned[3] ? 1 : 0;
            wrong_unasked += learned[1] && learned[3] ? 0 : 1;
            break;
          }
          ++asked_total;
          const Category& rule = *hidden_category(hidden, asked->behavior, asked->name);
          auto object = std::find_if(
              task.objects.begin(), task.objects.end(),
              [&](const precon::WorldObject& w) { return w.name == asked->ask->object; });
          tell(task, *asked, object != task.objects.end() &&
                                 precon::in_category(object->attributes, rule));
          model = precon::learn_parameters(task);
        }
      }
      std::printf("| %zu | %zu |", n_objects, n_attributes);
      for (std::size_t count : exact) std::printf(" %zu |", count * 100 / tasks);
      std::printf(" %.2f | %zu |\n", static_cast<double>(asked_total) / static_cast<double>(tasks),
                  wrong_unasked * 100 / tasks);
    }
  }
  return 0;
}

int run_accuracy() {
  const std::size_t tasks = full_scale() ? 100 : 10;
  const std::size_t first = first_seed();
  const std::size_t objects[] = {8, 16, 32};
  const std::size_t attributes[] = {2, 3, 4};
  constexpr std::size_t kValues = 3;
  constexpr std::size_t kMaxDemonstrations = 8;
  std::printf(
      "Hidden rules learned exactly, %% of %zu tasks (seeds %zu..%zu), %zu values "
      "per attribute\n\n",
      tasks, first, first + tasks - 1, kValues);
  std::printf("| items | attributes | demonstrations |");
  for (const char* name : kRuleNames) std::printf(" %s |", name);
  std::printf(" category and quantifier | all | all, on the task's objects |"
              " determined: category and quantifier | determined: all |"
              " category wrong, not said undetermined |\n"
              "|---|---|---|");
  for (std::size_t r = 0; r < kColumns; ++r) std::printf("---|");
  std::printf("\n");
  std::vector<std::string> fewest;
  for (std::size_t n_objects : objects) {
    for (std::size_t n_attributes : attributes) {
      std::optional<std::size_t> first_ninety;
      std::optional<std::size_t> first_ninety_objects;
      for (std::size_t demos = 1; demos <= kMaxDemonstrations; ++demos) {
        std::array<std::size_t, kColumns> exact{};
        for (std::size_t seed = first; seed < first + tasks; ++seed) {
          ParameterGenerateOptions o;
          o.objects = n_objects;
          o.attributes = n_attributes;
          o.values = kValues;
          o.demonstrations = demos;
          o.seed = seed;
          ParameterTaskGenerator g(o);
          precon::Task task = g.task();
          precon::validate(task);
          const ParameterModel model = precon::learn_parameters(task);
          const auto learned = rules_learned(g, model);
          bool all = true;
          for (std::size_t r = 0; r < kRules; ++r) {
            exact[r] += learned[r] ? 1 : 0;
            all = all && learned[r];
          }
          exact[kObjectRules] += learned[1] && learned[3] ? 1 : 0;
          exact[kAll] += all ? 1 : 0;
          exact[kAllOnObjects] += same_on_objects(g, model, learned) ? 1 : 0;
          const Determined shown = determined(g, task);
          exact[kObjectRulesDetermined] += shown.category_and_quantifier ? 1 : 0;
          exact[kAllDetermined] += shown.all ? 1 : 0;
          const LearnedParameter* push = find(model, "Push", "item");
          exact[kCategoryWrongUnsaid] +=
              !learned[1] && (push == nullptr || push->alternatives == 0) ? 1 : 0;
        }
        std::printf("| %zu | %zu | %zu |", n_objects, n_attributes, demos);
        for (std::size_t count : exact) std::printf(" %zu |", count * 100 / tasks);
        std::printf("\n");
        auto ninety = [&](std::size_t column) { return exact[column] * 10 >= tasks * 9; };
        if (!first_ninety && ninety(kAll)) first_ninety = demos;
        if (!first_ninety_objects && ninety(kObjectRules)) first_ninety_objects = demos;
      }
      auto count = [&](const std::optional<std::size_t>& d) {
        return d ? std::to_string(*d) : "more than " + std::to_string(kMaxDemonstrations);
      };
      fewest.push_back(std::to_string(n_objects) + " items, " + std::to_string(n_attributes) +
                       " attributes: " + count(first_ninety_objects) +
                       " (category and quantifier), " + count(first_ninety) + " (all five)");
    }
  }
  std::printf("\nFewest demonstrations with the rules exact in >= 90%% of tasks:\n");
  for (const auto& line : fewest) std::printf("- %s\n", line.c_str());
  return run_accuracy_with_answers(tasks);
}

// ----- Learning's speed per event.

precon::Task parameterized_task(std::size_t n) {
  ParameterGenerateOptions o;
  o.objects = 16;
  o.attributes = 3;
  o.demonstrations = n;
  o.seed = 1;
  precon::Task task = ParameterTaskGenerator(o).task();
  precon::validate(task);
  return task;
}

// The same demonstrations with no argument, state or object, over a
// catalogue without parameters: what learning saw before issue 36.
precon::Task without_arguments(const precon::Task& task) {
  precon::Task out = precon::header_of(task);
  out.objects.clear();
  out.catalogue = precon::Catalogue();
  for (const auto& spec : task.catalogue.behaviors())
    out.catalogue.add(precon::BehaviorSpec{spec.id, spec.name, spec.amounts, spec.unit});
  out.demonstrations = task.demonstrations;
  for (auto& demo : out.demonstrations) {
    demo.states.clear();
    for (auto& step : demo.steps) step.arguments.clear();
  }
  precon::validate(out);
  return out;
}

std::size_t events(const precon::Task& task) {
  std::size_t count = 0;
  for (const auto& demo : task.demonstrations) count += demo.steps.size();
  return count;
}

// What learning a task costs: the precondition graphs and constraints
// (Model::learn) and what learn_parameters adds. Should Model::learn come to
// call learn_parameters itself, the second call here counts it twice.
void learn_each_iteration(benchmark::State& state, const precon::Task& task,
                          bool graphs = true) {
  for (auto _ : state) {
    if (!graphs) {
      // learn_parameters reads the task: no copy to make and free (before
      // stop 44 freeing the copy was timed too, about a tenth of it).
      precon::ParameterModel parameters = precon::learn_parameters(task);
      benchmark::DoNotOptimize(parameters);
      continue;
    }
    state.PauseTiming();
    precon::Task copy = task;
    state.ResumeTiming();
    precon::ParameterModel parameters = precon::learn_parameters(copy);
    benchmark::DoNotOptimize(parameters);
    benchmark::DoNotOptimize(precon::Model::learn(std::move(copy)));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(events(task)));
  state.counters["events"] = static_cast<double>(events(task));
}

void BM_LearnParameterized(benchmark::State& state) {
  learn_each_iteration(state, parameterized_task(static_cast<std::size_t>(state.range(0))));
}

void BM_LearnWithoutArguments(benchmark::State& state) {
  learn_each_iteration(
      state, without_arguments(parameterized_task(static_cast<std::size_t>(state.range(0)))));
}

// learn_parameters alone, on the parameterized logs: its share of the above.
void BM_LearnParametersOnly(benchmark::State& state) {
  learn_each_iteration(state, parameterized_task(static_cast<std::size_t>(state.range(0))),
                       false);
}

// Model::learn alone on the parameterized logs: the precondition graphs
// work on behaviors, so it should cost what BM_LearnWithoutArguments does.
void BM_ModelLearnParameterized(benchmark::State& state) {
  const precon::Task task = parameterized_task(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    state.PauseTiming();
    precon::Task copy = task;
    state.ResumeTiming();
    benchmark::DoNotOptimize(precon::Model::learn(std::move(copy)));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(events(task)));
  state.counters["events"] = static_cast<double>(events(task));
}

// ----- What bounds the ratio (docs/parameters.md, "What bounds the ratio").

// The facts of the worlds learning reads, per event: each demonstration's
// world before each step that records a state, every attribute of every
// object present (declared, overlaid by the recorded ones).
double world_facts_per_event(const precon::Task& task) {
  std::size_t facts = 0;
  for (const auto& demo : task.demonstrations) {
    std::vector<std::size_t> steps = {0};
    for (const auto& state : demo.states)
      if (state.step != 0) steps.push_back(state.step);
    for (std::size_t step : steps) {
      for (const auto& [object, attributes] :
           precon::state_before(task.objects, demo.states, step))
        facts += attributes.size();
    }
  }
  return static_cast<double>(facts) / static_cast<double>(events(task));
}

// The least a reader of the text does: every byte classified once and each
// name (a run of letters, digits and '_') hashed as it is read; nothing
// checked, looked up or kept. A lower bound on reading the bytes at all,
// not a reader.
std::uint64_t minimal_pass(const std::string& text) {
  std::uint64_t names = 0;
  std::uint64_t sum = 0;
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  bool in_name = false;
  for (const unsigned char c : text) {
    const bool name = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                      (c >= '0' && c <= '9') || c == '_';
    if (name) {
      hash = (hash ^ c) * 0x100000001b3ULL;
    } else if (in_name) {
      sum += hash;
      ++names;
      hash = 0xcbf29ce484222325ULL;
    }
    in_name = name;
  }
  return sum + names;
}

void minimal_pass_each_iteration(benchmark::State& state, const std::string& text,
                                 std::size_t steps) {
  for (auto _ : state) benchmark::DoNotOptimize(minimal_pass(text));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(steps));
  state.counters["events"] = static_cast<double>(steps);
  state.counters["bytes"] = static_cast<double>(text.size());
}

// The whole path from text, as `precon explain` takes it (formats/source.cpp,
// exec/learned_task.cpp): the YAML task file read into an event log,
// Model::learn, and learn_parameters on the task the model gives back.
void read_and_learn_each_iteration(benchmark::State& state, const std::string& text,
                                   std::size_t steps) {
  for (auto _ : state) {
    precon::Model model =
        precon::Model::learn(precon::parse_logged_yaml(text, "bench.yaml"));
    if (model.has_parameters()) {
      precon::ParameterModel parameters = precon::learn_parameters(model);
      benchmark::DoNotOptimize(parameters);
    }
    benchmark::DoNotOptimize(model);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(steps));
  state.counters["events"] = static_cast<double>(steps);
  state.counters["bytes"] = static_cast<double>(text.size());
}

precon::ParameterTaskGenerator speed_generator(std::size_t n) {
  ParameterGenerateOptions o;
  o.objects = 16;
  o.attributes = 3;
  o.demonstrations = n;
  o.seed = 1;
  return ParameterTaskGenerator(o);
}

// `precon generate --parameters`' file of the benchmark's task.
void BM_ReadAndLearnParameterized(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  read_and_learn_each_iteration(state, precon::parameter_task_yaml(speed_generator(n)),
                                events(parameterized_task(n)));
}

// The same demonstrations' steps without arguments, scenes or objects: a
// plain `demonstrations:` list, each step its behavior.
std::string text_without_arguments(const precon::Task& task) {
  std::string text = "name: without-arguments\ndemonstrations:\n";
  for (const auto& demo : task.demonstrations) {
    text += "  -";
    for (const auto& step : demo.steps) text += ' ' + step.behavior;
    text += '\n';
  }
  return text;
}

void BM_ReadAndLearnWithoutArguments(benchmark::State& state) {
  const precon::Task task = parameterized_task(static_cast<std::size_t>(state.range(0)));
  read_and_learn_each_iteration(state, text_without_arguments(task), events(task));
}

// The minimal pass over each file's bytes (what bounds reading them), and
// the facts of the worlds per event (what bounds learning from them).
void BM_MinimalPassParameterized(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const precon::Task task = parameterized_task(n);
  minimal_pass_each_iteration(state, precon::parameter_task_yaml(speed_generator(n)),
                              events(task));
  state.counters["world_facts_per_event"] = world_facts_per_event(task);
}

void BM_MinimalPassWithoutArguments(benchmark::State& state) {
  const precon::Task task = parameterized_task(static_cast<std::size_t>(state.range(0)));
  minimal_pass_each_iteration(state, text_without_arguments(task), events(task));
}

void register_speed() {
  std::vector<std::int64_t> sizes = {1000};
  if (full_scale()) sizes.push_back(10000);
  const std::pair<const char*, void (*)(benchmark::State&)> speed[] = {
      {"BM_LearnParameterized", BM_LearnParameterized},
      {"BM_LearnWithoutArguments", BM_LearnWithoutArguments},
      {"BM_LearnParametersOnly", BM_LearnParametersOnly},
      {"BM_ModelLearnParameterized", BM_ModelLearnParameterized},
      {"BM_ReadAndLearnParameterized", BM_ReadAndLearnParameterized},
      {"BM_ReadAndLearnWithoutArguments", BM_ReadAndLearnWithoutArguments},
      {"BM_MinimalPassParameterized", BM_MinimalPassParameterized},
      {"BM_MinimalPassWithoutArguments", BM_MinimalPassWithoutArguments},
  };
  for (std::int64_t n : sizes) {
    for (const auto& [name, run] : speed)
      benchmark::RegisterBenchmark(name, run)->Arg(n)->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--accuracy") == 0) return run_accuracy();
  register_speed();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
