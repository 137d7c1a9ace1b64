// CSV event logs (RFC 4180), with PM4Py's column names by default
// (docs/formats.md, "CSV event logs").
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "precon/formats/event_log.hpp"
#include "precon/task/event_log.hpp"

namespace precon {

// One row an event: its case (the demonstration), its activity (the
// behavior), its timestamp (ISO 8601) and, when options name them, its
// amount and actor columns; a `precon:behavior` column, when the header has
// it, gives an event's behavior ID (the activity is then its name). The
// first row is the header. Rows may come in any order: they are sorted,
// stably, by case (case IDs made of digits by their number, the others byte
// by byte, digits first), then by timestamp, then by row; without a
// timestamp column, by case then row (docs/formats.md, "Case order").
// Each demonstration keeps its case ID (EventLog::case_id).
[[nodiscard]] LoggedTask parse_csv_log(std::string_view text, const std::string& file,
                                       const LogReadOptions& options);

// The same read from a file ("-" is standard input) in chunks: memory is the
// model's event log plus one case when the rows come grouped by case in
// order (as files are written), else plus about 30 bytes a row; never the
// file's text.
[[nodiscard]] LoggedTask read_csv_log_file(const std::string& path,
                                           const LogReadOptions& options);

namespace detail {

// Where a chunked CSV reader's bytes come from: `read` fills up to `size`
// bytes at `data` and returns how many (0 at the end; a failure throws);
// `rewind`, when the input can be read again, goes back to its start.
struct ByteSource {
  std::function<std::size_t(char* data, std::size_t size)> read;
  std::function<void()> rewind;  // empty: read once (a pipe)
  std::size_t size_hint = 0;     // the input's size when known (else 0)
};

inline constexpr std::size_t kCsvChunkBytes = std::size_t{64} << 10;

// Reads a CSV event log from `source`, `chunk_bytes` at a time (tests use
// tiny chunks to put every boundary everywhere).
[[nodiscard]] LoggedTask read_csv_log(const ByteSource& source, const std::string& file,
                                      const LogReadOptions& options,
                                      std::size_t chunk_bytes = kCsvChunkBytes);

}  // namespace detail

}  // namespace precon
