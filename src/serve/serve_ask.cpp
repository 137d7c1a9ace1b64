// Asking the teacher over `precon serve` (issue 31; docs/protocol.md,
// "Asking the teacher"): the `questions`, `answer` and `told` ops. An answer
// is a told fact: the model becomes the model with it told (learned again,
// validated), and the session continues under it, its steps replayed.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "formats/json/json.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/told.hpp"
#include "present/questions.hpp"
#include "serve/serve_ops.hpp"

namespace precon::detail {
namespace {

using nlohmann::json;

std::string json_text(const std::string& text) {
  return json(text).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string dumped(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

// Where an answer's names come from, for the messages of validate_told and
// merge_told: the request, not a file.
ToldName answer_name(const std::string& id) { return ToldName{id, Location{}}; }

// The request's `key`, a list of distinct behavior IDs (`example` shows one
// in the message when it is not), as told names.
std::vector<ToldName> distinct_names(const json& request, const char* key,
                                     const std::string& example) {
  const std::string field = std::string("\"") + key + "\": ";
  const json& list = request_field(request, key);
  if (!list.is_array())
    throw ProtocolError(field + "expected a list of behavior IDs such as " + example +
                        ", got " + dumped(list));
  std::vector<ToldName> names;
  for (const auto& item : list) {
    if (!item.is_string())
      throw ProtocolError(field + "expected behavior IDs (strings), got " + dumped(item));
    ToldName name = answer_name(item.get<std::string>());
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw ProtocolError(field + json_text(name.id) + " is named twice");
    names.push_back(std::move(name));
  }
  return names;
}

// {"kind": "alternatives", "behavior": "Ha", "options": ["Ha", "Tu"],
// "alternatives": true}: the options asked about (the question's, behavior
// first) told a choice (true) or not (false).
ToldFacts alternatives_answer(const json& request, const std::string& behavior) {
  ToldGroup group;
  group.behaviors = distinct_names(request, "options", "[\"Ha\", \"Tu\"]");
  if (group.behaviors.size() < 2)
    throw ProtocolError("\"options\": expected two behavior IDs or more");
  if (!(group.behaviors.front() == answer_name(behavior)))
    throw ProtocolError("\"options\": expected " + json_text(behavior) +
                        " (the question's behavior) first");
  const json& answer = request_field(request, "alternatives");
  if (!answer.is_boolean())
    throw ProtocolError("\"alternatives\": expected true or false, got " + dumped(answer));
  ToldFacts fact;
  (answer.get<bool>() ? fact.alternatives : fact.not_alternatives).push_back(std::move(group));
  return fact;
}

}  // namespace

ToldFacts answer_fact(const json& request) {
  std::string kind = request_string(request, "kind");
  std::string behavior = request_string(request, "behavior");
  ToldFacts fact;
  if (kind == "preconditions") {
    fact.preconditions.push_back(ToldPreconditions{
        answer_name(behavior),
        distinct_names(request, "needs", "[\"Bo\", \"T\"] ([] for none)")});
  } else if (kind == "required") {
    const json& required = request_field(request, "required");
    if (!required.is_boolean())
      throw ProtocolError("\"required\": expected true or false, got " + dumped(required));
    (required.get<bool>() ? fact.required : fact.optional)
        .push_back(answer_name(behavior));
  } else if (kind == "alternatives") {
    fact = alternatives_answer(request, behavior);
  } else if (kind == "category") {
    // {"kind": "category", "behavior": "Clean", "parameter": "toy", "object":
    // "red_toy", "fits": true}
    const std::string parameter = request_string(request, "parameter");
    const std::string object = request_string(request, "object");
    const json& fits = request_field(request, "fits");
    if (!fits.is_boolean())
      throw ProtocolError("\"fits\": expected true or false, got " + dumped(fits));
    ToldObjects told{answer_name(behavior + "." + parameter), {answer_name(object)}};
    (fits.get<bool>() ? fact.fits : fact.does_not_fit).push_back(std::move(told));
  } else {
    throw ProtocolError(
        "\"kind\" must be \"preconditions\", \"required\", \"alternatives\" or "
        "\"category\", got " +
        json_text(kind));
  }
  return fact;
}

std::shared_ptr<LearnedTask> answered_task(const LearnedTask& task,
                                           const ToldFacts& answer) {
  // The answer's names are placed as "answer N" (the Nth fact told), so that
  // a contradiction names both answers.
  const Location where{"answer " + std::to_string(task.model().told().size() + 1), 0, 0};
  auto placed = [&](ToldName name) {
    name.where = where;
    return name;
  };
  ToldFacts fact;
  for (const auto& p : answer.preconditions) {
    ToldPreconditions told{placed(p.behavior), {}};
    for (const auto& n : p.needs) told.needs.push_back(placed(n));
    fact.preconditions.push_back(std::move(told));
  }
  for (const auto& n : answer.required) fact.required.push_back(placed(n));
  for (const auto& n : answer.optional) fact.optional.push_back(placed(n));
  auto placed_groups = [&](const std::vector<ToldGroup>& from, std::vector<ToldGroup>& to) {
    for (const auto& g : from) {
      ToldGroup group{{}, where};
      for (const auto& n : g.behaviors) group.behaviors.push_back(placed(n));
      to.push_back(std::move(group));
    }
  };
  placed_groups(answer.alternatives, fact.alternatives);
  placed_groups(answer.not_alternatives, fact.not_alternatives);
  auto placed_objects = [&](const ToldList<ToldObjects>& from, ToldList<ToldObjects>& to) {
    for (const auto& o : from) {
      ToldObjects told{placed(o.parameter), {}};
      for (const auto& n : o.objects) told.objects.push_back(placed(n));
      to.push_back(std::move(told));
    }
  };
  placed_objects(answer.fits, fact.fits);
  placed_objects(answer.does_not_fit, fact.does_not_fit);
  try {
    ToldFacts told = merge_told(task.model().told(), fact);
    auto model = std::make_shared<const Model>(task.model().with_told(std::move(told)));
    return std::make_shared<LearnedTask>(std::move(model));
  } catch (const InputError& e) {
    throw ProtocolError("answer refused, nothing changed: " + e.message());
  }
}

std::size_t request_max(const json& request) {
  if (!request.contains("max")) return 0;
  const json& value = request["max"];
  if (value.is_number_unsigned()) return value.get<std::size_t>();
  if (value.is_number_integer() && value.get<std::int64_t>() >= 0)
    return static_cast<std::size_t>(value.get<std::int64_t>());
  throw ProtocolError("\"max\": expected a whole number (0: all), got " + dumped(value));
}

json questions_reply(LearnedTask& task, const ConstraintOptions& options,
                     std::size_t max) {
  auto asked = task.questions(options);
  return {{"questions", questions_json(asked, max)}, {"count", asked.size()}};
}

json op_questions(ServeSession& serve, const json& request) {
  std::size_t max = request_max(request);
  return questions_reply(*serve.task(), serve.constraint_options(), max);
}

json op_answer(ServeSession& serve, const json& request) {
  ToldFacts fact = answer_fact(request);
  auto task = answered_task(*serve.task(), fact);
  // The reply is made first: the change is the last thing the request does,
  // and nothing may fail after it.
  json reply = questions_reply(*task, serve.constraint_options(), 1);
  reply["told"] = told_json(task->model().told());
  serve.change_task(task);
  reply["outcome"] = std::string(to_string(std::as_const(serve).session().outcome()));
  return reply;
}

json op_told(ServeSession& serve, const json& /*request*/) {
  return {{"told", told_json(serve.model().told())}};
}

}  // namespace precon::detail
