#include "serve/protocol.hpp"

#include <exception>

#include "formats/event_log/log_export.hpp"
#include "formats/json/json.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/task.hpp"
#include "serve/serve_ops.hpp"

namespace precon {
namespace {

using nlohmann::json;

// Output must always be valid JSON text, even when a message quotes bytes
// from a malformed request.
std::string dump_line(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string json_quote(const std::string& text) {
  return json(text).dump(-1, ' ', false, json::error_handler_t::replace);
}

// nlohmann's messages start with "[json.exception.parse_error.101] ".
std::string without_exception_tag(const std::string& what) {
  auto end = what.find("] ");
  return what.rfind("[json.exception.", 0) == 0 && end != std::string::npos
             ? what.substr(end + 2)
             : what;
}

json op_next(ServeSession& serve, const json& /*request*/) {
  const Session& session = std::as_const(serve).session();
  auto proposal = session.next();
  json reply = {{"outcome", std::string(to_string(session.outcome()))}};
  if (proposal) {
    reply["step"] = proposal_json(serve.model(), *proposal);
    reply["unit"] = serve.model().unit(proposal->unit).id;
    // The parameters no object present can be given for: the controller
    // says which (a record with them), or observes a world that has one.
    if (!proposal->missing_arguments.empty())
      reply["missing_arguments"] = proposal->missing_arguments;
  } else {
    reply["step"] = nullptr;
    if (session.state().divergence)
      reply["divergence"] = divergence_json(*session.state().divergence);
  }
  return reply;
}

json op_record(ServeSession& serve, const json& request) {
  Step step = request_step(request, "step");
  std::optional<std::string> note = validate_request_step(serve.model(), step, "step");
  Actor actor = request_actor(request, "actor");
  detail::refuse_after_divergence(std::as_const(serve).session());
  Session& session = serve.session();
  std::size_t warnings_before = session.state().warnings.size();
  Outcome outcome = session.record(step, actor);
  const SessionState& state = session.state();
  json warnings = json::array();
  for (std::size_t i = warnings_before; i < state.warnings.size(); ++i)
    warnings.push_back(state.warnings[i]);
  json reply = {{"outcome", std::string(to_string(outcome))},
                {"warnings", warnings},
                {"remaining", amount_json(state.remaining())}};
  if (note) reply["note"] = *note;
  if (state.steps.back().ignored) reply["ignored"] = true;
  if (state.divergence) reply["divergence"] = divergence_json(*state.divergence);
  return reply;
}

json op_state(ServeSession& serve, const json& /*request*/) {
  return detail::state_reply(std::as_const(serve));
}

json op_reset(ServeSession& serve, const json& request) {
  std::uint64_t seed = request.contains("seed") ? request_seed(request, "seed")
                                                : std::as_const(serve).session().seed();
  serve.reset(seed);
  return {{"seed", seed},
          {"outcome", std::string(to_string(std::as_const(serve).session().outcome()))}};
}

json op_ops(ServeSession& serve, const json& /*request*/) {
  return {{"ops", serve.op_names()}};
}

}  // namespace

namespace detail {

json state_reply(const ServeSession& serve) {
  const Session& session = serve.session();
  json reply = session_state_json(serve.model(), session.state());
  reply["seed"] = session.seed();
  reply["mode"] = std::string(to_string(serve.mode()));
  // Only a task with parameters or objects has a world to show.
  if (serve.model().has_parameters()) reply["world"] = world_json(session.world());
  return reply;
}

void refuse_after_divergence(const Session& session) {
  const auto& divergence = session.state().divergence;
  if (!divergence) return;
  // Taken after the divergence, a step would be one the model never placed,
  // and undo would take it back instead of the step that diverged.
  const std::string step = std::to_string(divergence->step + 1);
  throw ProtocolError("the session diverged at step " + step + " (" + divergence->message +
                      "); nothing recorded: undo takes back step " + step +
                      ", reset starts over");
}

}  // namespace detail

const std::map<std::string, OpHandler>& default_ops() {
  // One line per op; see protocol.hpp for how to add one.
  static const std::map<std::string, OpHandler> ops = {
      {"next", op_next},         {"record", op_record}, {"state", op_state},
      {"reset", op_reset},       {"ops", op_ops},       {"check", detail::op_check},
      {"undo", detail::op_undo},
      {"questions", detail::op_questions},
      {"answer", detail::op_answer},
      {"told", detail::op_told},
  };
  return ops;
}

ServeSession::ServeSession(std::shared_ptr<const Model> model, Mode mode,
                           std::uint64_t seed)
    : ServeSession(std::make_shared<LearnedTask>(std::move(model)), mode, seed,
                   ConstraintOptions{}) {}

ServeSession::ServeSession(std::shared_ptr<LearnedTask> task, Mode mode,
                           std::uint64_t seed, const ConstraintOptions& options)
    : task_(std::move(task)),
      model_(task_->shared_model()),
      policy_(task_->policy(mode, options)),
      mode_(mode),
      session_(model_, policy_, seed, task_->parameters()),
      ops_(default_ops()),
      options_(options) {
  // Only a task with parameters or objects has a world to observe: the ops
  // of one without them are what they were.
  if (model_->has_parameters()) ops_["observe"] = detail::op_observe;
}

ServeSession::ServeSession(ServeSession&&) noexcept = default;
ServeSession& ServeSession::operator=(ServeSession&&) noexcept = default;
ServeSession::~ServeSession() = default;

Checker& ServeSession::checker(Mode mode) {
  auto& checker = checkers_[mode == Mode::generalize ? 1 : 0];
  if (!checker) checker = std::make_unique<Checker>(task_->checker(mode, options_));
  return *checker;
}

void ServeSession::add_op(std::string name, OpHandler handler) {
  ops_[std::move(name)] = std::move(handler);
}

std::vector<std::string> ServeSession::op_names() const {
  std::vector<std::string> names;
  for (const auto& [name, handler] : ops_) names.push_back(name);
  return names;
}

void ServeSession::reset(std::uint64_t seed) {
  replace_session(Session(model_, policy_, seed, task_->parameters()));
}

void ServeSession::replace_session(Session session) {
  // A checkpoint taken before belongs to the session kept here: the
  // rollback puts it back, then restores the checkpoint onto it.
  if (in_request_ && !replaced_) replaced_ = std::move(session_);
  session_ = std::move(session);
}

void ServeSession::change_task(std::shared_ptr<LearnedTask> task) {
  if (!task) throw InternalError("ServeSession::change_task: no task");
  auto model = task->shared_model();
  auto policy = task->policy(mode_, options_);
  // The steps with their arguments, and the worlds observed between them.
  const SessionState& state = session_.state();
  Session replayed = replay(model, policy, session_.seed(), task->parameters(), state.steps,
                            state.observations);
  // Nothing throws from here on. A rollback keeps task and session together:
  // what it kept of the old session no longer applies.
  replaced_.reset();
  checkpoint_.reset();
  task_ = std::move(task);
  model_ = std::move(model);
  policy_ = std::move(policy);
  session_ = std::move(replayed);
  checkers_[0].reset();
  checkers_[1].reset();
}

Session& ServeSession::session() {
  keep_for_rollback();
  return session_;
}

void ServeSession::keep_for_rollback() {
  // After a reset, the session before it is kept whole; the fresh one needs
  // no checkpoint.
  if (in_request_ && !checkpoint_ && !replaced_) checkpoint_ = session_.checkpoint();
}

void ServeSession::roll_back() {
  if (replaced_) session_ = std::move(*replaced_);
  if (checkpoint_) session_.restore(std::move(*checkpoint_));
  forget_rollback();
}

void ServeSession::forget_rollback() {
  in_request_ = false;
  replaced_.reset();
  checkpoint_.reset();
}

std::string ServeSession::handle_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' ||
                           line.back() == '\t' || line.back() == '\n')) {
    line.remove_suffix(1);
  }
  // A NUL would end the text for a parser reading it as a C string, and
  // the part before it would be executed as if it were the request.
  if (auto nul = line.find('\0'); nul != std::string_view::npos) {
    return dump_line({{"ok", false},
                      {"error", "request line has a NUL byte at column " +
                                    std::to_string(nul + 1) + "; ignored"}});
  }
  json request;
  try {
    request = json::parse(line);
  } catch (const json::exception& e) {
    return dump_line(
        {{"ok", false}, {"error", "not JSON: " + without_exception_tag(e.what())}});
  }
  return dump_line(handle(request));
}

json ServeSession::handle(const json& request) { return handle(request, nullptr); }

json ServeSession::handle(const json& request, const std::function<void()>& keep) {
  json reply;
  std::exception_ptr not_kept;
  try {
    if (!request.is_object())
      throw ProtocolError("expected a JSON object such as {\"op\": \"next\"}");
    std::string op = request_string(request, "op");
    auto handler = ops_.find(op);
    if (handler == ops_.end()) {
      std::string known;
      for (const auto& name : op_names()) known += (known.empty() ? "" : ", ") + name;
      throw ProtocolError("unknown op " + json_quote(op) + " (known: " + known + ")");
    }
    // A rejected request leaves the session as it was, whatever the handler
    // changed before it threw (session() kept a checkpoint before the first
    // change).
    forget_rollback();
    in_request_ = true;
    try {
      reply = handler->second(*this, request);
    } catch (...) {
      roll_back();
      throw;
    }
    if (keep) {
      try {
        keep();
      } catch (...) {
        roll_back();
        not_kept = std::current_exception();
      }
    }
    forget_rollback();
    if (!reply.is_object()) reply = json::object();
    reply["ok"] = true;
  } catch (const Error& e) {
    reply = {{"ok", false}, {"error", std::string(e.what())}};
  } catch (const std::exception& e) {
    reply = {{"ok", false},
             {"error", "internal error: " + without_exception_tag(e.what())}};
  }
  // Not a reply: the caller's own failure, raised past the dispatcher.
  if (not_kept) std::rethrow_exception(not_kept);
  if (request.is_object() && request.contains("id")) reply["id"] = request["id"];
  return reply;
}

const json& request_field(const json& request, const std::string& key) {
  auto it = request.find(key);
  if (it == request.end()) throw ProtocolError("missing " + json_quote(key));
  return *it;
}

std::string request_string(const json& request, const std::string& key) {
  const json& value = request_field(request, key);
  if (!value.is_string())
    throw ProtocolError(json_quote(key) + ": expected a string, got " + dump_line(value));
  return value.get<std::string>();
}

Step request_step(const json& request, const std::string& key) {
  const json& value = request_field(request, key);
  if (value.is_string()) {
    std::string text = value.get<std::string>();
    try {
      return parse_step(text, Location{"", 0, 1});
    } catch (const Error& e) {
      std::string column = e.where().column > 0
                               ? " (column " + std::to_string(e.where().column) + ")"
                               : "";
      throw ProtocolError(json_quote(key) + ": " + json_quote(text) + ": " + e.message() +
                          column);
    }
  }
  if (value.is_object()) {
    std::string behavior = request_string(value, "behavior");
    if (!is_valid_behavior_id(behavior)) {
      throw ProtocolError(
          json_quote(key) + ": " + json_quote(behavior) +
          " is not a behavior ID (a letter, then letters, digits or '_')");
    }
    Amount amount{1};
    if (value.contains("amount")) {
      try {
        amount = amount_from_json(value["amount"]);
      } catch (const Error& e) {
        throw ProtocolError(json_quote(key) + ": " + e.message());
      }
      if (amount.is_zero())
        throw ProtocolError(json_quote(key) + ": amount must be greater than 0");
    }
    Step step{behavior, amount, {}};
    if (value.contains("arguments")) step.arguments = request_arguments(value, key);
    return step;
  }
  throw ProtocolError(json_quote(key) +
                      ": expected a step such as \"E(1)\" or {\"behavior\": \"E\", "
                      "\"amount\": 1}, got " +
                      dump_line(value));
}

std::optional<std::string> validate_request_step(const Model& model, const Step& step,
                                                 const std::string& key) {
  try {
    return validate_step(model.header(), step);
  } catch (const InputError& e) {
    throw ProtocolError(json_quote(key) + ": " + e.message());
  }
}

Actor request_actor(const json& request, const std::string& key) {
  const json& value = request_field(request, key);
  std::optional<Actor> actor;
  if (value.is_string()) actor = parse_actor(value.get<std::string>());
  if (!actor) {
    throw ProtocolError(json_quote(key) + ": expected \"robot\" or \"helper\", got " +
                        dump_line(value));
  }
  return *actor;
}

Mode request_mode(const json& request, const std::string& key) {
  std::string name = request_string(request, key);
  auto parsed = parse_mode(name);
  if (!parsed) {
    throw ProtocolError(json_quote(key) +
                        " must be \"imitate\" or \"generalize\", got \"" + name + "\"");
  }
  return *parsed;
}

std::uint64_t request_seed(const json& request, const std::string& key) {
  const json& value = request_field(request, key);
  if (value.is_number_unsigned()) return value.get<std::uint64_t>();
  if (value.is_number_integer() && value.get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(value.get<std::int64_t>());
  throw ProtocolError(json_quote(key) +
                      ": expected a whole number from 0 to 2^64-1, got " +
                      dump_line(value));
}

json proposal_json(const Model& model, const Proposal& proposal) {
  json out = {{"behavior", proposal.step.behavior},
              {"name", activity_name(model, proposal.step.behavior)},
              {"amount", amount_json(proposal.step.amount)}};
  // Only a step with arguments has the key: the replies of a task without
  // parameters stay as they were.
  if (!proposal.step.arguments.empty())
    out["arguments"] = arguments_json(proposal.step.arguments);
  return out;
}

json session_state_json(const Model& model, const SessionState& state) {
  json history = json::array();
  for (UnitId unit : state.history) history.push_back(model.unit(unit).id);
  json in_progress = nullptr;
  if (state.in_progress) {
    const UnitProgress& p = *state.in_progress;
    json targets = json::array();
    json done = json::array();
    for (const auto& t : p.targets) targets.push_back(amount_json(t));
    for (const auto& d : p.done) done.push_back(amount_json(d));
    const std::string& behavior = model.unit(p.unit).members[p.member];
    in_progress = {{"unit", model.unit(p.unit).id},
                   {"member", p.member},
                   {"behavior", behavior},
                   {"name", activity_name(model, behavior)},
                   {"targets", targets},
                   {"done", done}};
  }
  // What helpers left undone of generalized behaviors, next first.
  json unfinished = json::array();
  for (auto p = state.unfinished.rbegin(); p != state.unfinished.rend(); ++p) {
    const auto& members = model.unit(p->unit).members;
    unfinished.push_back(
        {{"unit", model.unit(p->unit).id},
         {"members", std::vector<std::string>(
                         members.begin() + static_cast<std::ptrdiff_t>(p->member),
                         members.begin() + static_cast<std::ptrdiff_t>(p->end))}});
  }
  json steps = json::array();
  for (const auto& step : state.steps) {
    steps.push_back(step_json(step));
    steps.back()["name"] = activity_name(model, step.behavior);
    if (!step.arguments.empty()) steps.back()["arguments"] = arguments_json(step.arguments);
  }
  json out = {{"history", history},
              {"in_progress", in_progress},
              {"unfinished", unfinished},
              {"remaining", amount_json(state.remaining())},
              {"outcome", std::string(to_string(state.outcome))},
              {"steps", steps},
              {"warnings", state.warnings}};
  if (state.divergence) out["divergence"] = divergence_json(*state.divergence);
  return out;
}

}  // namespace precon

namespace precon {

LineRead read_request_line(std::istream& in, std::string& line, std::size_t limit) {
  line.clear();
  bool too_long = false;
  std::streambuf* buffer = in.rdbuf();
  for (int c = buffer->sbumpc();; c = buffer->sbumpc()) {
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (too_long) return LineRead::too_long;
      return line.empty() ? LineRead::end : LineRead::line;
    }
    if (c == '\n') return too_long ? LineRead::too_long : LineRead::line;
    if (too_long) continue;
    if (line.size() == limit) {
      too_long = true;
      line.clear();
      line.shrink_to_fit();
      continue;
    }
    line.push_back(static_cast<char>(c));
  }
}

}  // namespace precon
