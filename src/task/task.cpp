#include "precon/task/task.hpp"

#include "precon/util/error.hpp"
#include "task/step_reading.hpp"

namespace precon {
namespace {

std::string allowed_list(const BehaviorSpec& spec) {
  std::string out;
  for (const auto& amount : spec.amounts) {
    if (!out.empty()) out += ", ";
    out += amount.to_string();
  }
  return out;
}

}  // namespace

namespace detail {

void check_against_catalogue(const Step& step, const Catalogue& catalogue) {
  const BehaviorSpec* spec = catalogue.find(step.behavior);
  if (spec == nullptr) {
    std::string known;
    for (const auto& b : catalogue.behaviors())
      known += (known.empty() ? "" : ", ") + b.id;
    throw InputError(
        "unknown behavior '" + step.behavior + "' (the catalogue has: " + known + ")",
        step.where);
  }
  if (!catalogue.allows(step.behavior, step.amount)) {
    throw InputError("behavior '" + step.behavior + "' cannot do " +
                         step.amount.to_string() +
                         " in one step (allowed: " + allowed_list(*spec) + ")",
                     step.where);
  }
}

}  // namespace detail

void validate(Task& task) {
  if (task.demonstrations.empty()) {
    throw InputError("the task has no demonstrations", Location{task.source, 0, 0});
  }
  for (const auto& demo : task.demonstrations) {
    if (demo.steps.empty()) throw InputError("empty demonstration", demo.where);
    for (const auto& step : demo.steps) {
      if (task.catalogue_given) {
        detail::check_against_catalogue(step, task.catalogue);
      } else {
        task.catalogue.allow(step.behavior, step.amount);
      }
    }
  }
  validate_told(task.told, task.catalogue);
}

std::optional<std::string> validate_step(const Task& task, const Step& step) {
  if (task.catalogue_given) {
    detail::check_against_catalogue(step, task.catalogue);
    return std::nullopt;
  }
  const BehaviorSpec* spec = task.catalogue.find(step.behavior);
  if (spec == nullptr || task.catalogue.allows(step.behavior, step.amount))
    return std::nullopt;
  const std::string text = format_step(step.behavior, step.amount);
  return text + ": the demonstrations did " + step.behavior + " only in steps of " +
         allowed_list(*spec) + "; the task declares no catalogue (behaviors:), so " +
         text + " is taken as given";
}

Task header_of(const Task& task) {
  Task header;
  header.name = task.name;
  header.threshold = task.threshold;
  header.catalogue = task.catalogue;
  header.catalogue_given = task.catalogue_given;
  header.told = task.told;
  header.objects = task.objects;
  header.source = task.source;
  return header;
}

}  // namespace precon
