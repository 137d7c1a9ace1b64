// The constraint model: what the normalized demonstrations say
// about order and amounts, made explicit so that a planner can act on it
// beyond the demonstrated histories and anyone can check a sequence against
// it. Built on the thesis's normalization (repeats, relevance, generalized
// behaviors); see docs/constraints.md for each rule.
//
// Private: include "precon/exec/learned_task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/exec/learned_task.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "precon/learn/fwd.hpp"
#include "precon/task/amount.hpp"

namespace precon {

using InstanceId = std::size_t;  // index into Constraints::instances()

// The k-th occurrence of a unit: "St#2", or "B" when no demonstration does B
// more than once.
struct Instance {
  std::string id;
  UnitId unit = 0;
  std::size_t occurrence = 1;      // k, 1-based
  std::vector<Amount> totals;      // target amount per member: the most common
  std::vector<Amount> lowest;      // per member, the smallest total seen
  std::vector<Amount> highest;     // per member, the largest total seen
  std::size_t demonstrations = 0;  // how many demonstrations contain it (its support)
  bool required = false;           // every demonstration contains it
  bool planned = false;            // the planner does it (docs/constraints.md)
  // Told (docs/constraints.md, "Told facts"): `required` was told, not
  // counted; `preconditions_told`: what must come before it is complete.
  bool required_told = false;
  bool preconditions_told = false;
  std::optional<std::size_t> choice;  // index into Constraints::choices()
};

// An exclusive choice, "L or M": optional units done once that never occur
// in the same demonstration and fill the same place (the same required
// instances around them). The planner does the most common one.
// A told choice (alternatives: [[L, M]]) is one whatever the demonstrations
// did; a told not_alternatives pair is never in one.
struct Choice {
  std::vector<InstanceId> options;  // ascending
  std::size_t demonstrations = 0;   // demonstrations with one of them
  bool required = false;            // every demonstration has one of them
  bool told = false;                // the teacher said so (alternatives)
};

// `before` must come before `after` (generalization 1.3.1).
struct Precedence {
  InstanceId before = 0;
  InstanceId after = 0;
  std::size_t holds = 0;     // demonstrations where before comes first
  std::size_t together = 0;  // demonstrations containing both
  std::size_t adjacent = 0;  // demonstrations where before is immediately before
  // The posterior probability that the order is required rather than a
  // habit (docs/constraints.md, "Evidence"); 1 for U#1 before U#2 and for
  // a told order, 0 for an order into a told instance the told ones do not
  // imply.
  double strength = 1;
  bool told = false;  // the teacher said so (Y needs X)
  // For a covering pair weighed by its evidence: p, the chance that
  // `before` comes first when only the rest of the order constrains the two
  // (what makes an order kept every time still weak).
  std::optional<double> chance;
  // Fixed positions imply it (`before` always 1st, or fixed before a later
  // fixed `after`): its strength is at least theirs.
  bool by_position = false;

  [[nodiscard]] Amount support() const;  // holds / together
};

// An instance every demonstration has at the same position (1.3.3).
struct FixedPosition {
  InstanceId instance = 0;
  std::size_t position = 0;  // 1-based, in aggregated steps
};

// The default --confidence: an order is required when the posterior
// probability that it is more than a habit is at least this.
inline const Amount kDefaultConfidence{19, 25};
// The task graph's default: the best estimate of the graph draws the orders
// more likely required than not (docs/constraints.md, "Two decisions").
inline const Amount kGraphConfidence{1, 2};

struct ConstraintOptions {
  // The fraction of co-occurring demonstrations that must agree on an order
  // for it to become a candidate precedence (1 = all of them).
  Amount order_support{1};
  // The strength a candidate needs to be required (0 < C <= 1); weaker
  // candidates are habits: preferred by the planner, notes in check.
  Amount confidence = kDefaultConfidence;
};

// The options' names as errors name them (InputError::field()), for each
// front end to spell its own way (the CLI's --order-support, Python's
// order_support).
inline constexpr const char* kOrderSupportField = "order support";
inline constexpr const char* kConfidenceField = "confidence";

// Parses an order support ("0.8", "4/5"); throws InputError "order support:
// expected ..." (the field kOrderSupportField) unless 0 < S <= 1.
[[nodiscard]] Amount parse_order_support(const std::string& text);
// Parses a confidence ("0.95", "19/20"); throws InputError "confidence:
// expected ..." (the field kConfidenceField) unless 0 < C <= 1.
[[nodiscard]] Amount parse_confidence(const std::string& text);

// The normalized demonstrations as instances, flat: 4 bytes a step. Either
// its own steps (pushed), or a view of another log's demonstrations, the
// first few or all but one (subset), sharing its steps.
class InstanceLog {
 public:
  // Appending: an own log only (not a view).
  void push(InstanceId id) { steps_.push_back(static_cast<std::uint32_t>(id)); }
  void end_demonstration() { starts_.push_back(steps_.size()); }
  void reserve(std::size_t steps, std::size_t demonstrations);

  // `base`'s demonstrations [0, count) without `skip` (kNoSkip: none), in
  // order, in O(1): eval's folds, whose instances are the whole model's
  // (Constraints::learn with the demonstrations given). Throws
  // InternalError unless count <= base's size and skip < count or kNoSkip.
  static constexpr std::size_t kNoSkip = static_cast<std::size_t>(-1);
  [[nodiscard]] static InstanceLog subset(std::shared_ptr<const InstanceLog> base,
                                          std::size_t count, std::size_t skip = kNoSkip);

  [[nodiscard]] std::size_t size() const {
    return base_ ? count_ - (skip_ == kNoSkip ? 0 : 1) : starts_.size() - 1;
  }
  [[nodiscard]] std::size_t step_count() const {
    return base_ ? steps_in_view_ : steps_.size();
  }
  [[nodiscard]] std::span<const std::uint32_t> operator[](std::size_t d) const {
    if (base_) return (*base_)[d < skip_ ? d : d + 1];
    return {steps_.data() + starts_[d], steps_.data() + starts_[d + 1]};
  }

 private:
  std::vector<std::uint32_t> steps_;
  std::vector<std::size_t> starts_{0};
  // A view's: the log it shows, how many of its first demonstrations, the
  // one left out, and its steps.
  std::shared_ptr<const InstanceLog> base_;
  std::size_t count_ = 0;
  std::size_t skip_ = kNoSkip;
  std::size_t steps_in_view_ = 0;
};

// What the constraint model is learned from, counted from the normalized
// demonstrations before any option (support, confidence) applies: a function
// of the demonstrations alone, so a model file keeps it (docs/formats.md)
// and commands on a model file do not count again. Instances are in
// Constraints' order: by unit, then occurrence.
struct ConstraintStatistics {
  // Demonstrations that reached these amounts at an instance (one total per
  // member), and the first of them (0-based).
  struct AmountVote {
    std::vector<Amount> amounts;
    std::size_t count = 0;
    std::size_t first = 0;
    friend bool operator==(const AmountVote&, const AmountVote&) = default;
  };
  struct InstanceCounts {
    std::size_t support = 0;  // demonstrations that have it
    std::optional<std::size_t>
        position;                     // in the first demonstration (aggregated, 1-based)
    std::size_t same_position = 0;    // demonstrations that have it there
    std::vector<AmountVote> amounts;  // by first demonstration
    friend bool operator==(const InstanceCounts&, const InstanceCounts&) = default;
  };

  std::size_t demonstrations = 0;
  // Per unit: [k] = the demonstrations that do it k times (k >= 1); the
  // size is one more than the most times.
  std::vector<std::vector<std::size_t>> count_votes;
  std::vector<InstanceCounts> instances;
  // [after * n + before] for n instances: the demonstrations with `before`
  // first, and with it immediately first.
  std::vector<std::uint32_t> holds;
  std::vector<std::uint32_t> adjacent;

  friend bool operator==(const ConstraintStatistics&,
                         const ConstraintStatistics&) = default;
};

class Constraints {
 public:
  // Counts what the model is learned from: linear in the steps of the
  // demonstrations, plus a counter per pair of instances.
  [[nodiscard]] static ConstraintStatistics count(const Model& model);
  // The same for demonstrations whose unit log is `log` over `units` (a
  // model's demonstrations cut in blocks: eval counts each block's without
  // a model of its own).
  [[nodiscard]] static ConstraintStatistics count(const std::vector<Unit>& units,
                                                  const UnitLog& log);
  // From counts of this model's demonstrations (a model file's).
  [[nodiscard]] static Constraints learn(const Model& model,
                                         const ConstraintStatistics& counts,
                                         const ConstraintOptions& options = {});
  // The same, the demonstrations as instances given instead of counted
  // again from the model's unit log: they must be what that counting gives
  // (eval's folds: a view of the whole model's, when the fold has the same
  // units and each as many instances). Throws InternalError when their
  // number of demonstrations or steps is not the model's.
  [[nodiscard]] static Constraints learn(const Model& model,
                                         const ConstraintStatistics& counts,
                                         const ConstraintOptions& options,
                                         InstanceLog demonstrations);

  // Where the optional instances of some demonstrations stand: for each of
  // their occurrences, the required instances right before and after it
  // (the choices' evidence, learned from the demonstrations, not the
  // counts), with the required instances they were found with. Eval's
  // folds are blocks of one model's demonstrations: the union of their
  // blocks' places is what learning a fold finds when the fold requires
  // the same instances, without a pass over its steps.
  struct ChoicePlaces {
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;  // the start or the end
    std::vector<char> required;                          // per instance
    std::vector<std::uint32_t> places;  // (instance, before, after), in order, once each
    void merge(const ChoicePlaces& other);
  };
  // Demonstrations [first, last) of `demonstrations`, with `required`.
  [[nodiscard]] static ChoicePlaces places_of(const InstanceLog& demonstrations,
                                              std::vector<char> required,
                                              std::size_t first, std::size_t last);
  // Each place of places_of's, with the demonstration it is in:
  // note(d, instance, before, after), d from first to last.
  static void for_each_place(
      const InstanceLog& demonstrations, const std::vector<char>& required,
      std::size_t first, std::size_t last,
      const std::function<void(std::size_t, std::uint32_t, std::uint32_t, std::uint32_t)>&
          note);
  // Per instance, whether it is required.
  [[nodiscard]] std::vector<char> required_instances() const;
  // learn with the demonstrations given, and their places (used when the
  // required instances are `places`' own; found again otherwise).
  [[nodiscard]] static Constraints learn(const Model& model,
                                         const ConstraintStatistics& counts,
                                         const ConstraintOptions& options,
                                         InstanceLog demonstrations,
                                         const ChoicePlaces* places);
  // Throws InputError unless `statistics` could be this model's: one entry
  // per unit, instance and pair, amounts per member, as many demonstrations.
  static void check_fits(const Model& model, const ConstraintStatistics& statistics);
  // From the model's own statistics when it has them (read from a model
  // file), else counted; then the counts go to `counted` when it is given.
  // (Front ends ask a LearnedTask, which learns once per option set.)
  [[nodiscard]] static Constraints learn(const Model& model,
                                         const ConstraintOptions& options = {},
                                         ConstraintStatistics* counted = nullptr);

  [[nodiscard]] const std::vector<Instance>& instances() const { return instances_; }
  [[nodiscard]] const Instance& instance(InstanceId id) const {
    return instances_.at(id);
  }
  // How many times each unit is done: the most common count among the
  // demonstrations that do it (0 for none). The planner's target.
  [[nodiscard]] std::size_t count(UnitId unit) const { return counts_.at(unit); }
  // The fewest and most times a demonstration does it (min 0 when some
  // demonstration does not); instances exist up to max_count.
  [[nodiscard]] std::size_t min_count(UnitId unit) const { return min_counts_.at(unit); }
  [[nodiscard]] std::size_t max_count(UnitId unit) const {
    return by_unit_.at(unit).size();
  }
  [[nodiscard]] const std::vector<Choice>& choices() const { return choices_; }
  // Every pair of optional single instances that could be a choice: never
  // together, a place in common, not told otherwise (a learned choice's
  // options pairwise, and pairs the greedy grouping left apart), ascending.
  // What "Are L and M alternatives?" asks about (learn/questions.cpp).
  [[nodiscard]] const std::vector<std::pair<InstanceId, InstanceId>>& exclusive_pairs()
      const {
    return exclusive_pairs_;
  }
  // "L or M".
  [[nodiscard]] std::string describe(const Choice& choice) const;
  // The k-th (1-based) occurrence of a unit, when it is a kept instance.
  [[nodiscard]] std::optional<InstanceId> instance_of(UnitId unit,
                                                      std::size_t occurrence) const;
  // Aggregated steps an instance takes: its unit's member count.
  [[nodiscard]] std::size_t size(InstanceId id) const;

  // Every required precedence (not reduced), ordered by (before, after):
  // the candidates whose strength reaches the confidence, and what they imply.
  [[nodiscard]] const std::vector<Precedence>& precedence() const { return precedence_; }
  // The candidates below the confidence: orders the demonstrations kept that
  // may be habits. Strongest first.
  [[nodiscard]] const std::vector<Precedence>& habitual() const { return habitual_; }
  // The candidates whose strength is least decided (closest to 1/2 among
  // those between 1 - C and C), least sure first; at most `limit`.
  [[nodiscard]] std::vector<Precedence> uncertain(std::size_t limit = 5) const;
  // The candidate orders between units (required and habits) with no other
  // candidate between them: the edges a task graph draws or leaves out,
  // ordered by (before, after). O(n^2 / 64) words per candidate.
  [[nodiscard]] std::vector<Precedence> covering_candidates() const;
  // The transitive reduction of precedence(): what explain and graph show.
  [[nodiscard]] std::vector<Precedence> reduction() const;
  // Candidates left out because, with the stronger ones, they would close a
  // cycle or imply an order the demonstrations contradict; in the order dropped.
  [[nodiscard]] const std::vector<Precedence>& dropped() const { return dropped_; }
  [[nodiscard]] bool precedes(InstanceId before, InstanceId after) const;
  // The counts and strength of any pair (strength 0 when it is no candidate).
  [[nodiscard]] const Precedence& pair(InstanceId before, InstanceId after) const {
    return pairs_.at(before).at(after);
  }
  // The strength of a pattern every one of `kept_by` demonstrations kept
  // when nothing says how likely it is by chance: Laplace's rule of
  // succession, (h + 1) / (h + 2).
  [[nodiscard]] static double pattern_strength(std::size_t kept_by);
  // A strict sequence (one generalized behavior: its members done together)
  // and a fixed position are each one such pattern.
  [[nodiscard]] double sequence_strength(UnitId unit) const;
  [[nodiscard]] double fixed_strength() const;
  // How many more demonstrations keeping a habit would make it required
  // (its chance unchanged); none for a pair without a chance, or past 1000.
  [[nodiscard]] std::optional<std::size_t> more_to_require(const Precedence& p) const;
  // Why a habit is not required, for the person who demonstrated it:
  // "kept in 5 of 5, but Bo comes first in 67% of orders by chance, given
  // the other orders: 5 are too few to call it required (strength 0.75 <
  // 0.76; 1 more keeping it would be enough)".
  [[nodiscard]] std::string why_habit(const Precedence& p) const;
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

  // Each normalized demonstration as its instances, in order.
  [[nodiscard]] const InstanceLog& demonstrations() const { return demonstrations_; }
  [[nodiscard]] const Amount& order_support() const { return order_support_; }
  [[nodiscard]] const Amount& confidence() const { return confidence_; }

  // "Sa before E".
  [[nodiscard]] std::string describe(const Precedence& p) const;
  // The told orders that are in the model (both ends demonstrated), as
  // (before, after) instances, in the order told.
  [[nodiscard]] const std::vector<std::pair<InstanceId, InstanceId>>& told_orders()
      const {
    return told_orders_;
  }

 private:
  [[nodiscard]] static Constraints with_options(const ConstraintOptions& options);
  [[nodiscard]] ConstraintStatistics count_into(const Model& model);
  [[nodiscard]] ConstraintStatistics count_into(const std::vector<Unit>& units,
                                                const UnitLog& log);
  void decide(const Model& model, const ConstraintStatistics& counts);
  static void count_units(const UnitLog& log, ConstraintStatistics& counts);
  void make_instances(const std::vector<Unit>& units, const ConstraintStatistics& counts);
  void count_demonstrations(const UnitLog& log, ConstraintStatistics* counts);
  void learn_amounts(const ConstraintStatistics& counts);
  void apply_told_requirements(const Model& model);
  void collect_told_orders(const Model& model);
  void learn_fixed_positions(const ConstraintStatistics& counts);
  void learn_pairs(const ConstraintStatistics& counts);
  void learn_choices(const Model& model);
  [[nodiscard]] std::vector<std::vector<std::pair<std::size_t, std::size_t>>>
  single_places(const std::vector<char>& is_single) const;
  void add_told_choices(const Model& model, std::vector<bool>& grouped);
  void add_choice(Choice choice, std::vector<bool>& grouped);
  void plan_instances();
  void learn_precedence();
  void close_consistently(std::vector<Precedence> candidates);
  void weigh_evidence();
  [[nodiscard]] std::vector<std::vector<bool>> orders_of_positions() const;
  void index_precedence();
  void classify(const Model& model);

  std::vector<Instance> instances_;
  std::vector<std::size_t> counts_;      // per unit
  std::vector<std::size_t> min_counts_;  // per unit
  std::vector<Choice> choices_;
  std::vector<std::pair<InstanceId, InstanceId>> exclusive_pairs_;
  std::vector<std::vector<InstanceId>> by_unit_;  // per unit, by occurrence
  std::vector<std::size_t> unit_sizes_;           // per unit
  std::vector<Precedence> precedence_;
  std::vector<Precedence> dropped_;
  std::vector<Precedence> habitual_;
  std::vector<std::vector<Precedence>> pairs_;         // [x][y]: the counts of every pair
  std::vector<std::vector<bool>> order_;               // the candidates, closed
  std::vector<std::vector<bool>> precedes_;            // [before][after]: required
  std::vector<std::vector<InstanceId>> predecessors_;  // per instance, ascending
  std::vector<std::vector<InstanceId>> successors_;    // per instance, ascending
  std::vector<FixedPosition> fixed_;
  // The told orders as (before, after) instances, and the told facts that
  // name an instance this model has not (never demonstrated, removed).
  std::vector<std::pair<InstanceId, InstanceId>> told_orders_;
  InstanceLog demonstrations_;
  const ChoicePlaces* given_places_ = nullptr;  // while learning only
  std::string class_;
  std::vector<std::string> parts_;
  Amount order_support_{1};
  Amount confidence_ = kDefaultConfidence;
};

}  // namespace precon
