// Running a helper program (Graphviz's `dot`) without a shell: arguments are
// passed as they are, so no user text is ever interpreted by /bin/sh.
#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace precon {

struct ProcessResult {
  int exit_code = -1;      // -1 when the program was killed by a signal
  int signal = 0;          // the signal that ended it, 0 if it exited
  std::string out;         // everything it wrote to stdout
  std::string err;         // everything it wrote to stderr
  bool timed_out = false;  // it ran past the timeout and was killed
};

// No timeout: wait as long as the program runs.
inline constexpr std::chrono::milliseconds kNoTimeout{0};

// Runs argv[0] (looked up in PATH when it has no '/') with `input` on its
// stdin, and collects stdout and stderr. Throws SystemError when the program cannot
// be started (not installed); a program that runs and fails is a result.
// With a `timeout`, a program still running after it is killed (SIGKILL, with
// everything it started: it runs in a process group of its own) and the
// result says timed_out.
[[nodiscard]] ProcessResult run_process(const std::vector<std::string>& argv,
                                        std::string_view input,
                                        std::chrono::milliseconds timeout = kNoTimeout);

}  // namespace precon
