// The constraint model: what the normalized demonstrations say
// about order and amounts, made explicit so that a planner can act on it
// beyond the demonstrated histories and anyone can check a sequence against
// it. Built on the thesis's normalization (repeats, relevance, generalized
// behaviors); see docs/constraints.md for each rule.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"

namespace precon {

using InstanceId = std::size_t;  // index into Constraints::instances()

// The k-th occurrence of a unit: "St#2", or "B" when B is done only once.
struct Instance {
  std::string id;
  UnitId unit = 0;
  std::size_t occurrence = 1;      // k, 1-based
  std::vector<Amount> totals;      // target amount per member
  std::size_t demonstrations = 0;  // how many demonstrations contain it
};

// `before` must come before `after` (generalization 1.3.1).
struct Precedence {
  InstanceId before = 0;
  InstanceId after = 0;
  std::size_t holds = 0;     // demonstrations where before comes first
  std::size_t together = 0;  // demonstrations containing both
  std::size_t adjacent = 0;  // demonstrations where before is immediately before

  [[nodiscard]] Amount support() const;  // holds / together
};

// An instance every demonstration has at the same position (1.3.3).
struct FixedPosition {
  InstanceId instance = 0;
  std::size_t position = 0;  // 1-based, in aggregated steps
};

struct ConstraintOptions {
  // The fraction of co-occurring demonstrations that must agree on an order
  // for it to become a precedence (1 = all of them).
  Amount order_support{1};
};

// Parses --order-support ("0.8", "4/5"); throws Error unless 0 < S <= 1.
[[nodiscard]] Amount parse_order_support(const std::string& text);

class Constraints {
 public:
  [[nodiscard]] static Constraints learn(const Model& model,
                                         const ConstraintOptions& options = {});

  [[nodiscard]] const std::vector<Instance>& instances() const { return instances_; }
  [[nodiscard]] const Instance& instance(InstanceId id) const {
    return instances_.at(id);
  }
  // How many times each unit is done (0 for none).
  [[nodiscard]] std::size_t count(UnitId unit) const { return counts_.at(unit); }
  // The k-th (1-based) occurrence of a unit, when it is a kept instance.
  [[nodiscard]] std::optional<InstanceId> instance_of(UnitId unit,
                                                      std::size_t occurrence) const;
  // Aggregated steps an instance takes: its unit's member count.
  [[nodiscard]] std::size_t size(InstanceId id) const;

  // Every kept precedence (not reduced), ordered by (before, after).
  [[nodiscard]] const std::vector<Precedence>& precedence() const { return precedence_; }
  // The transitive reduction of precedence(): what explain and graph show.
  [[nodiscard]] std::vector<Precedence> reduction() const;
  // Pairs that held but were dropped to break a cycle, in the order dropped.
  [[nodiscard]] const std::vector<Precedence>& dropped() const { return dropped_; }
  [[nodiscard]] bool precedes(InstanceId before, InstanceId after) const;
  // The same relation as adjacency lists, ascending: the instances that must
  // come directly before (after) `id`. The planner walks these instead of
  // testing every pair with precedes().
  [[nodiscard]] const std::vector<InstanceId>& predecessors(InstanceId id) const {
    return predecessors_.at(id);
  }
  [[nodiscard]] const std::vector<InstanceId>& successors(InstanceId id) const {
    return successors_.at(id);
  }

  [[nodiscard]] const std::vector<FixedPosition>& fixed_positions() const {
    return fixed_;
  }
  [[nodiscard]] std::optional<std::size_t> fixed_position(InstanceId id) const;

  // "1.1", "1.2" or "1.3"; for 1.3 the parts found ("1.3.1", "1.3.2", "1.3.3").
  [[nodiscard]] const std::string& task_class() const { return class_; }
  [[nodiscard]] const std::vector<std::string>& class_parts() const { return parts_; }

  // Each normalized demonstration as its kept instances, in order.
  [[nodiscard]] const std::vector<std::vector<InstanceId>>& demonstrations() const {
    return demonstrations_;
  }
  [[nodiscard]] const Amount& order_support() const { return order_support_; }

  // "Sa before E".
  [[nodiscard]] std::string describe(const Precedence& p) const;

 private:
  void learn_instances(const Model& model);
  void learn_precedence(const Model& model);
  void break_cycles();
  void index_precedence();
  void learn_fixed_positions(const Model& model);
  void classify(const Model& model);

  std::vector<Instance> instances_;
  std::vector<std::size_t> counts_;               // per unit
  std::vector<std::vector<InstanceId>> by_unit_;  // per unit, by occurrence
  std::vector<std::size_t> unit_sizes_;           // per unit
  std::vector<Precedence> precedence_;
  std::vector<Precedence> dropped_;
  std::vector<std::vector<bool>> precedes_;            // [before][after]
  std::vector<std::vector<InstanceId>> predecessors_;  // per instance, ascending
  std::vector<std::vector<InstanceId>> successors_;    // per instance, ascending
  std::vector<FixedPosition> fixed_;
  std::vector<std::vector<InstanceId>> demonstrations_;
  std::string class_;
  std::vector<std::string> parts_;
  Amount order_support_{1};
};

}  // namespace precon
