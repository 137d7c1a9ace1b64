// Warnings the commands print on stderr when what was asked cannot mean what
// the user probably meant: the command still runs, and its output is the
// same as without the warning.
#pragma once

#include <CLI/CLI.hpp>
#include <string_view>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/demonstration.hpp"

namespace precon::cli {

// Prints "precon COMMAND: warning: TEXT" on stderr.
void warn(std::string_view command, std::string_view text);
// Prints "precon COMMAND: note: TEXT" on stderr: something to know that
// changes nothing (validate_step's note on an amount never demonstrated).
void note(std::string_view command, std::string_view text);

// validate_step for each of `steps`: an InputError for a step the task's
// catalogue does not allow; each note without a catalogue printed.
void validate_steps(std::string_view command, const Model& model,
                    const std::vector<Step>& steps);

// --order-support and --confidence shape the constraint model, which only
// --mode generalize uses: given with imitate mode they change nothing.
void warn_if_constraint_flags_unused(const CLI::App& command, Mode mode);

// A model whose every behavior was dropped as irrelevant has nothing to do:
// it runs as "done (0 steps)" and its constraints hold trivially.
void warn_if_nothing_learned(std::string_view command, const Model& model);

// Demonstrations that break a told fact: kept (a model accepts the data it
// learned from), each named with its line and the fact, the first few.
void warn_about_told_breaks(std::string_view command, const Model& model);

}  // namespace precon::cli
