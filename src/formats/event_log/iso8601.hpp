// The ISO 8601 instants of event logs (XES time:timestamp, CSV time
// columns): private to the formats.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string_view>

namespace precon::detail {

// An instant as an exact count: seconds since 1970-01-01T00:00:00Z and the
// nanoseconds into that second. Compared exactly, never through a double.
struct Instant {
  std::int64_t seconds = 0;
  std::int32_t nanos = 0;
  friend auto operator<=>(const Instant&, const Instant&) = default;
};

// An ISO 8601 date or date-time: "2024-03-01", "2024-03-01T10:15",
// "2024-03-01T10:15:30", with a fraction of up to 9 digits, with 'T' or ' '
// between date and time, and a zone "Z", "+01:00", "+0100" or "+01" or none
// (then it is read as UTC). nullopt for anything else.
[[nodiscard]] std::optional<Instant> parse_iso8601(std::string_view text);

}  // namespace precon::detail
