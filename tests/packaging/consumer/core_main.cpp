// The core library alone: learn demonstrations given in step notation, plan
// over the constraints, execute. Only core headers, so nlohmann/json is
// never compiled, and only libprecon_core.a is linked: no expat, zlib,
// yaml-cpp, nlohmann or cpp-httplib (the packaging tests check both).
#include <iostream>
#include <memory>
#include <string>

#include "precon/exec/policy_factory.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

int main() {
  try {
    auto logged = precon::parse_logged_text("a b c\nb a c\n", "core.txt");
    auto model =
        std::make_shared<const precon::Model>(precon::Model::learn(std::move(logged)));
    precon::Session session(model, precon::make_policy(precon::Mode::generalize, model),
                            1);
    std::size_t steps = 0;
    while (auto next = session.next()) {
      session.record(next->step, precon::Actor::robot);
      ++steps;
    }
    std::cout << "core: " << steps << " steps [" << precon::to_string(session.outcome())
              << "]\n";
    return session.outcome() == precon::Outcome::done ? 0 : 1;
  } catch (const precon::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
