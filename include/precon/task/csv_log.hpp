// CSV event logs (RFC 4180), with PM4Py's column names by default
// (docs/formats.md, "CSV event logs").
#pragma once

#include <string>
#include <string_view>

#include "precon/task/event_log.hpp"
#include "precon/task/log_formats.hpp"

namespace precon {

// One row an event: its case (the demonstration), its activity (the
// behavior), its timestamp (ISO 8601) and, when options name them, its
// amount and actor columns. The first row is the header. Rows may come in
// any order: they are sorted, stably, by case (case IDs made of digits by
// their number, the others byte by byte, digits first), then by timestamp,
// then by row; without a timestamp column, by case then row.
[[nodiscard]] LoggedTask parse_csv_log(std::string_view text, const std::string& file,
                                       const LogReadOptions& options);

}  // namespace precon
