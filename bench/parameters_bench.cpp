// Learning the hidden rules of generated tasks (issue 36; docs/learning.md,
// "Parameters: how many demonstrations"): tasks of `precon generate
// --parameters` (tools/generate_parameters.hpp), learned by
// learn_parameters, compared with the rules they were made with.
//
//   precon_parameters_bench --accuracy
//       for 1 to 8 demonstrations, on a grid of items (8, 16, 32) and
//       attributes (2, 3, 4) with 3 values each: the share of tasks (seeds
//       1..T) whose learned rule equals the hidden one, for each rule and
//       for all five at once, then the fewest demonstrations that reach 90%.
//   precon_parameters_bench [Google Benchmark flags]
//       learning's speed per event on the generated logs (Model::learn and
//       learn_parameters), against the same logs without arguments, states
//       or objects: BM_LearnParameterized/N and BM_LearnWithoutArguments/N.
//
// PRECON_BENCH_SCALE=quick (the default; CI, seconds) has T = 10 and
// N = 1,000 demonstrations; PRECON_BENCH_SCALE=full, T = 100 and N up to
// 10,000.
//
// "Equal" is equal in meaning over the attributes' values (the generator's
// vocabulary, the values the rules name, and none): a category that admits
// exactly the same attribute values, a decision list that gives the same
// answer for every item, a choice with the same tests and order, a number's
// range with the same ends.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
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

// ----- The accuracy table.

int run_accuracy() {
  const std::size_t tasks = full_scale() ? 100 : 10;
  const std::size_t objects[] = {8, 16, 32};
  const std::size_t attributes[] = {2, 3, 4};
  constexpr std::size_t kValues = 3;
  constexpr std::size_t kMaxDemonstrations = 8;
  std::printf("Hidden rules learned exactly, %% of %zu tasks (seeds 1..%zu), %zu values "
              "per attribute\n\n",
              tasks, tasks, kValues);
  std::printf("| items | attributes | demonstrations |");
  for (const char* name : kRuleNames) std::printf(" %s |", name);
  std::printf(" all |\n|---|---|---|");
  for (std::size_t r = 0; r <= kRules; ++r) std::printf("---|");
  std::printf("\n");
  std::vector<std::string> fewest;
  for (std::size_t n_objects : objects) {
    for (std::size_t n_attributes : attributes) {
      std::optional<std::size_t> first_ninety;
      for (std::size_t demos = 1; demos <= kMaxDemonstrations; ++demos) {
        std::array<std::size_t, kRules + 1> exact{};
        for (std::size_t seed = 1; seed <= tasks; ++seed) {
          ParameterGenerateOptions o;
          o.objects = n_objects;
          o.attributes = n_attributes;
          o.values = kValues;
          o.demonstrations = demos;
          o.seed = seed;
          ParameterTaskGenerator g(o);
          precon::Task task = g.task();
          precon::validate(task);
          auto learned = rules_learned(g, precon::learn_parameters(task));
          bool all = true;
          for (std::size_t r = 0; r < kRules; ++r) {
            exact[r] += learned[r] ? 1 : 0;
            all = all && learned[r];
          }
          exact[kRules] += all ? 1 : 0;
        }
        std::printf("| %zu | %zu | %zu |", n_objects, n_attributes, demos);
        for (std::size_t count : exact) std::printf(" %zu |", count * 100 / tasks);
        std::printf("\n");
        if (!first_ninety && exact[kRules] * 10 >= tasks * 9) first_ninety = demos;
      }
      fewest.push_back(std::to_string(n_objects) + " items, " + std::to_string(n_attributes) +
                       " attributes: " +
                       (first_ninety ? std::to_string(*first_ninety)
                                     : "more than " + std::to_string(kMaxDemonstrations)));
    }
  }
  std::printf("\nFewest demonstrations with all five rules exact in >= 90%% of tasks:\n");
  for (const auto& line : fewest) std::printf("- %s\n", line.c_str());
  return 0;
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

void learn_each_iteration(benchmark::State& state, const precon::Task& task) {
  for (auto _ : state) {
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

void register_speed() {
  std::vector<std::int64_t> sizes = {1000};
  if (full_scale()) sizes.push_back(10000);
  for (std::int64_t n : sizes) {
    benchmark::RegisterBenchmark("BM_LearnParameterized", BM_LearnParameterized)
        ->Arg(n)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("BM_LearnWithoutArguments", BM_LearnWithoutArguments)
        ->Arg(n)
        ->Unit(benchmark::kMillisecond);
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
