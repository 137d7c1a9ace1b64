// precon check TASK|MODEL "STEPS": is a sequence (or a prefix of one)
// consistent with what was learned? --file checks one sequence per line.
#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/exec/check.hpp"
#include "precon/io/check_output.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "precon/util/files.hpp"

namespace precon::cli {
namespace {

struct CheckOptions {
  std::string source;
  std::string steps;
  std::string file;
  std::string mode;
  std::string format;
  std::string order_support;
  std::string confidence;
};

struct Sequence {
  std::vector<Step> steps;
  std::size_t line = 0;  // in --file, 1-based; 0 for the argument
};

// Non-empty lines that are not comments ('#').
std::vector<Sequence> read_sequences(const std::string& path) {
  std::string text = read_file(path);
  std::vector<Sequence> out;
  std::size_t number = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + begin, end - begin);
    begin = end + 1;
    ++number;
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || line[first] == '#') continue;
    out.push_back(
        Sequence{parse_steps(line, Location{path, static_cast<int>(number), 1}), number});
  }
  return out;
}

void run_check(const CheckOptions& opt) {
  if (opt.steps.empty() == opt.file.empty()) {
    throw InputError("check: give either STEPS or --file FILE (one of them)");
  }
  Mode mode = mode_of(opt.mode);
  auto model = load(opt.source);
  Constraints c =
      Constraints::learn(*model, constraint_options(opt.order_support, opt.confidence));
  std::vector<Sequence> sequences;
  if (opt.file.empty()) {
    sequences.push_back(Sequence{parse_steps(opt.steps, Location{"STEPS", 1, 1}), 0});
  } else {
    sequences = read_sequences(opt.file);
  }
  nlohmann::json all = nlohmann::json::array();
  std::string text;
  for (const auto& s : sequences) {
    CheckReport report = check(model, c, s.steps, mode);
    nlohmann::json j = check_json(report);
    if (s.line > 0) {
      j["line"] = s.line;
      text += "line " + std::to_string(s.line) + ": ";
    }
    text += check_text(report);
    all.push_back(std::move(j));
  }
  if (opt.format == "json") {
    emit((opt.file.empty() ? all[0] : all).dump(2) + "\n");
  } else {
    emit(text);
  }
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto opt = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a sequence of steps (complete or in progress) against what was learned");
  add_source_option(*cmd, opt->source);
  cmd->add_option("STEPS", opt->steps, "The steps done so far, e.g. \"F(2) Sa(1) E(2)\"");
  cmd->add_option("--file", opt->file, "Check every sequence in this file, one per line");
  opt->mode = std::string(to_string(Mode::imitate));
  cmd->add_option(
         "--mode", opt->mode,
         "imitate: against the demonstrated histories (Section 3.4); generalize: "
         "against the learned constraints (precedence, strict sequences, fixed "
         "positions, counts, amounts)")
      ->check(CLI::IsMember(mode_names()))
      ->capture_default_str();
  add_format_option(*cmd, opt->format, {"text", "json"});
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_check(*opt); });
}

}  // namespace precon::cli
