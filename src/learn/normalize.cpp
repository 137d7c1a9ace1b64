#include "learn/normalize.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <set>

#include "learn/shard.hpp"
#include "precon/util/error.hpp"
#include "util/huge_pages.hpp"
#include "util/strings.hpp"
#include "util/tuple_set.hpp"

namespace precon {
namespace {

using detail::Run;
using detail::RunReader;

constexpr std::uint32_t kNoSymbol = std::numeric_limits<std::uint32_t>::max();

// The one behavior that follows (precedes) every occurrence of each behavior,
// over behavior numbers (ShardNeighbours: a shard's table, or a merge).
class NeighbourTable {
 public:
  explicit NeighbourTable(std::size_t behaviors)
      : next_(behaviors, kUnset), prev_(behaviors, kUnset) {}

  // Behavior x immediately followed by y, where either may be kNone: the
  // start or the end of a demonstration.
  void note_pair(int x, int y) {
    if (x != kNone) note_neighbour(next_[x], y);
    if (y != kNone) note_neighbour(prev_[y], x);
  }

  void note(std::span<const std::uint32_t> behaviors) {
    int previous = kNone;
    for (std::uint32_t b : behaviors) {
      note_pair(previous, static_cast<int>(b));
      previous = static_cast<int>(b);
    }
    if (previous != kNone) note_pair(previous, kNone);
  }

  // Chains x -> y where each is the other's only neighbour on that side,
  // ordered by their first behavior's number.
  [[nodiscard]] std::vector<std::vector<std::uint32_t>> chains() const {
    return chains_of(next_, prev_);
  }

  [[nodiscard]] static std::vector<std::vector<std::uint32_t>> chains_of(
      const std::vector<int>& next, const std::vector<int>& prev) {
    const std::size_t n = next.size();
    std::vector<int> link(n, kNone);
    std::vector<char> has_incoming(n, 0);
    for (std::size_t x = 0; x < n; ++x) {
      int y = next[x];
      if (y < 0 || y == static_cast<int>(x) || prev[y] != static_cast<int>(x)) continue;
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

  // The table as a shard's statistics.
  void move_to(ShardNeighbours& out) {
    out.next = std::move(next_);
    out.prev = std::move(prev_);
  }

  static constexpr int kNone = ShardNeighbours::kNone;  // occurrences disagree, or one
                                                        // has no neighbour
 private:
  static constexpr int kUnset = ShardNeighbours::kUnset;  // no occurrence seen yet

  // Without branches: once behaviors disagree, which one comes next is
  // unpredictable.
  static void note_neighbour(int& slot, int neighbour) {
    slot = slot == kUnset || slot == neighbour ? neighbour : kNone;
  }

  std::vector<int> next_;
  std::vector<int> prev_;
};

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
// The chains cut before every member whose preconditions were told and
// after every member a told precondition needs.
std::vector<std::vector<std::uint32_t>> cut_by_told(
    const std::vector<std::vector<std::uint32_t>>& chains, const Catalogue& catalogue,
    const ToldFacts& told) {
  if (told.preconditions.empty()) return chains;
  const auto& behaviors = catalogue.behaviors();
  std::set<std::string> needed;
  for (const auto& p : told.preconditions) {
    for (const auto& x : p.needs) needed.insert(x.id);
  }
  std::vector<std::vector<std::uint32_t>> out;
  for (const auto& chain : chains) {
    out.emplace_back();
    for (std::size_t m = 0; m < chain.size(); ++m) {
      // Told preconditions say what comes before, never "right after": a
      // told member starts a unit of its own, and a told need ends one (what
      // needs it may come right after it).
      if (m > 0 && (told.preconditions_of(behaviors[chain[m]].id) != nullptr ||
                    needed.count(behaviors[chain[m - 1]].id) != 0))
        out.emplace_back();
      out.back().push_back(chain[m]);
    }
  }
  std::erase_if(out, [](const auto& c) { return c.size() < 2; });
  return out;
}

std::vector<Unit> make_units(const std::vector<std::vector<std::uint32_t>>& all_chains,
                             const std::vector<char>& seen, const Catalogue& catalogue,
                             const ToldFacts& told, std::vector<Membership>& membership) {
  const std::vector<std::vector<std::uint32_t>> chains =
      cut_by_told(all_chains, catalogue, told);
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
    unit.id = join(unit.members, "+");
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

constexpr std::uint32_t kRemoved = kNoSymbol;

// The behavior of each event symbol: what a pass over the log reads per step
// (4 bytes, where a Symbol holds an amount too).
std::vector<std::uint32_t> behaviors_of_symbols(const EventLog& log) {
  std::vector<std::uint32_t> behavior_of(log.symbol_count());
  for (std::uint32_t s = 0; s < behavior_of.size(); ++s)
    behavior_of[s] = log.symbol(s).behavior;
  return behavior_of;
}

// Marks the symbols of removed behaviors kRemoved in `behavior_of`.
void mark_removed(std::vector<std::uint32_t>& behavior_of,
                  const std::vector<char>& removed) {
  for (std::uint32_t& b : behavior_of) {
    if (removed[b] != 0) b = kRemoved;
  }
}

// Generalization 3 and the neighbours of generalized behaviors in one pass:
// the behaviors of a demonstration's kept steps, each run of one behavior
// noted once.
void note_aggregated(NeighbourTable& table, std::span<const std::uint32_t> demo,
                     const std::vector<std::uint32_t>& kept) {
  int previous = NeighbourTable::kNone;
  for (std::uint32_t s : demo) {
    std::uint32_t b = kept[s];
    if (b == kRemoved || static_cast<int>(b) == previous) continue;
    table.note_pair(previous, static_cast<int>(b));
    previous = static_cast<int>(b);
  }
  if (previous != NeighbourTable::kNone) table.note_pair(previous, NeighbourTable::kNone);
}

// The unit steps already met, by the event symbols they were made of: a unit
// step's events (its members' runs in order) determine it, so a step read
// before is found in one lookup per event, without summing amounts or
// hashing a UnitStep. Node 0 is the empty sequence.
class UnitStepTrie {
 public:
  static constexpr std::uint32_t kRoot = 0;
  static constexpr std::uint32_t kUntracked = kNoSymbol;

  explicit UnitStepTrie(std::size_t event_symbols)
      : events_(event_symbols),
        dense_nodes_(std::max<std::size_t>(
            1, kDenseEntries / std::max<std::size_t>(1, event_symbols))),
        dense_(event_symbols, kUntracked),
        symbols_(1, kNoSymbol) {}

  // The node for `node`'s events followed by `event`, made when new;
  // kUntracked once the trie is full (the caller then interns the step from
  // its amounts).
  [[nodiscard]] std::uint32_t child(std::uint32_t node, std::uint32_t event) {
    if (node == kUntracked) return kUntracked;
    if (node < dense_nodes_) {
      const std::size_t at = node * events_ + event;
      if (dense_[at] == kUntracked) {
        const std::uint32_t made = make_node();  // may grow dense_
        dense_[at] = made;
      }
      return dense_[at];
    }
    std::uint64_t key = (static_cast<std::uint64_t>(node) << 32) | event;
    std::size_t at = slot_of(key);
    if (keys_[at] == key) return values_[at];
    std::uint32_t made = make_node();
    if (made == kUntracked) return kUntracked;
    keys_[at] = key;
    values_[at] = made;
    if (++used_ * 2 > keys_.size()) grow();
    return made;
  }

  // The unit symbol of the step at `node` (kNoSymbol until set).
  [[nodiscard]] std::uint32_t& symbol(std::uint32_t node) { return symbols_[node]; }

 private:
  // Unit steps with long runs of parts could make a node per event; past
  // this many the rest are interned from their amounts, at the old cost.
  static constexpr std::size_t kMaxNodes = std::size_t{1} << 16;

  std::uint32_t make_node() {
    if (symbols_.size() >= kMaxNodes) return kUntracked;
    symbols_.push_back(kNoSymbol);
    if (symbols_.size() <= dense_nodes_)
      dense_.resize(dense_.size() + events_, kUntracked);
    return static_cast<std::uint32_t>(symbols_.size() - 1);
  }

  [[nodiscard]] std::size_t slot_of(std::uint64_t key) const {
    std::size_t mask = keys_.size() - 1;
    std::size_t at = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> 40) & mask;
    while (keys_[at] != 0 && keys_[at] != key) at = (at + 1) & mask;
    return at;
  }

  void grow() {
    std::vector<std::uint64_t> keys(keys_.size() * 2, 0);
    std::vector<std::uint32_t> values(keys.size());
    keys.swap(keys_);
    values.swap(values_);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (keys[i] == 0) continue;
      std::size_t at = slot_of(keys[i]);
      keys_[at] = keys[i];
      values_[at] = values[i];
    }
  }

  // The first nodes' children in a row per node, by event symbol (a load,
  // where the hash table's probe is a hash and a cache miss: the events
  // after a prefix are few, but amounts make them vary); the rest in the
  // table.
  static constexpr std::size_t kDenseEntries = std::size_t{1} << 18;
  std::size_t events_;       // event symbols: a row's length
  std::size_t dense_nodes_;  // nodes with a row
  std::vector<std::uint32_t> dense_;
  std::vector<std::uint64_t> keys_ =
      std::vector<std::uint64_t>(64, 0);  // node << 32 | event, 0 empty
  std::vector<std::uint32_t> values_ = std::vector<std::uint32_t>(64);
  std::size_t used_ = 0;
  std::vector<std::uint32_t> symbols_;  // per node
};

// Rewrites each demonstration's kept steps as unit symbols (a unit step being
// a generalized behavior's members, or a lone behavior, each with the total
// of its run of steps), counting the demonstrations each unit is in.
class UnitWriter {
 public:
  UnitWriter(const EventLog& log, const std::vector<std::uint32_t>& kept,
             std::vector<Unit>& units, const std::vector<Membership>& membership,
             UnitLog& out)
      : log_(log),
        kept_(kept),
        units_(units),
        membership_(membership),
        out_(out),
        trie_(log.symbol_count()),
        single_(log.symbol_count(), kNoSymbol),
        last_demo_(units.size(), kNoSymbol) {
    for (const auto& unit : units) member_counts_.push_back(unit.members.size());
  }

  // One demonstration's unit steps, each read as its members' runs in one
  // loop over the events (a run: the kept events of one behavior, removed
  // ones between them skipped), then appended to the log in one piece: the
  // state of a step is in locals, not a member per event, and no event is
  // copied aside (a new step's amounts are summed from the demonstration).
  void write(std::span<const std::uint32_t> demo, std::uint32_t d) {
    if (symbols_.size() < demo.size()) symbols_.resize(demo.size());
    std::size_t written = 0;
    const std::uint32_t* p = demo.data();
    const std::uint32_t* const end = p + demo.size();
    while (true) {
      while (p != end && kept_[*p] == kRemoved) count_removed(*p++, d);
      if (p == end) break;
      const std::uint32_t* const start = p;
      std::uint32_t behavior = kept_[*p];
      Membership m = membership_[behavior];
      if (m.member != 0)
        throw InternalError("generalized behavior split in a demonstration");
      const std::uint32_t unit = m.unit;
      const std::size_t members = member_counts_[unit];
      if (members == 1 &&
          (p + 1 == end || (kept_[p[1]] != behavior && kept_[p[1]] != kRemoved))) {
        // A lone behavior's step of one event, most of a log's: its symbol
        // by the event, one load, where the trie's walk keeps its node in
        // memory across the loop. Made from its amount the first time (no
        // trie node: a second call of child() would take it out of line).
        std::uint32_t& single = single_[*p];
        if (single == kNoSymbol)
          single = unit_symbol(UnitStepTrie::kUntracked, unit, {p, p + 1});
        symbols_[written++] = single;
        ++p;
        count_in(unit, d);
        continue;
      }
      std::uint32_t node = UnitStepTrie::kRoot;
      for (std::uint32_t member = 0;; ++member) {
        for (; p != end; ++p) {
          const std::uint32_t b = kept_[*p];
          if (b == kRemoved) {
            count_removed(*p, d);
            continue;
          }
          if (b != behavior) break;
          node = trie_.child(node, *p);
        }
        if (member + 1 == members) break;
        if (p == end)
          throw InternalError("generalized behavior cut short in a demonstration");
        behavior = kept_[*p];
        m = membership_[behavior];
        if (m.unit != unit || m.member != member + 1)
          throw InternalError("generalized behavior split in a demonstration");
      }
      symbols_[written++] = unit_symbol(node, unit, {start, p});
      count_in(unit, d);
    }
    out_.push_all(symbols_.data(), symbols_.data() + written);
    out_.end_demonstration();
  }

  // Per behavior of the log's catalogue, the demonstrations with it, for
  // the removed ones (0 for the rest): what relevance counted when it
  // removed them, seen in the same pass (a model file's check of its
  // removals needs nothing else; a second pass was a twelfth of loading).
  [[nodiscard]] const std::vector<std::size_t>& removed_containing() const {
    return removed_containing_;
  }

 private:
  // Demonstration d has `unit`: counted once.
  void count_in(std::uint32_t unit, std::uint32_t d) {
    if (last_demo_[unit] != d) {
      last_demo_[unit] = d;
      ++units_[unit].demonstrations;
    }
  }

  // Demonstration d has the removed event `e`'s behavior: counted once.
  void count_removed(std::uint32_t e, std::uint32_t d) {
    const std::uint32_t b = log_.symbol(e).behavior;
    if (b >= removed_containing_.size()) {
      removed_containing_.resize(b + 1, 0);
      removed_last_.resize(b + 1, kNoSymbol);
    }
    if (removed_last_[b] != d) {
      removed_last_[b] = d;
      ++removed_containing_[b];
    }
  }

  // The symbol of the unit step of `unit` made of `events` (kept and
  // removed), whose trie node is `node`.
  std::uint32_t unit_symbol(std::uint32_t node, std::uint32_t unit,
                            std::span<const std::uint32_t> events) {
    if (node != UnitStepTrie::kUntracked && trie_.symbol(node) != kNoSymbol)
      return trie_.symbol(node);
    scratch_.unit = unit;
    scratch_.amounts.clear();
    std::uint32_t behavior = kNoSymbol;
    for (std::uint32_t e : events) {
      if (kept_[e] == kRemoved) continue;
      const Symbol& symbol = log_.symbol(e);
      if (symbol.behavior == behavior) {
        scratch_.amounts.back() += symbol.amount;
      } else {
        scratch_.amounts.push_back(symbol.amount);
        behavior = symbol.behavior;
      }
    }
    std::uint32_t made = out_.intern(scratch_);
    if (node != UnitStepTrie::kUntracked) trie_.symbol(node) = made;
    return made;
  }

  const EventLog& log_;
  const std::vector<std::uint32_t>& kept_;
  std::vector<Unit>& units_;
  const std::vector<Membership>& membership_;
  UnitLog& out_;
  UnitStepTrie trie_;
  std::vector<std::uint32_t> single_;       // per event symbol: its step alone, once made
  std::vector<std::size_t> member_counts_;  // per unit
  std::vector<std::uint32_t> last_demo_;    // per unit
  std::vector<std::uint32_t> symbols_;      // the demonstration's unit steps
  UnitStep scratch_;
  std::vector<std::size_t> removed_containing_;  // per log behavior
  std::vector<std::uint32_t> removed_last_;      // per log behavior
};

// The kept behaviors some demonstration has.
std::vector<char> seen_of(const std::vector<std::uint32_t>& kept, std::size_t behaviors) {
  std::vector<char> seen(behaviors, 0);
  for (std::uint32_t b : kept) {
    if (b != kRemoved) seen[b] = 1;
  }
  return seen;
}

// Notes every demonstration's aggregated kept behaviors.
NeighbourTable neighbours_in(const EventLog& log, const std::vector<std::uint32_t>& kept,
                             std::size_t behaviors) {
  NeighbourTable table(behaviors);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    note_aggregated(table, log.demonstration(d), kept);
  return table;
}

// The log's demonstrations as unit steps, counting into `units`.
std::shared_ptr<UnitLog> write_unit_log(
    const EventLog& log, const std::vector<std::uint32_t>& kept, std::vector<Unit>& units,
    const std::vector<Membership>& membership,
    std::vector<std::size_t>* removed_containing = nullptr, LogRoom room = {}) {
  auto out = std::make_shared<UnitLog>();
  out->reserve_steps(std::max(room.steps, log.step_count()),
                     std::max(room.demonstrations, log.demonstration_count()));
  UnitWriter writer(log, kept, units, membership, *out);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    try {
      writer.write(log.demonstration(d), static_cast<std::uint32_t>(d));
    } catch (const InputError& e) {
      // A total that overflows (the sum of a repeat) is the demonstration's
      // fault: say which, by its line (the file is the caller's to add).
      if (!e.where().file.empty() || e.where().line > 0) throw;
      std::string_view case_id = log.case_id(d);
      throw InputError(
          "demonstration " + std::to_string(d + 1) +
              (case_id.empty() ? "" : " (case '" + std::string(case_id) + "')") +
              ": the total of a repeated behavior: " + e.message(),
          Location{"", log.line(d), 0});
    }
  }
  if (removed_containing != nullptr) *removed_containing = writer.removed_containing();
  return out;
}

// Each symbol of a shard's log: its behavior in the plan's catalogue, or
// kRemoved.
std::vector<std::uint32_t> kept_in(const LoggedTask& shard, const ShardPlan& plan) {
  const auto& local = shard.header.catalogue.behaviors();
  const Catalogue& catalogue = plan.header.catalogue;
  std::vector<char> removed = removed_mask(plan.removed, catalogue);
  std::vector<std::uint32_t> global(local.size(), kRemoved);
  for (std::size_t b = 0; b < local.size(); ++b) {
    auto at = catalogue.index_of(local[b].id);
    if (!at) {
      throw InputError("behavior '" + local[b].id +
                       "' of a shard is not in the plan's catalogue");
    }
    if (removed[*at] == 0) global[b] = static_cast<std::uint32_t>(*at);
  }
  std::vector<std::uint32_t> kept = behaviors_of_symbols(shard.log);
  for (std::uint32_t& b : kept) b = global[b];
  return kept;
}

// Where each behavior sits in `units`; throws InputError when a behavior is
// not in the catalogue or in two units.
std::vector<Membership> membership_of(const std::vector<Unit>& units,
                                      const Catalogue& catalogue) {
  std::vector<Membership> membership(catalogue.behaviors().size(), Membership{});
  for (std::uint32_t u = 0; u < units.size(); ++u) {
    for (std::uint32_t m = 0; m < units[u].members.size(); ++m) {
      auto at = catalogue.index_of(units[u].members[m]);
      if (!at || membership[*at].unit != kNoSymbol) {
        throw InputError("unit '" + units[u].id +
                         "': a member not in the catalogue, or in two units");
      }
      membership[*at] = Membership{u, m};
    }
  }
  return membership;
}

// A flat list of K-tuples as tuples, and back: sets of places and pairs.
template <std::size_t K>
std::vector<std::array<std::uint32_t, K>> tuples_of(
    const std::vector<std::uint32_t>& flat) {
  std::vector<std::array<std::uint32_t, K>> out(flat.size() / K);
  for (std::size_t i = 0; i < out.size(); ++i)
    std::copy_n(flat.begin() + static_cast<std::ptrdiff_t>(i * K), K, out[i].begin());
  return out;
}

template <std::size_t K>
std::vector<std::uint32_t> flat_of(std::vector<std::array<std::uint32_t, K>> tuples) {
  std::sort(tuples.begin(), tuples.end());
  tuples.erase(std::unique(tuples.begin(), tuples.end()), tuples.end());
  std::vector<std::uint32_t> out;
  out.reserve(tuples.size() * K);
  for (const auto& t : tuples) out.insert(out.end(), t.begin(), t.end());
  return out;
}

// In one pass over the two when each is in order, as the evidence counted
// or merged before is (eval's folds merge the evidence of many blocks, one
// at a time: sorting the whole union again at each was most of eval on a
// log with choices); sorted otherwise.
template <std::size_t K>
std::vector<std::uint32_t> union_of(const std::vector<std::uint32_t>& a,
                                    const std::vector<std::uint32_t>& b) {
  if (detail::strictly_ordered<K>(a) && detail::strictly_ordered<K>(b))
    return detail::merged_in_order<K>(a, b);
  auto tuples = tuples_of<K>(a);
  auto more = tuples_of<K>(b);
  tuples.insert(tuples.end(), more.begin(), more.end());
  return flat_of<K>(std::move(tuples));
}

// The exclusive choices among behaviors, as the constraint model finds them
// among units (docs/constraints.md, "Relevance and choices"): behaviors some
// demonstration lacks, done in one run wherever they are done, never in one
// demonstration and in the same place (the same behaviors right before and
// after them in some demonstration of each). In catalogue order, each opens
// a choice and takes every later one exclusive with all it took; a choice
// of one-offs only (each option in one demonstration) is none.
// A told not_alternatives pair is never one (the teacher said no).
std::vector<std::vector<std::uint32_t>> exclusive_choices(
    std::span<const std::size_t> containing, std::size_t total,
    const ChoiceEvidence& evidence, const Catalogue& catalogue, const ToldFacts* told) {
  const std::size_t n = containing.size();
  std::vector<char> candidate = choice_candidates(containing, total);
  for (std::uint32_t b : evidence.repeated) {
    if (b < n) candidate[b] = 0;
  }
  std::vector<std::vector<std::array<std::uint32_t, 2>>> places(n);
  for (const auto& [b, before, after] : tuples_of<3>(evidence.places)) {
    if (b < n && candidate[b] != 0) places[b].push_back({before, after});
  }
  const auto together = tuples_of<2>(evidence.together);
  const auto& behaviors = catalogue.behaviors();
  auto exclusive = [&](std::uint32_t a, std::uint32_t b) {
    if (told != nullptr && a < behaviors.size() && b < behaviors.size() &&
        told->told_not_alternatives(behaviors[a].id, behaviors[b].id))
      return false;
    if (std::binary_search(together.begin(), together.end(),
                           std::array{std::min(a, b), std::max(a, b)}))
      return false;
    return std::any_of(places[a].begin(), places[a].end(), [&](const auto& place) {
      return std::binary_search(places[b].begin(), places[b].end(), place);
    });
  };
  std::vector<std::vector<std::uint32_t>> out;
  std::vector<char> grouped(n, 0);
  for (std::uint32_t b = 0; b < n; ++b) {
    if (candidate[b] == 0 || grouped[b] != 0 || places[b].empty()) continue;
    std::vector<std::uint32_t> options{b};
    for (std::uint32_t c = b + 1; c < n; ++c) {
      if (candidate[c] == 0 || grouped[c] != 0) continue;
      if (std::all_of(options.begin(), options.end(),
                      [&](std::uint32_t o) { return exclusive(o, c); }))
        options.push_back(c);
    }
    if (options.size() < 2) continue;
    for (std::uint32_t o : options) grouped[o] = 1;
    // One-off steps at one place (a different one each time) are noise, not
    // alternatives: some option must recur.
    if (std::none_of(options.begin(), options.end(),
                     [&](std::uint32_t o) { return containing[o] >= 2; }))
      continue;
    out.push_back(std::move(options));
  }
  return out;
}

// Relevance over a whole log: the plain rule, and when it removes something,
// again with the choices (their evidence read only then).
std::vector<Removal> relevance_removals(const EventLog& log, const Catalogue& catalogue,
                                        const Amount& threshold,
                                        const ToldFacts* told = nullptr) {
  const std::size_t total = log.demonstration_count();
  std::vector<std::size_t> containing =
      demonstrations_containing(log, catalogue.behaviors().size());
  std::vector<Removal> removed =
      removals_of(containing, total, catalogue, threshold, nullptr, told);
  if (removed.empty()) return removed;
  std::vector<char> candidates = choice_candidates(containing, total);
  ChoiceEvidence evidence = choice_evidence(log, candidates, candidates);
  return removals_of(containing, total, catalogue, threshold, &evidence, told);
}

// The demonstrations that make each told choice, for its options: the sum
// of its options' (a demonstration that does two of them breaks what was
// told and is reported, told_breaks; counted for each, at most all).
void judge_told_choices(std::span<const std::size_t> containing, std::size_t total,
                        const Catalogue& catalogue, const ToldFacts& told,
                        std::vector<std::size_t>& judged) {
  for (const ToldGroup& group : told.alternatives) {
    std::vector<std::size_t> options;
    std::size_t made = 0;
    for (const ToldName& name : group.behaviors) {
      const auto index = catalogue.index_of(name.id);
      if (!index || *index >= containing.size()) continue;
      options.push_back(*index);
      made += containing[*index];
    }
    made = std::min(made, total);
    for (std::size_t o : options) judged[o] = std::max(judged[o], made);
  }
}

}  // namespace

void ChoiceEvidence::merge(const ChoiceEvidence& other) {
  repeated = union_of<1>(repeated, other.repeated);
  places = union_of<3>(places, other.places);
  together = union_of<2>(together, other.together);
}

std::vector<char> choice_candidates(std::span<const std::size_t> containing,
                                    std::size_t demonstrations) {
  std::vector<char> out(containing.size(), 0);
  for (std::size_t b = 0; b < containing.size(); ++b)
    out[b] = static_cast<char>(containing[b] > 0 && containing[b] < demonstrations);
  return out;
}

namespace {

// The pass choice_evidence makes: each demonstration's runs, and for the
// behaviors `counted` marks their places (sink.place) and second runs
// (sink.repeat), for those `paired` marks each pair in one demonstration
// (sink.pair), with the demonstration's number.
template <class Sink>
void scan_choices(const EventLog& log, const std::vector<char>& counted,
                  const std::vector<char>& paired, Sink& sink) {
  const std::vector<std::uint32_t> behavior_of = behaviors_of_symbols(log);
  std::vector<std::uint32_t> runs;
  std::vector<char> seen(counted.size(), 0);
  std::vector<std::uint32_t> present;  // the paired behaviors of one demonstration
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    runs.clear();
    for (std::uint32_t s : log.demonstration(d)) {
      if (runs.empty() || runs.back() != behavior_of[s]) runs.push_back(behavior_of[s]);
    }
    present.clear();
    for (std::size_t j = 0; j < runs.size(); ++j) {
      const std::uint32_t b = runs[j];
      if (counted[b] == 0) continue;
      sink.place({b, j > 0 ? runs[j - 1] : ChoiceEvidence::kEnd,
                  j + 1 < runs.size() ? runs[j + 1] : ChoiceEvidence::kEnd},
                 d);
      if (seen[b] != 0) {
        sink.repeat({b}, d);
        continue;
      }
      seen[b] = 1;
      if (paired[b] != 0) present.push_back(b);
    }
    std::sort(present.begin(), present.end());
    for (std::size_t i = 0; i < present.size(); ++i) {
      for (std::size_t k = i + 1; k < present.size(); ++k)
        sink.pair({present[i], present[k]}, d);
    }
    for (std::size_t j = 0; j < runs.size(); ++j) seen[runs[j]] = 0;
  }
}

// Each tuple once.
struct EvidenceSets {
  detail::TupleSet<3> places;
  detail::TupleSet<2> together;
  detail::TupleSet<1> repeated;
  void place(const std::array<std::uint32_t, 3>& t, std::size_t) { places.insert(t); }
  void repeat(const std::array<std::uint32_t, 1>& t, std::size_t) { repeated.insert(t); }
  void pair(const std::array<std::uint32_t, 2>& t, std::size_t) { together.insert(t); }
};

}  // namespace

ChoiceEvidence choice_evidence(const EventLog& log, const std::vector<char>& counted,
                               const std::vector<char>& paired) {
  EvidenceSets sets;
  scan_choices(log, counted, paired, sets);
  ChoiceEvidence out;
  out.repeated = sets.repeated.flat();
  out.places = sets.places.flat();
  out.together = sets.together.flat();
  return out;
}

// Dense over the behaviors (and the end, ChoiceEvidence::kEnd): the places
// of a few dozen behaviors' runs are noted by index.
ChoiceSightings::ChoiceSightings(const EventLog& log, const std::vector<char>& candidates)
    : repeated_(static_cast<std::uint32_t>(candidates.size())),
      places_(static_cast<std::uint32_t>(candidates.size())),
      together_(static_cast<std::uint32_t>(candidates.size())) {
  scan_choices(log, candidates, candidates, *this);
  repeated_.finish();
  places_.finish();
  together_.finish();
}

template <class Read>
ChoiceEvidence ChoiceSightings::read(const Read& read) const {
  ChoiceEvidence out;
  out.repeated = read(repeated_);
  out.places = read(places_);
  out.together = read(together_);
  return out;
}

ChoiceEvidence ChoiceSightings::first(std::size_t count) const {
  return read([count](const auto& sightings) { return sightings.before(count); });
}

ChoiceEvidence ChoiceSightings::without(std::size_t d) const {
  return read([d](const auto& sightings) { return sightings.without(d); });
}

std::vector<Removal> removals_of(std::span<const std::size_t> containing,
                                 std::size_t total, const Catalogue& catalogue,
                                 const Amount& threshold, const ChoiceEvidence* choices,
                                 const ToldFacts* told) {
  const auto& behaviors = catalogue.behaviors();
  // The demonstrations each behavior is judged by: its own, or for an option
  // of a choice, those that make the choice (never two options in one).
  std::vector<std::size_t> judged(containing.begin(), containing.end());
  if (choices != nullptr) {
    for (const auto& options :
         exclusive_choices(containing, total, *choices, catalogue, told)) {
      std::size_t made = 0;
      for (std::uint32_t o : options) made += containing[o];
      for (std::uint32_t o : options) judged[o] = made;
    }
  }
  if (told != nullptr) judge_told_choices(containing, total, catalogue, *told, judged);
  std::vector<Removal> removed;
  for (std::size_t b = 0; b < behaviors.size(); ++b) {
    if (containing[b] == 0) continue;  // never demonstrated: nothing to remove
    if (Amount(static_cast<std::int64_t>(judged[b]), static_cast<std::int64_t>(total)) <
        threshold) {
      removed.push_back(Removal{behaviors[b].id, containing[b], total});
    }
  }
  return removed;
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

std::vector<std::size_t> demonstrations_containing(const EventLog& log,
                                                   std::size_t behaviors) {
  const std::size_t total = log.demonstration_count();
  std::vector<std::size_t> containing(behaviors, 0);
  std::vector<std::size_t> last_demo(behaviors, total);
  for (std::size_t d = 0; d < total; ++d) {
    for (std::uint32_t s : log.demonstration(d)) {
      const std::uint32_t b = log.symbol(s).behavior;
      if (last_demo[b] == d) continue;
      last_demo[b] = d;
      ++containing[b];
    }
  }
  return containing;
}

std::vector<Removal> irrelevant_behaviors(const Task& task) {
  return irrelevant_behaviors(event_log_of(task), task.catalogue, task.threshold);
}

std::vector<Removal> irrelevant_behaviors(const EventLog& log, const Catalogue& catalogue,
                                          const Amount& threshold) {
  return relevance_removals(log, catalogue, threshold);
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
                                const Amount& threshold, const ToldFacts& told) {
  CompactNormalized out;
  const std::size_t behaviors = catalogue.behaviors().size();
  // Each symbol's behavior, then kRemoved for those found irrelevant.
  std::vector<std::uint32_t> kept = behaviors_of_symbols(log);
  out.removed = relevance_removals(log, catalogue, threshold, &told);
  mark_removed(kept, removed_mask(out.removed, catalogue));

  // Generalized behaviors are found on the aggregated demonstrations.
  std::vector<Membership> membership;
  out.units = make_units(neighbours_in(log, kept, behaviors).chains(),
                         seen_of(kept, behaviors), catalogue, told, membership);
  out.demonstrations = write_unit_log(log, kept, out.units, membership);
  return out;
}

ShardRelevance relevance_counts_of(const LoggedTask& shard) {
  ShardRelevance out;
  out.header = shard.header;
  out.demonstrations = shard.log.demonstration_count();
  out.containing =
      demonstrations_containing(shard.log, shard.header.catalogue.behaviors().size());
  return out;
}

ShardRelevance relevance_of(const LoggedTask& shard) {
  ShardRelevance out = relevance_counts_of(shard);
  out.choices = shard_choices(shard, out.containing);
  return out;
}

ChoiceEvidence shard_choices(const LoggedTask& shard,
                             std::span<const std::size_t> containing) {
  // Any behavior may lack from another shard's demonstration: places for
  // all; pairs with one every demonstration here has are implied.
  std::vector<char> demonstrated(containing.size(), 0);
  for (std::size_t b = 0; b < demonstrated.size(); ++b)
    demonstrated[b] = static_cast<char>(containing[b] > 0);
  return choice_evidence(shard.log, demonstrated,
                         choice_candidates(containing, shard.log.demonstration_count()));
}

ShardNeighbours neighbours_of(const LoggedTask& shard, const ShardPlan& plan) {
  const std::size_t behaviors = plan.header.catalogue.behaviors().size();
  std::vector<std::uint32_t> kept = kept_in(shard, plan);
  ShardNeighbours out;
  neighbours_in(shard.log, kept, behaviors).move_to(out);
  out.seen = seen_of(kept, behaviors);
  return out;
}

std::vector<Unit> units_of(const ShardNeighbours& merged, const ShardPlan& plan) {
  const std::size_t behaviors = plan.header.catalogue.behaviors().size();
  if (merged.next.size() != behaviors || merged.prev.size() != behaviors ||
      merged.seen.size() != behaviors) {
    throw InputError("a neighbour table of " + std::to_string(merged.next.size()) +
                     " behaviors for a catalogue of " + std::to_string(behaviors));
  }
  for (std::size_t b = 0; b < behaviors; ++b) {
    for (int n : {merged.next[b], merged.prev[b]}) {
      if (n < ShardNeighbours::kUnset || n >= static_cast<int>(behaviors))
        throw InputError("a neighbour table names behavior " + std::to_string(n));
    }
  }
  std::vector<Membership> membership;
  return make_units(NeighbourTable::chains_of(merged.next, merged.prev), merged.seen,
                    plan.header.catalogue, plan.header.told, membership);
}

ShardUnitLog unit_log_of(const LoggedTask& shard, const ShardPlan& plan,
                         const std::vector<Unit>& units,
                         std::vector<std::size_t>* removed_containing, LogRoom room) {
  std::vector<std::uint32_t> kept = kept_in(shard, plan);
  std::vector<Membership> membership = membership_of(units, plan.header.catalogue);
  for (std::uint32_t b : kept) {
    if (b != kRemoved && membership[b].unit == kNoSymbol) {
      throw InputError("behavior '" + plan.header.catalogue.behaviors()[b].id +
                       "' is in no unit");
    }
  }
  std::vector<Unit> counted = units;
  for (auto& unit : counted) unit.demonstrations = 0;
  std::shared_ptr<UnitLog> log =
      write_unit_log(shard.log, kept, counted, membership, removed_containing, room);
  if (removed_containing != nullptr)
    removed_containing->resize(shard.header.catalogue.behaviors().size(), 0);
  ShardUnitLog out;
  for (const auto& unit : counted) out.containing.push_back(unit.demonstrations);
  out.log = std::move(*log);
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

std::vector<std::string> repeated_behaviors(const std::vector<Removal>& removed,
                                            const EventLog& log,
                                            const Catalogue& catalogue) {
  std::vector<char> mask = removed_mask(removed, catalogue);
  std::vector<char> repeated(catalogue.behaviors().size(), 0);
  RunReader reader(log, mask);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    for (const Run& run : reader.read(log.demonstration(d))) {
      if (run.parts >= 2) repeated[run.behavior] = 1;
    }
  }
  std::vector<std::string> out;
  for (std::size_t b = 0; b < repeated.size(); ++b) {
    if (repeated[b] != 0) out.push_back(catalogue.behaviors()[b].id);
  }
  return out;
}

Normalized normalize(const Task& task) {
  EventLog log = event_log_of(task);
  CompactNormalized compact =
      normalize_log(log, task.catalogue, task.threshold, task.told);
  return normalized_view(compact.units, compact.removed, *compact.demonstrations, log,
                         task.catalogue);
}

}  // namespace precon
