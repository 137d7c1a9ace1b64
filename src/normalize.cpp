#include "precon/normalize.hpp"

#include <algorithm>
#include <limits>

#include "precon/error.hpp"
#include "src/huge_pages.hpp"

namespace precon {
namespace {

constexpr std::uint32_t kNoSymbol = std::numeric_limits<std::uint32_t>::max();

// One aggregated step: consecutive kept steps of one behavior (generalization
// 3). Removed behaviors are dropped first, so a run may span one.
struct Run {
  std::uint32_t behavior = 0;
  std::uint32_t first = 0;        // the symbol of its first step
  std::uint32_t parts_begin = 0;  // into RunReader::parts
  std::uint32_t parts = 0;        // how many steps it aggregates
  Amount total;                   // their sum
};

// Turns a demonstration into its runs, reusing its buffers between calls.
class RunReader {
 public:
  RunReader(const EventLog& log, const std::vector<char>& removed)
      : log_(log), removed_(removed) {}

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

// The one behavior that follows (precedes) every occurrence of each behavior,
// over behavior numbers.
class NeighbourTable {
 public:
  explicit NeighbourTable(std::size_t behaviors)
      : next_(behaviors, kUnset), prev_(behaviors, kUnset) {}

  void note(std::span<const std::uint32_t> behaviors) {
    for (std::size_t i = 0; i < behaviors.size(); ++i) {
      note_neighbour(next_[behaviors[i]], i + 1 < behaviors.size()
                                              ? static_cast<int>(behaviors[i + 1])
                                              : kNone);
      note_neighbour(prev_[behaviors[i]],
                     i > 0 ? static_cast<int>(behaviors[i - 1]) : kNone);
    }
  }

  // Chains x -> y where each is the other's only neighbour on that side,
  // ordered by their first behavior's number.
  [[nodiscard]] std::vector<std::vector<std::uint32_t>> chains() const {
    const std::size_t n = next_.size();
    std::vector<int> link(n, kNone);
    std::vector<char> has_incoming(n, 0);
    for (std::size_t x = 0; x < n; ++x) {
      int y = next_[x];
      if (y < 0 || y == static_cast<int>(x) || prev_[y] != static_cast<int>(x)) continue;
      link[x] = y;
      has_incoming[y] = 1;
    }
    std::vector<std::vector<std::uint32_t>> out;
    for (std::size_t start = 0; start < n; ++start) {
      if (link[start] == kNone || has_incoming[start] != 0) continue;
      std::vector<std::uint32_t> chain{static_cast<std::uint32_t>(start)};
      for (int at = link[start]; at != kNone; at = link[at]) {
        chain.push_back(static_cast<std::uint32_t>(at));
      }
      out.push_back(std::move(chain));
    }
    return out;
  }

 private:
  static constexpr int kUnset = -2;  // no occurrence seen yet
  static constexpr int kNone = -1;   // occurrences disagree, or one has no neighbour

  static void note_neighbour(int& slot, int neighbour) {
    if (slot == kUnset) {
      slot = neighbour;
    } else if (slot != neighbour) {
      slot = kNone;
    }
  }

  std::vector<int> next_;
  std::vector<int> prev_;
};

std::string join(const std::vector<std::string>& parts, char separator) {
  std::string out;
  for (const auto& part : parts) {
    if (!out.empty()) out += separator;
    out += part;
  }
  return out;
}

std::vector<char> removed_mask(const std::vector<Removal>& removed,
                               const Catalogue& catalogue) {
  std::vector<char> mask(catalogue.behaviors().size(), 0);
  for (const auto& r : removed) mask[*catalogue.index_of(r.behavior)] = 1;
  return mask;
}

// Where each behavior sits in the units.
struct Membership {
  std::uint32_t unit = kNoSymbol;
  std::uint32_t member = 0;
};

// The units: the generalized behaviors, and every other kept behavior seen
// on its own, in catalogue order of their first member.
std::vector<Unit> make_units(const std::vector<std::vector<std::uint32_t>>& chains,
                             const std::vector<char>& seen, const Catalogue& catalogue,
                             std::vector<Membership>& membership) {
  const auto& behaviors = catalogue.behaviors();
  std::vector<int> chain_of(behaviors.size(), -1);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    for (std::uint32_t b : chains[c]) chain_of[b] = static_cast<int>(c);
  }
  std::vector<Unit> units;
  membership.assign(behaviors.size(), Membership{});
  auto add_unit = [&](const std::vector<std::uint32_t>& members) {
    Unit unit;
    for (std::uint32_t m = 0; m < members.size(); ++m) {
      membership[members[m]] = Membership{static_cast<std::uint32_t>(units.size()), m};
      unit.members.push_back(behaviors[members[m]].id);
    }
    unit.id = join(unit.members, '+');
    units.push_back(std::move(unit));
  };
  for (std::uint32_t b = 0; b < behaviors.size(); ++b) {
    if (seen[b] == 0) continue;
    if (chain_of[b] < 0) {
      add_unit({b});
    } else if (chains[chain_of[b]].front() == b) {
      add_unit(chains[chain_of[b]]);
    }
  }
  return units;
}

// Rewrites runs as unit symbols, counting the demonstrations each unit is in.
class UnitWriter {
 public:
  UnitWriter(const EventLog& log, std::vector<Unit>& units,
             const std::vector<Membership>& membership, UnitLog& out)
      : units_(units),
        membership_(membership),
        out_(out),
        single_(log.symbol_count(), kNoSymbol),
        last_demo_(units.size(), kNoSymbol) {}

  void write(const std::vector<Run>& runs, std::uint32_t demo) {
    for (std::size_t i = 0; i < runs.size();) {
      Membership m = membership_[runs[i].behavior];
      if (m.member != 0)
        throw Error("internal: generalized behavior split in a demonstration");
      std::size_t members = units_[m.unit].members.size();
      if (i + members > runs.size())
        throw Error("internal: generalized behavior cut short in a demonstration");
      out_.push(symbol_of(m.unit, runs.data() + i, members));
      if (last_demo_[m.unit] != demo) {
        last_demo_[m.unit] = demo;
        ++units_[m.unit].demonstrations;
      }
      i += members;
    }
    out_.end_demonstration();
  }

 private:
  std::uint32_t symbol_of(std::uint32_t unit, const Run* runs, std::size_t members) {
    // Most unit steps are one plain step: remembered by its event symbol.
    bool plain = members == 1 && runs[0].parts == 1;
    if (plain && single_[runs[0].first] != kNoSymbol) return single_[runs[0].first];
    scratch_.unit = unit;
    scratch_.amounts.clear();
    for (std::size_t k = 0; k < members; ++k) scratch_.amounts.push_back(runs[k].total);
    std::uint32_t symbol = out_.intern(scratch_);
    if (plain) single_[runs[0].first] = symbol;
    return symbol;
  }

  std::vector<Unit>& units_;
  const std::vector<Membership>& membership_;
  UnitLog& out_;
  std::vector<std::uint32_t> single_;     // event symbol -> unit symbol
  std::vector<std::uint32_t> last_demo_;  // per unit
  UnitStep scratch_;
};

std::span<const std::uint32_t> behaviors_of(const std::vector<Run>& runs,
                                            std::vector<std::uint32_t>& out) {
  out.clear();
  for (const auto& run : runs) out.push_back(run.behavior);
  return out;
}

}  // namespace

std::size_t UnitLog::StepHash::operator()(const UnitStep& step) const noexcept {
  std::uint64_t h = step.unit;
  for (const auto& a : step.amounts) {
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(a.num());
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(a.den());
  }
  return static_cast<std::size_t>(h ^ (h >> 29));
}

void UnitLog::reserve_steps(std::size_t steps, std::size_t demonstrations) {
  starts_.reserve(demonstrations + 1);
  detail::reserve_on_huge_pages(steps_, steps);
}

std::uint32_t UnitLog::intern(const UnitStep& step) {
  auto it = symbol_ids_.find(step);
  if (it != symbol_ids_.end()) return it->second;
  auto symbol = static_cast<std::uint32_t>(symbols_.size());
  symbols_.push_back(step);
  symbol_ids_.emplace(step, symbol);
  return symbol;
}

UnitSequence UnitLog::sequence(std::size_t d) const {
  UnitSequence out;
  for (std::uint32_t s : demonstration(d)) out.push_back(symbols_[s]);
  return out;
}

std::vector<Step> aggregate_repeats(const std::vector<Step>& steps,
                                    std::vector<std::vector<Amount>>* parts) {
  std::vector<Step> out;
  if (parts != nullptr) parts->clear();
  for (const auto& step : steps) {
    if (!out.empty() && out.back().behavior == step.behavior) {
      out.back().amount += step.amount;
      if (parts != nullptr) parts->back().push_back(step.amount);
    } else {
      out.push_back(step);
      if (parts != nullptr) parts->push_back({step.amount});
    }
  }
  return out;
}

std::vector<Removal> irrelevant_behaviors(const Task& task) {
  return irrelevant_behaviors(event_log_of(task), task.catalogue, task.threshold);
}

std::vector<Removal> irrelevant_behaviors(const EventLog& log, const Catalogue& catalogue,
                                          const Amount& threshold) {
  const std::size_t total = log.demonstration_count();
  const auto& behaviors = catalogue.behaviors();
  // One pass: how many demonstrations contain each catalogue behavior.
  std::vector<std::size_t> containing(behaviors.size(), 0);
  std::vector<std::size_t> last_demo(behaviors.size(), total);
  for (std::size_t d = 0; d < total; ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      std::uint32_t b = log.symbol(s).behavior;
      if (last_demo[b] == d) continue;
      last_demo[b] = d;
      ++containing[b];
    }
  }
  std::vector<Removal> removed;
  for (std::size_t b = 0; b < behaviors.size(); ++b) {
    if (containing[b] == 0) continue;  // never demonstrated: nothing to remove
    if (Amount(static_cast<std::int64_t>(containing[b]),
               static_cast<std::int64_t>(total)) < threshold) {
      removed.push_back(Removal{behaviors[b].id, containing[b], total});
    }
  }
  return removed;
}

std::vector<std::vector<std::string>> generalized_behaviors(
    const std::vector<std::vector<Step>>& demonstrations, const Catalogue& catalogue) {
  // Behaviors outside the catalogue are numbered after it.
  StringMap<std::uint32_t> number;
  std::vector<std::string> names;
  for (const auto& spec : catalogue.behaviors()) {
    number.emplace(spec.id, static_cast<std::uint32_t>(names.size()));
    names.push_back(spec.id);
  }
  std::vector<std::vector<std::uint32_t>> numbered;
  for (const auto& demo : demonstrations) {
    numbered.emplace_back();
    for (const auto& step : demo) {
      auto [it, inserted] =
          number.try_emplace(step.behavior, static_cast<std::uint32_t>(names.size()));
      if (inserted) names.push_back(step.behavior);
      numbered.back().push_back(it->second);
    }
  }
  NeighbourTable table(names.size());
  for (const auto& demo : numbered) table.note(demo);
  std::vector<std::vector<std::string>> chains;
  for (const auto& chain : table.chains()) {
    chains.emplace_back();
    for (std::uint32_t b : chain) chains.back().push_back(names[b]);
  }
  return chains;
}

CompactNormalized normalize_log(const EventLog& log, const Catalogue& catalogue,
                                const Amount& threshold) {
  CompactNormalized out;
  out.removed = irrelevant_behaviors(log, catalogue, threshold);
  std::vector<char> removed = removed_mask(out.removed, catalogue);
  RunReader reader(log, removed);
  std::vector<std::uint32_t> behaviors;

  // Generalized behaviors are found on the aggregated demonstrations.
  NeighbourTable neighbours(catalogue.behaviors().size());
  std::vector<char> seen(catalogue.behaviors().size(), 0);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    neighbours.note(behaviors_of(reader.read(log.demonstration(d)), behaviors));
    for (std::uint32_t b : behaviors) seen[b] = 1;
  }
  std::vector<Membership> membership;
  out.units = make_units(neighbours.chains(), seen, catalogue, membership);

  out.demonstrations = std::make_shared<UnitLog>();
  out.demonstrations->reserve_steps(log.step_count(), log.demonstration_count());
  UnitWriter writer(log, out.units, membership, *out.demonstrations);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    writer.write(reader.read(log.demonstration(d)), static_cast<std::uint32_t>(d));
  }
  return out;
}

Normalized normalized_view(const std::vector<Unit>& units,
                           const std::vector<Removal>& removed,
                           const UnitLog& demonstrations, const EventLog& log,
                           const Catalogue& catalogue) {
  Normalized out;
  out.units = units;
  out.removed = removed;
  std::vector<char> mask = removed_mask(removed, catalogue);
  RunReader reader(log, mask);
  const auto& behaviors = catalogue.behaviors();
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    out.demonstrations.push_back(demonstrations.sequence(d));
    std::vector<Step> aggregated;
    for (const Run& run : reader.read(log.demonstration(d))) {
      const std::string& behavior = behaviors[run.behavior].id;
      aggregated.push_back(Step{behavior, run.total, {}});
      if (run.parts < 2) continue;
      Repeat repeat{d, behavior, {}, run.total};
      for (std::uint32_t s : reader.parts(run))
        repeat.parts.push_back(log.symbol(s).amount);
      out.repeats.push_back(std::move(repeat));
    }
    out.aggregated.push_back(std::move(aggregated));
  }
  return out;
}

Normalized normalize(const Task& task) {
  EventLog log = event_log_of(task);
  CompactNormalized compact = normalize_log(log, task.catalogue, task.threshold);
  return normalized_view(compact.units, compact.removed, *compact.demonstrations, log,
                         task.catalogue);
}

}  // namespace precon
