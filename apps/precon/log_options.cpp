#include "apps/precon/log_options.hpp"

#include <vector>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "formats/event_log/activity_names.hpp"
#include "learn/merge.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/check_output.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// The flag of each option the readers' errors name (InputError::field()).
std::string_view flag_of(LogOption option) {
  switch (option) {
    case LogOption::input_format:
      return "--input-format";
    case LogOption::amount_key:
      return "--amount-key";
    case LogOption::sort_by_time:
      return "--sort-by-time";
    case LogOption::lifecycle:
      return "--lifecycle";
    case LogOption::case_column:
      return "--case";
    case LogOption::activity_column:
      return "--activity";
    case LogOption::timestamp_column:
      return "--timestamp";
    case LogOption::amount_column:
      return "--amount";
    case LogOption::actor_column:
      return "--actor";
  }
  return "";
}

// What `read` gives, its errors about an option spelled as the option's flag.
template <class Read>
auto with_flags(Read read) {
  try {
    return read();
  } catch (const InputError& e) {
    if (auto option = parse_log_option(e.field())) throw e.respelled(flag_of(*option));
    throw;
  }
}

}  // namespace

void add_log_options(CLI::App& command, LogInput& input) {
  input.command = command.get_name();
  LogReadOptions& o = input.options;
  const std::string group = "Event logs (docs/formats.md)";
  std::vector<std::string> formats = input_format_names();
  command
      .add_option_function<std::string>(
          "--input-format",
          [&o](const std::string& name) { o.format = *parse_input_format(name); },
          "Read TASK (and learn --add, check --file) as " + join(formats, "|") +
              " (default: automatic, by its extension: .xes, .xes.gz, .csv, .yaml)")
      ->check(CLI::IsMember(formats))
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
  command
      .add_option_function<std::string>(
          "--lifecycle",
          [&o](const std::string& name) { o.lifecycle = *parse_lifecycle(name); },
          "XES: the events that are steps, by lifecycle:transition (default: complete)")
      ->check(CLI::IsMember({"start", "complete", "all"}))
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
                    bool json) {
  if (!is_event_log_format(resolve_input_format(path, input.options))) return false;
  std::vector<LogWarning> warnings;
  LoggedTask logged =
      with_flags([&] { return read_event_log(path, input.options, &warnings); });
  for (const auto& w : warnings)
    warn(input.command, w.where.to_string() + ": " + w.message);
  const auto& behaviors = logged.header.catalogue.behaviors();
  std::string out;
  std::vector<Step> steps;
  for (std::size_t d = 0; d < logged.log.demonstration_count(); ++d) {
    steps.clear();
    Location where{logged.header.source, logged.log.line(d), 0};
    for (std::uint32_t s : logged.log.demonstration(d)) {
      const Symbol& symbol = logged.log.symbol(s);
      steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount, where});
    }
    CheckReport report = checker.check(steps);
    if (json) {
      out += d == 0 ? "[\n  " : ",\n  ";
      append_check_json(out, report, static_cast<std::size_t>(logged.log.line(d)), 1);
    } else {
      out += "line " + std::to_string(logged.log.line(d)) + ": ";
      append_check_text(out, report);
    }
  }
  if (json) out += logged.log.demonstration_count() == 0 ? "[]\n" : "\n]\n";
  emit(out);
  return true;
}

Task with_log_file(const Task& task, const std::string& path, const LogInput& input) {
  return with_flags([&] { return with_file(task, path, input.options); });
}

}  // namespace precon::cli
