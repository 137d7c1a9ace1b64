#include "learn/prefix_index.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <exception>
#include <limits>
#include <system_error>
#include <thread>

#include "precon/util/error.hpp"
#include "util/huge_pages.hpp"

namespace precon {

namespace {

std::atomic<std::size_t> builds_in_two_{0};

// Asks for the cache line at `address` ahead of its use: the reads of a
// partition pass are independent, so many can be in flight at once.
inline void prefetch(const void* address) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}

}  // namespace

// Builds the tree top-down, as a most-significant-digit radix sort of the
// demonstrations: those through a node are partitioned by the unit they take
// next; a part of two or more is a child node, a part of one the tail of its
// demonstration. A pass reads independent places in the log, so the memory
// system fetches many at once, where adding demonstrations one at a time, as
// the thesis builds its graphs, waits on each node of each walk in turn. The
// partition is stable, so every part keeps its demonstrations in order and
// the rules that name the earliest demonstration (a tie between unit steps,
// the order of ends) come out as they would one demonstration at a time.
class PrefixIndex::Builder {
 public:
  // With `record`, each edge's demonstrations are noted by step there
  // (EdgeSteps). From `two_threads_from` demonstrations on (and without
  // `record`), a second thread builds the subtrees placed last (below).
  Builder(const UnitLog& log, PrefixIndex& index, EdgeSteps* record = nullptr,
          std::size_t two_threads_from = kNever)
      : log_(log),
        index_(index),
        buffers_(own_buffers_),
        record_(record),
        two_threads_from_(two_threads_from) {
    // Keys by symbol, in a flat table the partition passes read.
    std::uint32_t top = kEnds;
    key_of_.reserve(log.symbol_count());
    for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
      key_of_.push_back(log.unit_of(s) + 1);
      top = std::max(top, key_of_.back());
    }
    count_.assign(top + 1, 0);
  }

  void build() {
    auto demos = static_cast<std::uint32_t>(log_.demonstration_count());
    reserve_index(demos + std::size_t{1});
    for (auto& buffer : buffers_.walks) detail::reserve_on_huge_pages(buffer, demos);
    for (auto& buffer : buffers_.steps) detail::reserve_on_huge_pages(buffer, demos);
    for (auto& buffer : buffers_.walks) buffer.resize(demos);
    for (auto& buffer : buffers_.steps) buffer.resize(demos);
    for (std::uint32_t d = 0; d < demos; ++d) {
      auto steps = log_.demonstration(d);
      buffers_.walks[0][d] =
          Walk{steps.data(), static_cast<std::uint32_t>(steps.size()), d};
    }
    index_.first_edge_.assign(1, 0);
    index_.first_end_.assign(1, 0);
    pending_.push_back(Pending{0, demos, 0, kNone, 0, false});
    if (record_ == nullptr && demos >= two_threads_from_) {
      build_in_two();
    } else {
      add_pending();
    }
    if (record_ != nullptr)
      record_->first_group.resize(index_.edges_.size() + 1,
                                  static_cast<std::uint32_t>(record_->step.size()));
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // The step of a demonstration that ends at the node, and its key: before
  // every unit.
  static constexpr std::uint32_t kEnded = kNone;
  static constexpr std::uint32_t kEnds = 0;
  static constexpr std::size_t kNever = std::numeric_limits<std::size_t>::max();

  // A demonstration being placed: where its steps are, and its number. Kept
  // beside it so that a pass reads only the log's lines it needs.
  struct Walk {
    const std::uint32_t* steps;
    std::uint32_t length;
    std::uint32_t demo;
  };
  // A node still to partition: buffers_.walks[buffer][begin, end) share its prefix of
  // `depth` units; edges_[edge] leads to it (kNone for the root).
  // `foreign`: the edge is the first builder's (a subtree handed to the
  // second thread), linked when the two are joined.
  struct Pending {
    std::uint32_t begin;
    std::uint32_t end;
    std::uint32_t depth;
    std::uint32_t edge;
    std::uint32_t buffer;
    bool foreign;
  };
  // Two buffers of the demonstrations being placed ("walks"), each with the
  // step every one takes at its node's depth: a partition moves a node's
  // walks from one buffer to the other. The two threads' builders share
  // them: their nodes' walks are apart.
  struct Buffers {
    std::vector<Walk> walks[2];
    std::vector<std::uint32_t> steps[2];
  };
  // An edge of the first builder that leads to a node of the second.
  struct Link {
    std::uint32_t edge;
    std::uint32_t node;
  };

  // The second thread's builder: `first`'s log, keys and buffers, into
  // `index`, from the nodes `pending` (handed over in stack order).
  Builder(const Builder& first, PrefixIndex& index, std::vector<Pending> pending)
      : log_(first.log_),
        index_(index),
        key_of_(first.key_of_),
        buffers_(first.buffers_),
        count_(first.count_.size(), 0),
        pending_(std::move(pending)),
        record_(nullptr),
        two_threads_from_(kNever) {
    std::size_t demos = 0;
    for (const Pending& node : pending_) demos += node.end - node.begin;
    reserve_index(demos);
    index_.first_edge_.assign(1, 0);
    index_.first_end_.assign(1, 0);
  }

  // Room for `nodes` nodes (about one per demonstration placed) and an
  // edge per node and tail, more than a log of many demonstrations needs (a
  // long prefix that only a few share needs more: the vectors then grow).
  // Room never written costs address space, not memory, and spares the
  // copies of growing.
  void reserve_index(std::size_t nodes) {
    detail::reserve_on_huge_pages(index_.depth_, nodes);
    detail::reserve_on_huge_pages(index_.first_, nodes);
    detail::reserve_on_huge_pages(index_.first_edge_, nodes + 1);
    detail::reserve_on_huge_pages(index_.first_end_, nodes + 1);
    detail::reserve_on_huge_pages(index_.edges_, 2 * nodes);
    detail::reserve_on_huge_pages(index_.ending_, nodes);
  }

  void add_pending() {
    while (!pending_.empty()) {
      Pending node = pending_.back();
      pending_.pop_back();
      add_node(node);
    }
  }

  // The tree is numbered depth first, children in unit order, and the
  // nodes still pending at the bottom of the stack come last: their
  // subtrees, built apart with nodes, edges and ends numbered from 0, are
  // what the one-thread build appends after all else, their numbers
  // shifted by what came before. So once the bottom of the stack holds
  // about half of the demonstrations still to place, it is handed to a
  // second thread, and the arrays are joined after; the result is the one
  // thread's, array for array.
  void build_in_two() {
    // Tried while the first nodes are placed: a tree whose top is one
    // chain or one large part is split lower, and one that never splits is
    // built in one.
    constexpr int kTries = 64;
    for (int tries = 0; tries < kTries && !pending_.empty(); ++tries) {
      const std::size_t bottom = bottom_half();
      if (bottom > 0) {
        std::vector<Pending> handed(
            pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(bottom));
        for (Pending& node : handed) node.foreign = node.edge != kNone;
        PrefixIndex later(index_.log_, Unchecked{});
        Builder second(*this, later, std::move(handed));
        std::exception_ptr failure;
        {
          std::jthread thread;
          try {
            thread = std::jthread([&] {
              try {
                second.add_pending();
              } catch (...) {
                failure = std::current_exception();
              }
            });
          } catch (const std::system_error&) {
            break;  // no thread to be had: in one
          }
          pending_.erase(pending_.begin(),
                         pending_.begin() + static_cast<std::ptrdiff_t>(bottom));
          add_pending();
        }
        if (failure) std::rethrow_exception(failure);
        append(later, second.links_);
        ++builds_in_two_;
        return;
      }
      Pending node = pending_.back();
      pending_.pop_back();
      add_node(node);
    }
    add_pending();
  }

  // How many entries from the bottom of the stack hold between a quarter
  // and three quarters of its demonstrations, nearest half (0: none do, or
  // the stack has one entry).
  std::size_t bottom_half() const {
    if (pending_.size() < 2) return 0;
    std::size_t total = 0;
    for (const Pending& node : pending_) total += node.end - node.begin;
    std::size_t best = 0;
    std::size_t best_gap = total;
    std::size_t sum = 0;
    for (std::size_t j = 1; j < pending_.size(); ++j) {
      sum += pending_[j - 1].end - pending_[j - 1].begin;
      if (4 * sum < total) continue;
      if (4 * sum > 3 * total) break;
      const std::size_t gap = sum > total / 2 ? sum - total / 2 : total / 2 - sum;
      if (gap < best_gap) {
        best = j;
        best_gap = gap;
      }
    }
    return best;
  }

  // The second builder's arrays after this one's, numbers shifted.
  void append(const PrefixIndex& later, const std::vector<Link>& links) {
    const auto nodes = static_cast<std::uint32_t>(index_.depth_.size());
    const auto edges = static_cast<std::uint32_t>(index_.edges_.size());
    const auto ends = static_cast<std::uint32_t>(index_.ending_.size());
    index_.depth_.insert(index_.depth_.end(), later.depth_.begin(), later.depth_.end());
    index_.first_.insert(index_.first_.end(), later.first_.begin(), later.first_.end());
    for (std::size_t i = 1; i < later.first_edge_.size(); ++i)
      index_.first_edge_.push_back(later.first_edge_[i] + edges);
    for (std::size_t i = 1; i < later.first_end_.size(); ++i)
      index_.first_end_.push_back(later.first_end_[i] + ends);
    index_.ending_.insert(index_.ending_.end(), later.ending_.begin(),
                          later.ending_.end());
    for (Edge edge : later.edges_) {
      if (edge.count >= 2) edge.to += nodes;  // to a node; with 1, a demonstration
      index_.edges_.push_back(edge);
    }
    for (const Link& link : links) index_.edges_[link.edge].to = link.node + nodes;
  }

  // Edge `edge` of this builder, or of the first when `foreign`, leads to
  // node `node`.
  void link(std::uint32_t edge, bool foreign, std::uint32_t node) {
    if (foreign) {
      links_.push_back(Link{edge, node});
    } else {
      index_.edges_[edge].to = node;
    }
  }
  // Distinct unit steps through an edge, in order of first use.
  struct Vote {
    std::uint32_t step;
    std::uint32_t count;
  };

  std::uint32_t key(std::uint32_t step) const {
    return step == kEnded ? kEnds : key_of_[step];
  }

  void add_node(Pending node) {
    if (node.end - node.begin == 2 && record_ == nullptr) {
      add_pair(node);
      return;
    }
    auto id = static_cast<std::uint32_t>(index_.depth_.size());
    if (node.edge != kNone) link(node.edge, node.foreign, id);
    index_.depth_.push_back(node.depth);
    // The partitions are stable, so a node's walks are in the order of the
    // demonstrations: the first is the smallest through it.
    index_.first_.push_back(
        node.begin < node.end ? buffers_.walks[node.buffer][node.begin].demo : kNone);
    node.buffer = partition(node);
    const std::vector<Walk>& walks = buffers_.walks[node.buffer];
    const std::vector<std::uint32_t>& steps = buffers_.steps[node.buffer];
    std::uint32_t at = node.begin;
    while (at < node.end && steps[at] == kEnded)
      index_.ending_.push_back(walks[at++].demo);
    index_.first_end_.push_back(static_cast<std::uint32_t>(index_.ending_.size()));
    std::size_t first_child = pending_.size();
    while (at < node.end) {
      std::uint32_t part_end = at + 1;
      while (part_end < node.end && key(steps[part_end]) == key(steps[at])) ++part_end;
      add_edge(node, at, part_end);
      at = part_end;
    }
    index_.first_edge_.push_back(static_cast<std::uint32_t>(index_.edges_.size()));
    // Children are taken in unit order.
    std::reverse(pending_.begin() + static_cast<std::ptrdiff_t>(first_child),
                 pending_.end());
  }

  // A node two demonstrations share, and its subtree: the chain of nodes
  // while they take the same unit, then where they part (their ends, or
  // their tails in unit order). What add_node gives node by node, without a
  // partition per depth (half the nodes of a large log are such pairs, and
  // a partition's cost is mostly per node there). Each node's first
  // demonstration is the pair's first, and an edge of both takes the
  // first's step (a tie goes to the earliest).
  void add_pair(const Pending& node) {
    const Walk first = buffers_.walks[node.buffer][node.begin];
    const Walk second = buffers_.walks[node.buffer][node.begin + 1];
    std::uint32_t into = node.edge;
    bool foreign = node.foreign;
    for (std::uint32_t depth = node.depth;; ++depth) {
      if (into != kNone)
        link(into, foreign, static_cast<std::uint32_t>(index_.depth_.size()));
      foreign = false;
      index_.depth_.push_back(depth);
      index_.first_.push_back(first.demo);
      const std::uint32_t a = depth < first.length ? first.steps[depth] : kEnded;
      const std::uint32_t b = depth < second.length ? second.steps[depth] : kEnded;
      if (a == kEnded) index_.ending_.push_back(first.demo);
      if (b == kEnded) index_.ending_.push_back(second.demo);
      index_.first_end_.push_back(static_cast<std::uint32_t>(index_.ending_.size()));
      if (a != kEnded && b != kEnded && key(a) == key(b)) {
        into = static_cast<std::uint32_t>(index_.edges_.size());
        index_.edges_.push_back(PrefixIndex::Edge{log_.unit_of(a), 2, a, kNone});
        index_.first_edge_.push_back(static_cast<std::uint32_t>(index_.edges_.size()));
        continue;
      }
      // They part: a tail each, in unit order (an end's key is below every
      // unit's).
      const bool second_first = key(b) < key(a);
      for (const Walk* walk :
           {second_first ? &second : &first, second_first ? &first : &second}) {
        const std::uint32_t step = walk == &first ? a : b;
        if (step != kEnded)
          index_.edges_.push_back(
              PrefixIndex::Edge{log_.unit_of(step), 1, step, walk->demo});
      }
      index_.first_edge_.push_back(static_cast<std::uint32_t>(index_.edges_.size()));
      return;
    }
  }

  // The edge for the part [begin, end) of `node`, all taking one unit.
  void add_edge(const Pending& node, std::uint32_t begin, std::uint32_t end) {
    std::uint32_t count = end - begin;
    std::uint32_t step = most_common(buffers_.steps[node.buffer], begin, end);
    if (record_ != nullptr) record_groups(node, begin, end);
    UnitId unit = log_.unit_of(step);
    if (count == 1) {
      index_.edges_.push_back(
          PrefixIndex::Edge{unit, 1, step, buffers_.walks[node.buffer][begin].demo});
      return;
    }
    auto edge = static_cast<std::uint32_t>(index_.edges_.size());
    index_.edges_.push_back(PrefixIndex::Edge{unit, count, step, kNone});
    pending_.push_back(Pending{begin, end, node.depth + 1, edge, node.buffer, false});
  }

  // The groups of the edge about to be added (EdgeSteps), when its
  // demonstrations take more than one step.
  void record_groups(const Pending& node, std::uint32_t begin, std::uint32_t end) {
    EdgeSteps& r = *record_;
    const std::vector<Walk>& walks = buffers_.walks[node.buffer];
    const std::vector<std::uint32_t>& steps = buffers_.steps[node.buffer];
    r.first_group.resize(index_.edges_.size() + 1,
                         static_cast<std::uint32_t>(r.step.size()));
    if (std::all_of(steps.begin() + begin, steps.begin() + end,
                    [&](std::uint32_t s) { return s == steps[begin]; }))
      return;
    if (r.first_demo.empty()) r.first_demo.push_back(0);
    const auto groups_from = static_cast<std::ptrdiff_t>(r.step.size());
    for (std::uint32_t i = begin; i < end; ++i) {
      if (std::find(r.step.begin() + groups_from, r.step.end(), steps[i]) != r.step.end())
        continue;  // its group is made
      r.step.push_back(steps[i]);
      for (std::uint32_t j = i; j < end; ++j) {
        if (steps[j] == steps[i]) r.demos.push_back(walks[j].demo);
      }
      r.first_demo.push_back(static_cast<std::uint32_t>(r.demos.size()));
    }
  }

  // Orders the node's walks by the unit each takes at its depth (ends
  // first), stably, with that step beside each; returns the buffer that holds
  // them.
  std::uint32_t partition(const Pending& node) {
    const std::vector<Walk>& walks = buffers_.walks[node.buffer];
    std::vector<std::uint32_t>& steps = buffers_.steps[node.buffer];
    // A walk's step is a miss in a large log (its demonstrations far apart):
    // asked for 64 walks ahead, a memory latency's worth of passes, where 16
    // left a fifth of the build waiting (perf of run m.json at 100 k).
    constexpr std::uint32_t kAhead = 64;
    present_.clear();
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      if (i + kAhead < node.end && node.depth < walks[i + kAhead].length) {
        prefetch(walks[i + kAhead].steps + node.depth);
      }
      const Walk& walk = walks[i];
      steps[i] = node.depth < walk.length ? walk.steps[node.depth] : kEnded;
      if (count_[key(steps[i])]++ == 0) present_.push_back(key(steps[i]));
    }
    if (present_.size() == 1) {
      count_[present_.front()] = 0;
      return node.buffer;
    }
    return sort_by_key(node);
  }

  // A stable counting sort of the node's walks by key into the other buffer,
  // over the keys they have (counted by `partition`).
  std::uint32_t sort_by_key(const Pending& node) {
    std::sort(present_.begin(), present_.end());
    std::uint32_t offset = node.begin;
    for (std::uint32_t key : present_) {
      std::uint32_t n = count_[key];
      count_[key] = offset;
      offset += n;
    }
    std::uint32_t other = 1 - node.buffer;
    const std::vector<Walk>& walks = buffers_.walks[node.buffer];
    const std::vector<std::uint32_t>& steps = buffers_.steps[node.buffer];
    for (std::uint32_t i = node.begin; i < node.end; ++i) {
      std::uint32_t to = count_[key(steps[i])]++;
      buffers_.walks[other][to] = walks[i];
      buffers_.steps[other][to] = steps[i];
    }
    for (std::uint32_t key : present_) count_[key] = 0;
    return other;
  }

  // The unit step most of steps[begin, end) are; ties go to the earliest.
  std::uint32_t most_common(const std::vector<std::uint32_t>& steps, std::uint32_t begin,
                            std::uint32_t end) {
    std::uint32_t lead = steps[begin];
    std::uint32_t i = begin + 1;
    while (i < end && steps[i] == lead) ++i;
    if (i == end) return lead;
    votes_.assign(1, Vote{lead, i - begin});
    for (; i < end; ++i) {
      auto v = std::find_if(votes_.begin(), votes_.end(),
                            [&](const Vote& vote) { return vote.step == steps[i]; });
      if (v == votes_.end()) {
        votes_.push_back(Vote{steps[i], 1});
      } else {
        ++v->count;
      }
    }
    const Vote* best = &votes_.front();
    for (const Vote& v : votes_) {
      if (v.count > best->count) best = &v;
    }
    return best->step;
  }

  const UnitLog& log_;
  PrefixIndex& index_;
  std::vector<std::uint32_t> key_of_;  // per symbol: its unit + 1
  Buffers own_buffers_;                // the first builder's; the second's unused
  Buffers& buffers_;
  std::vector<std::uint32_t> count_;    // per key: the walks with it, then where they go
  std::vector<std::uint32_t> present_;  // the keys of the node being partitioned
  std::vector<Vote> votes_;
  std::vector<Pending> pending_;
  std::vector<Link> links_;  // the second builder's, to the first's edges
  EdgeSteps* record_;
  std::size_t two_threads_from_;
};

std::size_t PrefixIndex::builds_in_two() { return builds_in_two_.load(); }

PrefixIndex::PrefixIndex() : PrefixIndex(std::make_shared<const UnitLog>()) {}

// Two threads where a second core is to be had (or none is known).
PrefixIndex::PrefixIndex(std::shared_ptr<const UnitLog> demonstrations)
    : PrefixIndex(std::move(demonstrations),
                  std::thread::hardware_concurrency() != 1
                      ? kTwoThreadsFrom
                      : std::numeric_limits<std::size_t>::max()) {}

PrefixIndex::PrefixIndex(std::shared_ptr<const UnitLog> demonstrations,
                         std::size_t two_threads_from)
    : log_(std::move(demonstrations)) {
  Builder(*log_, *this, nullptr, two_threads_from).build();
}

PrefixIndex::PrefixIndex(std::shared_ptr<const UnitLog> demonstrations, Unchecked)
    : log_(std::move(demonstrations)) {}

PrefixIndex::Stored PrefixIndex::stored() const {
  if (overlay_) return materialized().stored();
  Stored out{first_edge_, {}, first_end_, ending_, depth_, first_};
  out.edges.reserve(4 * edges_.size());
  for (const Edge& e : edges_)
    out.edges.insert(out.edges.end(), {e.unit, e.count, e.step, e.to});
  return out;
}

PrefixIndex PrefixIndex::from_stored(std::shared_ptr<const UnitLog> demonstrations,
                                     Stored stored) {
  if (stored.edges.size() % 4 != 0)
    throw InputError("the prefix index: an edge is four words");
  PrefixIndex index(std::move(demonstrations), Unchecked{});
  index.first_edge_ = std::move(stored.first_edge);
  index.first_end_ = std::move(stored.first_end);
  index.ending_ = std::move(stored.ending);
  index.depth_ = std::move(stored.depth);
  index.first_ = std::move(stored.first);
  index.edges_.resize(stored.edges.size() / 4);
  for (std::size_t e = 0; e < index.edges_.size(); ++e) {
    const std::uint32_t* word = stored.edges.data() + 4 * e;
    index.edges_[e] = Edge{word[0], word[1], word[2], word[3]};
  }
  index.check_structure();
  return index;
}

PrefixIndex::Subset PrefixIndex::Subset::without(std::size_t demonstration) {
  return Subset(true, static_cast<std::uint32_t>(demonstration));
}

PrefixIndex::Subset PrefixIndex::Subset::first(std::size_t count) {
  return Subset(false, static_cast<std::uint32_t>(count));
}

bool PrefixIndex::Subset::keeps(std::uint32_t d) const {
  return without_ ? d != at_ : d < at_;
}

std::uint32_t PrefixIndex::Subset::renumbered(std::uint32_t d) const {
  return without_ && d > at_ ? d - 1 : d;
}

std::size_t PrefixIndex::Subset::kept(std::span<const std::uint32_t> ascending) const {
  if (without_)
    return ascending.size() -
           (std::binary_search(ascending.begin(), ascending.end(), at_) ? 1 : 0);
  return static_cast<std::size_t>(
      std::lower_bound(ascending.begin(), ascending.end(), at_) - ascending.begin());
}

std::uint32_t PrefixIndex::Subset::first_kept(
    std::span<const std::uint32_t> ascending) const {
  for (std::size_t i = 0; i < ascending.size() && i < 2; ++i) {
    if (keeps(ascending[i])) return ascending[i];
    if (!without_) break;  // the smallest is not kept: none is
  }
  return Cursor::kNoDemo;
}

std::optional<std::uint32_t> PrefixIndex::Subset::left_out() const {
  if (!without_) return std::nullopt;
  return at_;
}

PrefixIndex::EdgeSteps PrefixIndex::edge_steps() const {
  if (overlay_) return materialized().edge_steps();
  PrefixIndex again(log_, Unchecked{});
  EdgeSteps out;
  Builder(*log_, again, &out).build();
  if (again.edges_.size() != edges_.size())
    throw InternalError("the prefix index built again has other edges");
  if (out.first_demo.empty()) out.first_demo.push_back(0);
  return out;
}

namespace {

// Per symbol of `from`, the symbol of `to` for the same unit step
// (Cursor::kNoDemo where `to` has none).
std::vector<std::uint32_t> same_symbols(const UnitLog& from, const UnitLog& to) {
  std::vector<std::vector<std::uint32_t>> by_unit;
  for (std::uint32_t t = 0; t < to.symbol_count(); ++t) {
    const UnitId u = to.unit_of(t);
    if (by_unit.size() <= u) by_unit.resize(u + 1);
    by_unit[u].push_back(t);
  }
  std::vector<std::uint32_t> out(from.symbol_count(), PrefixIndex::Cursor::kNoDemo);
  for (std::uint32_t s = 0; s < from.symbol_count(); ++s) {
    const UnitId u = from.unit_of(s);
    if (u >= by_unit.size()) continue;
    for (std::uint32_t t : by_unit[u]) {
      if (to.symbol(t) == from.symbol(s)) out[s] = t;
    }
  }
  return out;
}

// The subset's symbol for each of the whole log's; one the subset's log has
// not is an internal error (the edges kept are its demonstrations' steps).
class SymbolMap {
 public:
  SymbolMap(const UnitLog& from, const UnitLog& to) : symbol_(same_symbols(from, to)) {}
  [[nodiscard]] std::uint32_t operator()(std::uint32_t s) const {
    if (symbol_[s] == PrefixIndex::Cursor::kNoDemo)
      throw InternalError("a subset's unit log without a step");
    return symbol_[s];
  }

 private:
  std::vector<std::uint32_t> symbol_;
};

// The most common step of edge e's kept demonstrations (tie: the one used
// first), a symbol of the whole log; `step`, the edge's, when its
// demonstrations take one step there.
std::uint32_t kept_step(const PrefixIndex::EdgeSteps& steps, std::size_t e,
                        std::uint32_t step, const PrefixIndex::Subset& subset) {
  if (steps.first_group[e] == steps.first_group[e + 1]) return step;
  std::size_t best_count = 0;
  std::uint32_t best_first = PrefixIndex::Cursor::kNoDemo;
  std::uint32_t best = step;
  for (std::uint32_t g = steps.first_group[e]; g < steps.first_group[e + 1]; ++g) {
    std::span<const std::uint32_t> group(steps.demos.data() + steps.first_demo[g],
                                         steps.demos.data() + steps.first_demo[g + 1]);
    const std::size_t count = subset.kept(group);
    const std::uint32_t earliest = subset.first_kept(group);
    if (count > best_count ||
        (count == best_count && count > 0 && earliest < best_first)) {
      best_count = count;
      best_first = earliest;
      best = steps.step[g];
    }
  }
  return best;
}

}  // namespace

PrefixIndex PrefixIndex::subset_shell(std::shared_ptr<const UnitLog> demonstrations,
                                      std::size_t count, std::size_t nodes) const {
  PrefixIndex out(std::move(demonstrations), Unchecked{});
  if (out.log_->demonstration_count() != count)
    throw InternalError("a subset's unit log of another size");
  // At most the whole index's sizes: reserved, so that no array grows by
  // copies.
  out.depth_.reserve(nodes);
  out.first_.reserve(nodes);
  out.first_edge_.reserve(nodes + 1);
  out.first_end_.reserve(nodes + 1);
  out.edges_.reserve(edges_.size());
  out.ending_.reserve(ending_.size());
  out.first_edge_.assign(1, 0);
  out.first_end_.assign(1, 0);
  return out;
}

PrefixIndex PrefixIndex::restricted(const EdgeSteps& steps, Subset subset,
                                    std::shared_ptr<const UnitLog> demonstrations) const {
  if (overlay_)
    return materialized().restricted(steps, subset, std::move(demonstrations));
  if (steps.first_group.size() != edges_.size() + 1)
    throw InternalError("edge steps of another prefix index");
  if (std::optional<std::uint32_t> d = subset.left_out())
    return without(steps, *d, std::move(demonstrations));
  constexpr std::uint32_t kNone = Cursor::kNoDemo;
  const std::size_t nodes = depth_.size();
  auto ends_of = [&](std::size_t n) {
    return std::span<const std::uint32_t>(ending_.data() + first_end_[n],
                                          ending_.data() + first_end_[n + 1]);
  };
  // Children first: the kept demonstrations through each node, and the
  // smallest of them.
  std::vector<std::uint32_t> kept(nodes, 0);
  std::vector<std::uint32_t> first(nodes, kNone);
  for (std::size_t n = nodes; n-- > 0;) {
    auto k = static_cast<std::uint32_t>(subset.kept(ends_of(n)));
    std::uint32_t f = subset.first_kept(ends_of(n));
    for (const Edge& e : edges(static_cast<std::uint32_t>(n))) {
      if (e.count == 1) {
        if (!subset.keeps(e.to)) continue;
        ++k;
        f = std::min(f, e.to);
      } else {
        k += kept[e.to];
        f = std::min(f, first[e.to]);
      }
    }
    kept[n] = k;
    first[n] = f;
  }
  // A node stays when two kept demonstrations share it; the nodes keep
  // their order (the tree's preorder without the subtrees that go).
  std::vector<std::uint32_t> id(nodes, kNone);
  std::vector<char> stays(nodes, 0);
  stays[0] = 1;
  std::uint32_t next_id = 0;
  for (std::size_t n = 0; n < nodes; ++n) {
    if (stays[n] == 0) continue;
    id[n] = next_id++;
    for (const Edge& e : edges(static_cast<std::uint32_t>(n))) {
      if (e.count >= 2 && kept[e.to] >= 2) stays[e.to] = 1;
    }
  }
  PrefixIndex out = subset_shell(std::move(demonstrations), kept[0], next_id);
  const UnitLog& log = *out.log_;
  const SymbolMap mapped(*log_, log);
  auto step_of = [&](std::size_t e) {
    return mapped(kept_step(steps, e, edges_[e].step, subset));
  };
  for (std::size_t n = 0; n < nodes; ++n) {
    if (stays[n] == 0) continue;
    out.depth_.push_back(depth_[n]);
    out.first_.push_back(first[n] == kNone ? kNone : subset.renumbered(first[n]));
    for (std::uint32_t d : ends_of(n)) {
      if (subset.keeps(d)) out.ending_.push_back(subset.renumbered(d));
    }
    out.first_end_.push_back(static_cast<std::uint32_t>(out.ending_.size()));
    const auto all = edges(static_cast<std::uint32_t>(n));
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Edge& e = all[i];
      const std::size_t at = first_edge_[n] + i;
      if (e.count == 1) {
        if (subset.keeps(e.to))
          out.edges_.push_back(Edge{e.unit, 1, mapped(e.step), subset.renumbered(e.to)});
      } else if (kept[e.to] == 1) {
        // The one kept demonstration through the node: its tail from here.
        const std::uint32_t d = subset.renumbered(first[e.to]);
        out.edges_.push_back(Edge{e.unit, 1, log.demonstration(d)[depth_[n]], d});
      } else if (kept[e.to] >= 2) {
        out.edges_.push_back(Edge{e.unit, kept[e.to], step_of(at), id[e.to]});
      }
    }
    out.first_edge_.push_back(static_cast<std::uint32_t>(out.edges_.size()));
  }
  return out;
}

PrefixIndex::Path PrefixIndex::path_of(std::uint32_t left_out) const {
  constexpr std::uint32_t kNone = Cursor::kNoDemo;
  const Subset subset = Subset::without(left_out);
  Path p;
  p.nodes.push_back(0);
  p.into.push_back(kNone);
  const auto steps_of_it = log_->demonstration(left_out);
  for (std::size_t depth = 0; depth < steps_of_it.size(); ++depth) {
    const auto list = edges(p.nodes.back());
    const UnitId unit = log_->unit_of(steps_of_it[depth]);
    auto it = std::lower_bound(list.begin(), list.end(), unit,
                               [](const Edge& e, UnitId u) { return e.unit < u; });
    if (it == list.end() || it->unit != unit || it->count == 1) break;
    p.into.push_back(first_edge_[p.nodes.back()] +
                     static_cast<std::uint32_t>(it - list.begin()));
    p.nodes.push_back(it->to);
  }
  // The first node of the path only one other demonstration shares, and
  // the nodes after it (a chain, consecutive in preorder): they go.
  p.cut = p.nodes.size();
  for (std::size_t i = 1; i < p.nodes.size(); ++i) {
    if (edges_[p.into[i]].count == 2) {
      p.cut = i;
      break;
    }
  }
  // The smallest other demonstration through each node of the path,
  // children first.
  p.first.assign(p.nodes.size(), kNone);
  for (std::size_t i = p.nodes.size(); i-- > 0;) {
    const std::uint32_t n = p.nodes[i];
    if (first_[n] != left_out) {
      p.first[i] = first_[n];
      continue;
    }
    std::uint32_t f = subset.first_kept(std::span<const std::uint32_t>(
        ending_.data() + first_end_[n], ending_.data() + first_end_[n + 1]));
    for (const Edge& e : edges(n)) {
      if (e.count == 1) {
        if (e.to != left_out) f = std::min(f, e.to);
      } else {
        f = std::min(f, i + 1 < p.nodes.size() && e.to == p.nodes[i + 1] ? p.first[i + 1]
                                                                         : first_[e.to]);
      }
    }
    p.first[i] = f;
  }
  return p;
}

PrefixIndex PrefixIndex::without(const EdgeSteps& steps, std::uint32_t left_out,
                                 std::shared_ptr<const UnitLog> demonstrations) const {
  constexpr std::uint32_t kNone = Cursor::kNoDemo;
  const Subset subset = Subset::without(left_out);
  const Path p = path_of(left_out);
  const std::vector<std::uint32_t>& path = p.nodes;
  const std::vector<std::uint32_t>& first = p.first;
  const std::size_t cut = p.cut;
  const std::uint32_t gone_from = cut < path.size() ? path[cut] : kNone;
  const auto gone = static_cast<std::uint32_t>(path.size() - cut);
  auto id_of = [&](std::uint32_t n) { return n < gone_from ? n : n - gone; };
  PrefixIndex out = subset_shell(std::move(demonstrations),
                                 log_->demonstration_count() - 1, depth_.size() - gone);
  const UnitLog& log = *out.log_;
  const SymbolMap mapped(*log_, log);
  std::size_t on_path = 0;  // path[on_path] is the next node of the path
  for (std::uint32_t n = 0; n < depth_.size(); ++n) {
    if (n >= gone_from && n < gone_from + gone) continue;
    const bool passes = on_path < cut && path[on_path] == n;
    out.depth_.push_back(depth_[n]);
    const std::uint32_t f = passes ? first[on_path] : first_[n];
    out.first_.push_back(f == kNone ? kNone : subset.renumbered(f));
    for (std::uint32_t e = first_end_[n]; e < first_end_[n + 1]; ++e) {
      if (ending_[e] != left_out) out.ending_.push_back(subset.renumbered(ending_[e]));
    }
    out.first_end_.push_back(static_cast<std::uint32_t>(out.ending_.size()));
    for (std::uint32_t i = first_edge_[n]; i < first_edge_[n + 1]; ++i) {
      const Edge& e = edges_[i];
      if (e.count == 1) {
        if (e.to != left_out)
          out.edges_.push_back(Edge{e.unit, 1, mapped(e.step), subset.renumbered(e.to)});
      } else if (e.to == gone_from) {
        // The one other demonstration through it: its tail from here.
        const std::uint32_t d = subset.renumbered(first[cut]);
        out.edges_.push_back(Edge{e.unit, 1, log.demonstration(d)[depth_[n]], d});
      } else if (passes && on_path + 1 < cut && e.to == path[on_path + 1]) {
        out.edges_.push_back(Edge{e.unit, e.count - 1,
                                  mapped(kept_step(steps, i, e.step, subset)),
                                  id_of(e.to)});
      } else {
        out.edges_.push_back(Edge{e.unit, e.count, mapped(e.step), id_of(e.to)});
      }
    }
    out.first_edge_.push_back(static_cast<std::uint32_t>(out.edges_.size()));
    if (passes) ++on_path;
  }
  return out;
}

// A subtracted() view's nodes: those the left-out demonstration passes and
// that stay, each with its edges, ends and first demonstration as the
// plain index without it has them (numbered as the whole index numbers
// demonstrations and nodes).
struct PrefixIndex::Overlay {
  std::uint32_t left_out = 0;
  std::uint32_t gone_from = Cursor::kNoDemo;  // the first node that goes
  std::uint32_t gone = 0;                     // the chain of nodes from it
  std::vector<std::uint32_t> nodes;           // ascending (a path in preorder)
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> first_edge{0};
  std::vector<Edge> edges;
  std::vector<std::uint32_t> first_end{0};
  std::vector<std::uint32_t> ending;
  // A FirstFew view: the demonstrations kept are the first `count`, and
  // `kept` says how many of them pass each node of the whole index.
  bool first_few = false;
  std::uint32_t count = 0;
  std::vector<std::uint32_t> kept;
  std::shared_ptr<const EdgeSteps> steps;
  std::size_t node_count = 0;

  // The node's place in `nodes`, or nodes.size() when it is the whole index's.
  [[nodiscard]] std::size_t find(std::uint32_t node) const {
    auto it = std::lower_bound(nodes.begin(), nodes.end(), node);
    return it != nodes.end() && *it == node ? static_cast<std::size_t>(it - nodes.begin())
                                            : nodes.size();
  }
};

PrefixIndex PrefixIndex::subtracted(std::shared_ptr<const PrefixIndex> whole,
                                    const EdgeSteps& steps, std::uint32_t left_out,
                                    std::shared_ptr<const UnitLog> demonstrations) {
  const PrefixIndex& t = *whole;
  if (t.overlay_) throw InternalError("a view of a prefix index view");
  if (steps.first_group.size() != t.edges_.size() + 1)
    throw InternalError("edge steps of another prefix index");
  const std::size_t n = t.log_->demonstration_count();
  if (left_out >= n || demonstrations->demonstration_count() + 1 != n ||
      demonstrations->symbol_count() != t.log_->symbol_count())
    throw InternalError("a subtracted prefix index over another unit log");
  const Subset subset = Subset::without(left_out);
  const Path p = t.path_of(left_out);
  auto o = std::make_shared<Overlay>();
  o->left_out = left_out;
  if (p.cut < p.nodes.size()) o->gone_from = p.nodes[p.cut];
  o->gone = static_cast<std::uint32_t>(p.nodes.size() - p.cut);
  for (std::size_t i = 0; i < p.cut; ++i) {
    const std::uint32_t node = p.nodes[i];
    o->nodes.push_back(node);
    o->first.push_back(p.first[i]);
    for (std::uint32_t e = t.first_end_[node]; e < t.first_end_[node + 1]; ++e) {
      if (t.ending_[e] != left_out) o->ending.push_back(t.ending_[e]);
    }
    o->first_end.push_back(static_cast<std::uint32_t>(o->ending.size()));
    for (std::uint32_t k = t.first_edge_[node]; k < t.first_edge_[node + 1]; ++k) {
      const Edge& e = t.edges_[k];
      if (e.count == 1) {
        if (e.to != left_out) o->edges.push_back(e);
      } else if (e.to == o->gone_from) {
        // The one other demonstration through it: its tail from here.
        const std::uint32_t d = p.first[p.cut];
        o->edges.push_back(Edge{e.unit, 1, t.log_->demonstration(d)[t.depth_[node]], d});
      } else if (i + 1 < p.cut && e.to == p.nodes[i + 1]) {
        o->edges.push_back(
            Edge{e.unit, e.count - 1, kept_step(steps, k, e.step, subset), e.to});
      } else {
        o->edges.push_back(e);
      }
    }
    o->first_edge.push_back(static_cast<std::uint32_t>(o->edges.size()));
  }
  PrefixIndex out(std::move(demonstrations), Unchecked{});
  out.base_ = std::move(whole);
  out.overlay_ = std::move(o);
  return out;
}

PrefixIndex::FirstFew::FirstFew(std::shared_ptr<const PrefixIndex> whole,
                                std::shared_ptr<const EdgeSteps> steps)
    : whole_(std::move(whole)), steps_(std::move(steps)) {
  if (whole_->overlay_) throw InternalError("the first few of a prefix index view");
  if (steps_->first_group.size() != whole_->edges_.size() + 1)
    throw InternalError("edge steps of another prefix index");
  kept_.assign(whole_->depth_.size(), 0);
  // Each node's parent and where each demonstration ends or its tail
  // starts, in one pass: adding one then climbs from there to the root.
  const PrefixIndex& t = *whole_;
  parent_.assign(t.depth_.size(), 0);
  last_node_.assign(t.log_->demonstration_count(), 0);
  for (std::uint32_t n = 0; n < t.depth_.size(); ++n) {
    for (std::uint32_t e = t.first_end_[n]; e < t.first_end_[n + 1]; ++e)
      last_node_[t.ending_[e]] = n;
    for (const Edge& e : t.edges(n)) (e.count == 1 ? last_node_ : parent_)[e.to] = n;
  }
}

void PrefixIndex::FirstFew::add_up_to(std::size_t count) {
  if (count < added_ || count > last_node_.size())
    throw InternalError("the first few demonstrations added out of order");
  for (; added_ < count; ++added_) {
    ++kept_[0];
    for (std::uint32_t node = last_node_[added_]; node != 0; node = parent_[node]) {
      if (++kept_[node] == 2) ++nodes_;
    }
  }
}

PrefixIndex PrefixIndex::FirstFew::index(
    std::shared_ptr<const UnitLog> demonstrations) const {
  if (demonstrations->demonstration_count() != added_ ||
      demonstrations->symbol_count() != whole_->log_->symbol_count())
    throw InternalError("the first few demonstrations over another unit log");
  auto o = std::make_shared<Overlay>();
  o->left_out = Cursor::kNoDemo;  // none: the numbers stay
  o->first_few = true;
  o->count = static_cast<std::uint32_t>(added_);
  o->kept = kept_;
  o->steps = steps_;
  o->node_count = nodes_;
  PrefixIndex out(std::move(demonstrations), Unchecked{});
  out.base_ = whole_;
  out.overlay_ = std::move(o);
  return out;
}

PrefixIndex::EdgeList PrefixIndex::edges_at(std::uint32_t node) const {
  if (!overlay_) [[likely]]
    return EdgeList(edges(node));
  const Overlay& o = *overlay_;
  const PrefixIndex& t = *base_;
  if (!o.first_few) {
    const std::size_t i = o.find(node);
    if (i == o.nodes.size()) return EdgeList(t.edges(node));
    return EdgeList(std::span<const Edge>(o.edges.data() + o.first_edge[i],
                                          o.edges.data() + o.first_edge[i + 1]));
  }
  // The first `count` only: a tail of another goes, a child node passed by
  // one of them becomes its tail (the smallest through it), and a node's
  // count and most common step are theirs.
  const Subset subset = Subset::first(o.count);
  std::vector<Edge> out;
  for (std::uint32_t k = t.first_edge_[node]; k < t.first_edge_[node + 1]; ++k) {
    const Edge& e = t.edges_[k];
    if (e.count == 1) {
      if (e.to < o.count) out.push_back(e);
      continue;
    }
    const std::uint32_t kept = o.kept[e.to];
    if (kept == 1) {
      const std::uint32_t d = t.first_[e.to];
      out.push_back(Edge{e.unit, 1, t.log_->demonstration(d)[t.depth_[node]], d});
    } else if (kept >= 2) {
      out.push_back(Edge{e.unit, kept, kept_step(*o.steps, k, e.step, subset), e.to});
    }
  }
  return EdgeList(std::move(out));
}

bool PrefixIndex::has_node(std::uint32_t node) const {
  if (!overlay_) return node < depth_.size();
  const Overlay& o = *overlay_;
  if (o.first_few) return node == 0 || o.kept[node] >= 2;
  return node < o.gone_from || node >= o.gone_from + o.gone;
}

std::span<const std::uint32_t> PrefixIndex::ends_at(std::uint32_t node) const {
  const PrefixIndex& t = tree();
  std::span<const std::uint32_t> all(t.ending_.data() + t.first_end_[node],
                                     t.ending_.data() + t.first_end_[node + 1]);
  if (overlay_) [[unlikely]] {
    const Overlay& o = *overlay_;
    if (o.first_few)  // ascending: those below the count
      return all.first(static_cast<std::size_t>(
          std::lower_bound(all.begin(), all.end(), o.count) - all.begin()));
    const std::size_t i = o.find(node);
    if (i < o.nodes.size())
      return {o.ending.data() + o.first_end[i], o.ending.data() + o.first_end[i + 1]};
  }
  return all;
}

std::uint32_t PrefixIndex::first_at(std::uint32_t node) const {
  if (overlay_) [[unlikely]] {
    const Overlay& o = *overlay_;
    if (o.first_few) return base_->first_[node];  // the smallest: one of the first
    const std::size_t i = o.find(node);
    return i < o.nodes.size() ? o.first[i] : base_->first_[node];
  }
  return first_[node];
}

std::uint32_t PrefixIndex::number(std::uint32_t d) const {
  if (overlay_ && d != Cursor::kNoDemo && d > overlay_->left_out) [[unlikely]]
    return d - 1;
  return d;
}

std::size_t PrefixIndex::node_count() const {
  if (!overlay_) return depth_.size();
  if (overlay_->first_few) return overlay_->node_count;
  return base_->depth_.size() - overlay_->gone;
}

PrefixIndex PrefixIndex::materialized() const {
  if (!overlay_) return *this;
  const PrefixIndex& t = *base_;
  // The nodes kept, numbered in their order (the tree's preorder).
  std::vector<std::uint32_t> id(t.depth_.size(), Cursor::kNoDemo);
  std::uint32_t next_id = 0;
  for (std::uint32_t n = 0; n < t.depth_.size(); ++n) {
    if (has_node(n)) id[n] = next_id++;
  }
  PrefixIndex out = t.subset_shell(log_, log_->demonstration_count(), node_count());
  for (std::uint32_t n = 0; n < t.depth_.size(); ++n) {
    if (id[n] == Cursor::kNoDemo) continue;
    out.depth_.push_back(t.depth_[n]);
    out.first_.push_back(number(first_at(n)));
    for (std::uint32_t d : ends_at(n)) out.ending_.push_back(number(d));
    out.first_end_.push_back(static_cast<std::uint32_t>(out.ending_.size()));
    for (const Edge& e : edges_at(n)) {
      out.edges_.push_back(e.count == 1 ? Edge{e.unit, 1, e.step, number(e.to)}
                                        : Edge{e.unit, e.count, e.step, id[e.to]});
    }
    out.first_edge_.push_back(static_cast<std::uint32_t>(out.edges_.size()));
  }
  if (next_id != node_count())
    throw InternalError("a prefix index view's nodes miscounted");
  return out;
}

namespace {

[[noreturn]] void bad_index(const std::string& what) {
  throw InputError("the prefix index does not fit the demonstrations: " + what);
}

// Marks demonstration d as placed by the index: each exactly once.
void place(std::vector<char>& placed, std::uint32_t d) {
  if (d >= placed.size() || placed[d] != 0)
    bad_index("a demonstration placed twice or unknown");
  placed[d] = 1;
}

}  // namespace

// What the walks of this class rely on, each in one pass: linear in the
// nodes, edges and demonstrations.
void PrefixIndex::check_structure() const {
  const UnitLog& log = *log_;
  const std::size_t nodes = depth_.size();
  const std::size_t demos = log.demonstration_count();
  if (nodes == 0 || depth_[0] != 0) bad_index("no root");
  if (first_edge_.size() != nodes + 1 || first_end_.size() != nodes + 1 ||
      first_.size() != nodes)
    bad_index("one entry per node expected");
  auto ascending_from_zero = [](const std::vector<std::uint32_t>& starts,
                                std::size_t end) {
    return starts.front() == 0 && starts.back() == end &&
           std::is_sorted(starts.begin(), starts.end());
  };
  if (!ascending_from_zero(first_edge_, edges_.size()) ||
      !ascending_from_zero(first_end_, ending_.size()))
    bad_index("the edges or ends of a node out of order");
  std::vector<char> placed(demos, 0);
  std::vector<char> has_parent(nodes, 0);
  // Per node: the demonstrations through it, summed children first (a
  // child comes after its parent).
  std::vector<std::size_t> through(nodes, 0);
  for (std::size_t n = nodes; n-- > 0;) {
    const std::uint32_t depth = depth_[n];
    if (first_[n] >= demos && !(demos == 0 && first_[n] == Cursor::kNoDemo))
      bad_index("a node's first demonstration");
    for (std::uint32_t e = first_end_[n]; e < first_end_[n + 1]; ++e)
      place(placed, ending_[e]);
    std::size_t total = first_end_[n + 1] - first_end_[n];
    const Edge* previous = nullptr;
    for (const Edge& e : edges(static_cast<std::uint32_t>(n))) {
      if (e.step >= log.symbol_count() || log.unit_of(e.step) != e.unit || e.count == 0 ||
          (previous != nullptr && previous->unit >= e.unit))
        bad_index("an edge");
      previous = &e;
      total += e.count;
      if (e.count == 1) {
        // Its step is not compared with the demonstration's (a read in
        // another place per demonstration, a third of loading): no bound
        // depends on it, and the file's checksum vouches for it.
        place(placed, e.to);
        continue;
      }
      if (e.to <= n || e.to >= nodes || has_parent[e.to] != 0 ||
          depth_[e.to] != depth + 1 || through[e.to] != e.count)
        bad_index("an edge to a node");
      has_parent[e.to] = 1;
    }
    through[n] = total;
  }
  if (through[0] != demos || std::find(placed.begin(), placed.end(), 0) != placed.end())
    bad_index("not every demonstration placed");
  for (std::size_t n = 1; n < nodes; ++n)
    if (has_parent[n] == 0) bad_index("a node without a parent");
}

std::optional<PrefixIndex::Cursor> PrefixIndex::step(Cursor at, UnitId unit) const {
  if (at.demo != Cursor::kNoDemo) {
    auto rest = log_->demonstration(at.demo);
    if (at.pos >= rest.size() || log_->unit_of(rest[at.pos]) != unit) return std::nullopt;
    return Cursor{0, at.demo, at.pos + 1};
  }
  auto list = edges_at(at.node);
  auto it = std::lower_bound(list.begin(), list.end(), unit,
                             [](const Edge& e, UnitId u) { return e.unit < u; });
  if (it == list.end() || it->unit != unit) return std::nullopt;
  if (it->count == 1) return Cursor{0, number(it->to), tree().depth_[at.node] + 1};
  return Cursor{it->to};
}

std::optional<PrefixIndex::Cursor> PrefixIndex::find(
    std::span<const UnitId> history) const {
  Cursor at = root();
  for (UnitId unit : history) {
    auto next = step(at, unit);
    if (!next) return std::nullopt;
    at = *next;
  }
  return at;
}

std::vector<PrefixEdge> PrefixIndex::next(Cursor at) const {
  std::vector<PrefixEdge> out;
  if (at.demo != Cursor::kNoDemo) {
    auto rest = log_->demonstration(at.demo);
    if (at.pos < rest.size())
      out.push_back(PrefixEdge{log_->unit_of(rest[at.pos]), 1, rest[at.pos]});
    return out;
  }
  for (const Edge& e : edges_at(at.node))
    out.push_back(PrefixEdge{e.unit, e.count, e.step});
  return out;
}

std::size_t PrefixIndex::ends(Cursor at) const {
  if (at.demo != Cursor::kNoDemo) {
    return at.pos == log_->demonstration(at.demo).size() ? 1 : 0;
  }
  return ends_at(at.node).size();
}

namespace {

// Distinct demonstration numbers below `count`, in ascending order. Near the
// root a prefix is shared by a large part of the log: marking them in a
// bitset and reading it back is linear where sorting is not.
std::vector<std::size_t> ascending(std::vector<std::size_t> numbers, std::size_t count) {
  constexpr std::size_t kBits = 64;
  if (numbers.size() < count / kBits) {
    std::sort(numbers.begin(), numbers.end());
    return numbers;
  }
  std::vector<std::uint64_t> marked((count + kBits - 1) / kBits, 0);
  for (std::size_t n : numbers) marked[n / kBits] |= std::uint64_t{1} << (n % kBits);
  numbers.clear();
  for (std::size_t w = 0; w < marked.size(); ++w) {
    for (std::uint64_t bits = marked[w]; bits != 0; bits &= bits - 1) {
      numbers.push_back(w * kBits + static_cast<std::size_t>(std::countr_zero(bits)));
    }
  }
  return numbers;
}

}  // namespace

std::vector<std::size_t> PrefixIndex::demonstrations_from(Cursor at) const {
  if (at.demo != Cursor::kNoDemo) return {at.demo};
  std::vector<std::size_t> out;
  std::vector<std::uint32_t> pending{at.node};
  while (!pending.empty()) {
    std::uint32_t node = pending.back();
    pending.pop_back();
    for (std::uint32_t d : ends_at(node)) out.push_back(number(d));
    for (const Edge& e : edges_at(node)) {
      if (e.count == 1) {
        out.push_back(number(e.to));
      } else {
        pending.push_back(e.to);
      }
    }
  }
  return ascending(std::move(out), log_->demonstration_count());
}

std::size_t PrefixIndex::count(Cursor at) const {
  if (at.demo != Cursor::kNoDemo) return 1;
  std::size_t n = ends_at(at.node).size();
  for (const Edge& e : edges_at(at.node)) n += e.count;
  return n;
}

std::vector<std::size_t> PrefixIndex::first_demonstrations(Cursor at,
                                                           std::size_t limit) const {
  std::vector<std::size_t> out;
  if (limit == 0) return out;
  if (at.demo != Cursor::kNoDemo) {
    out.push_back(at.demo);
    return out;
  }
  // Best first, smallest demonstration first: a candidate is a node (keyed
  // by the first demonstration through it), a single demonstration (a tail),
  // or the demonstrations ending at a node from its `at`th end on
  // (ascending). Only the nodes on the way to the first `limit` are opened,
  // each once.
  enum class Kind : std::uint8_t { node, demo, ends };
  struct Candidate {
    std::uint32_t key;  // the smallest demonstration it stands for
    Kind kind;
    std::uint32_t node;  // the node (node, ends)
    std::uint32_t at;    // for ends: the place among the node's ends
  };
  auto later = [](const Candidate& a, const Candidate& b) { return a.key > b.key; };
  std::vector<Candidate> heap{
      Candidate{number(first_at(at.node)), Kind::node, at.node, 0}};
  while (!heap.empty() && out.size() < limit) {
    std::pop_heap(heap.begin(), heap.end(), later);
    Candidate c = heap.back();
    heap.pop_back();
    auto push = [&](Candidate next) {
      heap.push_back(next);
      std::push_heap(heap.begin(), heap.end(), later);
    };
    switch (c.kind) {
      case Kind::demo:
        out.push_back(c.key);
        break;
      case Kind::ends: {
        out.push_back(c.key);
        const auto ends = ends_at(c.node);
        if (c.at + 1 < ends.size())
          push(Candidate{number(ends[c.at + 1]), Kind::ends, c.node, c.at + 1});
        break;
      }
      case Kind::node:
        if (const auto ends = ends_at(c.node); !ends.empty())
          push(Candidate{number(ends.front()), Kind::ends, c.node, 0});
        for (const Edge& e : edges_at(c.node)) {
          push(e.count == 1 ? Candidate{number(e.to), Kind::demo, 0, 0}
                            : Candidate{number(first_at(e.to)), Kind::node, e.to, 0});
        }
        break;
    }
  }
  return out;
}

}  // namespace precon
