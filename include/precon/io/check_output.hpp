// The output of `precon check`: a CheckReport (exec/check.hpp) as JSON and
// as text.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "precon/exec/check.hpp"

namespace precon {

// docs/constraints.md: {"mode", "ok", "consistent", "complete", "first_error",
// "broken", "missing", "extra", "amounts", ...}.
[[nodiscard]] nlohmann::json check_json(const CheckReport& report);
[[nodiscard]] std::string check_text(const CheckReport& report);

}  // namespace precon
