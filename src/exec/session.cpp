#include "precon/exec/session.hpp"

#include <algorithm>
#include <stdexcept>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "task/decompose.hpp"
#include "util/strings.hpp"

namespace precon {

std::string_view to_string(Actor actor) {
  return actor == Actor::robot ? "robot" : "helper";
}

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::in_progress:
      return "in_progress";
    case Outcome::done:
      return "done";
    case Outcome::diverged:
      return "diverged";
    case Outcome::stuck:
      return "stuck";
  }
  return "in_progress";
}

std::optional<Actor> parse_actor(std::string_view text) {
  return parse_name(text, {Actor::robot, Actor::helper});
}

Amount SessionState::remaining() const {
  if (!in_progress) return Amount{};
  const auto& p = *in_progress;
  return p.targets[p.member] - p.done[p.member];
}

namespace {

const Policy& checked(const std::shared_ptr<const Model>& model,
                      const std::shared_ptr<const Policy>& policy) {
  if (!model || !policy)
    throw std::invalid_argument("a session needs a model and a policy");
  if (policy->model() != model) {
    throw std::invalid_argument("the session's policy was made for another model");
  }
  return *policy;
}

// The behavior of the last step matched against the model (ignored steps
// leave the sequence as the normalizer reads it); nullptr when there is none.
// `skip` leaves out that many steps at the end (the one being recorded).
const std::string* last_behavior(const std::vector<ExecutedStep>& steps,
                                 std::size_t skip) {
  for (std::size_t k = steps.size() - std::min(skip, steps.size()); k-- > 0;) {
    if (!steps[k].ignored) return &steps[k].behavior;
  }
  return nullptr;
}

// The first member still to do of a unit's progress.
const std::string& next_member(const Model& model, const UnitProgress& p) {
  return model.unit(p.unit).members[p.member];
}

// Of the members a helper left undone, the latest rest that does not start
// with `last` (a step right after a step of the same behavior would read as
// one step with it); nullopt when every rest does.
std::optional<std::size_t> rest_apart_from(const Model& model,
                                           const std::vector<UnitProgress>& unfinished,
                                           const std::string* last) {
  for (std::size_t k = unfinished.size(); k-- > 0;) {
    if (last == nullptr || next_member(model, unfinished[k]) != *last) return k;
  }
  return std::nullopt;
}

// Whether some option starts with another behavior than `last`.
bool option_apart_from(const Model& model, const std::vector<Option>& options,
                       const std::string* last) {
  return std::any_of(options.begin(), options.end(), [&](const Option& o) {
    return last == nullptr || model.unit(o.unit).members.front() != *last;
  });
}

// A helper's step of the behavior of the step just before it that does not
// continue the member in progress: the normalizer (and so `check`) reads the
// two as one step, so the session does too, instead of starting the member
// (or its behavior) afresh. Only for generalized behaviors: a behavior of its
// own done twice in a row is a second occurrence of its unit, which the
// planner's back-to-back rule names. True when it took the step so.
bool repeat_of_last_step(SessionState& state, const Model& model, const Step& step,
                         const MemberRef& where) {
  if (model.unit(where.unit).members.size() < 2) return false;
  const std::string* last = last_behavior(state.steps, 1);
  if (last == nullptr || *last != step.behavior) return false;
  if (state.in_progress && state.in_progress->unit == where.unit &&
      state.in_progress->member == where.member)
    return false;
  state.warnings.push_back("helper step " + format_step(step.behavior, step.amount) +
                           " right after " + step.behavior +
                           " is more of that step (the two read as one): counted "
                           "with it, not as " +
                           step.behavior + " again");
  return true;
}

// A helper's step that does the first member still to do of what a helper
// left undone (thesis 3.2: the robot notices what another did for it): that
// rest goes on from the step, instead of the step starting its behavior
// again (an occurrence more than planned). The latest such rest.
void resume_owed(SessionState& state, const MemberRef& where) {
  auto& unfinished = state.unfinished;
  for (std::size_t k = unfinished.size(); k-- > 0;) {
    if (unfinished[k].unit != where.unit || unfinished[k].member != where.member) continue;
    state.in_progress = std::move(unfinished[k]);
    unfinished.erase(unfinished.begin() + static_cast<std::ptrdiff_t>(k));
    return;
  }
}

}  // namespace

// Set member by member: g++ 12 takes a braced temporary's Location for
// uninitialized (-Wmaybe-uninitialized).
Step given_step(const ExecutedStep& done) {
  Step step;
  step.behavior = done.behavior;
  step.amount = done.amount;
  step.arguments = done.arguments;
  return step;
}

Session::Session(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
                 std::uint64_t seed)
    : Session(std::move(model), std::move(policy), seed, nullptr) {}

Session::Session(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
                 std::uint64_t seed, std::shared_ptr<const ParameterModel> parameters)
    : model_(std::move(model)),
      policy_(std::move(policy)),
      // An empty model is none: nothing of the session changes with it.
      parameters_(parameters && !parameters->empty() ? std::move(parameters) : nullptr),
      seed_(seed),
      cursor_(checked(model_, policy_).start()),
      tie_(seed),
      options_(cursor_.options()) {
  world_ = initial_state(model_->header().objects, {});
  state_.warnings = policy_->warnings();
  settle();
}

void Session::observe(WorldState world) {
  world_ = std::move(world);
  state_.observations.push_back(Observation{state_.steps.size(), world_});
  // A quantified behavior's target follows the world (more objects, or
  // fewer); without parameters nothing depends on it.
  if (parameters_ && state_.outcome != Outcome::diverged) settle();
}

Option Session::chosen_option() const {
  // Never a unit that starts with the behavior just done when another is
  // possible: the two steps would read as one (a member a helper left
  // undone, done last, can be the first member of a planned unit).
  const std::string* last = last_behavior(state_.steps, 0);
  // Nor a quantified behavior with nothing left to do here while another
  // has something (pass_empty_option() passes it when none has).
  auto empty = [&](const Option& o) {
    auto left = objects_left(model_->unit(o.unit).members.front());
    return left && *left == 0;
  };
  std::vector<Option> apart;
  for (const Option& o : options_) {
    if ((last == nullptr || model_->unit(o.unit).members.front() != *last) &&
        !(parameters_ && empty(o)))
      apart.push_back(o);
  }
  if (apart.empty() && parameters_) {
    for (const Option& o : options_) {
      if (last == nullptr || model_->unit(o.unit).members.front() != *last)
        apart.push_back(o);
    }
  }
  const std::vector<Option>& among = apart.empty() ? options_ : apart;
  return choose_in_world(*model_, among, tie_, parameters_.get(), world_);
}

std::vector<Step> Session::done_of(std::string_view behavior) const {
  std::vector<Step> out;
  for (const auto& s : state_.steps) {
    if (!s.ignored && s.behavior == behavior) out.push_back(given_step(s));
  }
  return out;
}

std::optional<std::size_t> Session::objects_left(std::string_view behavior) const {
  if (!parameters_) return std::nullopt;
  const Quantifier* q = parameters_->quantifier(behavior);
  if (q == nullptr) return std::nullopt;
  WorldState left = world_;
  for (const auto& s : state_.steps) {
    if (s.ignored || s.behavior != behavior) continue;
    for (const auto& a : s.arguments) {
      if (a.name == q->parameter) left.erase(a.value);
    }
  }
  return quantified_count(*parameters_, behavior, left);
}

Amount Session::target_of(const std::string& behavior, const Amount& planned,
                          const Amount& done) const {
  auto left = objects_left(behavior);
  if (!left) return planned;
  // One step per object: what is done of it, and one more per object left.
  return done + Amount(static_cast<std::int64_t>(*left));
}

void Session::retarget_member() {
  if (!parameters_ || !state_.in_progress) return;
  UnitProgress& p = *state_.in_progress;
  const std::string& behavior = model_->unit(p.unit).members[p.member];
  p.targets[p.member] = target_of(behavior, p.targets[p.member], p.done[p.member]);
}

bool Session::pass_empty_option(std::vector<UnitId>& passed) {
  if (!parameters_ || parameters_->quantifiers.empty()) return false;
  if (state_.outcome != Outcome::in_progress || state_.in_progress || options_.empty())
    return false;
  const Option chosen = chosen_option();
  if (std::find(passed.begin(), passed.end(), chosen.unit) != passed.end()) return false;
  auto left = objects_left(model_->unit(chosen.unit).members.front());
  if (!left || *left != 0) return false;
  passed.push_back(chosen.unit);
  start_unit(chosen);
  return true;
}

void Session::check_arguments_of(const ExecutedStep& step) {
  const BehaviorSpec* spec = model_->header().catalogue.find(step.behavior);
  if (spec == nullptr || spec->parameters.empty()) return;
  // The step in the world now, after the earlier steps of its behavior when
  // they matter (a quantified one is done once per object): check_arguments
  // of that short sequence, its last step's problems.
  std::vector<Step> sequence;
  if (parameters_->quantifier(step.behavior) != nullptr) {
    sequence = done_of(step.behavior);
  } else {
    sequence.push_back(given_step(step));
  }
  std::vector<StepState> scene;
  if (!world_.empty()) {
    StepState now;
    for (const auto& [name, attributes] : world_)
      now.objects.push_back(ObjectState{name, attributes, {}});
    scene.push_back(std::move(now));
  }
  for (ArgumentProblem problem :
       check_arguments(*parameters_, model_->header(), sequence, scene)) {
    if (problem.step + 1 != sequence.size() || !problem.breaks() ||
        problem.kind == ArgumentProblemKind::left_out)
      continue;
    problem.step = state_.steps.size() - 1;
    state_.warnings.push_back(std::string(to_string(step.actor)) + " " +
                              format_argument_problem(problem));
  }
}

std::optional<Proposal> Session::next() const {
  if (state_.outcome != Outcome::in_progress) return std::nullopt;
  UnitId unit = 0;
  std::size_t member = 0;
  Amount remaining;
  if (state_.in_progress) {
    unit = state_.in_progress->unit;
    member = state_.in_progress->member;
    remaining = state_.remaining();
  } else {
    if (options_.empty()) return std::nullopt;
    const Option chosen = chosen_option();
    unit = chosen.unit;
    remaining = target_of(model_->unit(unit).members.front(),
                          chosen.targets.empty() ? Amount(1) : chosen.targets.front(),
                          Amount{});
  }
  const std::string& behavior = model_->unit(unit).members[member];
  // Only the first step of the plan: listing all of a long repeat's steps
  // on every call would make a run quadratic in its length.
  auto part = first_part(remaining, model_->allowed_amounts(behavior));
  if (!part) return std::nullopt;
  Proposal proposal{Step{behavior, *part, {}}, unit, member, {}};
  const BehaviorSpec* spec = model_->header().catalogue.find(behavior);
  if (parameters_ && spec != nullptr && !spec->parameters.empty()) {
    const Task& header = model_->header();
    proposal.step.arguments =
        choose_arguments(*parameters_, header, behavior, world_, done_of(behavior));
    proposal.missing_arguments =
        missing_arguments(header, behavior, proposal.step.arguments);
  }
  return proposal;
}

Outcome Session::record(const Step& step, Actor actor) {
  state_.steps.push_back(
      ExecutedStep{step.behavior, step.amount, actor, false, step.arguments});
  if (state_.outcome == Outcome::diverged) return state_.outcome;
  if (parameters_ && !step.arguments.empty()) check_arguments_of(state_.steps.back());
  auto where = model_->locate(step.behavior);
  if (!where) {
    state_.steps.back().ignored = true;
    const Removal* removed = model_->removal(step.behavior);
    std::string why = removed != nullptr
                          ? "was removed as irrelevant (in " +
                                std::to_string(removed->demonstrations) + " of " +
                                std::to_string(removed->of) + " demonstrations)"
                          : "was never demonstrated";
    state_.warnings.push_back(std::string(to_string(actor)) + " step " +
                              format_step(step.behavior, step.amount) + ": " +
                              step.behavior + " " + why + "; ignored for matching");
    return state_.outcome;
  }
  // Generalize carries on past a step after the end as past any step out of
  // order (a warning names what it breaks); imitate has no demonstration
  // that goes on.
  if (state_.outcome != Outcome::in_progress && !cursor_.carries_on()) {
    diverge(format_step(step.behavior, step.amount) +
            " comes after the task was complete");
    return state_.outcome;
  }
  if (actor == Actor::helper && cursor_.carries_on() &&
      repeat_of_last_step(state_, *model_, step, *where))
    return state_.outcome;
  if (state_.in_progress && !continues(*where)) {
    if (!cursor_.carries_on()) {
      const UnitProgress& p = *state_.in_progress;
      diverge(format_step(step.behavior, step.amount) + " does not continue " +
              model_->unit(p.unit).id + ", which is in progress: expected " +
              model_->unit(p.unit).members[p.member] + " (" +
              state_.remaining().to_string() + " remaining)");
      return state_.outcome;
    }
    interrupt(step, actor, *where);
  }
  if (!state_.in_progress && actor == Actor::helper && cursor_.carries_on())
    resume_owed(state_, *where);
  if (!state_.in_progress && !start(step, actor, *where)) return state_.outcome;
  apply(step);
  settle();
  return state_.outcome;
}

bool Session::continues(const MemberRef& where) const {
  const UnitProgress& p = *state_.in_progress;
  return where.unit == p.unit && where.member == p.member;
}

std::string Session::chain(UnitId unit) const {
  return join(model_->unit(unit).members, " → ");
}

// A helper's step that does not continue the generalized behavior in
// progress (generalize only). The member in progress, when begun, is left
// short; the members not begun are still done, after the helper's step (a
// member is a required step of its own: `check` would call it missing). A
// later member of the same behavior skips ahead to it; anything else ends the
// behavior for the policy's history and starts afresh. Either way the robot
// carries on.
void Session::interrupt(const Step& step, Actor actor, const MemberRef& where) {
  UnitProgress& p = *state_.in_progress;
  const bool begun = !p.done[p.member].is_zero();
  std::string what;
  if (begun) {
    const std::string& member = model_->unit(p.unit).members[p.member];
    const BehaviorSpec* spec = model_->catalogue().find(member);
    what = member + " " + format_quantity(state_.remaining(), spec ? spec->unit : "") +
           " short";
  }
  const bool ahead =
      where.unit == p.unit && where.member > p.member && where.member < p.end;
  const std::size_t from = p.member + (begun ? 1 : 0);
  std::string later = leave_unfinished(p, from, ahead ? where.member : p.end);
  if (!later.empty()) what += (what.empty() ? "" : "; ") + later + " still to do";
  state_.warnings.push_back(std::string(to_string(actor)) + " step " +
                            format_step(step.behavior, step.amount) + " breaks " +
                            chain(p.unit) + ": " + what);
  if (ahead) {
    p.member = where.member;
    return;
  }
  const bool counted = p.counted;
  UnitId done = p.unit;
  state_.in_progress.reset();
  if (!counted) complete_unit(done);
}

std::string Session::leave_unfinished(const UnitProgress& p, std::size_t from,
                                      std::size_t to) {
  if (from >= to) return {};
  UnitProgress rest = p;
  rest.member = from;
  rest.end = to;
  rest.counted = true;
  state_.unfinished.push_back(std::move(rest));
  std::string names;
  for (std::size_t m = from; m < to; ++m)
    names += (names.empty() ? "" : ", ") + model_->unit(p.unit).members[m];
  return names;
}

// The start of a unit: one of the options, or (when the policy carries on) a
// helper's step out of order. False when the session diverged instead.
bool Session::start(const Step& step, Actor actor, const MemberRef& where) {
  // A later member without its start (generalize only) starts its behavior
  // there: of a planned unit, as planned; the members before it are done
  // once this occurrence is.
  const bool stray = where.member != 0 && cursor_.carries_on();
  // Of several options of the unit (demonstrations that did it with
  // different amounts), a helper's step goes with one whose target it is;
  // else the last.
  auto exact = [&](const Option& o) {
    return actor == Actor::helper && o.targets.size() > where.member &&
           o.targets[where.member] == step.amount;
  };
  const Option* match = nullptr;
  const Option* exact_match = nullptr;
  for (const auto& option : options_) {
    if (option.unit != where.unit || (where.member != 0 && !stray)) continue;
    match = &option;
    if (exact(option)) exact_match = &option;
  }
  if (exact_match != nullptr) match = exact_match;
  std::optional<Unplanned> unplanned;
  if (match == nullptr && (where.member == 0 || stray))
    unplanned = cursor_.unplanned(where.unit);
  if (match == nullptr && !unplanned) {
    diverge(format_step(step.behavior, step.amount) + " fits no demonstration after " +
            model_->describe(state_.history) + ": expected " + expected_now());
    return false;
  }
  start_unit(match != nullptr ? *match : unplanned->start);
  std::string broken = unplanned ? std::move(unplanned->broken) : std::string();
  if (stray) {
    std::string earlier = leave_unfinished(*state_.in_progress, 0, where.member);
    broken = chain(where.unit) + ": started at " + step.behavior + "; " + earlier +
             " still to do" + (broken.empty() ? "" : "; " + broken);
  }
  // An unplanned step that breaks nothing (an optional step the plan left
  // out) is no warning.
  if ((unplanned || stray) && !broken.empty()) {
    state_.warnings.push_back(std::string(to_string(actor)) + " step " +
                              format_step(step.behavior, step.amount) + " breaks " +
                              broken);
  }
  state_.in_progress->member = where.member;
  return true;
}

void Session::start_unit(const Option& option) {
  UnitProgress progress;
  progress.unit = option.unit;
  progress.targets = option.targets;
  if (progress.targets.empty())
    progress.targets.assign(model_->unit(option.unit).members.size(), Amount(1));
  progress.done.assign(progress.targets.size(), Amount{});
  progress.end = progress.targets.size();
  state_.in_progress = std::move(progress);
}

void Session::apply(const Step& step) {
  UnitProgress& p = *state_.in_progress;
  Amount remaining = p.targets[p.member] - p.done[p.member];
  if (step.amount > remaining) {
    state_.warnings.push_back(format_step(step.behavior, step.amount) +
                              " is more than the " + remaining.to_string() +
                              " remaining of " + step.behavior + "'s target " +
                              p.targets[p.member].to_string() + "; counted as complete");
    p.done[p.member] = p.targets[p.member];
  } else {
    p.done[p.member] += step.amount;
  }
}

void Session::settle() {
  // Each unit passed without a step once at most: a policy that offers it
  // again and again is not followed round in circles.
  std::vector<UnitId> passed;
  do {
    settle_progress();
    update_outcome();
  } while (pass_empty_option(passed));
}

void Session::settle_progress() {
  while (state_.in_progress) {
    retarget_member();
    UnitProgress& p = *state_.in_progress;
    const std::string& behavior = model_->unit(p.unit).members[p.member];
    Amount remaining = p.targets[p.member] - p.done[p.member];
    if (!remaining.is_zero()) {
      if (first_part(remaining, model_->allowed_amounts(behavior))) break;
      state_.warnings.push_back(behavior + " reached " + p.done[p.member].to_string() +
                                " of its target " + p.targets[p.member].to_string() +
                                ": the remaining " + remaining.to_string() +
                                " cannot be done with its allowed amounts");
    }
    if (++p.member == p.end) {
      const bool counted = p.counted;
      UnitId done = p.unit;
      state_.in_progress.reset();
      if (!counted) complete_unit(done);
      // What a helper left undone comes next, the latest first, but not a
      // rest that starts with the behavior just done while something else
      // can come between (the two would read as one step): then a planned
      // unit goes first (next() takes one that starts otherwise).
      const std::string* last = last_behavior(state_.steps, 0);
      std::optional<std::size_t> rest = rest_apart_from(*model_, state_.unfinished, last);
      if (!rest && !state_.unfinished.empty() &&
          !option_apart_from(*model_, options_, last))
        rest = state_.unfinished.size() - 1;
      if (rest) {
        state_.in_progress = std::move(state_.unfinished[*rest]);
        state_.unfinished.erase(state_.unfinished.begin() +
                                static_cast<std::ptrdiff_t>(*rest));
      }
    }
  }
}

void Session::complete_unit(UnitId unit) {
  state_.history.push_back(unit);
  cursor_.advance(unit);
  tie_.advance(unit);
  options_ = cursor_.options();
}

void Session::update_outcome() {
  if (state_.outcome == Outcome::diverged) return;
  // A unit in progress is more to do, also when a step after the end (a
  // helper's, in generalize) started it.
  if (state_.in_progress || !options_.empty()) {
    state_.outcome = Outcome::in_progress;
  } else {
    state_.outcome = cursor_.complete() ? Outcome::done : Outcome::stuck;
  }
}

void Session::diverge(std::string message) {
  state_.outcome = Outcome::diverged;
  state_.divergence = Divergence{state_.steps.size() - 1, std::move(message)};
}

Session::Checkpoint::Checkpoint(const Session& session)
    : history_size_(session.state_.history.size()),
      steps_size_(session.state_.steps.size()),
      warnings_size_(session.state_.warnings.size()),
      observations_size_(session.state_.observations.size()),
      in_progress_(session.state_.in_progress),
      unfinished_(session.state_.unfinished),
      outcome_(session.state_.outcome),
      divergence_(session.state_.divergence),
      cursor_(session.cursor_),
      tie_(session.tie_),
      options_(session.options_) {}

void Session::restore(Checkpoint checkpoint) {
  SessionState& s = state_;
  if (s.history.size() < checkpoint.history_size_ ||
      s.steps.size() < checkpoint.steps_size_ ||
      s.warnings.size() < checkpoint.warnings_size_ ||
      s.observations.size() < checkpoint.observations_size_) {
    throw InternalError("a session checkpoint restored onto another session");
  }
  s.history.resize(checkpoint.history_size_);
  s.steps.erase(s.steps.begin() + static_cast<std::ptrdiff_t>(checkpoint.steps_size_),
                s.steps.end());
  s.warnings.erase(
      s.warnings.begin() + static_cast<std::ptrdiff_t>(checkpoint.warnings_size_),
      s.warnings.end());
  s.observations.erase(
      s.observations.begin() + static_cast<std::ptrdiff_t>(checkpoint.observations_size_),
      s.observations.end());
  // The world is the last one observed (kept in the list): no copy of it in
  // the checkpoint.
  world_ = s.observations.empty() ? initial_state(model_->header().objects, {})
                                   : s.observations.back().world;
  s.in_progress = std::move(checkpoint.in_progress_);
  s.unfinished = std::move(checkpoint.unfinished_);
  s.outcome = checkpoint.outcome_;
  s.divergence = std::move(checkpoint.divergence_);
  cursor_ = std::move(checkpoint.cursor_);
  tie_ = checkpoint.tie_;
  options_ = std::move(checkpoint.options_);
}

std::string Session::expected_now() const {
  if (options_.empty()) return "nothing more (the task is complete)";
  std::string out = options_.size() == 1 ? "" : "one of ";
  for (std::size_t i = 0; i < options_.size(); ++i) {
    if (i > 0) out += ", ";
    out += model_->unit(options_[i].unit).members.front();
  }
  return out;
}

Session Session::replayed(std::size_t count) const {
  std::span<const ExecutedStep> steps(state_.steps);
  return replay(model_, policy_, seed_, parameters_,
                steps.first(std::min(count, steps.size())), state_.observations);
}

Session replay(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
               std::uint64_t seed, std::span<const ExecutedStep> steps) {
  return replay(std::move(model), std::move(policy), seed, nullptr, steps, {});
}

Session replay(std::shared_ptr<const Model> model, std::shared_ptr<const Policy> policy,
               std::uint64_t seed, std::shared_ptr<const ParameterModel> parameters,
               std::span<const ExecutedStep> steps,
               std::span<const Observation> observations) {
  Session session(std::move(model), std::move(policy), seed, std::move(parameters));
  std::size_t next = 0;
  // The worlds observed before each step, then the step; those observed
  // after the last step replayed too (not those after a later one).
  for (std::size_t i = 0; i <= steps.size(); ++i) {
    for (; next < observations.size() && observations[next].step <= i; ++next)
      session.observe(observations[next].world);
    if (i == steps.size()) break;
    const ExecutedStep& step = steps[i];
    session.record(given_step(step), step.actor);
  }
  return session;
}

}  // namespace precon
