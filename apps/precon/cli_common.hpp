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
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/exec/run.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/util/error.hpp"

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

// The flag that sets the field an InputError names (InputError::field():
// "amount key" is --amount-key, "order support" --order-support); "" for a
// field no flag sets. The library names fields in words; the program spells
// them as its flags.
[[nodiscard]] std::string flag_of_field(std::string_view field);
// `e` with every field it names spelled as its flag: what the program prints.
[[nodiscard]] InputError spelled_as_flags(const InputError& e);

// Parses every --helper "K: STEP", each step located as its argument
// (`--helper "2: Qq"`) for validate_steps.
[[nodiscard]] std::vector<HelperEvent> parse_helpers(
    const std::vector<std::string>& texts);

// The spellings of an enumerated flag's values, each with its value; the
// first is the default.
template <typename E>
using Choices = std::vector<std::pair<std::string, E>>;

// Adds the option `names` whose value is one of `choices`, parsed straight
// into `target` by CLI11's CheckedTransformer (spelling to the enum's
// number), which keeps its value when the option is not given. CLI::IsMember
// runs first, so that a bad value (a number too, which CheckedTransformer
// would take) is "--flag: VALUE not in {a,b}" and --help shows
// "TEXT:{a,b}", as for a plain string choice.
template <typename E>
CLI::Option* add_enum_option(CLI::App& command, const std::string& names, E& target,
                             const Choices<E>& choices, const std::string& help) {
  using Number = std::underlying_type_t<E>;
  std::vector<std::string> spellings;
  std::vector<std::pair<std::string, Number>> numbers;
  for (const auto& [spelling, value] : choices) {
    spellings.push_back(spelling);
    numbers.emplace_back(spelling, static_cast<Number>(value));
  }
  // transform() puts a validator first: IsMember, added last, runs first.
  return command
      .add_option_function<Number>(
          names, [&target](const Number& number) { target = static_cast<E>(number); },
          help)
      ->transform(CLI::CheckedTransformer(numbers).description(""))
      ->transform(CLI::IsMember(spellings))
      ->type_name("TEXT");
}

// The same with the first choice as the default, shown in --help
// ("TEXT:{a,b}=a").
template <typename E>
CLI::Option* add_choice_option(CLI::App& command, const std::string& names, E& target,
                               const Choices<E>& choices, const std::string& help) {
  target = choices.front().second;
  return add_enum_option(command, names, target, choices, help)
      ->default_str(choices.front().first);
}

// The choices of `names`, each parsed by `parse` (which knows every one).
template <typename E, typename Parse>
[[nodiscard]] Choices<E> choices_of(const std::vector<std::string>& names, Parse parse) {
  Choices<E> choices;
  for (const auto& name : names) choices.emplace_back(name, *parse(name));
  return choices;
}

// What the commands' --format offers, each command some of them.
enum class Format { text, json, decl, yaml, xes, csv, btcpp };
// "text", "json", ...
[[nodiscard]] std::string_view format_name(Format format);

// Adds --format with the given choices; the default is the first.
CLI::Option* add_format_option(CLI::App& command, Format& format,
                               const std::vector<Format>& choices);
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
// Adds --mode (the policy) with `help`; the default is imitate.
CLI::Option* add_mode_option(CLI::App& command, Mode& mode, const std::string& help);
// The same, with the help of the commands that run a policy.
CLI::Option* add_mode_option(CLI::App& command, Mode& mode);

// Writes to stdout only once everything is computed: an error leaves nothing
// half-printed. A failed write is a SystemError ("write error on standard
// output: REASON", precon::standard_output_error); main checks every other
// write to std::cout when it flushes and closes stdout at exit.
void emit(const std::string& text);

// Prints the "wrote FILE" summary of a command that wrote `output` (-o):
// on stdout, or on stderr when `output` is "-" (the file is stdout).
void report_written(const std::string& output, const std::string& summary);

// The subcommands, one file each.
void add_ask_command(CLI::App& app);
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
