// load, load_model, loads_model, load_task and parse_steps: files and
// texts into Models, Tasks and Steps.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::python {

namespace {

// The event log options of load() and load_task(), as keyword arguments
// (docs/python.md; the CLI's --input-format, --amount-key, ...).
struct LogArgs {
  std::string input_format = "automatic";
  std::string amount_key;
  bool sort_by_time = false;
  std::string lifecycle = "complete";
  std::string case_column = "case:concept:name";
  std::string activity_column = "concept:name";
  std::string timestamp_column = "time:timestamp";
  std::string amount_column;
  std::string actor_column;

  [[nodiscard]] LogReadOptions options() const {
    LogReadOptions o;
    auto format = parse_input_format(input_format);
    if (!format) {
      throw InputError("input_format: expected one of " +
                       join(input_format_names(), ", ") + ", got '" + input_format + "'");
    }
    auto life = parse_lifecycle(lifecycle);
    if (!life)
      throw InputError("lifecycle: expected start, complete or all, got '" + lifecycle +
                       "'");
    o.format = *format;
    o.amount_key = amount_key;
    o.sort_by_time = sort_by_time;
    o.lifecycle = *life;
    o.case_column = case_column;
    o.activity_column = activity_column;
    o.timestamp_column = timestamp_column;
    o.amount_column = amount_column;
    o.actor_column = actor_column;
    return o;
  }
};

// A reader's warnings (overlapping segments) as Python UserWarnings.
void warn_all(const std::vector<LogWarning>& warnings) {
  for (const auto& w : warnings) {
    std::string where = w.where.to_string();
    std::string text = where.empty() ? w.message : where + ": " + w.message;
    if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0)
      throw py::error_already_set();
  }
}

PyTask task_from_file(const std::string& path, const LogArgs& args) {
  LogReadOptions options = args.options();
  if (is_event_log_format(resolve_input_format(path, options))) {
    std::vector<LogWarning> warnings;
    PyTask out{read_event_log(path, options, &warnings)};
    warn_all(warnings);
    return out;
  }
  if (options.format == InputFormat::yaml ||
      (options.format == InputFormat::automatic && has_yaml_extension(path))) {
    Task task = load_task(path);
    PyTask out;
    out.task.header = header_of(task);
    out.task.log = event_log_of(task);
    out.task.parameters = parameters_of(task);
    return out;
  }
  std::string text = read_file(path);
  return PyTask{parse_logged_text(text, path)};
}

py::list steps_list(const std::vector<Step>& steps) {
  py::list out;
  // Each step without where it was written (a Python Step has no place);
  // set member by member: g++ 12 took the braced temporary's Location for
  // uninitialized (-Wmaybe-uninitialized, once the module is compiled
  // without link-time optimization).
  for (const auto& s : steps) {
    Step step;
    step.behavior = s.behavior;
    step.amount = s.amount;
    step.arguments = s.arguments;
    out.append(py::cast(std::move(step)));
  }
  return out;
}

void bind_load(py::module_& mod) {
  mod.def(
      "load",
      [](const std::string& path, const std::string& input_format,
         const std::string& amount_key, bool sort_by_time, const std::string& lifecycle,
         const std::string& case_column, const std::string& activity_column,
         const std::string& timestamp_column, const std::string& amount_column,
         const std::string& actor_column, const std::optional<std::string>& told) {
        LogArgs args{input_format,     amount_key,    sort_by_time,
                     lifecycle,        case_column,   activity_column,
                     timestamp_column, amount_column, actor_column};
        LogReadOptions options = args.options();
        std::shared_ptr<const Model> model;
        std::vector<LogWarning> warnings;
        {
          py::gil_scoped_release release;
          model = load_source(path, options, &warnings);
          if (told) {  // as the CLI's --told FILE (apps/precon/log_options.cpp)
            ToldFacts merged = merge_told(model->told(), load_told(*told));
            model = std::make_shared<const Model>(model->with_told(std::move(merged)));
          }
        }
        warn_all(warnings);
        return PyModel(model);
      },
      py::arg("path"), py::kw_only(), py::arg("input_format") = "automatic",
      py::arg("amount_key") = "", py::arg("sort_by_time") = false,
      py::arg("lifecycle") = "complete", py::arg("case") = "case:concept:name",
      py::arg("activity") = "concept:name", py::arg("timestamp") = "time:timestamp",
      py::arg("amount") = "", py::arg("actor") = "", py::arg("told") = py::none(),
      R"doc(Loads a task file (YAML, or text with one demonstration a line) and learns it,
or loads a model file (.json): the Model every ``precon`` command would use.
Event logs too (XES, CSV, interval annotations; docs/formats.md), chosen by the
name or ``input_format``; the keyword arguments are the CLI's --input-format,
--amount-key, --sort-by-time, --lifecycle, --case, --activity, --timestamp,
--amount and --actor. told: a told-facts file (YAML ``preconditions``,
``required``, ``optional``) added to the task's, as ``--told FILE``. A
reader's warnings are UserWarnings.)doc");
}

void bind_model_loading(py::module_& mod) {
  mod.def(
      "load_model",
      [](const std::string& path) {
        std::string text = read_file(path);
        py::gil_scoped_release release;
        return PyModel(std::make_shared<const Model>(load_model(text, path)));
      },
      py::arg("path"), "Loads a model file (``model.save()``, ``precon learn -o``).");
  mod.def(
      "loads_model",
      [](const std::string& text) {
        return PyModel(std::make_shared<const Model>(load_model(text, "<string>")));
      },
      py::arg("text"), "A Model from a model file's text (``model.model_file()``).");
}

void bind_task_loading(py::module_& mod) {
  mod.def(
      "load_task",
      [](const std::string& path, const std::string& input_format,
         const std::string& amount_key, bool sort_by_time, const std::string& lifecycle,
         const std::string& case_column, const std::string& activity_column,
         const std::string& timestamp_column, const std::string& amount_column,
         const std::string& actor_column, const std::optional<std::string>& told) {
        PyTask task =
            task_from_file(path, LogArgs{input_format, amount_key, sort_by_time,
                                         lifecycle, case_column, activity_column,
                                         timestamp_column, amount_column, actor_column});
        if (told) {  // as the CLI's --told FILE
          Task& header = task.task.header;
          header.told = merge_told(header.told, load_told(*told));
          validate_told(header.told, header.catalogue);
        }
        return task;
      },
      py::arg("path"), py::kw_only(), py::arg("input_format") = "automatic",
      py::arg("amount_key") = "", py::arg("sort_by_time") = false,
      py::arg("lifecycle") = "complete", py::arg("case") = "case:concept:name",
      py::arg("activity") = "concept:name", py::arg("timestamp") = "time:timestamp",
      py::arg("amount") = "", py::arg("actor") = "", py::arg("told") = py::none(),
      "Loads a task file (YAML, or text with one demonstration a line) or an event "
      "log (XES, CSV, interval annotations; docs/formats.md) without learning it. "
      "told: a told-facts file added to the task's (``--told FILE``).");
  mod.def(
      "parse_steps",
      [](const std::string& text) {
        return steps_list(parse_steps(text, Location{"STEPS", 1, 1}));
      },
      py::arg("text"),
      "Steps in step notation (\"F(2) St St(1/4)\") as a list of Steps.");
}

}  // namespace

void bind_loading(py::module_& mod) {
  bind_load(mod);
  bind_model_loading(mod);
  bind_task_loading(mod);
}

}  // namespace precon::python
