// The `check` op of `precon serve` (docs/protocol.md): mistake detection
// online — is the sequence so far consistent with what was learned?
#include <utility>

#include "precon/exec/check.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "present/check_output.hpp"
#include "serve/serve_ops.hpp"

namespace precon::detail {

using nlohmann::json;

// {"op": "check"[, "steps": "F(2) Sa(1)"][, "mode": "imitate"|"generalize"]}:
// without "steps", the steps executed in this session so far; without
// "mode", the session's own.
json op_check(ServeSession& serve, const json& request) {
  std::vector<Step> steps;
  json notes = json::array();
  if (request.contains("steps")) {
    try {
      steps = parse_steps(request_string(request, "steps"));
    } catch (const ProtocolError&) {
      throw;
    } catch (const Error& e) {
      throw ProtocolError("\"steps\": " + e.message());
    }
    for (const Step& step : steps) {
      if (auto note = validate_request_step(serve.model(), step, "steps"))
        notes.push_back(*note);
    }
  } else {
    for (const auto& s : std::as_const(serve).session().state().steps) {
      steps.push_back(Step{s.behavior, s.amount, {}});
    }
  }
  Mode mode = serve.mode();
  if (request.contains("mode")) mode = request_mode(request, "mode");
  json reply = {{"check", check_json(serve.checker(mode).check(steps))}};
  if (!notes.empty()) reply["notes"] = std::move(notes);
  return reply;
}

}  // namespace precon::detail
