// What the subcommands share: loading TASK|MODEL, output formats, printing.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "precon/model.hpp"
#include "precon/policy.hpp"
#include "precon/run.hpp"

namespace precon::cli {

// Exit codes (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

// Loads a task or model file given on the command line.
[[nodiscard]] std::shared_ptr<const Model> load(const std::string& path);

// Parses every --helper "K: STEP".
[[nodiscard]] std::vector<HelperEvent> parse_helpers(
    const std::vector<std::string>& texts);

// The unit a --behavior names: a unit ID (B+E+V) or one of its members (E).
[[nodiscard]] UnitId find_unit(const Model& model, const std::string& name);

// Adds --format with the given choices; the default is the first.
CLI::Option* add_format_option(CLI::App& command, std::string& format,
                               const std::vector<std::string>& choices);
// Adds the required TASK positional: a task file or a model file.
CLI::Option* add_source_option(CLI::App& command, std::string& source);
// Adds --seed.
CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed);
// Adds --mode (the policy).
CLI::Option* add_mode_option(CLI::App& command, std::string& mode);

// Writes to stdout only once everything is computed: an error leaves nothing
// half-printed.
void emit(const std::string& text);

// The subcommands, one file each.
void add_demo_command(CLI::App& app);
void add_graph_command(CLI::App& app);
void add_learn_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_serve_command(CLI::App& app);
void add_interactive_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_segment_command(CLI::App& app);
void add_generate_tracks_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_merge_command(CLI::App& app);

}  // namespace precon::cli
