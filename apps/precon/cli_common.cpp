#include "apps/precon/cli_common.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/source.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "serve/web.hpp"
#include "tools/track_gen.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::cli {

std::shared_ptr<const Model> load(const std::string& path) { return load_source(path); }

namespace {

// The flag of each option the log readers' errors name.
std::string_view flag_of(LogOption option) {
  switch (option) {
    case LogOption::input_format:
      return "--input-format";
    case LogOption::amount_key:
      return "--amount-key";
    case LogOption::sort_by_time:
      return "--sort-by-time";
    case LogOption::lifecycle:
      return "--lifecycle";
    case LogOption::case_column:
      return "--case";
    case LogOption::activity_column:
      return "--activity";
    case LogOption::timestamp_column:
      return "--timestamp";
    case LogOption::amount_column:
      return "--amount";
    case LogOption::actor_column:
      return "--actor";
  }
  return "";
}

}  // namespace

std::string flag_of_field(std::string_view field) {
  if (auto option = parse_log_option(field)) return std::string(flag_of(*option));
  static const std::vector<std::pair<std::string_view, std::string_view>> kFlags{
      {kOrderSupportField, "--order-support"},
      {kConfidenceField, "--confidence"},
      {"mode", "--mode"},
      {"format", "--format"},
      {kNoiseField, "--noise"},
      {kDropoutField, "--dropout"},
      {kRateField, "--rate"},
      {kMaxFramesField, "--max-frames"},
      {kSessionLogField, "--log"},
      {kResumeLogField, "--resume"},
  };
  for (const auto& [name, flag] : kFlags)
    if (name == field) return std::string(flag);
  return "";
}

InputError spelled_as_flags(const InputError& e) { return e.respelled_by(flag_of_field); }

std::vector<HelperEvent> parse_helpers(const std::vector<std::string>& texts) {
  std::vector<HelperEvent> events;
  for (const auto& text : texts) {
    try {
      events.push_back(parse_helper_event(text));
      events.back().step.where = Location{"--helper \"" + text + "\"", 0, 0};
    } catch (const InputError& e) {
      throw InputError("--helper: " + e.message());
    }
  }
  return events;
}

std::string_view format_name(Format format) {
  switch (format) {
    case Format::text:
      return "text";
    case Format::json:
      return "json";
    case Format::decl:
      return "decl";
    case Format::yaml:
      return "yaml";
    case Format::xes:
      return "xes";
    case Format::csv:
      return "csv";
    case Format::btcpp:
      return "btcpp";
  }
  return "text";
}

CLI::Option* add_format_option(CLI::App& command, Format& format,
                               const std::vector<Format>& choices) {
  Choices<Format> named;
  std::vector<std::string> names;
  for (Format f : choices) {
    named.emplace_back(std::string(format_name(f)), f);
    names.emplace_back(format_name(f));
  }
  return add_choice_option(command, "--format", format, named,
                           "Output format: " + join(names, "|"));
}

CLI::Option* add_source_option(CLI::App& command, std::string& source) {
  return command
      .add_option("TASK", source, "Task file (.yaml or text) or model file (.json)")
      ->required();
}

CLI::Validator whole_number(std::uint64_t low, std::uint64_t high) {
  std::string range = std::to_string(low) + " to " + std::to_string(high);
  return CLI::Validator(
      [low, high, range](std::string& text) -> std::string {
        bool digits = !text.empty() && text.size() <= 20 &&
                      std::all_of(text.begin(), text.end(),
                                  [](char c) { return c >= '0' && c <= '9'; });
        std::uint64_t value = 0;
        bool fits = digits;
        for (std::size_t i = 0; fits && i < text.size(); ++i) {
          auto digit = static_cast<std::uint64_t>(text[i] - '0');
          fits = value <= (std::numeric_limits<std::uint64_t>::max() - digit) / 10;
          value = value * 10 + digit;
        }
        if (!fits || value < low || value > high)
          return "expected a whole number from " + range + ", got '" + text + "'";
        return {};
      },
      "UINT in " + range);
}

CLI::Validator real_number(double low, double high, bool open_low) {
  std::ostringstream range;
  range << (open_low ? "(" : "[") << low << ", " << high << "]";
  return CLI::Validator(
      [low, high, open_low, range = range.str()](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        double value = std::strtod(text.c_str(), &end);
        bool parsed = !text.empty() && end == text.c_str() + text.size() && errno == 0 &&
                      std::isfinite(value);
        bool inside = parsed && (open_low ? value > low : value >= low) && value <= high;
        if (!inside) return "expected a number in " + range + ", got '" + text + "'";
        return {};
      },
      "NUMBER in " + range.str());
}

CLI::Option* add_seed_option(CLI::App& command, std::uint64_t& seed) {
  return command
      .add_option(
          "--seed", seed,
          "Seed for breaking ties between equally likely steps (default 0, as for every "
          "command that runs the task; docs/cli.md, \"Seeds\")")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
}

CLI::Option* add_mode_option(CLI::App& command, Mode& mode, const std::string& help) {
  // mode_names() lists imitate first: the default.
  return add_choice_option(command, "--mode", mode,
                           choices_of<Mode>(mode_names(), parse_mode), help);
}

CLI::Option* add_mode_option(CLI::App& command, Mode& mode) {
  return add_mode_option(
      command, mode,
      "How to choose steps: imitate (Section 3.4: follow a demonstrated history); "
      "generalize (obey the learned constraints - precedence, strict sequences, "
      "fixed positions, counts - in any order they allow, carrying on past a "
      "helper's out-of-order step; docs/constraints.md)");
}

void emit(const std::string& text) {
  errno = 0;
  std::cout << text;
  std::cout.flush();
  // A full disk or a closed pipe: an error, not a silently short output.
  if (!std::cout) throw standard_output_error(errno != 0 ? errno : EIO);
}

void report_written(const std::string& output, const std::string& summary) {
  // With `-o -` (or `-o /dev/stdout`) the file is stdout: the summary must
  // not end up inside it.
  OutputTarget target = resolve_output(output);
  if (target.kind == OutputKind::standard_output ||
      (target.kind == OutputKind::descriptor && target.descriptor == STDOUT_FILENO)) {
    std::cerr << summary;
    return;
  }
  emit(summary);
}

}  // namespace precon::cli
