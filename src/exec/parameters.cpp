#include "precon/exec/parameters.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "learn/parameter_words.hpp"
#include "precon/task/catalogue.hpp"

// The helpers have a namespace of their own: the unity build puts this file
// in a batch with others (docs/development.md, "Build and test times").
namespace precon::parameters_exec {
namespace {
const ParameterSpec* spec_of(const BehaviorSpec& behavior, std::string_view name) {
  for (const auto& p : behavior.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

const Argument* argument_named(const std::vector<Argument>& arguments,
                               std::string_view name) {
  for (const auto& a : arguments) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const Attributes* declared_attributes(const Task& header, std::string_view object) {
  for (const auto& o : header.objects) {
    if (o.name == object) return &o.attributes;
  }
  return nullptr;
}

// An object's attributes now: the world's when it is present, else the ones
// the task declares (a step may name an object the scene did not list).
const Attributes* attributes_now(const Task* header, const WorldState& world,
                                 std::string_view object) {
  auto it = world.find(object);
  if (it != world.end()) return &it->second;
  return header != nullptr ? declared_attributes(*header, object) : nullptr;
}

// What a test is about: the object an argument of the step names (subject
// "toy"), the candidate (subject ""), or an object of the world by name.
struct TestContext {
  const Task* header = nullptr;  // for the objects' declared attributes, if any
  const WorldState& world;
  const std::vector<Argument>* arguments = nullptr;
  const std::string* candidate = nullptr;
};

bool holds(const AttributeTest& test, const TestContext& context) {
  std::string_view object = test.subject;
  if (test.subject.empty()) {
    if (context.candidate == nullptr) return test.negated;
    object = *context.candidate;
  } else if (context.arguments != nullptr) {
    if (const Argument* a = argument_named(*context.arguments, test.subject))
      object = a->value;
  }
  const Attributes* attributes = attributes_now(context.header, context.world, object);
  bool equal = false;
  if (attributes != nullptr) {
    auto it = attributes->find(test.attribute);
    equal = it != attributes->end() && it->second == test.value;
  }
  return equal != test.negated;
}

bool all_hold(const std::vector<AttributeTest>& tests, const TestContext& context) {
  return std::all_of(tests.begin(), tests.end(),
                     [&](const AttributeTest& t) { return holds(t, context); });
}

// The first case whose tests all hold gives the answer, else `otherwise`.
const std::string& decide(const DecisionList& list, const TestContext& context) {
  for (const auto& c : list.cases) {
    if (all_hold(c.when, context)) return c.then;
  }
  return list.otherwise;
}

// The objects `behavior` gave as `parameter` in `done`.
std::set<std::string, std::less<>> used_by(const std::vector<Step>& done,
                                           std::string_view behavior,
                                           std::string_view parameter) {
  std::set<std::string, std::less<>> used;
  for (const auto& step : done) {
    if (step.behavior != behavior) continue;
    if (const Argument* a = argument_named(step.arguments, parameter))
      used.insert(a->value);
  }
  return used;
}

// What a parameter's object must be: the catalogue's category, the learned
// one and, for the quantified parameter, the quantifier's.
struct ObjectRule {
  const ParameterSpec* spec = nullptr;
  const LearnedParameter* learned = nullptr;
  const Quantifier* quantifier = nullptr;

  [[nodiscard]] bool admits(const Attributes& attributes) const {
    if (spec != nullptr && !matches(attributes, spec->category)) return false;
    if (learned != nullptr && !in_category(attributes, learned->category)) return false;
    return quantifier == nullptr || in_category(attributes, quantifier->category);
  }
};

ObjectRule object_rule(const ParameterModel& model, const ParameterSpec& spec,
                       std::string_view behavior) {
  ObjectRule rule{&spec, model.find(behavior, spec.name), nullptr};
  const Quantifier* q = model.quantifier(behavior);
  if (q != nullptr && q->parameter == spec.name) rule.quantifier = q;
  return rule;
}

// The objects present that may be the parameter's value, by name (the
// world's order), less those `excluded`.
std::vector<std::string> candidates(const ObjectRule& rule, const WorldState& world,
                                    const std::set<std::string, std::less<>>& excluded) {
  std::vector<std::string> out;
  for (const auto& [name, attributes] : world) {
    if (rule.admits(attributes) && !excluded.contains(name)) out.push_back(name);
  }
  return out;
}

bool has_content(const ObjectChoice& choice) {
  return !choice.prefer.empty() || !choice.order_by.empty();
}

// The learned choice among `names` (non-empty): those meeting its tests (all
// when none does: a preference, not a requirement), then the least (or most)
// `order_by`; an object without that number comes after those with it; ties
// by name.
std::string choose_object(const ObjectChoice& choice,
                          const std::vector<std::string>& names,
                          const TestContext& context) {
  std::vector<std::string> preferred;
  for (const auto& name : names) {
    TestContext about = context;
    about.candidate = &name;
    if (all_hold(choice.prefer, about)) preferred.push_back(name);
  }
  if (preferred.empty()) preferred = names;
  if (choice.order_by.empty()) return preferred.front();
  auto number = [&](const std::string& name) -> std::optional<Amount> {
    const std::string* value = attribute_of(context.world, name, choice.order_by);
    return value == nullptr ? std::nullopt : attribute_number(*value);
  };
  auto before = [&](const std::string& a, const std::string& b) {
    auto na = number(a);
    auto nb = number(b);
    if (na.has_value() != nb.has_value()) return na.has_value();
    if (na && *na != *nb) return choice.descending ? *na > *nb : *na < *nb;
    return a < b;
  };
  return *std::min_element(preferred.begin(), preferred.end(), before);
}

bool present(const WorldState& world, std::string_view object) {
  return world.empty() || world.contains(object);
}

// The value a learned rule (a constant, a decision list, an object choice)
// gives `spec` here, or nullopt when none applies. `arguments` are the
// step's others (a rule may test them).
struct RuleValue {
  std::string value;
  std::string why;  // "every demonstration gave", for check's words
};

std::optional<RuleValue> rule_value(const ObjectRule& rule, const TestContext& context,
                                    const std::set<std::string, std::less<>>& done) {
  const LearnedParameter* lp = rule.learned;
  if (lp == nullptr) return std::nullopt;
  // A quantified parameter takes the objects not done yet: no constant or
  // rule, only a learned choice says in which order.
  if (rule.quantifier == nullptr) {
    if (lp->constant && (rule.spec->kind == ParameterKind::number ||
                         present(context.world, *lp->constant))) {
      return RuleValue{*lp->constant, "every demonstration gave"};
    }
    if (lp->rule) {
      const std::string& value = decide(*lp->rule, context);
      if (!value.empty() &&
          (rule.spec->kind == ParameterKind::number || present(context.world, value))) {
        return RuleValue{value, "the learned rule gives here"};
      }
    }
  }
  if (rule.spec->kind == ParameterKind::object && lp->choice &&
      has_content(*lp->choice)) {
    auto names = candidates(
        rule, context.world,
        rule.quantifier != nullptr ? done : std::set<std::string, std::less<>>{});
    if (!names.empty()) {
      return RuleValue{choose_object(*lp->choice, names, context),
                       "the learned choice takes here"};
    }
  }
  return std::nullopt;
}

Argument make_argument(const ParameterSpec& spec, std::string value) {
  Argument a;
  a.name = spec.name;
  a.value = std::move(value);
  if (spec.kind == ParameterKind::number) a.number = attribute_number(a.value);
  return a;
}

// A number parameter's value without a rule: its target (else the least seen).
std::optional<Argument> number_value(const ParameterSpec& spec,
                                     const LearnedParameter* lp) {
  if (lp == nullptr) return std::nullopt;
  std::optional<Amount> number = lp->target ? lp->target : lp->low;
  if (!number) return std::nullopt;
  return make_argument(spec, number->to_string());
}

// An object parameter's value without a rule: the first (by name) of its
// objects present that this behavior has not used (a quantified one must
// not), else, unquantified, the first.
std::optional<Argument> object_value(const ObjectRule& rule, const WorldState& world,
                                     const std::set<std::string, std::less<>>& used) {
  auto fresh = candidates(rule, world, used);
  if (!fresh.empty()) return make_argument(*rule.spec, fresh.front());
  if (rule.quantifier != nullptr) return std::nullopt;
  auto any = candidates(rule, world, {});
  if (any.empty()) return std::nullopt;
  return make_argument(*rule.spec, any.front());
}

// Whether a rule of `lp` tests other arguments of the step (then it is given
// after them).
bool rule_reads_arguments(const LearnedParameter* lp, const BehaviorSpec& behavior) {
  if (lp == nullptr || !lp->rule) return false;
  for (const auto& c : lp->rule->cases) {
    for (const auto& t : c.when) {
      if (spec_of(behavior, t.subject) != nullptr) return true;
    }
  }
  return false;
}

std::string rule_category_words(const Task& header, const ObjectRule& rule) {
  Category category = rule.learned != nullptr ? rule.learned->category : Category{};
  if (rule.quantifier != nullptr) {
    const Category& q = rule.quantifier->category;
    for (const auto& [key, value] : q.shared) category.shared[key] = value;
    for (const auto& [key, value] : q.excluded) category.excluded[key] = value;
    if (!q.varying.empty()) {
      category.varying = q.varying;
      category.values = q.values;
    }
  }
  return describe_category(header, category, rule.spec->category);
}

std::string range_words(const LearnedParameter& lp, const std::string& unit) {
  if (*lp.low == *lp.high) return format_quantity(*lp.low, unit);
  return lp.low->to_string() + "–" + format_quantity(*lp.high, unit);
}

std::string subject_words(const std::string& behavior, const std::string& parameter) {
  return behavior + "'s " + parameter;
}

ArgumentProblem problem(ArgumentProblemKind kind, std::size_t step, const Step& s,
                        const Argument& a, std::string message) {
  return ArgumentProblem{kind, step, s.behavior, a.name, a.value, std::move(message)};
}

// The number argument `a` against what was learned of it.
std::optional<ArgumentProblem> check_number(const ParameterSpec& spec,
                                            const LearnedParameter* lp, std::size_t i,
                                            const Step& step, const Argument& a) {
  const std::string what = subject_words(step.behavior, a.name) + " " + a.value;
  std::optional<Amount> number = a.number ? a.number : attribute_number(a.value);
  if (!number) {
    return problem(ArgumentProblemKind::out_of_range, i, step, a,
                   what + " is not a number");
  }
  if (lp == nullptr) return std::nullopt;
  if (lp->low && lp->high) {
    if (*number < *lp->low || *number > *lp->high) {
      return problem(ArgumentProblemKind::out_of_range, i, step, a,
                     subject_words(step.behavior, a.name) + " " +
                         format_quantity(*number, spec.unit) + " is outside the " +
                         (*lp->low == *lp->high ? "value" : "range") + " seen, " +
                         range_words(*lp, spec.unit));
    }
  } else if (lp->constant && attribute_number(*lp->constant) != number) {
    return problem(ArgumentProblemKind::out_of_range, i, step, a,
                   what + " is not " + *lp->constant + ", the value seen");
  }
  return std::nullopt;
}

// The object argument `a` against its category and the learned rule.
std::optional<ArgumentProblem> check_object(
    const ObjectRule& rule, const TestContext& context,
    const std::set<std::string, std::less<>>& done, std::size_t i, const Step& step,
    const Argument& a) {
  const std::string what = subject_words(step.behavior, a.name) + " " + a.value;
  const Task& header = *context.header;
  const Attributes* attributes = attributes_now(&header, context.world, a.value);
  if (attributes == nullptr) {
    return problem(ArgumentProblemKind::outside_category, i, step, a,
                   what + " is not an object of this world");
  }
  if (!rule.admits(*attributes)) {
    return problem(
        ArgumentProblemKind::outside_category, i, step, a,
        what + " is not " + detail::with_article(rule_category_words(header, rule)));
  }
  auto expected = rule_value(rule, context, done);
  if (expected && expected->value != a.value) {
    return problem(ArgumentProblemKind::against_rule, i, step, a,
                   what + ", not " + expected->value + " as " + expected->why +
                       " (allowed: " + a.value + " is " +
                       detail::with_article(rule_category_words(header, rule)) + ")");
  }
  return std::nullopt;
}

// Where each object of a quantifier's category was done, step by step.
struct QuantifiedRecord {
  const Quantifier* quantifier = nullptr;
  ObjectRule rule{};
  std::map<std::string, std::size_t, std::less<>> first_done{};  // object -> step
  std::set<std::string, std::less<>> expected{};  // of its category, present at some step
};

void note_expected(QuantifiedRecord& record, const WorldState& world) {
  for (const auto& [name, attributes] : world) {
    if (record.rule.admits(attributes)) record.expected.insert(name);
  }
}

std::string ordinal_step(std::size_t step) { return "step " + std::to_string(step + 1); }

// How many objects a quantified behavior is done for in `world` (its
// category with the catalogue's and the learned parameter's).
std::size_t objects_for(const ParameterModel& model, const Task& header,
                        const Quantifier& q, const WorldState& world) {
  const BehaviorSpec* spec = header.catalogue.find(q.behavior);
  const ParameterSpec* p = spec != nullptr ? spec_of(*spec, q.parameter) : nullptr;
  if (p == nullptr) return 0;
  return candidates(object_rule(model, *p, q.behavior), world, {}).size();
}

bool same_step(const Step& a, const Step& b) {
  return a.behavior == b.behavior && a.amount == b.amount;
}

// The plan's steps from `i` on repeat `block` steps how many times.
std::size_t repeats(const std::vector<Step>& plan, std::size_t i, std::size_t block) {
  std::size_t r = 1;
  while (i + (r + 1) * block <= plan.size()) {
    bool same = true;
    for (std::size_t k = 0; k < block && same; ++k) {
      same = same_step(plan[i + k], plan[i + r * block + k]);
    }
    if (!same) break;
    ++r;
  }
  return r;
}

// The plan with each quantified behavior done as many times as its objects
// present. A run "B B B" becomes n Bs; a repeated block with one B in it
// ("Pick Put Pick Put", Put quantified) is repeated n times; a quantified
// step beyond n is dropped; and one short of n is done again right after
// its last occurrence.
std::vector<Step> shape_quantified(const ParameterModel& model, const Task& header,
                                   const std::vector<Step>& plan,
                                   const WorldState& world) {
  std::map<std::string, std::size_t, std::less<>> wanted;
  for (const auto& q : model.quantifiers)
    wanted[q.behavior] = objects_for(model, header, q, world);
  std::map<std::string, std::size_t, std::less<>> emitted;
  std::vector<Step> out;
  auto emit = [&](const Step& step) {
    auto w = wanted.find(step.behavior);
    if (w == wanted.end()) {
      out.push_back(step);
    } else if (emitted[step.behavior] < w->second) {
      ++emitted[step.behavior];
      out.push_back(step);
    }
  };
  std::size_t i = 0;
  while (i < plan.size()) {
    const Step& step = plan[i];
    auto w = wanted.find(step.behavior);
    if (w == wanted.end() || emitted[step.behavior] >= w->second) {
      emit(step);
      ++i;
      continue;
    }
    std::size_t next = i + 1;
    while (next < plan.size() && plan[next].behavior != step.behavior) ++next;
    std::size_t block = 1;
    std::size_t r = 1;
    if (next < plan.size()) {
      const std::size_t cycle = repeats(plan, i, next - i);
      if (cycle > 1) {
        block = next - i;
        r = cycle;
      }
    }
    if (block == 1 && r == 1) {
      emit(step);
      ++i;
      continue;
    }
    const std::size_t times = w->second - emitted[step.behavior];
    for (std::size_t t = 0; t < times; ++t) {
      for (std::size_t k = 0; k < block; ++k) emit(plan[i + k]);
    }
    i += block * r;
  }
  // Short of its count: done again after its last step.
  for (const auto& q : model.quantifiers) {
    const std::size_t have = emitted[q.behavior];
    const std::size_t need = wanted[q.behavior];
    if (have == 0 || have >= need) continue;
    auto last = std::find_if(out.rbegin(), out.rend(),
                             [&](const Step& s) { return s.behavior == q.behavior; });
    const Step copy = *last;
    out.insert(last.base(), need - have, copy);
  }
  return out;
}

}  // namespace
}  // namespace precon::parameters_exec

namespace precon {

std::vector<Argument> choose_arguments(const ParameterModel& model, const Task& header,
                                       std::string_view behavior, const WorldState& world,
                                       const std::vector<Step>& done) {
  using namespace parameters_exec;
  const BehaviorSpec* spec = header.catalogue.find(behavior);
  if (spec == nullptr || spec->parameters.empty()) return {};
  // Two passes: a rule that tests another argument of the step is given
  // after the others; the result is in declaration order.
  std::vector<std::optional<Argument>> chosen(spec->parameters.size());
  std::vector<Argument> so_far;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < spec->parameters.size(); ++k) {
      const ParameterSpec& p = spec->parameters[k];
      const ObjectRule rule = object_rule(model, p, behavior);
      if (rule_reads_arguments(rule.learned, *spec) != (pass == 1)) continue;
      const auto used = used_by(done, behavior, p.name);
      const TestContext context{&header, world, &so_far, nullptr};
      std::optional<Argument> value;
      if (auto ruled = rule_value(rule, context, used)) {
        value = make_argument(p, ruled->value);
      } else if (p.kind == ParameterKind::number) {
        value = number_value(p, rule.learned);
      } else {
        value = object_value(rule, world, used);
      }
      if (value) {
        so_far.push_back(*value);
        chosen[k] = std::move(value);
      }
    }
  }
  std::vector<Argument> out;
  for (auto& a : chosen) {
    if (a) out.push_back(std::move(*a));
  }
  return out;
}

std::vector<std::string> missing_arguments(const Task& header, std::string_view behavior,
                                           const std::vector<Argument>& arguments) {
  using namespace parameters_exec;
  std::vector<std::string> out;
  const BehaviorSpec* spec = header.catalogue.find(behavior);
  if (spec == nullptr) return out;
  for (const auto& p : spec->parameters) {
    if (argument_named(arguments, p.name) == nullptr) out.push_back(p.name);
  }
  return out;
}

std::optional<std::size_t> quantified_count(const ParameterModel& model,
                                            std::string_view behavior,
                                            const WorldState& world) {
  using namespace parameters_exec;
  const Quantifier* q = model.quantifier(behavior);
  if (q == nullptr) return std::nullopt;
  // The quantifier's category and the learned parameter's (the catalogue's
  // is in both: they were learned from validated steps).
  const ObjectRule rule{nullptr, model.find(behavior, q->parameter), q};
  return candidates(rule, world, {}).size();
}

std::optional<std::string> choose_behavior(const ParameterModel& model,
                                           const std::vector<std::string>& candidates_now,
                                           const WorldState& world) {
  using namespace parameters_exec;
  auto allowed = [&](const std::string& b) {
    return std::find(candidates_now.begin(), candidates_now.end(), b) !=
           candidates_now.end();
  };
  for (const auto& choice : model.choices) {
    // About them: two or more of its options are allowed now.
    if (std::count_if(choice.options.begin(), choice.options.end(), allowed) < 2)
      continue;
    const std::string& taken =
        decide(choice.rule, TestContext{nullptr, world, nullptr, nullptr});
    if (allowed(taken)) return taken;
  }
  return std::nullopt;
}

std::vector<Step> parameterize_plan(const ParameterModel& model, const Task& header,
                                    const std::vector<Step>& plan,
                                    const WorldState& world) {
  using namespace parameters_exec;
  std::vector<Step> out;
  // Which behavior a learned choice takes is the session's to decide, as it
  // plans (Session::next, choose_in_world): not rewritten here.
  std::vector<Step> shaped = shape_quantified(model, header, plan, world);
  for (Step step : shaped) {
    step.arguments = choose_arguments(model, header, step.behavior, world, out);
    out.push_back(std::move(step));
  }
  return out;
}

std::vector<ArgumentProblem> check_arguments(const ParameterModel& model,
                                             const Task& header,
                                             const std::vector<Step>& steps,
                                             const std::vector<StepState>& states) {
  using namespace parameters_exec;
  std::vector<ArgumentProblem> out;
  std::vector<QuantifiedRecord> records;
  for (const auto& q : model.quantifiers) {
    const BehaviorSpec* spec = header.catalogue.find(q.behavior);
    const ParameterSpec* p = spec != nullptr ? spec_of(*spec, q.parameter) : nullptr;
    if (p != nullptr)
      records.push_back(QuantifiedRecord{&q, object_rule(model, *p, q.behavior)});
  }
  // The objects each behavior gave each parameter so far.
  std::map<std::pair<std::string, std::string>, std::set<std::string, std::less<>>> used;
  WorldState world = initial_state(header.objects, states);
  auto next_state = std::find_if(states.begin(), states.end(),
                                 [](const StepState& s) { return s.step > 0; });
  for (std::size_t i = 0; i <= steps.size(); ++i) {
    for (; next_state != states.end() && next_state->step <= i; ++next_state) {
      apply_state(world, header.objects, *next_state);
    }
    for (auto& record : records) note_expected(record, world);
    if (i == steps.size()) break;
    const Step& step = steps[i];
    const BehaviorSpec* spec = header.catalogue.find(step.behavior);
    if (spec == nullptr) continue;
    for (const auto& p : spec->parameters) {
      const Argument* a = argument_named(step.arguments, p.name);
      if (a == nullptr) continue;  // validation's: every parameter is given
      const ObjectRule rule = object_rule(model, p, step.behavior);
      std::optional<ArgumentProblem> found;
      if (p.kind == ParameterKind::number) {
        found = check_number(p, rule.learned, i, step, *a);
      } else {
        const TestContext context{&header, world, &step.arguments, nullptr};
        found = check_object(rule, context, used[{step.behavior, p.name}], i, step, *a);
      }
      if (found) out.push_back(std::move(*found));
    }
    for (const auto& a : step.arguments) used[{step.behavior, a.name}].insert(a.value);
    for (auto& record : records) {
      if (record.quantifier->behavior != step.behavior) continue;
      const Argument* a = argument_named(step.arguments, record.quantifier->parameter);
      if (a == nullptr) continue;
      auto [it, first] = record.first_done.emplace(a->value, i);
      if (first) continue;
      out.push_back(problem(ArgumentProblemKind::done_twice, i, step, *a,
                            subject_words(step.behavior, a->name) + " " + a->value +
                                " was done already at " + ordinal_step(it->second) +
                                ": " + step.behavior + " is done once for every " +
                                rule_category_words(header, record.rule)));
    }
  }
  for (const auto& record : records) {
    for (const auto& object : record.expected) {
      if (record.first_done.contains(object)) continue;
      out.push_back(ArgumentProblem{
          ArgumentProblemKind::left_out, steps.size(), record.quantifier->behavior,
          record.quantifier->parameter, object,
          object + " was left out: " + record.quantifier->behavior +
              " is done for every " + rule_category_words(header, record.rule)});
    }
  }
  return out;
}

std::string format_argument_problem(const ArgumentProblem& problem) {
  using namespace parameters_exec;
  if (problem.kind == ArgumentProblemKind::left_out) return problem.message;
  return ordinal_step(problem.step) + ": " + problem.message;
}

void add_argument_problems(CheckReport& report, const std::vector<ArgumentProblem>& problems) {
  for (const auto& problem : problems) {
    std::string text = format_argument_problem(problem);
    if (problem.kind == ArgumentProblemKind::against_rule) {
      report.notes.push_back(std::move(text));
    } else if (problem.kind == ArgumentProblemKind::left_out) {
      report.complete = false;
      if (report.mode() == Mode::generalize) {
        report.generalize().missing.push_back(std::move(text));
      } else {
        report.notes.push_back(std::move(text));
      }
    } else {
      report.consistent = false;
      report.complete = false;
      const std::size_t step = problem.step + 1;
      if (!report.first_error || step < *report.first_error) report.first_error = step;
      report.parameters.push_back(std::move(text));
    }
  }
}

}  // namespace precon
