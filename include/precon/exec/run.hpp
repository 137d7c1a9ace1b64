// A whole execution with helper events scripted in advance ("7: E(1)"): a
// thin loop over Session.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/session.hpp"

namespace precon {

// Once `after` primitive steps have been executed in total (robot and
// helper), the helper performs `step` (with its arguments: the objects it
// used), after telling `state` (what it sees changed: each object's
// attributes replace the ones the world had, Session::observe).
struct HelperEvent {
  std::size_t after = 0;
  Step step;
  std::vector<ObjectState> state{};  // none told when empty
};

// Parses "K: STEP" or "K: [STATE] STEP" (the state notation, docs/formats.md,
// as `check` reads it: "3: [box.open=true] Put(1, toy=duck, place=box)");
// throws Error naming what is wrong.
[[nodiscard]] HelperEvent parse_helper_event(std::string_view text,
                                             const Location& where = {});
[[nodiscard]] std::string format_helper_event(const HelperEvent& event);

// Runs a session to its end: the robot does next() until nothing is left,
// the helper acts at its positions. Events never reached are warned about.
[[nodiscard]] SessionState execute(std::shared_ptr<const Model> model,
                                   std::shared_ptr<const Policy> policy,
                                   std::uint64_t seed,
                                   std::vector<HelperEvent> helpers = {});
// The same from `session` as it stands (made with what was learned of
// parameters and told its world: a run in a scene): a helper's state is
// observed over the session's world before its step.
[[nodiscard]] SessionState execute(Session session, std::vector<HelperEvent> helpers = {});

// The steps of an execution in step notation (without their arguments);
// helper steps in [brackets] when `mark_helper`.
[[nodiscard]] std::string format_execution(const std::vector<ExecutedStep>& steps,
                                           bool mark_helper);
// Only the robot's steps, or the whole sequence, as step notation.
[[nodiscard]] std::string format_execution_by(const std::vector<ExecutedStep>& steps,
                                              Actor actor);

}  // namespace precon
