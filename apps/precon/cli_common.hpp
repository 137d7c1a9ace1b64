// What the subcommands share: loading TASK|MODEL, the common options, output.
// Each subcommand lives in its own file (cmd_*.cpp): add_x_command() sets up
// its options, and its callback calls a plain run_x(options).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/fwd.hpp"

namespace precon::cli {

// Exit codes (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;  // a bug; also a demo that disagrees
inline constexpr int kExitBadInput = 2;  // bad input or usage
inline constexpr int kExitSystem = 2;    // the system refused (a file, a disk)

// A command that ran and reports a negative result (the demo disagreeing
// with the thesis): its output is already written; main prints the message
// and exits with `code`.
class Failure : public std::runtime_error {
 public:
  Failure(const std::string& message, int code)
      : std::runtime_error(message), code_(code) {}
  [[nodiscard]] int code() const { return code_; }

 private:
  int code_;
};

// Loads a task or model file given on the command line.
[[nodiscard]] std::shared_ptr<const Model> load(const std::string& path);

// Parses every --helper "K: STEP".
[[nodiscard]] std::vector<HelperEvent> parse_helpers(
    const std::vector<std::string>& texts);

// Adds --format with the given choices; the default is the first.
CLI::Option* add_format_option(CLI::App& command, std::string& format,
                               const std::vector<std::string>& choices);
// Adds the required TASK positional: a task file or a model file.
CLI::Option* add_source_option(CLI::App& command, std::string& source);
// Adds --seed.
// A whole number from `low` to `high`, digits only: CLI11 itself would read
// "-1" into an unsigned option as 2^64 - 1 (a run that never ends).
[[nodiscard]] CLI::Validator whole_number(std::uint64_t low, std::uint64_t high);
// A real number from `low` to `high` (excluded with `open_low`): huge or
// negative speeds and durations would make unbounded work.
[[nodiscard]] CLI::Validator real_number(double low, double high, bool open_low = false);

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed);
// Adds --mode (the policy).
CLI::Option* add_mode_option(CLI::App& command, std::string& mode);
// The Mode of a --mode value (add_mode_option only lets mode_names() through).
[[nodiscard]] Mode mode_of(const std::string& mode);

// Writes to stdout only once everything is computed: an error leaves nothing
// half-printed. A failed write is a SystemError ("write error on standard
// output: REASON", precon::stdout_write_error); main checks every other
// write to std::cout when it flushes and closes stdout at exit.
void emit(const std::string& text);

// Prints the "wrote FILE" summary of a command that wrote `output` (-o):
// on stdout, or on stderr when `output` is "-" (the file is stdout).
void report_written(const std::string& output, const std::string& summary);

// The subcommands, one file each.
void add_check_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_explain_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_generate_tracks_command(CLI::App& app);
void add_graph_command(CLI::App& app);
void add_interactive_command(CLI::App& app);
void add_learn_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_segment_command(CLI::App& app);
void add_serve_command(CLI::App& app);
void add_web_command(CLI::App& app);
void add_simulate_command(CLI::App& app);

}  // namespace precon::cli
