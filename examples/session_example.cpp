// Driving a learned task from C++: the robot asks what to do, does it, and
// reports what a helper did meanwhile. Built as build/examples/session_example.
#include <iostream>

#include "precon/precon.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: session_example TASK.yaml\n";
    return 2;
  }
  try {
    auto model = precon::load_source(argv[1]);
    precon::Session session(model, precon::make_policy(precon::Mode::imitate, model),
                            /*seed=*/0);
    bool helped = false;
    while (auto proposal = session.next()) {
      // Halfway, a person does part of the robot's next step.
      if (!helped && session.state().steps.size() == 2) {
        helped = true;
        precon::Step part = proposal->step;
        session.record(part, precon::Actor::helper);
        std::cout << "helper did  " << precon::format_step(part.behavior, part.amount)
                  << "\n";
        continue;
      }
      std::cout << "robot does  "
                << precon::format_step(proposal->step.behavior, proposal->step.amount)
                << "\n";
      session.record(proposal->step, precon::Actor::robot);
    }
    std::cout << "outcome: " << precon::to_string(session.outcome()) << "\n";
    return session.outcome() == precon::Outcome::done ? 0 : 1;
  } catch (const precon::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
