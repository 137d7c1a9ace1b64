#include "precon/exec/learned_task.hpp"

#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include "exec/generalize_policy.hpp"
#include "precon/learn/model.hpp"

namespace precon {
namespace {

bool same_options(const ConstraintOptions& a, const ConstraintOptions& b) {
  return a.order_support == b.order_support && a.confidence == b.confidence;
}

}  // namespace

// What was learned so far, per option set, behind one lock: learning is
// done once, by the first thread that asks; every later request returns the
// same immutable object.
struct LearnedTask::Learned {
  struct ForOptions {
    ConstraintOptions options;
    std::shared_ptr<const Constraints> constraints;
    std::shared_ptr<const Policy> generalize;
  };

  std::mutex mutex;
  // The counts every option set decides from: the model file's, or counted
  // by the first constraint model learned here.
  std::shared_ptr<const ConstraintStatistics> statistics;
  std::vector<ForOptions> by_options;  // a handful: a linear search
  std::shared_ptr<const Policy> imitate;
  std::shared_ptr<const ParameterModel> parameters;
  std::size_t constraint_models = 0;
  std::size_t parameter_models = 0;

  ForOptions& entry(const ConstraintOptions& options) {
    for (auto& e : by_options) {
      if (same_options(e.options, options)) return e;
    }
    return by_options.emplace_back(ForOptions{options, nullptr, nullptr});
  }

  // The constraint model of `e`, learned now if it is not yet. The caller
  // holds `mutex`: one acquisition covers the check, the learning and
  // whatever the caller makes from it, so no two threads learn one set.
  const std::shared_ptr<const Constraints>& constraints_locked(const Model& model,
                                                               ForOptions& e) {
    if (e.constraints) return e.constraints;
    if (statistics) {
      e.constraints = std::make_shared<const Constraints>(
          Constraints::learn(model, *statistics, e.options));
    } else {
      // The first: counting and learning in one pass, the counts kept for
      // the next option set.
      ConstraintStatistics counted;
      e.constraints = std::make_shared<const Constraints>(
          Constraints::learn(model, e.options, &counted));
      statistics = std::make_shared<const ConstraintStatistics>(std::move(counted));
    }
    ++constraint_models;
    return e.constraints;
  }

  // What was learned of parameters, learned now if it is not yet (the
  // caller holds `mutex`).
  const std::shared_ptr<const ParameterModel>& parameters_locked(const Model& model) {
    if (!parameters) {
      parameters = std::make_shared<const ParameterModel>(
          model.has_parameters() ? learn_parameters(model)
                                 : ParameterModel{});
      ++parameter_models;
    }
    return parameters;
  }
};

LearnedTask::LearnedTask(std::shared_ptr<const Model> model)
    : model_(std::move(model)), learned_(std::make_unique<Learned>()) {
  if (!model_) throw std::invalid_argument("LearnedTask: no model");
  if (const ConstraintStatistics* counts = model_->constraint_statistics())
    learned_->statistics = std::make_shared<const ConstraintStatistics>(*counts);
}

LearnedTask::~LearnedTask() = default;

std::shared_ptr<const Constraints> LearnedTask::constraints(
    const ConstraintOptions& options) {
  std::lock_guard lock(learned_->mutex);
  return learned_->constraints_locked(*model_, learned_->entry(options));
}

std::shared_ptr<const Policy> LearnedTask::policy(Mode mode,
                                                  const ConstraintOptions& options) {
  std::lock_guard lock(learned_->mutex);
  if (mode == Mode::imitate) {
    if (!learned_->imitate)
      learned_->imitate = std::make_shared<const ImitatePolicy>(model_);
    return learned_->imitate;
  }
  Learned::ForOptions& e = learned_->entry(options);
  if (!e.generalize) {
    // The planner keeps each learned behavior choice open for the world
    // (docs/parameters.md, "Behavior choices by the world").
    std::vector<std::vector<std::string>> open;
    if (model_->has_parameters()) {
      for (const auto& choice : learned_->parameters_locked(*model_)->choices)
        open.push_back(choice.options);
    }
    e.generalize = std::make_shared<const GeneralizePolicy>(
        model_, learned_->constraints_locked(*model_, e), open);
  }
  return e.generalize;
}

Checker LearnedTask::checker(Mode mode, const ConstraintOptions& options) {
  if (mode == Mode::imitate) return Checker(model_);
  Checker out(model_, constraints(options), mode);
  if (model_->has_parameters()) out.quantify(*parameters());
  return out;
}

std::vector<Question> LearnedTask::questions(const ConstraintOptions& options) {
  return precon::questions(*model_, *constraints(options));
}

std::shared_ptr<const ParameterModel> LearnedTask::parameters() {
  std::lock_guard lock(learned_->mutex);
  return learned_->parameters_locked(*model_);
}

std::size_t LearnedTask::constraint_models_learned() const {
  std::lock_guard lock(learned_->mutex);
  return learned_->constraint_models;
}

std::size_t LearnedTask::parameter_models_learned() const {
  std::lock_guard lock(learned_->mutex);
  return learned_->parameter_models;
}

}  // namespace precon
