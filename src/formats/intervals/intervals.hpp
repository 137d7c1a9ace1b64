// Interval annotations of recorded demonstrations, as procedural-video
// datasets publish them: segments `recording, step, start, end`, as CSV
// (with that header) or JSON (an array of objects with those keys)
// (docs/formats.md, "Interval annotations").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "precon/formats/event_log.hpp"
#include "precon/task/event_log.hpp"

namespace precon {

// One recording is one demonstration, in the order recordings first appear;
// its steps in the order of their start times (stable). A segment whose
// start or end is empty (JSON: null or missing) is a step the recording
// skipped: left out. A segment that starts before the previous one of its
// recording ends is kept and reported in `warnings`. Times are decimal
// seconds, read exactly; an end before its start is an InputError.
[[nodiscard]] LoggedTask parse_intervals(std::string_view text, const std::string& file,
                                         const LogReadOptions& options,
                                         std::vector<LogWarning>* warnings = nullptr);

}  // namespace precon
