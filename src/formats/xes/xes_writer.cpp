#include "formats/xes/xes_writer.hpp"

#include "util/markup.hpp"

namespace precon::detail {
namespace {

// The precon extension (docs/precon.xesext), declared when a log uses it.
constexpr const char* kPreconExtensionUri = "urn:precon:xes:extension:precon";

std::string xes_attribute(const std::string& type, const std::string& key,
                          const std::string& value) {
  return "<" + type + " key=\"" + key + "\" value=\"" + xml_escape(value) + "\"/>";
}

// A float always: a decimal amount as its exact text; "1/3" has none, so
// its nearest float, and its exact text as precon:amount, which precon
// reads back (the reader prefers it).
std::string xes_amount(const Amount& amount) {
  if (amount.is_decimal()) return xes_attribute("float", "amount", amount.to_string());
  return xes_attribute("float", "amount", float_text(amount)) + "\n      " +
         xes_attribute("string", kExactAmountKey, amount.to_string());
}

}  // namespace

std::string xes_header(const std::string& name, const LogColumns& columns) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<!-- precon: IEEE 1849 (XES); docs/formats.md -->\n"
      "<log xes.version=\"2.0\" xmlns=\"http://www.xes-standard.org/\">\n"
      "  <extension name=\"Concept\" prefix=\"concept\" "
      "uri=\"http://www.xes-standard.org/concept.xesext\"/>\n";
  if (columns.actor) {
    out +=
        "  <extension name=\"Organizational\" prefix=\"org\" "
        "uri=\"http://www.xes-standard.org/org.xesext\"/>\n";
  }
  if (columns.behavior || columns.exact_amount || columns.arguments || columns.state) {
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

std::string xes_trace_start(std::size_t index) {
  return xes_named_trace_start(std::to_string(index + 1));
}

std::string xes_named_trace_start(const std::string& case_id) {
  return "  <trace>\n    " + xes_attribute("string", "concept:name", case_id) + "\n";
}

std::string xes_event(const LogEvent& e) {
  std::string out = "    <event>\n      " +
                    xes_attribute("string", "concept:name", e.activity) + "\n      ";
  if (e.needs_id) out += xes_attribute("string", kBehaviorKey, e.behavior) + "\n      ";
  out += xes_amount(e.amount) + "\n";
  if (!e.arguments.empty())
    out += "      " + xes_attribute("string", kArgumentsKey, e.arguments) + "\n";
  for (const Argument& a : e.argument_values) {
    // A number is a float, as `amount`: what a checker compares as a number.
    if (own_attribute(a.name))
      out += "      " + xes_attribute(a.number ? "float" : "string", a.name,
                                      argument_attribute_text(a)) + "\n";
  }
  if (!e.state.empty()) out += "      " + xes_attribute("string", kStateKey, e.state) + "\n";
  if (!e.actor.empty())
    out += "      " + xes_attribute("string", "org:resource", e.actor) + "\n";
  if (e.ignored) out += "      " + xes_attribute("boolean", "ignored", "true") + "\n";
  return out + "    </event>\n";
}

std::string xes_log(const std::string& name, const std::vector<LogTrace>& traces,
                    const LogColumns& columns) {
  std::string out = xes_header(name, columns);
  for (std::size_t t = 0; t < traces.size(); ++t) {
    out += xes_trace_start(t);
    for (const LogEvent& e : traces[t]) out += xes_event(e);
    out += kXesTraceEnd;
  }
  out += kXesFooter;
  return out;
}

}  // namespace precon::detail
