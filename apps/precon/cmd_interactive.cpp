// precon interactive TASK|MODEL: the serve loop for a person at a terminal.
// precon proposes the next step; the person says the robot did it, or types
// what the helper did, asks for the state, or quits.
#include <unistd.h>

#include <cctype>
#include <iostream>
#include <string>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "precon/exec/policy_factory.hpp"
#include "precon/exec/session.hpp"
#include "precon/io/describe.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/unit_log.hpp"
#include "precon/util/error.hpp"

namespace precon::cli {
namespace {

constexpr const char* kHelp =
    "  Enter or y      the robot did the proposed step\n"
    "  E(1)            what the helper did (several steps: E(1) F(2))\n"
    "  robot F(1)      the robot did something else than proposed\n"
    "  state           what is done, what is in progress, warnings\n"
    "  help            this list\n"
    "  quit            stop here (so does the end of input)\n";

std::string trim(const std::string& text) {
  auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// "F(2)  (Add Flour, 2 cup)"
std::string describe_step(const Model& model, const Step& step) {
  std::string out = format_step(step.behavior, step.amount);
  const BehaviorSpec* spec = model.catalogue().find(step.behavior);
  if (spec == nullptr || spec->name.empty()) return out;
  out += "  (" + spec->name + ", " + step.amount.to_string();
  if (!spec->unit.empty()) out += " " + spec->unit;
  return out + ")";
}

std::string state_text(const Model& model, const SessionState& state) {
  std::string out = "  done: " + model.describe(state.history) + "\n";
  if (state.in_progress) {
    const UnitProgress& p = *state.in_progress;
    out += "  in progress: " + model.unit(p.unit).id + ", " +
           model.unit(p.unit).members[p.member] + " " + p.done[p.member].to_string() +
           " of " + p.targets[p.member].to_string() + " (" +
           state.remaining().to_string() + " remaining)\n";
  } else {
    out += "  in progress: nothing\n";
  }
  std::string steps = format_execution(state.steps, true);
  out += "  steps: " + (steps.empty() ? std::string("(none yet)") : steps) + "\n";
  out += "  outcome so far: " + std::string(to_string(state.outcome)) + "\n";
  for (const auto& w : state.warnings) out += "  warning: " + w + "\n";
  return out;
}

class Conversation {
 public:
  Conversation(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
               std::uint64_t seed, std::istream& in, std::ostream& out)
      : model_(model), session_(model, std::move(policy), seed), in_(in), out_(out) {}

  void run() {
    const Task& task = model_->task();
    out_ << "precon interactive: " << (task.name.empty() ? task.source : task.name)
         << "\nlearned " << model_->units().size() << " units from "
         << model_->demonstration_count() << " demonstrations. Commands:\n"
         << kHelp;
    while (auto proposal = session_.next()) {
      out_ << "\n[" << session_.state().steps.size() + 1
           << "] next: " << describe_step(*model_, proposal->step) << "\n> "
           << std::flush;
      std::string line;
      if (!std::getline(in_, line)) {
        out_ << "\n(end of input)\n";
        break;
      }
      // Piped input is not echoed by a terminal: echo it, so that the
      // transcript reads like the conversation it was.
      if (!echoes_) out_ << line << "\n";
      if (!answer(trim(line), *proposal)) break;
    }
    out_ << "\n" << execution_text(session_.state()) << std::flush;
  }

 private:
  // False when the person quits.
  bool answer(const std::string& line, const Proposal& proposal) {
    std::string command = lower(line);
    if (command.empty() || command == "y" || command == "yes") {
      record({proposal.step}, Actor::robot);
    } else if (command == "quit" || command == "q" || command == "exit") {
      return false;
    } else if (command == "state" || command == "s") {
      out_ << state_text(*model_, session_.state());
    } else if (command == "help" || command == "h" || command == "?") {
      out_ << kHelp;
    } else if (command == "n" || command == "no") {
      out_ << "type what the helper did instead, such as "
           << format_step(proposal.step.behavior, proposal.step.amount) << ", or quit\n";
    } else {
      record_text(line);
    }
    return true;
  }

  void record_text(const std::string& line) {
    Actor actor = Actor::helper;
    std::string steps_text = line;
    for (Actor a : {Actor::robot, Actor::helper}) {
      std::string word(to_string(a));
      if (lower(line.substr(0, word.size() + 1)) == word + " ") {
        actor = a;
        steps_text = line.substr(word.size() + 1);
      }
    }
    std::vector<Step> steps;
    try {
      steps = parse_steps(steps_text, Location{"", 0, 1});
    } catch (const Error& e) {
      out_ << "not understood: " << e.message() << ". Type help for the commands.\n";
      return;
    }
    if (steps.empty()) {
      out_ << "not understood. Type help for the commands.\n";
      return;
    }
    record(steps, actor);
  }

  // Records every step of the line, or none of them if one is rejected.
  void record(const std::vector<Step>& steps, Actor actor) {
    Session saved = session_;
    std::size_t warnings_before = session_.state().warnings.size();
    try {
      for (const auto& step : steps) {
        session_.record(step, actor);
        out_ << to_string(actor) << " did " << format_step(step.behavior, step.amount)
             << "\n";
      }
    } catch (const Error& e) {
      session_ = std::move(saved);
      out_ << "not recorded: " << e.what() << "\n";
      return;
    }
    const SessionState& state = session_.state();
    for (std::size_t i = warnings_before; i < state.warnings.size(); ++i)
      out_ << "warning: " << state.warnings[i] << "\n";
    if (state.divergence) out_ << "diverged: " << state.divergence->message << "\n";
  }

  std::shared_ptr<const Model> model_;
  Session session_;
  bool echoes_ = ::isatty(STDIN_FILENO) != 0;
  std::istream& in_;
  std::ostream& out_;
};

struct InteractiveOptions {
  std::string source;
  std::uint64_t seed = 0;
  std::string mode;
  std::string order_support;
  std::string confidence;
};

void run_interactive(const InteractiveOptions& opt) {
  ConstraintOptions constraints = constraint_options(opt.order_support, opt.confidence);
  auto model = load(opt.source);
  std::shared_ptr<const Policy> policy =
      make_policy(mode_of(opt.mode), model, constraints);
  Conversation(model, policy, opt.seed, std::cin, std::cout).run();
}

}  // namespace

void add_interactive_command(CLI::App& app) {
  auto opt = std::make_shared<InteractiveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "interactive", "Perform the task together with a person at the terminal");
  add_source_option(*cmd, opt->source);
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode);
  add_order_support_option(*cmd, opt->order_support);
  add_confidence_option(*cmd, opt->confidence);
  cmd->callback([opt] { run_interactive(*opt); });
}

}  // namespace precon::cli
