// The ops of the serve protocol that live in their own files, for
// default_ops() in protocol.cpp (docs/protocol.md). Private to the serve layer.
#pragma once

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>

#include "precon/task/told.hpp"

#include "serve/protocol.hpp"

namespace precon::detail {

// {"op": "check"[, "steps": "F(2) Sa(1)"][, "mode": "imitate"|"generalize"]}
// (serve_check.cpp).
[[nodiscard]] nlohmann::json op_check(ServeSession& serve, const nlohmann::json& request);

// {"op": "undo"}: the last recorded step taken back, by replaying the others;
// after a divergence, back to before the step that diverged (serve_undo.cpp).
[[nodiscard]] nlohmann::json op_undo(ServeSession& serve, const nlohmann::json& request);

// {"op": "observe", "world": SCENE} or {"op": "observe", "state": STATE}: the
// session's world, replaced by a scene or changed by a state sensed
// (serve_world.cpp; docs/protocol.md, "Parameters and the world").
[[nodiscard]] nlohmann::json op_observe(ServeSession& serve, const nlohmann::json& request);

// {"op": "observe", "world": SCENE} or {"op": "observe", "state": STATE}: the
// session's world, replaced by a scene or changed by a state sensed
// (serve_world.cpp; docs/protocol.md, "Parameters and the world"). Only a
// task with parameters or objects has the op.
[[nodiscard]] nlohmann::json op_observe(ServeSession& serve, const nlohmann::json& request);

// The `state` reply (and undo's): session_state_json with the seed, the
// mode and, for a task with parameters or objects, "world" (protocol.cpp).
[[nodiscard]] nlohmann::json state_reply(const ServeSession& serve);

// ProtocolError when `session` has diverged: it takes no more steps (record,
// or a frame that recognizes one) until undo or reset (protocol.cpp).
void refuse_after_divergence(const Session& session);

}  // namespace precon::detail

// Asking the teacher (issue 31; serve_ask.cpp).
namespace precon::detail {

// {"op": "questions"[, "max": N]}: {"questions": [question_json...], "count"}.
[[nodiscard]] nlohmann::json op_questions(ServeSession& serve,
                                          const nlohmann::json& request);
// {"op": "answer", "kind": "preconditions", "behavior": "P", "needs": [..]} or
// {"op": "answer", "kind": "required", "behavior": "P", "required": true}:
// the session continues under the model with that fact told.
[[nodiscard]] nlohmann::json op_answer(ServeSession& serve, const nlohmann::json& request);
// {"op": "told"}: {"told": told_json(...)} (formats/json/json.hpp).
[[nodiscard]] nlohmann::json op_told(ServeSession& serve, const nlohmann::json& request);

// The one fact an answer request tells; ProtocolError for a malformed one.
[[nodiscard]] ToldFacts answer_fact(const nlohmann::json& request);
// `task` with `fact` told besides what it was told: a new LearnedTask over
// the new model. ProtocolError (nothing changed) when the fact names a
// behavior the catalogue does not have, contradicts an earlier answer or
// closes a cycle of preconditions.
[[nodiscard]] std::shared_ptr<LearnedTask> answered_task(const LearnedTask& task,
                                                         const ToldFacts& fact);
// The "max" of a questions request (0: all).
[[nodiscard]] std::size_t request_max(const nlohmann::json& request);
// {"questions": [...], "count"} of `task` under `options`.
[[nodiscard]] nlohmann::json questions_reply(LearnedTask& task,
                                             const ConstraintOptions& options,
                                             std::size_t max);

}  // namespace precon::detail
