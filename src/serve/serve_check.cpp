// The `check` op of `precon serve` (docs/protocol.md): mistake detection
// online — is the sequence so far consistent with what was learned?
#include <utility>

#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "serve/serve_ops.hpp"

namespace precon::detail {

using nlohmann::json;

namespace {

// A world as the state recorded before step `step`: every object present,
// with all its attributes.
StepState scene_of(const WorldState& world, std::size_t step) {
  StepState state;
  state.step = step;
  for (const auto& [object, attributes] : world)
    state.objects.push_back(ObjectState{object, attributes, {}});
  return state;
}

// The session's steps' states: the world it started in (the last observed
// before its first step, else the task's objects), and each world observed
// later before the step it came before (the last of them, when several
// came before one step). A later world is applied over the one before, as
// a demonstration's states are: an object it no longer has stays present.
std::vector<StepState> observed_states(const Task& header, const SessionState& state) {
  std::vector<StepState> states{scene_of(initial_state(header.objects, {}), 0)};
  for (const Observation& o : state.observations) {
    if (states.back().step == o.step) states.pop_back();
    states.push_back(scene_of(o.world, o.step));
  }
  return states;
}

}  // namespace

// {"op": "check"[, "steps": "F(2) Sa(1)"][, "mode": "imitate"|"generalize"]}:
// without "steps", the steps executed in this session so far; without
// "mode", the session's own.
json op_check(ServeSession& serve, const json& request) {
  const bool parameters = serve.model().has_parameters();
  const Session& session = std::as_const(serve).session();
  std::vector<Step> steps;
  std::vector<StepState> states;
  json notes = json::array();
  if (request.contains("steps")) {
    try {
      // With parameters, the steps' states too, in brackets ("[t1 box]
      // Put(toy=t1)"), as `precon check` reads them.
      const std::string text = request_string(request, "steps");
      if (parameters) {
        Demonstration done = parse_demonstration(text);
        steps = std::move(done.steps);
        states = std::move(done.states);
      } else {
        steps = parse_steps(text);
      }
    } catch (const ProtocolError&) {
      throw;
    } catch (const Error& e) {
      throw ProtocolError("\"steps\": " + e.message());
    }
    for (const Step& step : steps) {
      if (auto note = validate_request_step(serve.model(), step, "steps"))
        notes.push_back(*note);
    }
    // Without a scene of their own, the steps are done in the session's world.
    if (parameters && (states.empty() || states.front().step != 0))
      states.insert(states.begin(), scene_of(session.world(), 0));
  } else {
    for (const auto& s : session.state().steps) steps.push_back(given_step(s));
    if (parameters) states = observed_states(serve.model().header(), session.state());
  }
  Mode mode = serve.mode();
  if (request.contains("mode")) mode = request_mode(request, "mode");
  CheckReport report = serve.checker(mode).check(steps);
  if (parameters) {
    add_argument_problems(report, check_arguments(*serve.task()->parameters(),
                                                  serve.model().header(), steps, states));
  }
  json reply = {{"check", check_json(report)}};
  if (!notes.empty()) reply["notes"] = std::move(notes);
  return reply;
}

}  // namespace precon::detail
