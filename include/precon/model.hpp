// What precon learned from a task: the normalized demonstrations, one
// precondition graph per unit, and the prefix index used to execute them.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "precon/event_log.hpp"
#include "precon/normalize.hpp"
#include "precon/precondition_graph.hpp"
#include "precon/prefix_index.hpp"
#include "precon/task.hpp"

namespace precon {

// Where a behavior sits in the learned units.
struct MemberRef {
  UnitId unit = 0;
  std::size_t member = 0;
};

// A model keeps the demonstrations as an event log and the normalized ones as
// a unit log (4 bytes a step each) with the prefix index over them. Task,
// Normalized and graph views are built on first use, once, and shared by
// copies: a copy of a Model is cheap, and all of it is immutable.
class Model {
 public:
  // Learns from a validated task (Chapter 3).
  [[nodiscard]] static Model learn(Task task);
  // Learns from a task held as an event log (parse_logged_text), without
  // building a Step per step.
  [[nodiscard]] static Model learn(LoggedTask task);

  // The task with its demonstrations as steps (built on first use when the
  // model was learned from an event log).
  [[nodiscard]] const Task& task() const;
  // The task without its demonstrations (name, threshold, catalogue, source).
  [[nodiscard]] const Task& header() const { return state_->header; }
  [[nodiscard]] const Catalogue& catalogue() const { return state_->header.catalogue; }
  [[nodiscard]] const Amount& threshold() const { return state_->header.threshold; }
  [[nodiscard]] const EventLog& event_log() const { return state_->log; }
  // Normalized demonstrations as UnitSteps, aggregated steps and repeats
  // (built on first use; unit_log() is the compact form).
  [[nodiscard]] const Normalized& normalized() const;
  [[nodiscard]] const UnitLog& unit_log() const { return state_->index.demonstrations(); }
  [[nodiscard]] const std::vector<Unit>& units() const { return state_->units; }
  [[nodiscard]] const Unit& unit(UnitId id) const { return state_->units.at(id); }
  [[nodiscard]] const std::vector<Removal>& removed() const { return state_->removed; }
  // Built on first use: execution needs only the prefix index, and a graph
  // with one node per event is what would make learning quadratic.
  [[nodiscard]] const std::vector<PreconditionGraph>& graphs() const;
  [[nodiscard]] const PrefixIndex& prefix_index() const { return state_->index; }
  [[nodiscard]] std::size_t demonstration_count() const {
    return state_->log.demonstration_count();
  }

  // The unit and member a behavior belongs to; nullopt when it was removed
  // or never demonstrated.
  [[nodiscard]] std::optional<MemberRef> locate(std::string_view behavior) const;
  [[nodiscard]] const Removal* removal(std::string_view behavior) const;
  [[nodiscard]] std::optional<UnitId> unit_by_id(std::string_view id) const;
  // The amounts a behavior can do in one step.
  [[nodiscard]] const std::vector<Amount>& allowed_amounts(
      std::string_view behavior) const;
  // "c d b" for a history of units.
  [[nodiscard]] std::string describe(const std::vector<UnitId>& history) const;

 private:
  template <typename T>
  struct Lazy {
    std::once_flag once;
    std::optional<T> value;
  };
  struct State {
    Task header;  // everything but the demonstrations
    EventLog log;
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

  static Model learn_state(std::shared_ptr<State> state);

  std::shared_ptr<State> state_ = std::make_shared<State>();
};

}  // namespace precon
