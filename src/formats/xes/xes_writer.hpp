// XES (IEEE 1849) out, next to its reader: the pieces of an exported log
// (formats/event_log/log_export.cpp puts them together, streaming the
// demonstrations of a large model). Private to the formats layer.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "formats/event_log/log_event.hpp"

namespace precon::detail {

// The declaration, the extensions (Organizational for the actor, precon's
// for the behavior ID or the exact amount), the globals and classifier, and
// the log's name.
[[nodiscard]] std::string xes_header(const std::string& name, const LogColumns& columns);
// `<trace>` with concept:name the index from 1.
[[nodiscard]] std::string xes_trace_start(std::size_t index);
// `<trace>` with concept:name `case_id`.
[[nodiscard]] std::string xes_named_trace_start(const std::string& case_id);
inline constexpr std::string_view kXesTraceEnd = "  </trace>\n";
inline constexpr std::string_view kXesFooter = "</log>\n";
// An event: its amount a float always (PM4Py's type), with precon:amount
// the exact text where the float is not exact (1/3).
[[nodiscard]] std::string xes_event(const LogEvent& e);
// A whole log of `traces`.
[[nodiscard]] std::string xes_log(const std::string& name,
                                  const std::vector<LogTrace>& traces,
                                  const LogColumns& columns);

}  // namespace precon::detail
