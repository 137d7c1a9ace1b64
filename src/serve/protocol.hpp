// The JSON-lines protocol of `precon serve` (docs/protocol.md): one request
// object per line in, one reply object per line out, over one Session. Kept
// apart from the program so that it can be tested in-process and embedded.
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/mode.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"

namespace precon {

// A request the protocol rejects: the reply is {"ok": false, "error": what()}.
class ProtocolError : public InputError {
 public:
  using InputError::InputError;
};

class ServeSession;
class Checker;
class LearnedTask;

// The longest request line `serve` reads: 1 MiB.
inline constexpr std::size_t kMaxRequestBytes = std::size_t{1} << 20;

// An op reads the request and returns the reply's fields; "ok": true (and the
// request's "id", if any) are added by the dispatcher. A handler throws
// ProtocolError (or any precon::Error) for a bad request; the dispatcher then
// restores the session as it was, so a handler need not validate first.
using OpHandler =
    std::function<nlohmann::json(ServeSession& serve, const nlohmann::json& request)>;

// The ops every ServeSession starts with: next, record, state, reset, check, undo,
// questions, answer, told, ops (and `frame`, added by enable_frames when the task has a
// scene).
//
// Adding an op takes two steps: write a function
//   nlohmann::json op_check(ServeSession& serve, const nlohmann::json& request)
// that reads its fields with the request_* helpers below and returns the
// reply's fields (in src/serve/protocol.cpp, or in a file of its own declared in
// src/serve/serve_ops.hpp), and add one line {"check", op_check} to
// default_ops(). Document it in docs/protocol.md. Code embedding a
// ServeSession can also call add_op() at run time.
[[nodiscard]] const std::map<std::string, OpHandler>& default_ops();

class ServeSession {
 public:
  // One session over a task of its own.
  ServeSession(std::shared_ptr<const Model> model, Mode mode, std::uint64_t seed);
  // Over `task`, which other sessions may share (web's): its policy and the
  // `check` op's checkers come from it, under the constraint options
  // (--order-support, --confidence), so that nothing is learned again.
  ServeSession(std::shared_ptr<LearnedTask> task, Mode mode, std::uint64_t seed,
               const ConstraintOptions& options);
  ServeSession(ServeSession&&) noexcept;
  ServeSession& operator=(ServeSession&&) noexcept;
  ~ServeSession();

  // One request line in, one reply line out (compact JSON, no newline).
  // Never throws for any input line.
  [[nodiscard]] std::string handle_line(std::string_view line);
  // The same for a parsed request.
  [[nodiscard]] nlohmann::json handle(const nlohmann::json& request);
  // The same, with `keep` called once the op has succeeded, before its change
  // is kept (the web server logs it there). When `keep` throws, the session
  // is rolled back as for a rejected request, at the same cost, and the
  // exception propagates.
  [[nodiscard]] nlohmann::json handle(const nlohmann::json& request,
                                      const std::function<void()>& keep);

  // Adds an op, or replaces the one of that name.
  void add_op(std::string name, OpHandler handler);
  [[nodiscard]] std::vector<std::string> op_names() const;

  // A fresh session with the given seed, same model and policy.
  void reset(std::uint64_t seed);
  // Replaces the session (undo's replay); during a request, the one before
  // is kept (moved, not copied) for the rollback.
  void replace_session(Session session);

  // Continues under `task` (the model with something told, the `answer`
  // op): the session keeps its seed, mode and steps, which are replayed
  // under the new model and policy, as if they had been recorded there; the
  // checkers are made again. Throws (and changes nothing) when the policy
  // cannot be made; after it, nothing of the request may fail, since the
  // rollback of a rejected request restores the session, not the task.
  void change_task(std::shared_ptr<LearnedTask> task);

  // The session, to change it with record() (or replace it with reset()).
  // During a request, the first such call keeps a checkpoint of the session
  // (Session::Checkpoint: what record() may change, not the steps so far),
  // which the dispatcher restores if the request is rejected: the cost of a
  // rollback does not grow with the session. An op that only reads asks
  // through a const ServeSession (std::as_const) and costs nothing.
  [[nodiscard]] Session& session();
  [[nodiscard]] const Session& session() const { return session_; }
  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] const std::shared_ptr<const Model>& shared_model() const {
    return model_;
  }
  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] const std::shared_ptr<LearnedTask>& task() const { return task_; }
  [[nodiscard]] const ConstraintOptions& constraint_options() const { return options_; }
  // The checker of the `check` op in `mode`, built on the first check and
  // kept: learning the constraint model again for every request would cost
  // far more than the check.
  [[nodiscard]] Checker& checker(Mode mode);

 private:
  std::shared_ptr<LearnedTask> task_;
  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Policy> policy_;
  Mode mode_;
  // Keeps the session as it was before the request changes it.
  void keep_for_rollback();

  Session session_;
  std::map<std::string, OpHandler> ops_;
  bool in_request_ = false;
  // The rollback of the request in progress: the session before reset()
  // replaced it (moved, not copied), and a checkpoint of the one record()
  // changed first.
  std::optional<Session> replaced_;
  std::optional<Session::Checkpoint> checkpoint_;
  void roll_back();
  void forget_rollback();
  ConstraintOptions options_;
  std::unique_ptr<Checker> checkers_[2];  // by Mode, made on the first check
};

// Reading a request's fields; each throws ProtocolError naming the field and
// what was expected.
[[nodiscard]] const nlohmann::json& request_field(const nlohmann::json& request,
                                                  const std::string& key);
[[nodiscard]] std::string request_string(const nlohmann::json& request,
                                         const std::string& key);
// A step as "E(1)" or "Clean(1, toy=blue_toy)", or as {"behavior": "E",
// "amount": 1} with, optionally, "arguments": {"toy": "blue_toy"} (what
// `next` replies).
[[nodiscard]] Step request_step(const nlohmann::json& request, const std::string& key);
// The "arguments" of a step object (`key` the request's field, for messages):
// {"toy": "blue_toy", "distance": 10}, a value an object's name or a number
// (a JSON number, or a string such as "1/2"); ProtocolError otherwise.
[[nodiscard]] std::vector<Argument> request_arguments(const nlohmann::json& step,
                                                      const std::string& key);
// {"toy": "blue_toy", "distance": 10}: a number as amount_json writes it.
[[nodiscard]] nlohmann::json arguments_json(const std::vector<Argument>& arguments);
// The objects a request's field `key` names, with their attributes, as a
// state (its `step` 0): in the state notation, "[blue_toy box.open=true]"
// (the brackets optional), or as an object {"blue_toy": {"color": "blue"},
// "box": null} (an attribute's value a string, a number, true or false).
// ProtocolError naming the field for a bad name or value, or an object the
// task does not declare (when it declares objects).
[[nodiscard]] StepState request_state(const nlohmann::json& request, const std::string& key,
                                      const Task& header);
// {"blue_toy": {"color": "blue", "kind": "toy"}, "box": {}}: every object
// present with its attributes, as the `observe` and `state` replies give it.
[[nodiscard]] nlohmann::json world_json(const WorldState& world);
// validate_step for a step of a request's field `key`: a step the task's
// catalogue does not allow is a ProtocolError naming the field; without a
// catalogue, what it notes is returned.
[[nodiscard]] std::optional<std::string> validate_request_step(const Model& model,
                                                               const Step& step,
                                                               const std::string& key);
[[nodiscard]] Actor request_actor(const nlohmann::json& request, const std::string& key);
// A non-negative integer that fits 64 bits.
[[nodiscard]] std::uint64_t request_seed(const nlohmann::json& request,
                                         const std::string& key);
// "imitate" or "generalize".
[[nodiscard]] Mode request_mode(const nlohmann::json& request, const std::string& key);

// Reads one request line of at most `limit` bytes. A longer line is skipped
// to its end without being held in memory, and `too_long` is returned.
enum class LineRead { line, too_long, end };
[[nodiscard]] LineRead read_request_line(std::istream& in, std::string& line,
                                         std::size_t limit = kMaxRequestBytes);

// {"behavior": "F", "name": "Add Flour", "amount": 2}: `name` the catalogue's
// name of the behavior, or its ID when it has none (as exported logs name it).
[[nodiscard]] nlohmann::json proposal_json(const Model& model, const Proposal& proposal);
// The `state` reply's fields: history, in_progress, remaining, outcome, ...
[[nodiscard]] nlohmann::json session_state_json(const Model& model,
                                                const SessionState& state);

}  // namespace precon
