#include "apps/precon/log_options.hpp"

#include <vector>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "formats/event_log/activity_names.hpp"
#include "learn/merge.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// What `read` gives, its errors about an option spelled as the option's flag
// (for the commands that print an error and go on, as main does for the rest).
template <class Read>
auto with_flags(Read read) {
  try {
    return read();
  } catch (const InputError& e) {
    throw spelled_as_flags(e);
  }
}

}  // namespace

void add_log_options(CLI::App& command, LogInput& input) {
  input.command = command.get_name();
  command
      .add_option("--told", input.told,
                  "Told facts (preconditions, required, optional, alternatives, "
                  "not_alternatives: a YAML file as "
                  "docs/formats.md, \"Told facts\", says) added to the task's own")
      ->group("Told facts");
  LogReadOptions& o = input.options;
  const std::string group = "Event logs (docs/formats.md)";
  std::vector<std::string> formats = input_format_names();
  add_enum_option(
      command, "--input-format", o.format,
      choices_of<InputFormat>(formats, parse_input_format),
      "Read TASK (and learn --add, check --file) as " + join(formats, "|") +
          " (default: automatic, by its extension: .xes, .xes.gz, .csv, .yaml)")
      ->group(group);
  command
      .add_option("--amount-key", o.amount_key,
                  "XES: the numeric event attribute that is a step's amount (default: "
                  "amount 1)")
      ->group(group);
  command
      .add_flag("--sort-by-time", o.sort_by_time,
                "XES: order each trace's events by time:timestamp (stable)")
      ->group(group);
  add_enum_option(command, "--lifecycle", o.lifecycle,
                  choices_of<Lifecycle>({"start", "complete", "all"}, parse_lifecycle),
                  "XES: the events that are steps, by lifecycle:transition (default: "
                  "complete)")
      ->group(group);
  command.add_option("--case", o.case_column, "CSV: the case (demonstration) column")
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--activity", o.activity_column, "CSV: the activity (behavior) column")
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--timestamp", o.timestamp_column,
                  "CSV: the ISO 8601 timestamp column (without it: the rows' order)")
      ->capture_default_str()
      ->group(group);
  command
      .add_option("--amount", o.amount_column,
                  "CSV: the amount column (default: amount 1)")
      ->group(group);
  command.add_option("--actor", o.actor_column, "CSV: the actor (resource) column")
      ->group(group);
}

std::shared_ptr<const Model> load(const std::string& path, const LogInput& input) {
  std::vector<LogWarning> warnings;
  auto model = with_flags([&] { return load_source(path, input.options, &warnings); });
  if (!input.told.empty()) {
    ToldFacts told = merge_told(model->told(), load_told(input.told));
    model = std::make_shared<const Model>(model->with_told(std::move(told)));
  }
  for (const auto& w : warnings) {
    std::string where = w.where.to_string();
    warn(input.command.empty() ? "load" : input.command,
         where.empty() ? w.message : where + ": " + w.message);
  }
  return model;
}

std::vector<std::pair<std::string, std::string>> mapped_names(const Model& model) {
  std::vector<std::pair<std::string, std::string>> names;
  for (const auto& spec : model.catalogue().behaviors()) {
    if (!spec.name.empty() && is_mapped_activity_id(spec.id) &&
        activity_name_of(spec.id) == spec.name) {
      names.emplace_back(spec.id, spec.name);
    }
  }
  return names;
}

std::string names_legend(const Model& model) {
  std::vector<std::string> names;
  for (const auto& [id, name] : mapped_names(model))
    names.push_back(id + " = \"" + printable(name) + "\"");
  return names.empty() ? "" : "names: " + join(names, ", ") + "\n";
}

nlohmann::json with_names(nlohmann::json out, const Model& model) {
  auto names = mapped_names(model);
  if (names.empty()) return out;
  nlohmann::json object = nlohmann::json::object();
  for (auto& [id, name] : names) object[id] = std::move(name);
  out["names"] = std::move(object);
  return out;
}

bool check_log_file(Checker& checker, const std::string& path, const LogInput& input,
                    bool json, const ArgumentCheck& arguments) {
  if (!is_event_log_format(resolve_input_format(path, input.options))) return false;
  std::vector<LogWarning> warnings;
  // Each report names its trace or case, not only an XML or CSV line.
  LogReadOptions options = input.options;
  options.keep_cases = true;
  LoggedTask logged =
      with_flags([&] { return read_event_log(path, options, &warnings); });
  for (const auto& w : warnings)
    warn(input.command, w.where.to_string() + ": " + w.message);
  std::string out;
  check_log(
      checker, logged, json ? CheckFormat::json : CheckFormat::text,
      [&](std::string_view text) { out += text; },
      [&](const std::string& text) { note(input.command, text); }, arguments);
  emit(out);
  return true;
}

Task with_log_file(const Task& task, const std::string& path, const LogInput& input) {
  return with_flags([&] { return with_file(task, path, input.options); });
}

}  // namespace precon::cli
