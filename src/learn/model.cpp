#include "precon/learn/model.hpp"

#include <algorithm>
#include <functional>
#include <mutex>

#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/prefix_index.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"

namespace precon {
namespace {

// A view built on first use, once, whichever thread asks first.
template <typename T>
struct Lazy {
  std::once_flag once;
  std::optional<T> value;
};

[[noreturn]] void inconsistent(const std::string& what) {
  throw InputError("a learned model that does not fit its task: " + what);
}

// What Model::assemble checks: that every index is in range and every name
// known, so that nothing reading the model can go out of bounds.
void check_learned(const Catalogue& catalogue, std::size_t demonstrations,
                   const std::vector<Unit>& units, const std::vector<Removal>& removed,
                   const UnitLog* log) {
  StringMap<char> placed;
  for (const auto& unit : units) {
    if (unit.members.empty()) inconsistent("a unit without members");
    for (const auto& member : unit.members) {
      if (catalogue.find(member) == nullptr || !placed.emplace(member, 1).second)
        inconsistent("unit '" + unit.id + "': an unknown or repeated member");
    }
  }
  for (const auto& removal : removed) {
    if (catalogue.find(removal.behavior) == nullptr || placed.contains(removal.behavior))
      inconsistent("removed behavior '" + removal.behavior + "'");
  }
  if (log == nullptr) inconsistent("no unit log");
  if (log->demonstration_count() != demonstrations)
    inconsistent("the unit log's demonstrations");
  for (std::uint32_t s = 0; s < log->symbol_count(); ++s) {
    const UnitStep& step = log->symbol(s);
    if (step.unit >= units.size() ||
        step.amounts.size() != units[step.unit].members.size())
      inconsistent("unit step " + std::to_string(s));
  }
}

void check_learned(const LoggedTask& task, const CompactNormalized& learned) {
  check_learned(task.header.catalogue, task.log.demonstration_count(), learned.units,
                learned.removed, learned.demonstrations.get());
}

}  // namespace

struct Model::State {
  Task header;  // everything but the demonstrations
  EventLog log;
  // Given for a log made on first use (Model::assemble with `events`):
  // `log` is empty until events() is first called.
  std::function<EventLog()> make_log;
  std::once_flag log_once;
  const EventLog& events() {
    if (make_log) {
      std::call_once(log_once, [this] {
        log = make_log();
        if (log.demonstration_count() != index.demonstrations().demonstration_count())
          throw InternalError("an event log made of other demonstrations");
      });
    }
    return log;
  }
  // The demonstrations' arguments and states: given with an event log, or
  // read on first use from `task` (Model::learn(Task) keeps the task: a
  // copy of every argument and state up front cost more than learning the
  // graphs of the steps, and their freeing as much again).
  Lazy<LogParameters> parameters;
  bool from_task = false;  // `parameters` read from `task` on first use
  void set_parameters(LogParameters given) {
    std::call_once(parameters.once, [&] { parameters.value = std::move(given); });
  }
  std::vector<Unit> units;
  std::vector<Removal> removed;
  PrefixIndex index;
  // behavior -> where it sits; unit ID -> unit (Model::locate is per step).
  StringMap<MemberRef> members;
  StringMap<UnitId> unit_ids;
  Lazy<Task> task;
  Lazy<Normalized> normalized;
  Lazy<std::vector<PreconditionGraph>> graphs;
};

Model::Model(std::shared_ptr<State> state) : state_(std::move(state)) {}

Model Model::learn(Task task) {
  auto state = std::make_shared<State>();
  state->header = header_of(task);
  state->log = event_log_of(task);
  state->from_task = true;
  std::call_once(state->task.once, [&] { state->task.value = std::move(task); });
  return learn_state(std::move(state));
}

Model Model::learn(LoggedTask task) {
  auto state = std::make_shared<State>();
  state->header = std::move(task.header);
  state->log = std::move(task.log);
  state->set_parameters(std::move(task.parameters));
  return learn_state(std::move(state));
}

Model Model::learn_state(std::shared_ptr<State> state) {
  CompactNormalized compact = normalize_log(state->log, state->header.catalogue,
                                            state->header.threshold, state->header.told);
  return with_learned(std::move(state), std::move(compact));
}

Model Model::assemble(LoggedTask task, CompactNormalized learned) {
  check_learned(task, learned);
  auto state = std::make_shared<State>();
  state->header = std::move(task.header);
  state->log = std::move(task.log);
  state->set_parameters(std::move(task.parameters));
  return with_learned(std::move(state), std::move(learned));
}

Model Model::assemble(LoggedTask task, CompactNormalized learned, PrefixIndex index) {
  check_learned(task, learned);
  if (&index.demonstrations() != learned.demonstrations.get())
    inconsistent("a prefix index over another unit log");
  auto state = std::make_shared<State>();
  state->header = std::move(task.header);
  state->log = std::move(task.log);
  state->set_parameters(std::move(task.parameters));
  return with_learned(std::move(state), std::move(learned), &index);
}

Model Model::assemble(Task header, std::function<EventLog()> events,
                      std::vector<Unit> units, std::vector<Removal> removed,
                      PrefixIndex index) {
  check_learned(header.catalogue, index.demonstrations().demonstration_count(), units,
                removed, &index.demonstrations());
  auto state = std::make_shared<State>();
  state->header = std::move(header);
  state->make_log = std::move(events);
  state->set_parameters({});
  state->units = std::move(units);
  state->removed = std::move(removed);
  state->index = std::move(index);
  return with_index(std::move(state));
}

Model Model::with_learned(std::shared_ptr<State> state, CompactNormalized learned,
                          PrefixIndex* index) {
  state->units = std::move(learned.units);
  state->removed = std::move(learned.removed);
  state->index = index != nullptr ? std::move(*index)
                                  : PrefixIndex(std::move(learned.demonstrations));
  return with_index(std::move(state));
}

Model Model::with_index(std::shared_ptr<State> state) {
  const auto& units = state->units;
  for (UnitId u = 0; u < units.size(); ++u) {
    state->unit_ids.emplace(units[u].id, u);
    for (std::size_t m = 0; m < units[u].members.size(); ++m)
      state->members.emplace(units[u].members[m], MemberRef{u, m});
  }
  return Model(std::move(state));
}

const Task& Model::build_task() const {
  std::call_once(state_->task.once, [this] {
    state_->task.value = task_of(state_->header, state_->events());
    apply_parameters(*state_->task.value, parameters());
  });
  return *state_->task.value;
}

const LogParameters& Model::parameters() const {
  // Without one given, the task is there (Model::learn(Task)).
  std::call_once(state_->parameters.once, [this] {
    state_->parameters.value = parameters_of(*state_->task.value);
  });
  return *state_->parameters.value;
}

namespace {
// An argument or a state in the task: what parameters_of() would keep.
bool has_arguments_or_states(const Task& task) {
  return std::any_of(task.demonstrations.begin(), task.demonstrations.end(),
                     [](const Demonstration& demo) {
                       return !demo.states.empty() ||
                              std::any_of(
                                  demo.steps.begin(), demo.steps.end(),
                                  [](const Step& s) { return !s.arguments.empty(); });
                     });
}
}  // namespace

bool Model::has_parameters() const {
  // Read from the task as it is, not from a copy of its arguments.
  const bool given = state_->from_task ? has_arguments_or_states(*state_->task.value)
                                       : !parameters().empty();
  if (given || !state_->header.objects.empty()) return true;
  const auto& behaviors = state_->header.catalogue.behaviors();
  return std::any_of(behaviors.begin(), behaviors.end(),
                     [](const BehaviorSpec& b) { return !b.parameters.empty(); });
}

const Task* Model::task_learned_from() const {
  return state_->from_task ? &*state_->task.value : nullptr;
}

const Task& Model::header() const { return state_->header; }
const ToldFacts& Model::told() const { return state_->header.told; }

// Learned again: a told precondition can cut a generalized behavior, and
// the constraint statistics are counted over the units.
Model Model::with_told(ToldFacts told) const {
  validate_told(told, state_->header.catalogue);
  validate_told_objects(told, state_->header.objects);
  auto state = std::make_shared<State>();
  state->header = state_->header;
  state->header.told = std::move(told);
  state->log = state_->events();
  state->set_parameters(parameters());
  return learn_state(std::move(state));
}
const Catalogue& Model::catalogue() const { return state_->header.catalogue; }
const Amount& Model::threshold() const { return state_->header.threshold; }
const EventLog& Model::event_log() const { return state_->events(); }
const UnitLog& Model::unit_log() const { return state_->index.demonstrations(); }
const std::vector<Unit>& Model::units() const { return state_->units; }
const Unit& Model::unit(UnitId id) const { return state_->units.at(id); }
const std::vector<Removal>& Model::removed() const { return state_->removed; }

const ConstraintStatistics* Model::constraint_statistics() const {
  return statistics_.get();
}

Model Model::with_constraint_statistics(ConstraintStatistics counts) const {
  Constraints::check_fits(*this, counts);
  Model out = *this;
  out.statistics_ = std::make_shared<const ConstraintStatistics>(std::move(counts));
  return out;
}
const PrefixIndex& Model::prefix_index() const { return state_->index; }
std::size_t Model::demonstration_count() const {
  // The unit log's: as many (check_learned), and there without the event
  // log made.
  return unit_log().demonstration_count();
}

const Normalized& Model::normalized() const {
  std::call_once(state_->normalized.once, [this] {
    state_->normalized.value =
        normalized_view(state_->units, state_->removed, unit_log(), state_->events(),
                        state_->header.catalogue);
  });
  return *state_->normalized.value;
}

const std::vector<PreconditionGraph>& Model::graphs() const {
  std::call_once(state_->graphs.once,
                 [this] { state_->graphs.value = build_graphs(normalized()); });
  return *state_->graphs.value;
}

std::optional<MemberRef> Model::locate(std::string_view behavior) const {
  auto it = state_->members.find(behavior);
  if (it == state_->members.end()) return std::nullopt;
  return it->second;
}

const Removal* Model::removal(std::string_view behavior) const {
  for (const auto& r : state_->removed) {
    if (r.behavior == behavior) return &r;
  }
  return nullptr;
}

std::optional<UnitId> Model::unit_by_id(std::string_view id) const {
  auto it = state_->unit_ids.find(id);
  if (it == state_->unit_ids.end()) return std::nullopt;
  return it->second;
}

const std::vector<Amount>& Model::allowed_amounts(std::string_view behavior) const {
  const BehaviorSpec* spec = state_->header.catalogue.find(behavior);
  if (spec == nullptr) {
    throw InputError("unknown behavior '" + std::string(behavior) + "'");
  }
  return spec->amounts;
}

std::string Model::describe(const std::vector<UnitId>& history) const {
  if (history.empty()) return "(nothing yet)";
  std::string out;
  for (UnitId u : history) {
    if (!out.empty()) out += ' ';
    out += unit(u).id;
  }
  return out;
}

}  // namespace precon
