// What is learned from a task, with one owner (docs/development.md, "What is
// learned, and who owns it"): the model, and per set of constraint options
// the constraint model and the generalize policy, each learned the first
// time it is asked for and then shared, immutable, by everything that asks
// again. Every front end (the commands, serve, web, Python) gets what it
// needs from one LearnedTask; nothing else learns a constraint model.
//
// Lifecycle (OMPL's SimpleSetup): made from a model (learned from a task, or
// loaded from a model file); then asked for constraints, policies and
// checkers any number of times, from any thread (the first request of an
// option set learns under a lock; later ones wait for it or find it). What
// it returned never changes: a different task (more demonstrations, a told
// fact) is a different model, and so a different LearnedTask.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/exec/mode.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/policy_factory.hpp"  // make_policy, for one-off use
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/learn/questions.hpp"

namespace precon {

class LearnedTask {
 public:
  // Throws std::invalid_argument without a model.
  explicit LearnedTask(std::shared_ptr<const Model> model);
  LearnedTask(const LearnedTask&) = delete;
  LearnedTask& operator=(const LearnedTask&) = delete;
  ~LearnedTask();

  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] const std::shared_ptr<const Model>& shared_model() const {
    return model_;
  }

  // The constraint model under `options`: learned on the first request for
  // these options (from the model file's statistics when it has them), the
  // same object afterwards.
  [[nodiscard]] std::shared_ptr<const Constraints> constraints(
      const ConstraintOptions& options = {});
  // The policy of `mode` (generalize: over constraints(options); imitate
  // ignores the options), made once per mode and options.
  [[nodiscard]] std::shared_ptr<const Policy> policy(
      Mode mode, const ConstraintOptions& options = {});
  // A checker of `mode` over this model (generalize: over
  // constraints(options)). Each call gives a checker of its own: a checker
  // keeps scratch space and serves one thread at a time.
  [[nodiscard]] Checker checker(Mode mode, const ConstraintOptions& options = {});

  // What to ask the teacher under `options`, best first (learn/questions.hpp).
  [[nodiscard]] std::vector<Question> questions(const ConstraintOptions& options = {});

  // What the demonstrations say of parameters, the world and "all of them"
  // (learn/parameters.hpp): learned on the first request, the same object
  // afterwards; empty for a task without parameters, objects or states
  // (nothing is built for it).
  [[nodiscard]] std::shared_ptr<const ParameterModel> parameters();

  // How many constraint models this task has learned so far: one per option
  // set asked for (what the tests count).
  [[nodiscard]] std::size_t constraint_models_learned() const;
  // How many times this task has learned its parameters: 0 or 1 (the
  // generalize policy's open choices and parameters() share the one).
  [[nodiscard]] std::size_t parameter_models_learned() const;

 private:
  struct Learned;  // src/exec/learned_task.cpp

  std::shared_ptr<const Model> model_;
  std::unique_ptr<Learned> learned_;
};

}  // namespace precon
