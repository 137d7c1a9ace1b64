// The commands of the constraint model (docs/constraints.md): explain, check,
// compare; `graph --precedence` is in src/present/graph_formats.hpp.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon::cli {

// Adds --order-support S (default 1).
CLI::Option* add_order_support_option(CLI::App& command, std::string& text);
// Adds --confidence C (default kDefaultConfidence).
CLI::Option* add_confidence_option(CLI::App& command, std::string& text);
// From the two flags' text; an empty confidence is the default.
[[nodiscard]] ConstraintOptions constraint_options(const std::string& order_support,
                                                   const std::string& confidence = "");

}  // namespace precon::cli
