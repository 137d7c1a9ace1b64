#include "precon/exec/run.hpp"

#include <algorithm>

#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"

namespace precon {

namespace {

// "[STATE] STEP" of a helper event: one step, the state before it.
void read_told_step(HelperEvent& event, std::string_view text, const Location& where) {
  Demonstration told = parse_demonstration(text, where);
  if (told.steps.size() != 1) {
    throw InputError("expected one step after the state, got " +
                         count_noun(told.steps.size(), "step"),
                     where);
  }
  for (auto& state : told.states) {
    if (state.step != 0)
      throw InputError("a helper's state comes before its step", state.where);
    for (auto& object : state.objects) event.state.push_back(std::move(object));
  }
  event.step = std::move(told.steps.front());
}

}  // namespace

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
    std::string_view rest = text.substr(colon + 1);
    if (rest.find('[') == std::string_view::npos) {
      event.step = parse_step(rest, step_where);
    } else {
      read_told_step(event, rest, step_where);
    }
  } catch (const Error& e) {
    throw InputError("helper event \"" + std::string(text) + "\": " + e.message(),
                     e.where());
  }
  return event;
}

std::string format_helper_event(const HelperEvent& event) {
  std::string out = std::to_string(event.after) + ": ";
  if (!event.state.empty()) out += "[" + format_state(event.state) + "] ";
  return out + (event.step.arguments.empty()
                    ? format_step(event.step.behavior, event.step.amount)
                    : format_step(event.step));
}

SessionState execute(std::shared_ptr<const Model> model,
                     std::shared_ptr<const Policy> policy, std::uint64_t seed,
                     std::vector<HelperEvent> helpers) {
  return execute(Session(std::move(model), std::move(policy), seed), std::move(helpers));
}

SessionState execute(Session session, std::vector<HelperEvent> helpers) {
  std::stable_sort(
      helpers.begin(), helpers.end(),
      [](const HelperEvent& a, const HelperEvent& b) { return a.after < b.after; });
  std::size_t next_event = 0;
  while (true) {
    while (next_event < helpers.size() &&
           helpers[next_event].after <= session.state().steps.size()) {
      const HelperEvent& event = helpers[next_event];
      if (!event.state.empty()) {
        WorldState world = session.world();
        apply_state(world, session.model().header().objects, StepState{0, event.state, {}});
        session.observe(std::move(world));
      }
      session.record(event.step, Actor::helper);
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
