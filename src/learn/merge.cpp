#include "learn/merge.hpp"

#include "learn/shard.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "task/step_reading.hpp"

namespace precon {
namespace {

// Appends `model`'s demonstrations to `out`, each step's symbol translated
// once: what with_demonstrations' validate() and event_log_of do per step
// (the catalogue grows in order of first appearance, or is checked), a
// table lookup per step here.
void append_log(LoggedTask& out, const Model& model) {
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  Catalogue& catalogue = out.header.catalogue;
  auto translate = [&](std::uint32_t s, std::size_t d) {
    const Symbol& from = log.symbol(s);
    Step step{behaviors[from.behavior].id, from.amount,
              Location{model.header().source, log.line(d), log.line(d) > 0 ? 1 : 0}};
    if (out.header.catalogue_given) {
      detail::check_against_catalogue(step, catalogue);
    } else {
      catalogue.allow(step.behavior, step.amount);
    }
    auto behavior = static_cast<std::uint32_t>(*catalogue.index_of(step.behavior));
    return out.log.intern(behavior, step.amount);
  };
  append_translated(out.log, log, translate,
                    [&](std::size_t d) { out.log.end_demonstration(log.line(d), log.case_id(d)); });
}

}  // namespace

namespace detail {
Catalogue keep_names(const Catalogue& rebuilt, const Catalogue& a, const Catalogue& b) {
  const Catalogue* from[] = {&a, &b};
  return with_names(rebuilt, from);
}
}  // namespace detail
using detail::keep_names;

Task combine_tasks(const Task& first, const Task& second) {
  check_same_task(first, second);
  // Told facts are kept and merged; two answers to one question that differ
  // are an error naming both (before any demonstration is copied).
  ToldFacts told = merge_told(first.told, second.told);
  Task out = with_demonstrations(first, second.demonstrations);
  if (!out.catalogue_given)
    out.catalogue = keep_names(out.catalogue, first.catalogue, second.catalogue);
  if (out.name.empty()) out.name = second.name;
  out.told = std::move(told);
  validate_told(out.told, out.catalogue);
  return out;
}

Task with_demonstrations(const Task& task, std::vector<Demonstration> more) {
  Task out = task;
  out.demonstrations.reserve(out.demonstrations.size() + more.size());
  for (auto& demo : more) out.demonstrations.push_back(std::move(demo));
  // Without a catalogue it is what the demonstrations use, in order of first
  // appearance: rebuilding it from all of them is what learning at once does.
  if (!out.catalogue_given) out.catalogue = Catalogue{};
  validate(out);
  if (!out.catalogue_given) out.catalogue = keep_names(out.catalogue, task.catalogue, {});
  return out;
}

Model merge_models(const Model& first, const Model& second) {
  // combine_tasks on the models' event logs: the same task, learned the same
  // way, without a Step per step (the Python module's tree of merges).
  check_same_task(first.header(), second.header());
  ToldFacts told = merge_told(first.told(), second.told());
  LoggedTask out{first.header(), EventLog{}};
  if (!out.header.catalogue_given) out.header.catalogue = Catalogue{};
  if (out.header.name.empty()) out.header.name = second.header().name;
  out.log.reserve_steps(first.event_log().step_count() + second.event_log().step_count(),
                        first.demonstration_count() + second.demonstration_count());
  append_log(out, first);
  append_log(out, second);
  if (!out.header.catalogue_given) {
    out.header.catalogue =
        keep_names(out.header.catalogue, first.catalogue(), second.catalogue());
  }
  out.header.told = std::move(told);
  validate_told(out.header.told, out.header.catalogue);
  return Model::learn(std::move(out));
}

Model add_demonstrations(const Model& model, std::vector<Demonstration> more) {
  return Model::learn(with_demonstrations(model.build_task(), std::move(more)));
}

}  // namespace precon
