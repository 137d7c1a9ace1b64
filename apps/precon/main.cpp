// precon: learn a task from a handful of demonstrations, then perform it.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/process.hpp"
#include "precon/util/error.hpp"
#include "precon/version.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace {

// PRECON_TEST_FAULT=internal|system|memory makes the program fail that way
// before it does anything, so that the tests can check each kind of
// failure's message and exit code (docs/cli.md); unset, nothing happens.
void inject_test_fault() {
  const char* fault = std::getenv("PRECON_TEST_FAULT");
  if (fault == nullptr) return;
  std::string_view kind(fault);
  if (kind == "internal") throw precon::InternalError("test fault (PRECON_TEST_FAULT)");
  if (kind == "system") throw precon::SystemError("PRECON_TEST_FAULT", "test fault", EIO);
  if (kind == "memory") throw std::bad_alloc();
}

// "FILE:LINE:COL: message" as it is; "precon: message" when no file is known.
void print_error(const precon::Error& e) {
  std::cerr << (e.where().file.empty() ? "precon: " : "") << e.what() << "\n";
}

// The closest of `names` to `typed`, when it is close enough to be what was
// meant (at most 2 edits, and fewer than half its letters).
std::string nearest(std::string_view typed, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& name : names) {
    std::size_t distance = precon::edit_distance(typed, name);
    if (distance < best_distance && 2 * distance < std::max(typed.size(), name.size())) {
      best = name;
      best_distance = distance;
    }
  }
  return best;
}

// The commands, and `help` (answered before CLI11 parses: not one of them).
std::vector<std::string> command_names(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  names.emplace_back("help");
  return names;
}

// The command being parsed (the program itself before one is named).
CLI::App* parsed_command(CLI::App& app) {
  CLI::App* command = &app;
  for (CLI::App* sub : app.get_subcommands()) command = sub;
  return command;
}

// "precon run --help": where the command's flags are listed.
std::string help_of(CLI::App& app) {
  CLI::App* command = parsed_command(app);
  return command == &app ? "precon --help" : "precon " + command->get_name() + " --help";
}

// The flags of the command being parsed (or of the program), long and short.
std::vector<std::string> flag_names(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : parsed_command(app)->get_options()) {
    for (const auto& name : option->get_lnames()) names.push_back("--" + name);
    for (const auto& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

// An argument written as a flag: "--x", "-x", not "-" (stdin), "--" or a
// negative number.
bool looks_like_flag(std::string_view arg) {
  if (arg.size() < 2 || arg[0] != '-' || arg == "--") return false;
  char next = arg[1] == '-' && arg.size() > 2 ? arg[2] : arg[1];
  return !(next >= '0' && next <= '9') && next != '.';
}

// "unknown flag '--sed'; did you mean '--seed'?" for the first argument that
// is a flag the command being parsed does not have; "" when there is none.
// CLI11 reports a missing TASK or -o first: a mistyped flag is the cause
// then, and the more useful thing to say.
std::string unknown_flag_hint(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> flags = flag_names(app);
  // The command's own arguments: those before its name are the program's.
  CLI::App* command = parsed_command(app);
  int first = 1;
  while (command != &app && first < argc && argv[first] != command->get_name()) ++first;
  for (int i = first; i < argc; ++i) {
    std::string_view arg = argv[i];
    if (arg == "--") break;  // the rest are values
    if (!looks_like_flag(arg)) continue;
    std::string flag(arg.substr(0, arg.find('=')));
    if (!flag.starts_with("--") && flag.size() > 2) flag.resize(2);  // -o3: -o
    if (std::find(flags.begin(), flags.end(), flag) != flags.end()) continue;
    std::string guess = nearest(flag, flags);
    return "unknown flag '" + flag + "'" +
           (guess.empty() ? "" : "; did you mean '" + guess + "'?");
  }
  return "";
}

constexpr const char* kHelpOfHelp =
    "Usage: precon help [COMMAND]\n"
    "  precon help           the commands (as precon --help)\n"
    "  precon help COMMAND   the flags of COMMAND (as precon COMMAND --help)\n";

// "precon --hlep": before a command, CLI11 would only say that a command is
// required. An unknown program flag gets the nearest one. nullopt: parse.
std::optional<int> answer_flag_typo(CLI::App& app, std::string_view arg) {
  if (!arg.starts_with("--")) return std::nullopt;
  std::string flag(arg.substr(0, arg.find('=')));
  std::vector<std::string> flags = flag_names(app);
  if (std::find(flags.begin(), flags.end(), flag) != flags.end()) return std::nullopt;
  std::string guess = nearest(flag, flags);
  std::cerr << "precon: unknown flag '" << flag << "'"
            << (guess.empty() ? "" : "; did you mean '" + guess + "'?")
            << " (see 'precon --help')\n";
  return precon::cli::kExitBadInput;
}

// `precon help [CMD]`, and a word that is no command: answered before CLI11
// parses (it would only say that a subcommand is required). nullopt: parse.
std::optional<int> answer_help_or_typo(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  if (argv[1][0] == '-') return answer_flag_typo(app, argv[1]);
  std::string word = argv[1];
  std::vector<std::string> names = command_names(app);
  if (word != "help" && std::find(names.begin(), names.end(), word) != names.end())
    return std::nullopt;
  if (word == "help") {
    if (argc == 2) {
      std::cout << app.help();
      return precon::cli::kExitOk;
    }
    std::string topic = argv[2];
    if (topic == "help" || topic == "--help" || topic == "-h") {
      std::cout << kHelpOfHelp;
      return precon::cli::kExitOk;
    }
    if (std::find(names.begin(), names.end(), topic) != names.end()) {
      std::cout << app.get_subcommand(topic)->help();
      return precon::cli::kExitOk;
    }
    word = topic;
  }
  std::string guess = nearest(word, names);
  std::cerr << "precon: unknown command '" << word << "'"
            << (guess.empty() ? "" : "; did you mean '" + guess + "'?")
            << " (see 'precon --help')\n";
  return precon::cli::kExitBadInput;
}

// The names of a required option, as its help lists them: "-o/--output
// FILE", "TASK".
std::string option_names(const CLI::Option& option) {
  if (option.get_lnames().empty() && option.get_snames().empty())
    return option.get_name();
  std::vector<std::string> names;
  for (const auto& name : option.get_snames()) names.push_back("-" + name);
  for (const auto& name : option.get_lnames()) names.push_back("--" + name);
  std::string type = option.get_type_name();
  if (type.empty() || type == "TEXT") type = "FILE";
  return precon::join(names, "/") + " " + type;
}

// CLI11's "--output is required" names one spelling of the flag and not its
// value: "-o/--output FILE is required", as --help lists the flag. nullopt
// when every required option was given (a count, not a missing flag).
std::optional<std::string> missing_option(CLI::App& app) {
  for (const CLI::Option* option : parsed_command(app)->get_options()) {
    if (option->get_required() && option->count() == 0)
      return option_names(*option) + " is required";
  }
  return std::nullopt;
}

// --max-input-size: a size such as 512M (precon::parse_byte_size).
CLI::Validator byte_size() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (precon::parse_byte_size(text)) return {};
        return "expected a size in bytes such as 1048576, 512M or 2G, got '" + text + "'";
      },
      "");
}

// The commands that read no input: generate writes a task from its flags,
// demo's scenarios are built in.
bool reads_input(const CLI::App& command) {
  return command.get_name() != "generate" && command.get_name() != "demo";
}

// --max-input-size and --max-markup-size on `where` (the program, before a
// command, or a command that reads input, after it: one place, so that every
// such command takes them). Each given --max-input-size is added to `given`.
void add_input_limit_options(CLI::App& where, std::vector<CLI::Option*>& given) {
  const std::string group = "Input limits (docs/robustness.md)";
  given.push_back(
      where
          .add_option("--max-input-size",
                      "The most bytes one input (a file, stdin) may have; default 1G, or "
                      "PRECON_MAX_INPUT_BYTES")
          ->type_name("SIZE")
          ->check(byte_size())
          ->each([](const std::string& text) {
            precon::cli::set_input_limit(*precon::parse_byte_size(text));
          })
          ->group(group));
  where
      .add_option("--max-markup-size",
                  "The most bytes one tag (with its attribute values), comment, CDATA "
                  "section or processing instruction of an XES file may have; default 1M")
      ->type_name("SIZE")
      ->check(byte_size())
      ->each([](const std::string& text) {
        precon::cli::set_markup_limit(*precon::parse_byte_size(text));
      })
      ->group(group);
}

int run_precon(int argc, char** argv) {
  using namespace precon::cli;
  CLI::App app{
      "precon: learn a task from a few demonstrations (precondition graphs), "
      "then perform it, alone or with a helper"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("precon ") + precon::kVersion);
  add_run_command(app);
  add_serve_command(app);
  add_web_command(app);
  add_interactive_command(app);
  add_simulate_command(app);
  add_segment_command(app);
  add_generate_tracks_command(app);
  add_learn_command(app);
  add_merge_command(app);
  add_generate_command(app);
  add_graph_command(app);
  add_explain_command(app);
  add_check_command(app);
  add_ask_command(app);
  add_compare_command(app);
  add_eval_command(app);
  add_report_command(app);
  add_demo_command(app);
  std::vector<CLI::Option*> input_size_given;
  add_input_limit_options(app, input_size_given);
  for (CLI::App* command : app.get_subcommands({}))
    if (reads_input(*command)) add_input_limit_options(*command, input_size_given);
  // Before any command runs (and only then, so that --help and a mistyped
  // flag never read it): the environment's limit, unless a flag set one.
  app.parse_complete_callback([input_size_given] {
    bool given = std::any_of(input_size_given.begin(), input_size_given.end(),
                             [](const CLI::Option* o) { return o->count() != 0; });
    if (!given) set_input_limit_from_environment();
  });
  try {
    inject_test_fault();
    if (auto answered = answer_help_or_typo(app, argc, argv)) return *answered;
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // A mistyped flag first ("--sed 3"; CLI11 would say that TASK is
    // missing), then a missing flag as --help spells it.
    std::string said = unknown_flag_hint(app, argc, argv);
    if (said.empty() && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
      said = missing_option(app).value_or("");
    std::string help = help_of(app);
    std::cerr << "precon: " << (said.empty() ? std::string(e.what()) : said) << " (see '"
              << help << "')\n";
    return kExitBadInput;
  } catch (const precon::InputError& e) {
    // The library names a field in words ("order support"): here, its flag.
    print_error(spelled_as_flags(e));
    return kExitBadInput;
  } catch (const precon::SystemError& e) {
    print_error(e);
    return kExitSystem;
  } catch (const precon::InternalError& e) {
    std::cerr << "precon: " << e.what() << " (a bug: please report it)\n";
    return kExitInternal;
  } catch (const Failure& e) {
    std::cerr << "precon: " << e.what() << "\n";
    return e.code();
  } catch (const std::bad_alloc&) {
    std::cerr << "precon: internal error: out of memory\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "precon: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace precon::cli;
  // A signal ends the program without leaving temporary files or locks (and
  // what a killed one left is removed and said); every write to std::cout
  // is checked (docs/robustness.md).
  install_cleanup_on_signals();
  report_removed_temporaries_on_stderr();
  install_checked_stdout();
  set_input_limit(precon::InputLimit{}.bytes);
  set_markup_limit(precon::MarkupLimit{}.bytes);
  int code = kExitOk;
  try {
    code = run_precon(argc, argv);
  } catch (const precon::SystemError& e) {
    // Help or a version printed to a stdout that cannot be written.
    print_error(e);
    code = kExitSystem;
  }
  // Output still buffered, and close()'s own report: a full disk or a
  // closed pipe fails the command instead of a silently short output.
  if (int error = finish_stdout(); error != 0 && code == kExitOk) {
    print_error(precon::standard_output_error(error));
    code = kExitSystem;
  }
  return code;
}
