#include "precon/exec/run.hpp"

#include <algorithm>

#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

HelperEvent parse_helper_event(std::string_view text, const Location& where) {
  auto colon = text.find(':');
  if (colon == std::string_view::npos) {
    throw InputError("expected a helper event \"K: STEP\" such as \"7: E(1)\", got \"" +
                         std::string(text) + "\"",
                     where);
  }
  std::string_view position = text.substr(0, colon);
  while (!position.empty() && position.front() == ' ') position.remove_prefix(1);
  while (!position.empty() && position.back() == ' ') position.remove_suffix(1);
  auto after = Amount::parse(position);
  if (position.empty() || !after || !after->is_integer()) {
    throw InputError("helper event \"" + std::string(text) +
                         "\": expected a whole number of steps before ':', got \"" +
                         std::string(position) + "\"",
                     where);
  }
  HelperEvent event;
  event.after = static_cast<std::size_t>(after->num());
  Location step_where = where;
  if (step_where.column > 0) step_where.column += static_cast<int>(colon + 1);
  try {
    event.step = parse_step(text.substr(colon + 1), step_where);
  } catch (const Error& e) {
    throw InputError("helper event \"" + std::string(text) + "\": " + e.message(),
                     e.where());
  }
  return event;
}

std::string format_helper_event(const HelperEvent& event) {
  return std::to_string(event.after) + ": " +
         format_step(event.step.behavior, event.step.amount);
}

SessionState execute(std::shared_ptr<const Model> model,
                     std::shared_ptr<const Policy> policy, std::uint64_t seed,
                     std::vector<HelperEvent> helpers) {
  std::stable_sort(
      helpers.begin(), helpers.end(),
      [](const HelperEvent& a, const HelperEvent& b) { return a.after < b.after; });
  Session session(std::move(model), std::move(policy), seed);
  std::size_t next_event = 0;
  while (true) {
    while (next_event < helpers.size() &&
           helpers[next_event].after <= session.state().steps.size()) {
      session.record(helpers[next_event].step, Actor::helper);
      ++next_event;
    }
    auto proposal = session.next();
    if (!proposal) break;
    session.record(proposal->step, Actor::robot);
  }
  SessionState state = session.state();
  for (; next_event < helpers.size(); ++next_event) {
    state.warnings.push_back("helper event \"" +
                             format_helper_event(helpers[next_event]) +
                             "\" was never reached: the execution ended after " +
                             count_noun(state.steps.size(), "step"));
  }
  return state;
}

std::string format_execution(const std::vector<ExecutedStep>& steps, bool mark_helper) {
  std::string out;
  for (const auto& step : steps) {
    if (!out.empty()) out += ' ';
    std::string text = format_step(step.behavior, step.amount);
    out += mark_helper && step.actor == Actor::helper ? "[" + text + "]" : text;
  }
  return out;
}

std::string format_execution_by(const std::vector<ExecutedStep>& steps, Actor actor) {
  std::vector<ExecutedStep> selected;
  for (const auto& step : steps) {
    if (step.actor == actor) selected.push_back(step);
  }
  return format_execution(selected, false);
}

}  // namespace precon
