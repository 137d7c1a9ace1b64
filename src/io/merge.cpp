#include "precon/io/merge.hpp"

#include "precon/io/model_io.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/shard.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task_io.hpp"
#include "precon/util/error.hpp"
#include "precon/util/files.hpp"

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
                    [&](std::size_t d) { out.log.end_demonstration(log.line(d)); });
}

// A catalogue rebuilt from the demonstrations, with the names its behaviors
// had in `a` or `b` (an event log's activity names: docs/formats.md).
Catalogue keep_names(const Catalogue& rebuilt, const Catalogue& a, const Catalogue& b) {
  const Catalogue* from[] = {&a, &b};
  return with_names(rebuilt, from);
}

}  // namespace

Task combine_tasks(const Task& first, const Task& second) {
  check_same_task(first, second);
  Task out = with_demonstrations(first, second.demonstrations);
  if (!out.catalogue_given)
    out.catalogue = keep_names(out.catalogue, first.catalogue, second.catalogue);
  if (out.name.empty()) out.name = second.name;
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

Task with_file(const Task& task, const std::string& path) {
  std::string text = read_file(path);
  std::size_t first = text.find_first_not_of(" \t\r\n");
  bool is_model =
      path.ends_with(".json") || (first != std::string::npos && text[first] == '{');
  if (is_model) return combine_tasks(task, load_model(text, path).task());
  if (has_yaml_extension(path)) return combine_tasks(task, parse_task_yaml(text, path));
  return with_demonstrations(task, parse_task_text(text, path).demonstrations);
}

Task with_file(const Task& task, const std::string& path, const LogReadOptions& options) {
  InputFormat format = resolve_input_format(path, options);
  if (!is_event_log_format(format)) {
    if (options.format == InputFormat::automatic) return with_file(task, path);
    std::string text = read_file(path);
    std::string name = path == "-" ? "<stdin>" : path;
    if (format == InputFormat::yaml)
      return combine_tasks(task, parse_task_yaml(text, name));
    return with_demonstrations(task, parse_task_text(text, name).demonstrations);
  }
  // An event log carries no catalogue: its demonstrations are added as plain
  // text's are, and its activity names kept.
  LoggedTask logged = read_event_log(path, options);
  Task more = task_of(logged.header, logged.log);
  Task out = with_demonstrations(task, std::move(more.demonstrations));
  if (!out.catalogue_given)
    out.catalogue = keep_names(out.catalogue, task.catalogue, more.catalogue);
  return out;
}

Model merge_models(const Model& first, const Model& second) {
  // combine_tasks on the models' event logs: the same task, learned the same
  // way, without a Step per step (the Python module's tree of merges).
  check_same_task(first.header(), second.header());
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
  return Model::learn(std::move(out));
}

Model add_demonstrations(const Model& model, std::vector<Demonstration> more) {
  return Model::learn(with_demonstrations(model.task(), std::move(more)));
}

}  // namespace precon
