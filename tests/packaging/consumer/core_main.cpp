// The core library alone: learn demonstrations given in step notation, plan
// over the constraints, execute, check what was done. Only public core
// headers (installed_test.sh checks that this file includes nothing else),
// so nlohmann/json is never compiled, and only libprecon_core.a is linked:
// no expat, zlib, yaml-cpp, nlohmann or cpp-httplib (the packaging tests
// check both).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"

int main() {
  try {
    auto logged = precon::parse_logged_text("a b c\nb a c\n", "core.txt");
    auto model =
        std::make_shared<const precon::Model>(precon::Model::learn(std::move(logged)));
    precon::LearnedTask learned(model);
    precon::Session session(model, learned.policy(precon::Mode::generalize), 1);
    std::vector<precon::Step> done;
    while (auto next = session.next()) {
      session.record(next->step, precon::Actor::robot);
      done.push_back(next->step);
    }
    precon::CheckReport report = learned.checker(precon::Mode::generalize).check(done);
    std::cout << "core: " << done.size() << " steps ["
              << precon::to_string(session.outcome()) << "], "
              << (report.complete ? "complete" : "incomplete") << " when checked\n";
    return session.outcome() == precon::Outcome::done && report.complete ? 0 : 1;
  } catch (const precon::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
