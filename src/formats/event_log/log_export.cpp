#include "precon/formats/log_export.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "formats/event_log/activity_names.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "util/markup.hpp"

namespace precon {
namespace {

// One exported event; `actor` empty for a demonstrated step; `behavior`
// the ID, which `needs_id` when the activity does not give it.
struct LogEvent {
  std::string activity;
  Amount amount;
  std::string actor;
  bool ignored = false;
  std::string behavior;
  bool needs_id = false;
};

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

// Where a log names a behavior ID, and how the file says so (XES: the
// extension's declaration; CSV: the column).
constexpr const char* kBehaviorKey = "precon:behavior";
constexpr const char* kPreconExtensionUri = "urn:precon:xes:extension:precon";

bool any_behavior(const std::vector<LogEvent>& events) {
  return std::any_of(events.begin(), events.end(),
                     [](const LogEvent& e) { return e.needs_id; });
}
using Trace = std::vector<LogEvent>;

std::string xes_attribute(const std::string& type, const std::string& key,
                          const std::string& value) {
  return "<" + type + " key=\"" + key + "\" value=\"" + xml_escape(value) + "\"/>";
}

// Exact: a decimal amount is a float's exact text; "1/3" has none, so it is
// a string, which precon reads back exactly too.
std::string xes_amount(const Amount& amount) {
  return xes_attribute(amount.is_decimal() ? "float" : "string", "amount",
                       amount.to_string());
}

std::string xes_header(const std::string& name, bool with_actor, bool with_behavior) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- precon: IEEE 1849 (XES); docs/formats.md -->\n"
      "<log xes.version=\"2.0\" xmlns=\"http://www.xes-standard.org/\">\n"
      "  <extension name=\"Concept\" prefix=\"concept\" "
      "uri=\"http://www.xes-standard.org/concept.xesext\"/>\n";
  if (with_actor) {
    out +=
        "  <extension name=\"Organizational\" prefix=\"org\" "
        "uri=\"http://www.xes-standard.org/org.xesext\"/>\n";
  }
  if (with_behavior) {
    // A prefix the log uses is declared (docs/precon.xesext defines it).
    out += std::string("  <extension name=\"precon\" prefix=\"precon\" uri=\"") +
           kPreconExtensionUri + "\"/>\n";
  }
  out += "  <global scope=\"trace\">\n    " +
         xes_attribute("string", "concept:name", "__INVALID__") +
         "\n  </global>\n  <global scope=\"event\">\n    " +
         xes_attribute("string", "concept:name", "__INVALID__") + "\n  </global>\n" +
         "  <classifier name=\"Activity\" keys=\"concept:name\"/>\n";
  if (!name.empty()) out += "  " + xes_attribute("string", "concept:name", name) + "\n";
  return out;
}

constexpr const char* kXesFooter = "</log>\n";

std::string xes_trace_start(std::size_t index) {
  return "  <trace>\n    " +
         xes_attribute("string", "concept:name", std::to_string(index + 1)) + "\n";
}

constexpr const char* kXesTraceEnd = "  </trace>\n";

std::string xes_event(const LogEvent& e) {
  std::string out = "    <event>\n      " +
                    xes_attribute("string", "concept:name", e.activity) + "\n      ";
  if (e.needs_id) out += xes_attribute("string", kBehaviorKey, e.behavior) + "\n      ";
  out += xes_amount(e.amount) + "\n";
  if (!e.actor.empty())
    out += "      " + xes_attribute("string", "org:resource", e.actor) + "\n";
  if (e.ignored) out += "      " + xes_attribute("boolean", "ignored", "true") + "\n";
  return out + "    </event>\n";
}

std::string xes_log(const std::string& name, const std::vector<Trace>& traces,
                    bool with_actor, bool with_behavior) {
  std::string out = xes_header(name, with_actor, with_behavior);
  for (std::size_t t = 0; t < traces.size(); ++t) {
    out += xes_trace_start(t);
    for (const LogEvent& e : traces[t]) out += xes_event(e);
    out += kXesTraceEnd;
  }
  return out + kXesFooter;
}

// RFC 4180: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

// The precon:behavior column is there once any behavior needs it, and then
// gives every row's ID (a column is the file's).
std::string csv_header(bool with_actor, bool with_behavior) {
  std::string out = "case:concept:name,concept:name,";
  if (with_behavior) out += std::string(kBehaviorKey) + ",";
  if (with_actor) out += "org:resource,";
  return out + "amount\n";
}

// A row after its case ID: ",ACTIVITY[,BEHAVIOR][,ACTOR],AMOUNT\n".
std::string csv_row(const LogEvent& e, bool with_behavior) {
  std::string out = "," + csv_field(e.activity) + ",";
  if (with_behavior) out += e.behavior + ",";
  if (!e.actor.empty()) out += e.actor + ",";
  return out + e.amount.to_string() + "\n";
}

std::string csv_log(const std::vector<Trace>& traces, bool with_actor,
                    bool with_behavior) {
  std::string out = csv_header(with_actor, with_behavior);
  for (std::size_t t = 0; t < traces.size(); ++t) {
    std::string case_id = std::to_string(t + 1);
    for (const LogEvent& e : traces[t]) out += case_id + csv_row(e, with_behavior);
  }
  return out;
}

std::string write_log(const Model& model, const std::vector<Trace>& traces,
                      LogFormat format, bool with_actor) {
  bool with_behavior = std::any_of(traces.begin(), traces.end(), any_behavior);
  if (format == LogFormat::xes)
    return xes_log(model.header().name, traces, with_actor, with_behavior);
  return csv_log(traces, with_actor, with_behavior);
}

bool ends_with_ci(const std::string& text, const std::string& suffix) {
  if (text.size() < suffix.size()) return false;
  return std::equal(suffix.begin(), suffix.end(), text.end() - suffix.size(),
                    [](char a, char b) {
                      return std::tolower(static_cast<unsigned char>(a)) ==
                             std::tolower(static_cast<unsigned char>(b));
                    });
}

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
  bool with_behavior = any_behavior(events);
  std::vector<std::string> rendered;
  rendered.reserve(events.size());
  for (const LogEvent& e : events)
    rendered.push_back(xes ? xes_event(e) : csv_row(e, with_behavior));
  out << (xes ? xes_header(model.header().name, false, with_behavior)
              : csv_header(false, with_behavior));
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    std::string case_id = std::to_string(d + 1);
    if (xes) out << xes_trace_start(d);
    for (std::uint32_t s : log.demonstration(d)) {
      if (!xes) out << case_id;
      out << rendered[s];
    }
    if (xes) out << kXesTraceEnd;
  }
  if (xes) out << kXesFooter;
}

std::string demonstrations_log(const Model& model, LogFormat format) {
  std::ostringstream out;
  write_demonstrations_log(model, format, out);
  return std::move(out).str();
}

std::string execution_log(const Model& model, const SessionState& state,
                          LogFormat format) {
  Trace trace;
  for (const ExecutedStep& s : state.steps) {
    LogEvent e = log_event(model, s.behavior, s.amount);
    e.actor = s.actor == Actor::helper ? "helper" : "robot";
    e.ignored = s.ignored;
    trace.push_back(std::move(e));
  }
  return write_log(model, {trace}, format, true);
}

}  // namespace precon
