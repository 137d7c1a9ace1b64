// Event logs as columns: a DataFrame's codes into a task's event log in one
// call (no Python loop over rows), and an event log back into columns.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "precon/task/event_log.hpp"

namespace precon::python {

namespace py = pybind11;

using Codes = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// Where each column is in the frame, for messages ("<dataframe>:ROW:COL").
struct Columns {
  std::string case_name, activity_name, timestamp_name, amount_name;
  int case_column = 0, activity_column = 0, timestamp_column = 0, amount_column = 0;
};

// The demonstrations of a frame: `cases` are case codes 0..C-1 (-1:
// missing) into `case_ids`, the case labels as text, `times` the timestamps as int64 (or none:
// row order; `missing_time` marks a missing one), `activities` codes into
// `behaviors`, the activity labels (-1: missing), mapped to behavior IDs as
// every log reader maps activity names (task/activity_names.hpp), or given
// by `ids` (one per label, from a precon:behavior column; "" where that is
// empty: mapped), `amount_codes` codes into `amounts` (none: every
// step does 1). Rows are ordered by case, in the order of case IDs every
// log reader uses (task/case_order.hpp: numbers first, by
// value), then stably by timestamp: equal timestamps keep row order; each
// demonstration keeps its case ID. `header` has the name,
// threshold and catalogue; without a catalogue one is built from the steps,
// as validate() does. Throws InputError naming the row.
[[nodiscard]] LoggedTask task_from_codes(
    const Codes& cases, const std::vector<std::string>& case_ids,
    const std::optional<Codes>& times,
    std::optional<std::int64_t> missing_time, const Codes& activities,
    const std::vector<std::string>& behaviors,
    const std::optional<std::vector<std::string>>& ids,
    const std::optional<Codes>& amount_codes, const std::vector<Amount>& amounts,
    Task header, const Columns& columns);

// pandas.factorize(values, sort=False) for a column of Python strings (None
// and NaN missing: -1), as (codes, uniques), without pandas' per-row costs;
// None when some value is neither (then pandas.factorize is used).
[[nodiscard]] py::object factorize_strings(const py::array& values);

// {"case": int64[steps], "case_ids": [str] (per demonstration) or None,
// "symbol": uint32[steps], "symbol_behavior":
// int64[symbols], "symbol_amount": [Fraction], "behaviors": [str] (IDs),
// "activities": [str] (each behavior's activity name, as log exports write
// it), "needs_id": bool (some activity does not map back to its ID: a
// precon:behavior column must give them)}.
[[nodiscard]] py::dict log_columns(const EventLog& log, const Catalogue& catalogue);

// The log's case IDs, one str per demonstration, or None when it has none
// (a task file's log).
[[nodiscard]] py::object case_ids_of(const EventLog& log);

}  // namespace precon::python
