#include "formats/event_log/log_export.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "formats/csv/csv_writer.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/event_log/log_event.hpp"
#include "formats/xes/xes_writer.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"

namespace precon {
namespace {

using detail::LogEvent;
using detail::LogTrace;

// The event of `behavior` done with `amount`: its activity, and its ID when
// the activity does not map to it (then precon:behavior carries it, so the
// log reads back to the same behavior: F named "Add Flour" is F, not
// Add_20Flour; a log's "Add flour" is Add_20flour by the mapping alone).
LogEvent log_event(const Model& model, const std::string& behavior,
                   const Amount& amount) {
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  return LogEvent{activity_name(model, behavior),
                  amount,
                  "",
                  false,
                  behavior,
                  spec != nullptr && activity_needs_id(*spec)};
}

// The columns `events` need (LogColumns), adding to `columns`.
void add_columns(const std::vector<LogEvent>& events, detail::LogColumns& columns) {
  for (const LogEvent& e : events) {
    columns.behavior = columns.behavior || e.needs_id;
    columns.exact_amount = columns.exact_amount || !e.amount.is_decimal();
    // An execution's arguments (execution_log); a demonstrations' log sets
    // its columns from its LogParameters.
    columns.arguments = columns.arguments || !e.arguments.empty();
  }
}

std::string write_log(const Model& model, const std::vector<LogTrace>& traces,
                      LogFormat format, bool with_actor) {
  detail::LogColumns columns;
  columns.actor = with_actor;
  for (const LogTrace& trace : traces) add_columns(trace, columns);
  if (format == LogFormat::xes) return detail::xes_log(model.header().name, traces, columns);
  return detail::csv_log(traces, columns);
}

bool ends_with_ci(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), text.end() - suffix.size(),
                    [](char a, char b) {
                      return std::tolower(static_cast<unsigned char>(a)) ==
                             std::tolower(static_cast<unsigned char>(b));
                    });
}

// Where the export is in a LogParameters, which is in the log's order.
struct ParameterCursor {
  std::size_t arguments = 0;
  std::size_t states = 0;
};

// One demonstration's events with their arguments and states: a step
// without either is its symbol's rendered event, as without parameters.
void write_parameterized(std::span<const std::uint32_t> steps, std::size_t d,
                         const std::vector<LogEvent>& events,
                         const std::vector<std::string>& rendered,
                         const LogParameters& parameters, bool xes,
                         const detail::LogColumns& columns, const std::string& case_id,
                         ParameterCursor& cursor, std::ostream& out);

}  // namespace

std::optional<LogFormat> log_format_of_path(const std::string& path) {
  if (ends_with_ci(path, ".xes")) return LogFormat::xes;
  if (ends_with_ci(path, ".csv")) return LogFormat::csv;
  return std::nullopt;
}

std::string activity_name(const Model& model, const std::string& behavior) {
  const BehaviorSpec* spec = model.catalogue().find(behavior);
  return spec != nullptr ? activity_of(*spec) : behavior;
}

void write_demonstrations_log(const Model& model, LogFormat format, std::ostream& out) {
  write_demonstrations_log(model, format, out, LogParameters{});
}

namespace {

// Demonstration d's states by step, from `parameters` (empty for none).
std::vector<std::string> states_by_step(const LogParameters& parameters, std::size_t d,
                                        std::size_t steps, std::size_t& next) {
  std::vector<std::string> out;
  while (next < parameters.states.size() && parameters.states[next].demonstration < d) ++next;
  if (next == parameters.states.size() || parameters.states[next].demonstration != d) return out;
  out.resize(steps);
  // A state after the last step has no event to go on: it is not exported.
  for (const StepState& state : parameters.states[next].states) {
    if (state.step < steps) out[state.step] = format_state(state.objects);
  }
  return out;
}

}  // namespace

void write_demonstrations_log(const Model& model, LogFormat format, std::ostream& out,
                              const LogParameters& parameters) {
  // Each distinct (behavior, amount) is rendered once: a log of millions of
  // steps is then one copy per step, streamed, never whole in memory.
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  std::vector<LogEvent> events;
  events.reserve(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    const Symbol& symbol = log.symbol(s);
    events.push_back(log_event(model, behaviors.at(symbol.behavior).id, symbol.amount));
  }
  bool xes = format == LogFormat::xes;
  detail::LogColumns columns;
  add_columns(events, columns);
  columns.arguments = !parameters.arguments.empty();
  columns.state = !parameters.states.empty();
  ParameterCursor cursor;
  std::vector<std::string> rendered;
  rendered.reserve(events.size());
  for (const LogEvent& e : events)
    rendered.push_back(xes ? detail::xes_event(e) : detail::csv_row(e, columns));
  out << (xes ? detail::xes_header(model.header().name, columns)
              : detail::csv_header(columns));
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    // The case ID read from a log; else the demonstration's number from 1.
    std::string case_id(log.case_id(d));
    if (case_id.empty()) case_id = std::to_string(d + 1);
    if (xes) {
      out << detail::xes_named_trace_start(case_id);
    } else {
      case_id = detail::csv_field(case_id);
    }
    if (parameters.empty()) {
      for (std::uint32_t s : log.demonstration(d)) {
        if (!xes) out << case_id;
        out << rendered[s];
      }
    } else {
      write_parameterized(log.demonstration(d), d, events, rendered, parameters, xes,
                          columns, case_id, cursor, out);
    }
    if (xes) out << detail::kXesTraceEnd;
  }
  if (xes) out << detail::kXesFooter;
}

namespace {

void write_parameterized(std::span<const std::uint32_t> steps, std::size_t d,
                         const std::vector<LogEvent>& events,
                         const std::vector<std::string>& rendered,
                         const LogParameters& parameters, bool xes,
                         const detail::LogColumns& columns, const std::string& case_id,
                         ParameterCursor& cursor, std::ostream& out) {
  const std::vector<std::string> states =
      states_by_step(parameters, d, steps.size(), cursor.states);
  const auto& arguments = parameters.arguments;
  while (cursor.arguments < arguments.size() && arguments[cursor.arguments].demonstration < d)
    ++cursor.arguments;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (!xes) out << case_id;
    const bool has_arguments = cursor.arguments < arguments.size() &&
                               arguments[cursor.arguments].demonstration == d &&
                               arguments[cursor.arguments].step == i;
    const bool has_state = !states.empty() && !states[i].empty();
    if (!has_arguments && !has_state && xes) {
      out << rendered[steps[i]];
      continue;
    }
    LogEvent e = events[steps[i]];
    if (has_arguments) e.arguments = format_arguments(arguments[cursor.arguments++].arguments);
    if (has_state) e.state = states[i];
    out << (xes ? detail::xes_event(e) : detail::csv_row(e, columns));
  }
}

}  // namespace

std::string demonstrations_log(const Model& model, LogFormat format) {
  std::ostringstream out;
  write_demonstrations_log(model, format, out);
  return std::move(out).str();
}

std::string execution_log(const Model& model, const SessionState& state,
                          LogFormat format) {
  LogTrace trace;
  for (const ExecutedStep& s : state.steps) {
    LogEvent e = log_event(model, s.behavior, s.amount);
    e.actor = s.actor == Actor::helper ? "helper" : "robot";
    e.ignored = s.ignored;
    e.arguments = format_arguments(s.arguments);  // "" without: as before
    trace.push_back(std::move(e));
  }
  return write_log(model, {trace}, format, true);
}

}  // namespace precon
