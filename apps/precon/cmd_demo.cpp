// precon demo: every thesis scenario, shown like Chapter 4, and checked
// against what the thesis printed.
#include <algorithm>
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/demo_reports.hpp"
#include "apps/precon/embedded_examples.hpp"
#include "precon/exec/policy.hpp"
#include "precon/exec/session.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "present/describe.hpp"
#include "tools/thesis.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// Step notation written as the thesis does ("F (2)"), normalized to "F(2)".
std::string canonical(const std::string& steps) {
  return format_steps(parse_steps(steps));
}

struct Tally {
  std::size_t scenarios = 0;
  std::size_t checks = 0;
  std::vector<std::string> mismatches;
};

std::string check_line(Tally& tally, const std::string& id, const std::string& what,
                       bool ok, const std::string& detail) {
  ++tally.checks;
  if (!ok) tally.mismatches.push_back(id + ": " + what);
  return std::string(ok ? "  ✓ " : "  ✗ ") + detail + "\n";
}

std::string show_scenario(const EmbeddedFile& file, std::uint64_t seed, Tally& tally) {
  std::string path = "examples/thesis/" + std::string(file.name);
  Task task = parse_task_yaml(file.content, path);
  ThesisScenario thesis = parse_thesis_scenario(file.content, path);
  std::string name = task.name;
  auto model = std::make_shared<const Model>(Model::learn(std::move(task)));
  auto policy = std::make_shared<const ImitatePolicy>(model);
  ++tally.scenarios;

  std::string out =
      "━━ " + thesis.id + " · " + name + " · Section " + thesis.section + "\n";
  if (!thesis.shows.empty()) out += "   " + thesis.shows + "\n";
  out += "demonstrations:\n";
  const auto& demos = model->build_task().demonstrations;
  for (std::size_t d = 0; d < demos.size(); ++d) {
    out += "  " + std::to_string(d + 1) + ". " + format_steps(demos[d].steps) + "\n";
  }
  out += "learned:\n" + learned_text(*model, "  ");

  SessionState run = execute(model, policy, seed);
  std::string sequence = format_execution(run.steps, false);
  out += "execution (seed " + std::to_string(seed) + "):\n  " + sequence + "   [" +
         std::string(to_string(run.outcome)) + "]\n";
  std::vector<std::string> valid;
  for (const auto& v : thesis.valid_outputs) valid.push_back(canonical(v));
  std::string printed = thesis.output.empty() ? "" : canonical(thesis.output);
  if (!printed.empty() && std::find(valid.begin(), valid.end(), printed) == valid.end()) {
    valid.push_back(printed);
  }
  if (!valid.empty()) {
    bool allowed = std::find(valid.begin(), valid.end(), sequence) != valid.end();
    std::string detail;
    if (sequence == printed) {
      detail = "the thesis printed the same sequence";
    } else {
      detail = valid.size() == 1
                   ? std::string("the only sequence the algorithm can produce")
                   : "one of the " + std::to_string(valid.size()) +
                         " sequences the algorithm can produce (ties are broken "
                         "at random)";
      if (!printed.empty()) detail += "; the thesis printed " + printed;
    }
    out += check_line(tally, thesis.id,
                      "execution " + sequence + " is not one the thesis allows",
                      allowed && run.outcome == Outcome::done, detail);
  }
  for (const auto& w : run.warnings) out += "  warning: " + w + "\n";

  if (!thesis.helper.empty()) {
    std::vector<HelperEvent> events;
    for (const auto& h : thesis.helper) events.push_back(parse_helper_event(h));
    std::string listed = join(thesis.helper, ", ");
    SessionState helped = execute(model, policy, seed, events);
    out += "with the helper (" + listed + "; [X] = the helper's step):\n  " +
           format_execution(helped.steps, true) + "   [" +
           std::string(to_string(helped.outcome)) + "]\n";
    if (!thesis.helper_output.empty()) {
      std::string expected = canonical(thesis.helper_output);
      bool same = format_execution(helped.steps, false) == expected;
      out += check_line(tally, thesis.id, "helper run differs from the thesis", same,
                        same ? "identical to the thesis's run with the helper"
                             : "the thesis printed " + expected);
    }
    if (!thesis.helper_robot_steps.empty()) {
      std::string expected = canonical(thesis.helper_robot_steps);
      std::string robot = format_execution_by(helped.steps, Actor::robot);
      out += check_line(
          tally, thesis.id, "robot's steps with the helper differ from the thesis",
          robot == expected,
          robot == expected ? "the robot's own steps are the thesis's: " + robot
                            : "the thesis's robot did " + expected);
    }
    for (const auto& w : helped.warnings) out += "  warning: " + w + "\n";
  }
  return out + "\n";
}

struct DemoOptions {
  std::uint64_t seed = 0;
  std::string reports;  // a directory, or empty
};

void run_demo(const DemoOptions& opt) {
  Tally tally;
  std::string out =
      "precon demo: the experiments of \"Learning to Generalize from Demonstrations\"\n"
      "(Browne & Nicolescu, 2012), learned and executed again.\n\n";
  for (const auto& file : embedded_examples())
    out += show_scenario(file, opt.seed, tally);
  out += "━━ " + std::to_string(tally.scenarios) + " scenarios, " +
         std::to_string(tally.checks) + " comparisons with the thesis: " +
         std::to_string(tally.checks - tally.mismatches.size()) + " agree\n";
  for (const auto& m : tally.mismatches) out += "  differs: " + m + "\n";
  if (!opt.reports.empty()) out += write_demo_reports(opt.reports, opt.seed);
  emit(out);
  if (!tally.mismatches.empty()) {
    throw Failure("the demo differs from the thesis", kExitInternal);
  }
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto opt = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Run every thesis scenario (Chapter 4) and compare with what the thesis printed");
  add_seed_option(*cmd, opt->seed);
  cmd->add_option("--reports", opt->reports,
                  "Also write each scenario's HTML report (precon report) into DIR");
  cmd->callback([opt] { run_demo(*opt); });
}

}  // namespace precon::cli
