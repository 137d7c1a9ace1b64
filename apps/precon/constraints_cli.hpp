// The commands of the constraint model (docs/constraints.md): explain, check,
// compare; `graph --precedence` is in src/present/graph_formats.hpp.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon::cli {

// Adds the options of the constraint model to `command`, under the heading
// "Constraint options" in its --help: --order-support S (default 1) and
// --confidence C (default kDefaultConfidence), each parsed into `options` as
// it is read (parse_order_support, parse_confidence: a bad value is their
// InputError, exit 2). `options` must outlive the parse.
void add_constraint_options(CLI::App& command, ConstraintOptions& options);

}  // namespace precon::cli
