// What precon learned from a task: the normalized demonstrations, one
// precondition graph per unit, and the prefix index used to execute them.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <string>
#include <string_view>
#include <vector>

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

class Model {
 public:
  // Learns from a validated task (Chapter 3).
  [[nodiscard]] static Model learn(Task task);

  [[nodiscard]] const Task& task() const { return task_; }
  [[nodiscard]] const Catalogue& catalogue() const { return task_.catalogue; }
  [[nodiscard]] const Normalized& normalized() const { return normalized_; }
  [[nodiscard]] const std::vector<Unit>& units() const { return normalized_.units; }
  [[nodiscard]] const Unit& unit(UnitId id) const { return normalized_.units.at(id); }
  // Built on first use: execution needs only the prefix index, and a graph
  // with one node per event is what would make learning quadratic.
  [[nodiscard]] const std::vector<PreconditionGraph>& graphs() const;
  [[nodiscard]] const PrefixIndex& prefix_index() const { return index_; }
  [[nodiscard]] std::size_t demonstration_count() const {
    return task_.demonstrations.size();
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
  // The graphs, computed once; shared by copies (they derive from the same
  // immutable demonstrations).
  struct LazyGraphs {
    std::once_flag once;
    std::vector<PreconditionGraph> graphs;
  };

  Task task_;
  Normalized normalized_;
  std::shared_ptr<LazyGraphs> graphs_ = std::make_shared<LazyGraphs>();
  PrefixIndex index_;
  // behavior -> where it sits; unit ID -> unit (Model::locate is per step).
  StringMap<MemberRef> members_;
  StringMap<UnitId> unit_ids_;
};

}  // namespace precon
