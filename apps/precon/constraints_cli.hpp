// The commands of the constraint model (docs/constraints.md): explain, check,
// compare, and what `graph --precedence` prints.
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

// `precon graph --precedence` in a graph format: text, json, dot, svg, png.
[[nodiscard]] std::string precedence_graph_output(const Model& model,
                                                  const std::string& format,
                                                  const std::string& order_support,
                                                  const std::string& confidence);

}  // namespace precon::cli
