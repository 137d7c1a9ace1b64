// Learns a task, performs it, and reads back its model file, through the
// umbrella header: what the README's "From C++" promises.
#include <iostream>
#include <memory>
#include <precon/precon.hpp>
#include <string>

int main() {
  try {
    auto task =
        precon::parse_task_text("F(2) Sa(1) St(1)\nF(2) St(1) Sa(1)\n", "tea.txt");
    auto model = std::make_shared<const precon::Model>(precon::Model::learn(task));
    precon::Session session(model, precon::make_policy(precon::Mode::imitate, model), 0);
    std::string steps;
    while (auto next = session.next()) {
      steps += (steps.empty() ? "" : " ") +
               precon::format_step(next->step.behavior, next->step.amount);
      session.record(next->step, precon::Actor::robot);
    }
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
