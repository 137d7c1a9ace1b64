// CSV event logs out (RFC 4180, PM4Py's column names), next to their reader:
// the pieces of an exported log (formats/event_log/log_export.cpp puts them
// together). Private to the formats layer.
#pragma once

#include <string>
#include <vector>

#include "formats/event_log/log_event.hpp"

namespace precon::detail {

// The precon:behavior column is there once any behavior needs it, and then
// gives every row's ID; precon:amount once an amount's float is not exact,
// and then gives those amounts' exact text (a column is the file's).
[[nodiscard]] std::string csv_header(const LogColumns& columns);
// A field as RFC 4180 writes it: quoted when it holds a comma, a quote or a
// line break.
[[nodiscard]] std::string csv_field(const std::string& text);
// A row after its case ID:
// ",ACTIVITY[,BEHAVIOR][,ACTOR],AMOUNT[,EXACT][,ARGUMENTS][,STATE][,ARGUMENT...]\n",
// AMOUNT a number always (1/3 as its nearest float, EXACT "1/3"); one
// ARGUMENT per columns.argument_columns, empty where the row has none.
[[nodiscard]] std::string csv_row(const LogEvent& e, const LogColumns& columns);
// A whole log of `traces`, case IDs from 1.
[[nodiscard]] std::string csv_log(const std::vector<LogTrace>& traces,
                                  const LogColumns& columns);

}  // namespace precon::detail
