// precon check TASK|MODEL "STEPS": is a sequence (or a prefix of one)
// consistent with what was learned? --file checks one sequence per line.
#include <fstream>
#include <sstream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/check.hpp"
#include "precon/error.hpp"

namespace precon::cli {
namespace {

struct Sequence {
  std::vector<Step> steps;
  std::size_t line = 0;  // in --file, 1-based; 0 for the argument
};

// Non-empty lines that are not comments ('#').
std::vector<Sequence> read_sequences(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read --file " + path, Location{path, 0, 0});
  std::vector<Sequence> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    out.push_back(Sequence{parse_steps(line, Location{path, number, 1}),
                           static_cast<std::size_t>(number)});
  }
  return out;
}

}  // namespace

void add_check_command(CLI::App& app) {
  struct Options {
    std::string source;
    std::string steps;
    std::string file;
    std::string mode = "imitate";
    std::string format;
    std::string order_support;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a sequence of steps (complete or in progress) against what was learned");
  add_source_option(*cmd, opt->source);
  cmd->add_option("STEPS", opt->steps, "The steps done so far, e.g. \"F(2) Sa(1) E(2)\"");
  cmd->add_option("--file", opt->file, "Check every sequence in this file, one per line");
  cmd->add_option(
         "--mode", opt->mode,
         "imitate: against the demonstrated histories (Section 3.4); generalize: "
         "against the learned constraints (precedence, strict sequences, fixed "
         "positions, counts, amounts)")
      ->check(CLI::IsMember({"imitate", "generalize"}))
      ->capture_default_str();
  add_format_option(*cmd, opt->format, {"text", "json"});
  add_order_support_option(*cmd, opt->order_support);
  cmd->callback([opt] {
    if (opt->steps.empty() == opt->file.empty()) {
      throw Error("check: give either STEPS or --file FILE (one of them)");
    }
    auto model = load(opt->source);
    Constraints c = Constraints::learn(*model, constraint_options(opt->order_support));
    std::vector<Sequence> sequences;
    if (opt->file.empty()) {
      sequences.push_back(Sequence{parse_steps(opt->steps, Location{"STEPS", 1, 1}), 0});
    } else {
      sequences = read_sequences(opt->file);
    }
    nlohmann::json all = nlohmann::json::array();
    std::string text;
    for (const auto& s : sequences) {
      CheckReport report = opt->mode == "generalize"
                               ? check_generalize(*model, c, s.steps)
                               : check_imitate(model, s.steps);
      nlohmann::json j = check_json(report);
      if (s.line > 0) {
        j["line"] = s.line;
        text += "line " + std::to_string(s.line) + ": ";
      }
      text += check_text(report);
      all.push_back(std::move(j));
    }
    if (opt->format == "json") {
      emit((opt->file.empty() ? all[0] : all).dump(2) + "\n");
    } else {
      emit(text);
    }
  });
}

}  // namespace precon::cli
