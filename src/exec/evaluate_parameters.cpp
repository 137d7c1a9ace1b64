#include "exec/evaluate_parameters.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

#include "exec/evaluate.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/util/error.hpp"

// The helpers have a namespace of their own: the unity build puts this file
// in a batch with others (docs/development.md, "Build and test times").
namespace precon::evaluate_parameters_detail {
namespace {

const Argument* argument_named(const std::vector<Argument>& arguments,
                               std::string_view name) {
  for (const auto& a : arguments) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

// Two values of one parameter are the same when their texts are, or (a
// number) when they read as the same number: "10" and "20/2".
bool same_value(const std::string& a, const std::string& b, ParameterKind kind) {
  if (a == b) return true;
  if (kind != ParameterKind::number) return false;
  const auto na = attribute_number(a);
  const auto nb = attribute_number(b);
  return na && nb && *na == *nb;
}

// What decides an argument, as the whole model has it.
PredictionKind argument_kind(const LearnedParameter* lp, ParameterKind kind) {
  if (lp != nullptr) {
    if (lp->constant) return PredictionKind::constant;
    if (lp->rule) return PredictionKind::rule;
    if (lp->choice && (!lp->choice->prefer.empty() || !lp->choice->order_by.empty()))
      return PredictionKind::choice;
  }
  return kind == ParameterKind::number ? PredictionKind::number : PredictionKind::category;
}

bool is_quantified(const ParameterModel& model, std::string_view behavior,
                   std::string_view parameter) {
  const Quantifier* q = model.quantifier(behavior);
  return q != nullptr && q->parameter == parameter;
}

// The first option of `options` a demonstration does, by its step: nullopt
// when it does none.
std::optional<std::size_t> first_option_step(const Demonstration& demo,
                                             const std::vector<std::string>& options) {
  for (std::size_t i = 0; i < demo.steps.size(); ++i) {
    if (std::find(options.begin(), options.end(), demo.steps[i].behavior) != options.end())
      return i;
  }
  return std::nullopt;
}

std::size_t steps_of(const Demonstration& demo, std::string_view behavior) {
  return static_cast<std::size_t>(
      std::count_if(demo.steps.begin(), demo.steps.end(),
                    [&](const Step& s) { return s.behavior == behavior; }));
}

// The most frequent of counted values: ties by the smaller key (values by
// name, counts by number, options by catalogue order through their index).
template <typename Key>
std::optional<Key> most_frequent(const std::map<Key, std::size_t>& counted) {
  std::optional<Key> best;
  std::size_t times = 0;
  for (const auto& [key, n] : counted) {
    if (n > times) {
      best = key;
      times = n;
    }
  }
  return best;
}

// What the demonstrations a fold learns from did, for its baselines.
class Baselines {
 public:
  Baselines(const Task& task, const std::vector<std::size_t>& others) {
    for (std::size_t d : others) {
      const Demonstration& demo = task.demonstrations[d];
      for (const Step& step : demo.steps) {
        for (const Argument& a : step.arguments) ++values_[{step.behavior, a.name}][a.value];
      }
      demonstrations_.push_back(&demo);
    }
  }

  // The value of (behavior, parameter) the others gave most often among
  // those present in `world` (a number: any), ties by name.
  std::optional<std::string> value(std::string_view behavior, std::string_view parameter,
                                   ParameterKind kind, const WorldState& world) const {
    auto it = values_.find({std::string(behavior), std::string(parameter)});
    if (it == values_.end()) return std::nullopt;
    std::map<std::string, std::size_t> present;
    for (const auto& [value, n] : it->second) {
      if (kind == ParameterKind::number || world.empty() || world.contains(value))
        present.emplace(value, n);
    }
    return most_frequent(present);
  }

  // How many times the others did `behavior` most often, ties by the fewer.
  std::size_t count(std::string_view behavior) const {
    std::map<std::size_t, std::size_t> counts;
    for (const Demonstration* demo : demonstrations_) ++counts[steps_of(*demo, behavior)];
    return most_frequent(counts).value_or(0);
  }

  // The option of `options` the others did first most often, ties by the
  // options' order.
  std::optional<std::string> option(const std::vector<std::string>& options) const {
    std::map<std::size_t, std::size_t> taken;
    for (const Demonstration* demo : demonstrations_) {
      if (auto i = first_option_step(*demo, options)) {
        const std::string& b = demo->steps[*i].behavior;
        ++taken[static_cast<std::size_t>(
            std::find(options.begin(), options.end(), b) - options.begin())];
      }
    }
    auto best = most_frequent(taken);
    if (!best) return std::nullopt;
    return options[*best];
  }

 private:
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::size_t>>
      values_;
  std::vector<const Demonstration*> demonstrations_;
};

// The rows of the whole model's parameters, quantifiers and choices, in
// their order, each found again by its subject while counting.
class Tally {
 public:
  PredictionCount& row(PredictionKind kind, const std::string& behavior,
                       const std::string& parameter,
                       const std::vector<std::string>& options = {}) {
    const auto key = std::make_tuple(static_cast<int>(kind_order(kind)), behavior,
                                     parameter, options);
    auto it = index_.find(key);
    if (it != index_.end()) return rows_[it->second];
    index_.emplace(key, rows_.size());
    rows_.push_back(PredictionCount{kind, behavior, parameter, options, 0, 0, 0});
    return rows_.back();
  }

  void count(PredictionCount& row, bool predicted, bool baseline) {
    ++row.of;
    row.predicted += predicted ? 1 : 0;
    row.baseline += baseline ? 1 : 0;
  }

  std::vector<PredictionCount> rows() && { return std::move(rows_); }

 private:
  // Arguments first (their kinds say what decides them), then quantifiers,
  // then behavior choices: the rows are kept in first-counted order within.
  static int kind_order(PredictionKind kind) {
    return kind == PredictionKind::quantifier ? 1 : kind == PredictionKind::behavior ? 2 : 0;
  }

  std::vector<PredictionCount> rows_;
  std::map<std::tuple<int, std::string, std::string, std::vector<std::string>>,
           std::size_t>
      index_;
};

// The order of the rows: arguments by behavior in catalogue order, then by
// parameter in declaration order; quantifiers and choices in the whole
// model's order.
std::vector<PredictionCount> ordered(std::vector<PredictionCount> rows, const Task& task,
                                     const ParameterModel& whole) {
  auto rank = [&](const PredictionCount& r) {
    std::size_t group = r.kind == PredictionKind::quantifier ? 1
                        : r.kind == PredictionKind::behavior ? 2
                                                             : 0;
    std::size_t first = 0;
    std::size_t second = 0;
    if (group == 0) {
      const auto& behaviors = task.catalogue.behaviors();
      for (std::size_t b = 0; b < behaviors.size(); ++b) {
        if (behaviors[b].id != r.behavior) continue;
        first = b;
        for (std::size_t p = 0; p < behaviors[b].parameters.size(); ++p) {
          if (behaviors[b].parameters[p].name == r.parameter) second = p;
        }
      }
    } else if (group == 1) {
      for (std::size_t q = 0; q < whole.quantifiers.size(); ++q) {
        if (whole.quantifiers[q].behavior == r.behavior) first = q;
      }
    } else {
      for (std::size_t c = 0; c < whole.choices.size(); ++c) {
        if (whole.choices[c].options == r.options) first = c;
      }
    }
    return std::make_tuple(group, first, second);
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const PredictionCount& a, const PredictionCount& b) {
                     return rank(a) < rank(b);
                   });
  return rows;
}

std::vector<PredictionCount> summed_by_kind(const std::vector<PredictionCount>& rows) {
  std::map<PredictionKind, PredictionCount> sums;
  for (const auto& r : rows) {
    PredictionCount& sum = sums.try_emplace(r.kind, PredictionCount{r.kind, "", "", {}, 0, 0, 0})
                               .first->second;
    sum.of += r.of;
    sum.predicted += r.predicted;
    sum.baseline += r.baseline;
  }
  std::vector<PredictionCount> out;
  for (auto& [kind, sum] : sums) out.push_back(std::move(sum));
  return out;
}

// One held-out demonstration against the model learned from the others.
class HeldOutJudge {
 public:
  HeldOutJudge(const Task& task, const ParameterModel& whole, const ParameterModel& fold,
               const Baselines& baselines, Tally& tally)
      : task_(task), whole_(whole), fold_(fold), baselines_(baselines), tally_(tally) {}

  void judge(const Demonstration& demo) {
    arguments(demo);
    quantifiers(demo);
    choices(demo);
  }

 private:
  // Each argument of each step, in the world before it, the steps before it
  // done; a quantified parameter's object is each one in turn, its count
  // judged below.
  void arguments(const Demonstration& demo) {
    std::vector<Step> done;
    for (std::size_t i = 0; i < demo.steps.size(); ++i) {
      const Step& step = demo.steps[i];
      const BehaviorSpec* spec = task_.catalogue.find(step.behavior);
      if (spec != nullptr && !spec->parameters.empty() && !step.arguments.empty()) {
        const WorldState world = state_before(task_.objects, demo.states, i);
        for (const ParameterSpec& p : spec->parameters) {
          const Argument* given = argument_named(step.arguments, p.name);
          if (given == nullptr || is_quantified(whole_, step.behavior, p.name)) continue;
          const auto predicted =
              predict_argument(fold_, task_, step, p.name, world, done);
          const auto baseline = baselines_.value(step.behavior, p.name, p.kind, world);
          PredictionCount& row = tally_.row(
              argument_kind(whole_.find(step.behavior, p.name), p.kind), step.behavior,
              p.name);
          tally_.count(row, predicted && same_value(*predicted, given->value, p.kind),
                       baseline && same_value(*baseline, given->value, p.kind));
        }
      }
      done.push_back(step);
    }
  }

  // How many times each quantified behavior is done in the demonstration's
  // scene (the world before its first step).
  void quantifiers(const Demonstration& demo) {
    const WorldState scene = state_before(task_.objects, demo.states, 0);
    for (const Quantifier& q : whole_.quantifiers) {
      const std::size_t actual = steps_of(demo, q.behavior);
      const std::size_t baseline = baselines_.count(q.behavior);
      const std::size_t predicted =
          quantified_count(fold_, q.behavior, scene).value_or(baseline);
      tally_.count(tally_.row(PredictionKind::quantifier, q.behavior, ""),
                   predicted == actual, baseline == actual);
    }
  }

  // Which option of each behavior choice is done, in the world before the
  // first step of one of them (none done: no choice made).
  void choices(const Demonstration& demo) {
    for (const BehaviorChoice& c : whole_.choices) {
      const auto at = first_option_step(demo, c.options);
      if (!at) continue;
      const std::string& actual = demo.steps[*at].behavior;
      const WorldState world = state_before(task_.objects, demo.states, *at);
      const auto baseline = baselines_.option(c.options);
      auto predicted = choose_behavior(fold_, c.options, world);
      if (!predicted) predicted = baseline;
      tally_.count(tally_.row(PredictionKind::behavior, "", "", c.options),
                   predicted == actual, baseline == actual);
    }
  }

  const Task& task_;
  const ParameterModel& whole_;
  const ParameterModel& fold_;
  const Baselines& baselines_;
  Tally& tally_;
};

}  // namespace
}  // namespace precon::evaluate_parameters_detail

namespace precon {

std::string_view to_string(PredictionKind kind) {
  switch (kind) {
    case PredictionKind::constant:
      return "constant";
    case PredictionKind::rule:
      return "rule";
    case PredictionKind::choice:
      return "choice";
    case PredictionKind::category:
      return "category";
    case PredictionKind::number:
      return "number";
    case PredictionKind::quantifier:
      return "quantifier";
    case PredictionKind::behavior:
      return "behavior";
  }
  throw InternalError("unknown prediction kind");
}

std::string PredictionCount::subject() const {
  if (kind == PredictionKind::behavior) {
    std::string out;
    for (std::size_t i = 0; i < options.size(); ++i)
      out += (i == 0 ? "" : i + 1 == options.size() ? " or " : ", ") + options[i];
    return out;
  }
  return parameter.empty() ? behavior : behavior + "'s " + parameter;
}

ParameterEvaluation evaluate_parameters(const Task& task, const ParameterModel& whole,
                                        const std::vector<std::size_t>& held_out) {
  return evaluate_parameters(task, whole, held_out,
                             [](const Task& others) { return learn_parameters(others); });
}

ParameterEvaluation evaluate_parameters(const Task& task, const ParameterModel& whole,
                                        const std::vector<std::size_t>& held_out,
                                        const FoldLearner& learn) {
  using namespace evaluate_parameters_detail;
  ParameterEvaluation out;
  if (whole.empty()) return out;
  out.held_out = held_out;
  Tally tally;
  for (std::size_t d : held_out) {
    std::vector<std::size_t> others;
    for (std::size_t o = 0; o < task.demonstrations.size(); ++o) {
      if (o != d) others.push_back(o);
    }
    const ParameterModel fold = learn(task_with(task, others));
    const Baselines baselines(task, others);
    HeldOutJudge(task, whole, fold, baselines, tally).judge(task.demonstrations.at(d));
  }
  out.counts = ordered(std::move(tally).rows(), task, whole);
  out.by_kind = summed_by_kind(out.counts);
  return out;
}

}  // namespace precon
