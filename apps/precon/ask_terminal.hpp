// precon ask in a terminal: one question at a time, answers written into
// the task file (docs/cli.md, "ask").
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/log_options.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"

namespace precon::cli {

struct AskOptions {
  LogInput log;
  std::string source;
  Format format = Format::text;
  std::size_t max = 0;  // 0: as many as there are
  bool list = false;
  ConstraintOptions constraints;
};

// Asks until the questions run out, --max is reached or the teacher stops
// (Ctrl-D); each answer is written into the task file (or the --told file)
// before the next question is chosen.
void ask_in_terminal(const AskOptions& options, std::shared_ptr<const Model> model);

}  // namespace precon::cli
