// The commands of the constraint model (docs/constraints.md): explain, check,
// compare, and what `graph --precedence` prints.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "precon/constraints.hpp"
#include "precon/model.hpp"

namespace precon::cli {

// Adds --order-support S (default 1).
CLI::Option* add_order_support_option(CLI::App& command, std::string& text);
[[nodiscard]] ConstraintOptions constraint_options(const std::string& order_support);

// `precon graph --precedence` in a graph format: text, json, dot, svg, png.
[[nodiscard]] std::string precedence_graph_output(const Model& model,
                                                  const std::string& format,
                                                  const std::string& order_support);

void add_explain_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_compare_command(CLI::App& app);

}  // namespace precon::cli
