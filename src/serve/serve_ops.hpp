// The ops of the serve protocol that live in their own files, for
// default_ops() in protocol.cpp (docs/protocol.md). Private to the serve layer.
#pragma once

#include <nlohmann/json.hpp>

#include "serve/protocol.hpp"

namespace precon::detail {

// {"op": "check"[, "steps": "F(2) Sa(1)"][, "mode": "imitate"|"generalize"]}
// (serve_check.cpp).
[[nodiscard]] nlohmann::json op_check(ServeSession& serve, const nlohmann::json& request);

// {"op": "undo"}: the last recorded step taken back, by replaying the others
// (serve_undo.cpp).
[[nodiscard]] nlohmann::json op_undo(ServeSession& serve, const nlohmann::json& request);

}  // namespace precon::detail
