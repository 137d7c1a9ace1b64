#include "apps/precon/process.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <string>

#include "precon/util/error.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

constexpr const char* kInputLimitVariable = "PRECON_MAX_INPUT_BYTES";
constexpr const char* kDotTimeoutVariable = "PRECON_DOT_TIMEOUT";

extern "C" void remove_pending_files_and_reraise(int signal_number) {
  detail::remove_pending_files();
  // The default action, once this handler returns and the signal is
  // unblocked: the program ends as that signal says (its exit status too).
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigemptyset(&fallback.sa_mask);
  ::sigaction(signal_number, &fallback, nullptr);
  ::raise(signal_number);
}

CheckedOutputBuffer* g_checked_stdout = nullptr;
std::streambuf* g_original_stdout = nullptr;

// The environment variable `name`, when it is set and not empty.
const char* environment_value(const char* name) {
  const char* text = std::getenv(name);
  return text == nullptr || *text == '\0' ? nullptr : text;
}

// A duration in seconds (a number above 0 such as "60" or "0.5").
std::optional<std::chrono::milliseconds> parse_seconds(const char* text) {
  char* end = nullptr;
  errno = 0;
  double seconds = std::strtod(text, &end);
  if (*end != '\0' || errno != 0 || !(seconds > 0) || seconds > 1e6) return std::nullopt;
  return std::chrono::milliseconds(
      std::max<std::int64_t>(1, static_cast<std::int64_t>(seconds * 1000)));
}

}  // namespace

void install_cleanup_on_signals() {
  for (int s : detail::kCleanupSignals) {
    struct sigaction old {};
    if (::sigaction(s, nullptr, &old) != 0) continue;
    if (old.sa_handler == SIG_IGN) continue;  // nohup: stay immune
    struct sigaction action {};
    action.sa_handler = remove_pending_files_and_reraise;
    sigemptyset(&action.sa_mask);
    for (int other : detail::kCleanupSignals) sigaddset(&action.sa_mask, other);
    ::sigaction(s, &action, nullptr);
  }
}

void install_checked_stdout() {
  if (g_checked_stdout != nullptr) return;
  std::cout.flush();
  // Never deleted: std::cout may be flushed after main returns.
  g_checked_stdout =
      new CheckedOutputBuffer(STDOUT_FILENO, "", "write error on standard output");
  // No exceptions(badbit) on std::cout: code that checks the stream itself
  // (serve, emit) keeps working, and a failed write sets badbit as ever.
  g_original_stdout = std::cout.rdbuf(g_checked_stdout);
}

int finish_stdout() noexcept {
  int error = 0;
  bool used = false;
  if (g_checked_stdout != nullptr && std::cout.rdbuf() == g_checked_stdout) {
    error = g_checked_stdout->drain();
    used = g_checked_stdout->used();
    std::cout.rdbuf(g_original_stdout);
    std::cout.clear();
  } else {
    // Someone replaced the buffer (sync_with_stdio(false) does): its state.
    std::cout.flush();
    used = true;
    if (!std::cout) error = EIO;
    std::cout.clear();
  }
  // The last chance to hear of a failed write (NFS reports it at close).
  // Nothing written and no stdout at all (`precon ... >&-`) is no error.
  if (::close(STDOUT_FILENO) != 0 && error == 0 && !(errno == EBADF && !used))
    error = errno;
  return error;
}

void report_removed_temporaries_on_stderr() {
  set_removed_temporary_report([](const std::string& removed, const std::string& target) {
    // A lock (its name ends in .lock; a temporary file's in .tmp.HEX) is
    // removed only when its writer is gone: this write takes it over.
    bool lock = removed.ends_with(".lock");
    std::cerr << "precon: removed " << removed << ", left by an interrupted write of "
              << target
              << (lock ? " (its writer is gone: this write takes the lock over)" : "")
              << "\n";
  });
}

void set_input_limit(std::uint64_t bytes) {
  set_default_input_limit(
      InputLimit{bytes, std::string("--max-input-size or ") + kInputLimitVariable});
}

void set_markup_limit(std::uint64_t bytes) {
  set_default_markup_limit(MarkupLimit{bytes, "--max-markup-size"});
}

void set_input_limit_from_environment() {
  const char* text = environment_value(kInputLimitVariable);
  if (text == nullptr) {
    set_input_limit(InputLimit{}.bytes);
    return;
  }
  std::optional<std::uint64_t> bytes = parse_byte_size(text);
  if (!bytes) {
    throw InputError(std::string(kInputLimitVariable) +
                     ": expected a size such as 1048576, 512M or 2G, got '" + text + "'");
  }
  set_input_limit(*bytes);
}

DotRendering dot_rendering() {
  DotRendering rendering;
  rendering.wait_longer = std::string(kDotTimeoutVariable) + "=SECONDS waits longer";
  const char* text = environment_value(kDotTimeoutVariable);
  if (text == nullptr) return rendering;
  std::optional<std::chrono::milliseconds> timeout = parse_seconds(text);
  if (!timeout) {
    throw InputError(std::string(kDotTimeoutVariable) +
                     ": expected a number of seconds above 0 (at most "
                     "1000000), got '" +
                     text + "'");
  }
  rendering.timeout = *timeout;
  return rendering;
}

}  // namespace precon::cli
