// Normalizing demonstrations (Chapter 3), before any graph is built:
// repeats are aggregated (generalization 3), irrelevant behaviors removed
// (generalization 2), and always-consecutive behaviors merged into
// generalized behaviors (1.3.2).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "learn/unit_log.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/event_log.hpp"
#include "precon/task/task.hpp"
#include "precon/task/told.hpp"
#include "util/tuple_set.hpp"

namespace precon {

// Consecutive steps of one behavior that became a single step (St St St).
struct Repeat {
  std::size_t demonstration = 0;  // 0-based
  std::string behavior;
  std::vector<Amount> parts;
  Amount total;
};

// A behavior dropped for appearing in too few demonstrations.
struct Removal {
  std::string behavior;
  std::size_t demonstrations = 0;  // how many contained it
  std::size_t of = 0;              // how many there were
};

// What relevance reads to find exclusive choices among behaviors
// (docs/constraints.md, "Relevance and choices"), over behavior numbers.
// Runs are the demonstrations' steps with repeats aggregated. Every part is
// a sorted set, so shards' evidence merges exactly (merge: the unions).
struct ChoiceEvidence {
  static constexpr std::uint32_t kEnd = 0xffffffffU;  // no run before (after) it
  std::vector<std::uint32_t> repeated;  // behaviors in two runs of one demonstration
  std::vector<std::uint32_t> places;    // (behavior, before, after) triples of runs
  std::vector<std::uint32_t> together;  // (a, b) pairs, a < b, in one demonstration

  void merge(const ChoiceEvidence& other);
  friend bool operator==(const ChoiceEvidence&, const ChoiceEvidence&) = default;
};

// The evidence about the behaviors `counted` marks (per behavior number):
// their runs' places and whether one is in two runs; and the pairs of those
// `paired` marks that are in one demonstration.
[[nodiscard]] ChoiceEvidence choice_evidence(const EventLog& log,
                                             const std::vector<char>& counted,
                                             const std::vector<char>& paired);

// choice_evidence(log, candidates, candidates) of some of the log's
// demonstrations, from one pass over all of them: each tuple with the first
// two demonstrations that show it, so that the first few demonstrations'
// evidence (the tuples seen before) and all but one's (the tuples another
// demonstration shows too) are read off without counting again. For the
// choices among behaviors those demonstrations lack and do (exclusive_choices
// reads no other), it is theirs when `candidates` marks every behavior some
// demonstration of the log lacks and does: a subset's are among them.
class ChoiceSightings {
 public:
  ChoiceSightings(const EventLog& log, const std::vector<char>& candidates);
  // The evidence of demonstrations [0, count).
  [[nodiscard]] ChoiceEvidence first(std::size_t count) const;
  // The evidence of every demonstration but d.
  [[nodiscard]] ChoiceEvidence without(std::size_t d) const;

  // What the pass over the log tells it (scan_choices).
  void place(const std::array<std::uint32_t, 3>& t, std::size_t d) { places_.see(t, d); }
  void repeat(const std::array<std::uint32_t, 1>& t, std::size_t d) {
    repeated_.see(t, d);
  }
  void pair(const std::array<std::uint32_t, 2>& t, std::size_t d) { together_.see(t, d); }

 private:
  // Each part's tuples as `read` reads them off its sightings.
  template <class Read>
  [[nodiscard]] ChoiceEvidence read(const Read& read) const;

  static_assert(ChoiceEvidence::kEnd == detail::TupleSightings<3>::kLast);
  detail::TupleSightings<1> repeated_;
  detail::TupleSightings<3> places_;
  detail::TupleSightings<2> together_;
};

struct Normalized {
  std::vector<Unit> units;  // ordered by the catalogue position of the first member
  std::vector<UnitSequence> demonstrations;
  // The demonstrations after removal and aggregation, before merging.
  std::vector<std::vector<Step>> aggregated;
  std::vector<Removal> removed;
  std::vector<Repeat> repeats;
};

// What learning keeps of the normalization: everything else in Normalized
// is derived from it and the event log on demand (normalized_view).
struct CompactNormalized {
  std::vector<Unit> units;
  std::shared_ptr<UnitLog> demonstrations;  // shared with the prefix index
  std::vector<Removal> removed;
};

// Chapter 3's normalization over an event log, in the thesis's order:
// relevance, repeats, generalized behaviors. A generalized behavior is cut
// before every member Y whose preconditions were told and after every member
// a told precondition needs (docs/constraints.md, "Told facts"): the
// teacher named them on their own, and "right after" is never told.
[[nodiscard]] CompactNormalized normalize_log(const EventLog& log,
                                              const Catalogue& catalogue,
                                              const Amount& threshold,
                                              const ToldFacts& told = {});

// The behaviors some demonstration repeats back to back (the Repeats of
// normalized_view, without building the view), in catalogue order.
[[nodiscard]] std::vector<std::string> repeated_behaviors(
    const std::vector<Removal>& removed, const EventLog& log, const Catalogue& catalogue);

// The full Normalized of a compact one (aggregated steps, repeats).
[[nodiscard]] Normalized normalized_view(const std::vector<Unit>& units,
                                         const std::vector<Removal>& removed,
                                         const UnitLog& demonstrations,
                                         const EventLog& log, const Catalogue& catalogue);

// Consecutive steps of the same behavior become one step with their total.
[[nodiscard]] std::vector<Step> aggregate_repeats(
    const std::vector<Step>& steps, std::vector<std::vector<Amount>>* parts = nullptr);

// Behaviors that appear in fewer than `threshold` of the demonstrations.
[[nodiscard]] std::vector<Removal> irrelevant_behaviors(const Task& task);
[[nodiscard]] std::vector<Removal> irrelevant_behaviors(const EventLog& log,
                                                        const Catalogue& catalogue,
                                                        const Amount& threshold);

// Chains of behaviors x -> y where every x is immediately followed by y and
// every y immediately preceded by x. The thesis states only the first half;
// without the second, a demonstration where x occurs without y would be
// rewritten with a y it never had.
[[nodiscard]] std::vector<std::vector<std::string>> generalized_behaviors(
    const std::vector<std::vector<Step>>& demonstrations, const Catalogue& catalogue);

// All of the above, in the thesis's order.
[[nodiscard]] Normalized normalize(const Task& task);

// Per behavior of a catalogue of `behaviors`, how many demonstrations of
// `log` contain it (what relevance counts; the report's and the model
// file's check read it too).
[[nodiscard]] std::vector<std::size_t> demonstrations_containing(const EventLog& log,
                                                                 std::size_t behaviors);

namespace detail {

// One aggregated step: consecutive kept steps of one behavior (generalization
// 3). Removed behaviors are dropped first, so a run may span one.
struct Run {
  std::uint32_t behavior = 0;
  std::uint32_t first = 0;        // the symbol of its first step
  std::uint32_t parts_begin = 0;  // into RunReader::parts
  std::uint32_t parts = 0;        // how many steps it aggregates
  Amount total;                   // their sum
};

// Turns a demonstration into its runs, reusing its buffers between calls
// (normalization, and the report's repeats and aggregated steps).
class RunReader {
 public:
  // `removed`: per behavior, whether relevance removed it (kept as a
  // reference: it outlives the reader).
  RunReader(const EventLog& log, const std::vector<char>& removed)
      : log_(log), removed_(removed) {}
  const std::vector<Run>& read(std::size_t d) { return read(log_.demonstration(d)); }

  const std::vector<Run>& read(std::span<const std::uint32_t> demo) {
    runs_.clear();
    parts_.clear();
    for (std::uint32_t s : demo) {
      const Symbol& symbol = log_.symbol(s);
      if (removed_[symbol.behavior] != 0) continue;
      if (!runs_.empty() && runs_.back().behavior == symbol.behavior) {
        runs_.back().total += symbol.amount;
        ++runs_.back().parts;
      } else {
        runs_.push_back(Run{symbol.behavior, s, static_cast<std::uint32_t>(parts_.size()),
                            1, symbol.amount});
      }
      parts_.push_back(s);
    }
    return runs_;
  }

  [[nodiscard]] std::span<const std::uint32_t> parts(const Run& run) const {
    return {parts_.data() + run.parts_begin, run.parts};
  }

 private:
  const EventLog& log_;
  const std::vector<char>& removed_;
  std::vector<Run> runs_;
  std::vector<std::uint32_t> parts_;
};

}  // namespace detail

}  // namespace precon
