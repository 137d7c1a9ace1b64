// Model: what precon learned, run, explained, checked and drawn.
#include <pybind11/stl.h>

#include <iostream>

#include "bindings.hpp"
#include "event_log.hpp"
#include "formats/declare/declare.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "learn/merge.hpp"
#include "present/check_output.hpp"
#include "present/describe.hpp"
#include "present/graph_formats.hpp"
#include "signatures.hpp"
#include "util/choice.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::python {

namespace {

TextOrBytes model_graph(PyModel& m, const std::string& format,
                        const std::optional<std::string>& behavior, bool precedence,
                        const AmountArg& order_support,
                        const OptionalAmountArg& confidence) {
  // The same formats and output as `precon graph` (present/graph_formats.hpp).
  const GraphFormat chosen = graph_format_from_name(format);
  const Model& model = *m.model;
  GraphRequest request;
  request.precedence = precedence;
  request.legend = false;  // as graph() has always drawn them
  if (precedence)
    request.constraints = graph_constraint_options(order_support, confidence);
  else if (chosen == GraphFormat::btcpp)
    request.constraints = constraint_options(order_support, confidence);
  if (behavior) {
    if (precedence) throw InputError("precedence=True cannot be used with behavior");
    request.only = find_unit(model, *behavior, "behavior");
  }
  std::string out = graph_output(*m.task, chosen, request);
  if (is_binary_graph_format(chosen)) return TextOrBytes(py::bytes(out));
  return TextOrBytes(py::str(out));
}

// What explain() gives: explain's text, its JSON text, or that JSON parsed.
enum class ExplainFormat { text, json, dict };
constexpr ExplainFormat kExplainFormats[] = {ExplainFormat::text, ExplainFormat::json,
                                             ExplainFormat::dict};

std::string_view explain_format_name(ExplainFormat format) {
  switch (format) {
    case ExplainFormat::text:
      return "text";
    case ExplainFormat::json:
      return "json";
    case ExplainFormat::dict:
      return "dict";
  }
  return "text";
}

const std::vector<std::string>& explain_format_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (ExplainFormat f : kExplainFormats) out.emplace_back(explain_format_name(f));
    return out;
  }();
  return names;
}

ExplainFormat explain_format_from_name(std::string_view name) {
  return parse_choice(name, "format", explain_format_names(), [](std::string_view text) {
    for (ExplainFormat f : kExplainFormats)
      if (explain_format_name(f) == text) return std::optional<ExplainFormat>(f);
    return std::optional<ExplainFormat>();
  });
}

// A Model pickles as the binary format (src/formats/binary/): its task and
// what was learned, read back without relearning.
// A model with parameters, objects or states pickles as its model file's
// JSON (the binary format has none of them yet), told apart by its '{'.
py::bytes model_pickle(const Model& model) {
  if (model.has_parameters()) return py::bytes(save_model(model));
  return pickled([&](detail::BinaryWriter& w) { detail::write_model_binary(w, model); });
}

std::shared_ptr<const Model> model_unpickle(const py::bytes& bytes) {
  std::string_view view = bytes_view(bytes);
  py::gil_scoped_release release;
  if (!view.empty() && view.front() == '{')
    return std::make_shared<const Model>(load_model(view, "pickle"));
  return std::make_shared<const Model>(detail::load_model_binary(view));
}

// The demonstrations as the event log `precon learn --export-log` writes,
// replaced atomically (the old file stays whole on failure), written as it
// is made and without the GIL (a large log is written while Python runs on).
void write_demonstrations(const PyModel& m, LogFormat format, const std::string& path) {
  py::gil_scoped_release release;
  write_file_atomically(
      path, [&](std::ostream& out) { write_demonstrations_log(*m.model, format, out); },
      &std::cout);
}


// A model with parameters has its steps' arguments checked as the CLI's
// check does (in the task's objects, the states the steps record); one
// without checks none.
ArgumentCheck argument_check(const PyModel& m) {
  ArgumentCheck arguments;
  if (m.model->has_parameters()) arguments.model = m.task->parameters().get();
  return arguments;
}

// check_log's one call: every demonstration of `logged` checked by one
// Checker, without the GIL, as `precon check --file LOG` checks them. As
// columns: consistent, complete, first_error (None when nothing broke),
// reports (each the text of `precon check --format json` for its case,
// CheckResult.to_json()'s) and the notes, which the caller warns of.
py::dict check_logged(PyModel& m, const PyTask& logged, const std::string& mode,
                      const AmountArg& order_support,
                      const OptionalAmountArg& confidence) {
  Mode parsed = mode_of(mode);
  ConstraintOptions options = constraint_options(order_support, confidence);
  const LoggedTask& log = logged.task;
  std::vector<std::string> notes;
  std::vector<CheckReport> reports;
  {
    py::gil_scoped_release release;
    Checker checker = m.task->checker(parsed, options);
    validate_symbols(checker.model().header(), log,
                     [&](const std::string& note) { notes.push_back(note); });
    reports.reserve(log.log.demonstration_count());
    // With the log's arguments and states, as `precon check --file LOG`.
    check_log_reports(checker, log, argument_check(m),
                      [&](std::size_t, CheckReport&& report) {
                        reports.push_back(std::move(report));
                      });
  }
  py::list consistent, complete, first_error, texts;
  std::string text;
  for (const CheckReport& report : reports) {
    consistent.append(report.consistent);
    complete.append(report.complete);
    first_error.append(report.first_error ? py::cast(*report.first_error) : py::none());
    text.clear();
    append_check_json(text, report);
    text += '\n';
    texts.append(py::str(text));
  }
  py::dict out;
  out["consistent"] = consistent;
  out["complete"] = complete;
  out["first_error"] = first_error;
  out["reports"] = texts;
  out["notes"] = py::cast(notes);
  out["case_ids"] = case_ids_of(log.log);  // issue 33: kept from the file, else None
  return out;
}

// run and session.
void bind_model_execution(py::class_<PyModel>& model) {
  model
      .def(
          "run",
          [](PyModel& m, const py::int_& seed, const HelpersArg& helpers,
             const std::string& mode, const AmountArg& order_support,
             const OptionalAmountArg& confidence) {
            std::uint64_t s = seed_of(seed);
            auto events = to_helpers(helpers);
            // A step the catalogue does not allow is an error, as for the
            // program's --helper (issue 34, item 2).
            for (const HelperEvent& event : events)
              (void)validate_step(m.model->header(), event.step);
            auto policy = policy_of(m, mode, order_support, confidence);
            Execution e;
            e.seed = s;
            e.mode = mode;
            {
              py::gil_scoped_release release;
              e.state = execute(m.model, policy, s, std::move(events));
            }
            return e;
          },
          py::arg("seed") = 0, py::arg("helpers") = py::none(),
          py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(Executes the task to its end (``precon run``): an Execution.

seed: breaks ties between equally likely steps (same seed, same execution).
helpers: scripted helper events, [(7, "E(1)")] or ["7: E(1)"]: once 7 steps are
done in total the helper does E(1). mode: "imitate" (follow a demonstrated
history) or "generalize" (any order the learned constraints allow).
order_support, confidence: as ``--order-support`` and ``--confidence``.)doc")
      .def(
          "session",
          [](PyModel& m, const py::int_& seed, const std::string& mode,
             const AmountArg& order_support, const OptionalAmountArg& confidence) {
            auto policy = policy_of(m, mode, order_support, confidence);
            // With what was learned of parameters: steps with arguments, in
            // the session's world (an empty model for a task without them).
            std::shared_ptr<const ParameterModel> parameters;
            {
              py::gil_scoped_release release;
              parameters = m.task->parameters();
            }
            return PySession{m.model, policy,
                             Session(m.model, policy, seed_of(seed), std::move(parameters)),
                             mode};
          },
          py::arg("seed") = 0, py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          "A Session: next() and record() until it is over (a robot's control loop).");
}

// explain and check.
void bind_model_questions(py::class_<PyModel>& model) {
  model
      .def(
          "explain",
          [](PyModel& m, const std::string& format, const AmountArg& order_support,
             const OptionalAmountArg& confidence) -> TextOrDict {
            const ExplainFormat chosen = explain_format_from_name(format);
            auto learned =
                constraints_of(m, constraint_options(order_support, confidence));
            const Constraints& c = *learned;
            if (chosen == ExplainFormat::text)
              return TextOrDict(py::str(explain_text(*m.model, c, *m.task->parameters())));
            nlohmann::json j = explain_json(*m.model, c, *m.task->parameters());
            if (chosen == ExplainFormat::dict) return TextOrDict(json_to_python(j));
            return TextOrDict(py::str(j.dump(2) + "\n"));
          },
          py::arg("format") = "text", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(What the demonstrations require, in words (``precon explain``).

format "text" (plain words), "json" (the JSON text of ``explain --format json``,
byte for byte) or "dict" (that JSON parsed).)doc")
      .def(
          "check",
          [](PyModel& m, const StepsArg& steps, const std::string& mode,
             const AmountArg& order_support, const OptionalAmountArg& confidence) {
            Mode parsed = mode_of(mode);
            auto list = to_steps(steps, Location{"STEPS", 1, 1});
            ConstraintOptions options = constraint_options(order_support, confidence);
            Checker checker = [&] {
              py::gil_scoped_release release;
              return m.task->checker(parsed, options);
            }();
            CheckReport report = checker.check(list);
            const ArgumentCheck arguments = argument_check(m);
            add_argument_check(report, arguments, m.model->header(), list, {});
            return Check{std::move(report)};
          },
          py::arg("steps"), py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(Is a sequence (complete, or a prefix in progress) consistent with the model?

steps: "CC(2) E(2)" or a list of steps. mode "imitate" (against the demonstrated
histories) or "generalize" (against the learned constraints). A CheckResult.)doc")
      .def(
          "check_file",
          [](PyModel& m, const std::string& path, const std::string& mode,
             const std::string& format, const AmountArg& order_support,
             const OptionalAmountArg& confidence) {
            Mode parsed = mode_of(mode);
            const CheckFormat chosen = check_format_from_name(format);
            ConstraintOptions options = constraint_options(order_support, confidence);
            std::string out;
            {
              py::gil_scoped_release release;
              Checker checker = m.task->checker(parsed, options);
              // The library's streaming check, as `precon check --file`.
              check_sequences(checker, path, chosen, input_limit(),
                              [&](std::string_view text) { out += text; }, {},
                              argument_check(m));
            }
            return out;
          },
          py::arg("path"), py::arg("mode") = "imitate", py::arg("format") = "text",
          py::arg("order_support") = 1, py::arg("confidence") = py::none(),
          R"doc(Checks every sequence of a file, one per line (``precon check --file``).

Blank lines and '#' comments are skipped; every line is read first, so a bad
one raises InputError (file, line, column) before anything is checked. The
report of each line, as text ("line N: ...") or as the JSON array of
``precon check --file --format json``, byte for byte.)doc")
      .def("_check_log", &check_logged, py::arg("task"), py::arg("mode") = "imitate",
           py::arg("order_support") = 1, py::arg("confidence") = py::none(),
           "Internal: check_log's reports of a Task's demonstrations, as the JSON of "
           "``precon check --file LOG --format json``.");
}

// questions and tell (issue 31): what to ask the teacher, and the answers.
void bind_model_asking(py::class_<PyModel>& model) {
  model
      .def(
          "questions",
          [](PyModel& m, const OptionalIntArg& max, const AmountArg& order_support,
             const OptionalAmountArg& confidence) {
            return JsonDicts(questions_of(m, max, order_support, confidence));
          },
          py::arg("max") = py::none(), py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(What to ask the teacher, best question first (``precon ask --format json``).

A list of dicts, exactly that command's JSON list: "kind" ("preconditions":
"What must be done before Y?", or "required": "Is Y needed every time?"),
"behavior", "instance", "text", "score", "decides", "candidates",
"demonstrations", "of", "evidence". max: the first N only (``--max N``);
order_support, confidence: as ``--order-support`` and ``--confidence``. What
is told is not asked again.)doc")
      .def(
          "tell",
          [](const PyModel& m, const PreconditionsArg& preconditions,
             const BehaviorsArg& required, const BehaviorsArg& optional,
             const GroupsArg& alternatives, const GroupsArg& not_alternatives,
             const ToldObjectsArg& fits, const ToldObjectsArg& does_not_fit) {
            ToldFacts told = merge_told(
                m.model->told(),
                told_of(m.model->catalogue(), preconditions, required, optional,
                        alternatives, not_alternatives, fits, does_not_fit));
            std::shared_ptr<const Model> out;
            {
              py::gil_scoped_release release;
              out = std::make_shared<const Model>(m.model->with_told(std::move(told)));
            }
            return PyModel(out);
          },
          py::kw_only(), py::arg("preconditions") = py::none(),
          py::arg("required") = py::none(), py::arg("optional") = py::none(),
          py::arg("alternatives") = py::none(), py::arg("not_alternatives") = py::none(),
          py::arg("fits") = py::none(), py::arg("does_not_fit") = py::none(),
          R"doc(A new Model: this one with the teacher's answers added to its told facts, learned again.

preconditions: {"P": ["Bo", "T"], "T": []}: everything that must be done
before P (a complete list; [] is "nothing"); required: behaviors done every
time; optional: behaviors that may be left out; alternatives: [["Ha", "Tu"]],
groups of which each demonstration does one and never two; not_alternatives:
[["L", "M"]], groups of which none excludes another; fits: {"Clean.toy":
["red_toy"]}, objects that would do as a parameter's (the answer yes to "Would
red_toy do as Clean's toy?"), does_not_fit: the same for no. As a task file's keys of the
same names (and ``--told FILE``). A behavior, parameter or object not in the task, a fact
told twice or differently from before (an object told both to fit and not to), a
behavior needing itself or a cycle raise InputError with the place "<told>:N" (N
counts the IDs and parameters given) and the CLI's message.)doc")
      .def_property_readonly(
          "told", [](const PyModel& m) { return told_dict(m.model->told()); },
          R"doc(The told facts: {"preconditions": {behavior: [needs]}, "required": [...],
"optional": [...], "alternatives": [[...]], "not_alternatives": [[...]]}, in the
order told; "fits" and "does_not_fit" ({"Clean.toy": [objects]}) only when told.)doc");
}

// graph, the model file and merge.
void bind_model_files(py::class_<PyModel>& model) {
  model
      .def("graph", &model_graph, py::arg("format") = "text",
           py::arg("behavior") = py::none(), py::arg("precedence") = false,
           py::arg("order_support") = 1, py::arg("confidence") = py::none(),
           R"doc(The precondition graphs (``precon graph``) as text.

format "text", "json" (``graph --format json``, byte for byte), "dot", "svg"
(drawn by Graphviz's ``dot`` program), "png" (bytes) or "btcpp" (the learned
order as a BehaviorTree.CPP v4 tree, ``graph --format btcpp``). behavior: one unit's
graph only. precedence=True: the learned precedence relation as a task graph
(``graph --precedence``).)doc")
      .def(
          "_precedence_json",
          [](PyModel& m, const AmountArg& order_support,
             const OptionalAmountArg& confidence) {
            auto learned =
                constraints_of(m, graph_constraint_options(order_support, confidence));
            return JsonDict(json_to_python(precedence_graph_json(*m.model, *learned)));
          },
          py::arg("order_support") = 1, py::arg("confidence") = py::none(),
          "Internal: the task graph's JSON as a dict (precedence()).")
      .def(
          "save",
          [](const PyModel& m, const std::string& path) {
            write_file_atomically(path, save_model_as(*m.model, path), &std::cout);
          },
          py::arg("path"),
          "Writes the model file (atomically: the old file stays whole on failure): "
          "the binary form for a name ending in .bin, else JSON.")
      .def(
          "to_decl",
          [](PyModel& m, const AmountArg& order_support,
             const OptionalAmountArg& confidence) {
            auto learned =
                constraints_of(m, constraint_options(order_support, confidence));
            return declare_model(*m.model, *learned);
          },
          py::arg("order_support") = 1, py::arg("confidence") = py::none(),
          R"doc(The learned constraints as a Declare model: the .decl text of
``precon explain --format decl``, byte for byte (Declare4Py and RuM read it).

Counted as Declare counts, in events (``St(1) St(2)`` is two events of St), with
activities named as ``to_xes`` and ``to_csv`` name them; what Declare cannot
say is in ``#`` comments. order_support, confidence: as ``--order-support`` and
``--confidence``.)doc")
      .def(
          "to_xes",
          [](const PyModel& m, const std::string& path) {
            write_demonstrations(m, LogFormat::xes, path);
          },
          py::arg("path"),
          R"doc(Writes the demonstrations as an XES event log (``precon learn --export-log
FILE.xes``), atomically: one trace a demonstration, one event a step.

``precon.load(path, amount_key="amount")`` reads it back to the same model
(a catalogue's units and allowed amounts are not in a log).)doc")
      .def(
          "to_csv",
          [](const PyModel& m, const std::string& path) {
            write_demonstrations(m, LogFormat::csv, path);
          },
          py::arg("path"),
          R"doc(Writes the demonstrations as a CSV event log with PM4Py's column names
(``precon learn --export-log FILE.csv``), atomically.

``precon.load(path, amount="amount")`` reads it back to the same model.)doc")
      .def(
          "model_file", [](const PyModel& m) { return save_model(*m.model); },
          "The model file's text (what save() writes, ``precon learn -o`` too).")
      .def(
          "merge",
          [](const PyModel& m, const PyModel& other) {
            std::shared_ptr<const Model> merged;
            {
              py::gil_scoped_release release;
              merged =
                  std::make_shared<const Model>(merge_models(*m.model, *other.model));
            }
            return PyModel(merged);
          },
          py::arg("other"),
          R"doc(This model's demonstrations then other's, learned: exactly the model learned
from all of them at once (``precon merge``). InputError if they are not the same
task (thresholds or catalogues differ).)doc");
}

void bind_model_properties(py::class_<PyModel>& model) {
  model
      .def_property_readonly(
          "name", [](const PyModel& m) { return m.model->header().name; },
          "The task's name.")
      .def_property_readonly(
          "threshold", [](const PyModel& m) { return to_fraction(m.model->threshold()); },
          "The relevance threshold (a Fraction).")
      .def_property_readonly(
          "catalogue",
          [](const PyModel& m) { return catalogue_dict(m.model->catalogue()); },
          "{behavior: {\"name\", \"amounts\" (Fractions), \"unit\"}}.")
      .def_property_readonly(
          "units",
          [](const PyModel& m) {
            py::list out;
            for (const auto& u : m.model->units())
              out.append(py::make_tuple(u.id, u.members, u.demonstrations));
            return out;
          },
          "The learned units, in order: (id, members, demonstrations containing it). A "
          "generalized behavior's id joins its members: \"B+E+V\".")
      .def_property_readonly(
          "removed",
          [](const PyModel& m) {
            py::list out;
            for (const auto& r : m.model->removed())
              out.append(py::make_tuple(r.behavior, r.demonstrations, r.of));
            return out;
          },
          "Behaviors removed as irrelevant: (behavior, demonstrations with it, of).")
      .def_property_readonly(
          "demonstration_count",
          [](const PyModel& m) { return m.model->demonstration_count(); },
          "How many demonstrations it was learned from.")
      .def_property_readonly(
          "event_count",
          [](const PyModel& m) { return m.model->event_log().step_count(); },
          "How many steps (events) those demonstrations have.")
      .def_property_readonly(
          "task",
          [](const PyModel& m) {
            // With its steps' arguments and states: without them a task
            // with parameters is not the one learned from (and its pickle
            // does not load: "Find leaves out its parameter 'toy'").
            return PyTask{LoggedTask{m.model->header(), m.model->event_log(),
                                     m.model->parameters()}};
          },
          "The task it was learned from (a Task).");
}

void bind_model_rest(py::class_<PyModel>& model) {
  model
      .def(
          "describe", [](const PyModel& m) { return learned_text(*m.model); },
          "What normalization found: removed behaviors, generalized behaviors, repeats.")
      .def(
          "_log_columns",
          [](const PyModel& m) {
            return log_columns(m.model->event_log(), m.model->catalogue());
          },
          "Internal: the event log as columns (to_dataframe).")
      .def(py::pickle(
          [](const PyModel& m) { return model_pickle(*m.model); },
          [](const py::bytes& bytes) { return PyModel(model_unpickle(bytes)); }))
      .def("__repr__", [](const PyModel& m) {
        return "<precon.Model '" + m.model->header().name +
               "': " + count_noun(m.model->units().size(), "unit") + " from " +
               count_noun(m.model->demonstration_count(), "demonstration") + ">";
      });
}

}  // namespace

py::class_<PyModel> declare_model(py::module_& mod) {
  return py::class_<PyModel>(mod, "Model",
                             R"doc(What precon learned from a task (immutable).

``precon.load(path)``, ``task.learn()`` or ``precon.load_model(path)`` make one.
``run()`` executes it with scripted helper events, ``session()`` step by step;
``explain()``, ``check()``, ``graph()`` and ``precedence()`` say what it learned.
``save(path)`` writes the model file every ``precon`` command accepts. Models
pickle compactly (their event log and what was learned as arrays, read back
without relearning), so Dask and multiprocessing can ship them.)doc");
}

void bind_model(py::class_<PyModel>& model) {
  bind_model_execution(model);
  bind_model_questions(model);
  bind_model_asking(model);
  bind_model_files(model);
  bind_model_properties(model);
  bind_model_rest(model);
}

}  // namespace precon::python
