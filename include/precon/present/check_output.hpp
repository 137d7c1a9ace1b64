// The output of `precon check`: a CheckReport (exec/check.hpp) as JSON and
// as text.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "precon/exec/check.hpp"

namespace precon {

// docs/constraints.md: {"mode", "ok", "consistent", "complete", "first_error",
// "broken", "missing", "extra", "amounts", ...}.
[[nodiscard]] nlohmann::json check_json(const CheckReport& report);
[[nodiscard]] std::string check_text(const CheckReport& report);

// Appends what check_json(report).dump(2) writes, byte for byte (with a
// "line" key when `line` is given, as j["line"] = *line would add), as an
// element `depth` levels deep in arrays that are dumped with indent 2 (its
// lines after the first indented by 2 * depth more spaces), without building
// the JSON value: check --file writes one per sequence.
void append_check_json(std::string& out, const CheckReport& report,
                       std::optional<std::size_t> line = std::nullopt,
                       std::size_t depth = 0);
// Appends check_text(report).
void append_check_text(std::string& out, const CheckReport& report);

}  // namespace precon
