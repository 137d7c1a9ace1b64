// A progress line on standard error for the commands that can run long
// (simulate, report, learn, generate): only when standard error is a
// terminal and --quiet is not given, so that logs and pipes never see it.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <string>

#include "util/progress.hpp"

namespace precon::cli {

class ProgressBar {
 public:
  // "LABEL: 412,000 of 1,000,000 UNIT (41%), 12 s"; total 0 = unknown.
  ProgressBar(std::string label, std::string unit, std::uint64_t total, bool quiet);
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  // Clears the line: what the command prints next starts on a clean line.
  ~ProgressBar();

  // Redraws at most 10 times a second (and not in the first half second, so
  // that a quick run shows nothing).
  void update(std::uint64_t done);
  // A new stage of the work ("learning", "writing"), shown at once.
  void stage(const std::string& text);
  // Erases the line now (the destructor does too): before the command
  // prints its result on a terminal shared with standard output.
  void finish();
  // The callback the library calls.
  [[nodiscard]] ProgressCallback callback();
  [[nodiscard]] bool shown() const { return enabled_; }

 private:
  void draw(const std::string& line);

  std::string label_;
  std::string unit_;
  std::uint64_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

// Adds -q,--quiet to a command whose progress a ProgressBar shows.
void add_quiet_option(CLI::App& command, bool& quiet);

}  // namespace precon::cli
