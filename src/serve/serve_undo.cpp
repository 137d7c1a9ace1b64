// The `undo` op of `precon serve` (docs/protocol.md): takes back the last
// recorded step, as `precon interactive`'s undo does, by replaying the others.
#include <algorithm>
#include <utility>

#include "precon/exec/mode.hpp"
#include "precon/exec/session.hpp"
#include "serve/serve_ops.hpp"

namespace precon::detail {

using nlohmann::json;

// {"op": "undo"}: the reply is the `state` reply of the session without its
// last step -- or, once diverged, without the step that diverged and any after
// it (an answer's replay can leave steps after it). With no step recorded it
// is rejected, and nothing changes.
json op_undo(ServeSession& serve, const json& /*request*/) {
  const Session& current = std::as_const(serve).session();
  std::size_t count = current.state().steps.size();
  if (count == 0) throw ProtocolError("nothing to undo: no step has been recorded");
  const auto& divergence = current.state().divergence;
  std::size_t kept = divergence ? std::min(divergence->step, count - 1) : count - 1;
  // The replay is built before the session is replaced: nothing can fail
  // after the change, and a rollback gets the session before it back whole.
  serve.replace_session(current.replayed(kept));
  return state_reply(std::as_const(serve));
}

}  // namespace precon::detail
