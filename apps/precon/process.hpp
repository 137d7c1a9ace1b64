// What the program owns of its process, and the library does not
// (docs/robustness.md): the signal handlers that remove an interrupted
// write's files, the checked standard output, and the environment variables
// that set limits. The library takes what these decide as values
// (src/util/files.hpp, formats/dot/dot.hpp).
#pragma once

#include <cstdint>
#include <optional>

#include "formats/dot/dot.hpp"

namespace precon::cli {

// Handlers of SIGINT, SIGTERM and SIGHUP (unless ignored: nohup stays
// immune) that remove the temporary files and locks being written
// (precon::detail::remove_pending_files), then end the program with the same
// signal (its exit status too). Call once at start-up.
void install_cleanup_on_signals();

// Makes std::cout write through a CheckedOutputBuffer on descriptor 1 (a
// failed write sets its badbit, as any stream's, and is remembered; a write
// with exceptions(badbit), write_file_atomically's to "-", throws
// "write error on standard output: REASON"), and finish_stdout() flush and
// close it: 0, or the errno of the first failure (close()'s included).
// Nothing written and a closed stdout is no failure.
void install_checked_stdout();
[[nodiscard]] int finish_stdout() noexcept;

// Says each temporary file a killed writer left that the library removes
// (RemovedTemporaryReport, util/files.hpp) on stderr: "precon: removed PATH,
// left by an interrupted write of TARGET". Call once at start-up.
void report_removed_temporaries_on_stderr();

// The input limit of --max-input-size SIZE (a size parse_byte_size takes),
// with the message's hint at both ways of raising it.
void set_input_limit(std::uint64_t bytes);
// PRECON_MAX_INPUT_BYTES as the input limit, when it is set and not empty;
// any other value than a size is an InputError naming the variable.
void set_input_limit_from_environment();
// The markup limit of --max-markup-size SIZE (XES: one tag, comment, CDATA
// section or processing instruction), with the flag as the message's hint.
void set_markup_limit(std::uint64_t bytes);

// How svg and png are drawn: Graphviz's `dot`, stopped after
// PRECON_DOT_TIMEOUT seconds (a number above 0 such as "60" or "0.5"; 60
// when unset); any other value is an InputError naming the variable. Read
// when a command draws, so that a command that never draws never fails on it.
[[nodiscard]] DotRendering dot_rendering();

}  // namespace precon::cli
