// Learns a task, performs it, checks it, explains what was learned and reads
// back its model file, through the umbrella header: what the README's "From
// C++" promises, with the public API alone (installed_test.sh checks that
// this file includes no other precon header).
#include <iostream>
#include <memory>
#include <precon/precon.hpp>
#include <string>
#include <vector>

int main() {
  try {
    auto task =
        precon::parse_task_text("F(2) Sa(1) St(1)\nF(2) St(1) Sa(1)\n", "tea.txt");
    auto model = std::make_shared<const precon::Model>(precon::Model::learn(task));
    precon::LearnedTask learned(model);
    precon::Session session(model, learned.policy(precon::Mode::imitate), 0);
    std::vector<precon::Step> done;
    std::string steps;
    while (auto next = session.next()) {
      steps += (steps.empty() ? "" : " ") +
               precon::format_step(next->step.behavior, next->step.amount);
      session.record(next->step, precon::Actor::robot);
      done.push_back(next->step);
    }
    // The same through make_policy and execute (run.hpp), as one call.
    precon::SessionState whole =
        precon::execute(model, precon::make_policy(precon::Mode::imitate, model), 0);
    if (precon::format_execution(whole.steps, false) != steps) return 1;
    if (!learned.checker(precon::Mode::generalize).check(done).complete) return 1;
    if (precon::explain_text(*model, *learned.constraints()).empty()) return 1;
    precon::Model reloaded = precon::load_model(precon::save_model(*model), "tea.json");
    // An event log (XES, through expat): its dependencies link too.
    precon::LoggedTask logged = precon::parse_event_log(
        "<log><trace><event><string key=\"concept:name\" value=\"Add tea\"/></event>"
        "</trace></log>",
        "tea.xes", precon::InputFormat::xes, precon::LogReadOptions{});
    if (logged.log.demonstration_count() != 1) return 1;
    std::cout << "precon " << precon::kVersion << ": " << steps << " ["
              << precon::to_string(session.outcome()) << "], model file with "
              << reloaded.demonstration_count() << " demonstrations\n";
    return session.outcome() == precon::Outcome::done ? 0 : 1;
  } catch (const precon::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
