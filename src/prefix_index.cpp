#include "precon/prefix_index.hpp"

#include <algorithm>
#include <bit>
#include <limits>

namespace precon {

// Adds demonstrations one at a time, as the thesis builds its graphs: a new
// demonstration follows the tree while it agrees with it, and where it meets
// another's tail the shared step becomes a node.
class PrefixIndex::Builder {
 public:
  explicit Builder(const UnitLog& log) : log_(log) {
    nodes_.push_back(Node{kNone, 0, 0});
  }

  void add(std::uint32_t demo) {
    auto sequence = log_.demonstration(demo);
    std::uint32_t node = 0;
    for (std::uint32_t i = 0;; ++i) {
      if (i == sequence.size()) {
        end_at(node, demo);
        return;
      }
      std::uint32_t step = sequence[i];
      std::uint32_t e = find_edge(node, log_.unit_of(step));
      if (e == kNone) {
        add_edge(node, log_.unit_of(step), demo, step);
        return;
      }
      if (edges_[e].count == 1) split_tail(e, i + 1);
      vote(e, step);
      ++edges_[e].count;
      node = edges_[e].to;
    }
  }

  void finish(PrefixIndex& index) {
    index.first_edge_.assign(1, 0);
    index.edges_.clear();
    index.depth_.clear();
    index.first_end_.assign(1, 0);
    std::vector<PrefixIndex::Edge> edges;
    for (const Node& node : nodes_) {
      edges.clear();
      for (std::uint32_t e = node.first; e != kNone; e = edges_[e].sibling) {
        const Edge& edge = edges_[e];
        edges.push_back(
            PrefixIndex::Edge{edge.unit, edge.count, most_common(edge), edge.to});
      }
      std::sort(edges.begin(), edges.end(),
                [](const auto& a, const auto& b) { return a.unit < b.unit; });
      index.edges_.insert(index.edges_.end(), edges.begin(), edges.end());
      index.first_edge_.push_back(static_cast<std::uint32_t>(index.edges_.size()));
      index.depth_.push_back(node.depth);
      index.first_end_.push_back(index.first_end_.back() + node.ends);
    }
    // Demonstrations by the node they end at, each node's in order.
    index.ending_.resize(ends_.size());
    std::vector<std::uint32_t> next(index.first_end_.begin(), index.first_end_.end() - 1);
    for (auto [node, demo] : ends_) index.ending_[next[node]++] = demo;
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  struct Node {
    std::uint32_t first;  // its first edge; the rest follow `sibling`
    std::uint32_t ends;
    std::uint32_t depth;
  };
  struct Edge {
    UnitId unit;
    std::uint32_t count;
    std::uint32_t to;  // a node, or with count 1 the demonstration of the tail
    std::uint32_t sibling;
    std::uint32_t lead;   // the unit step of the first demonstration through it
    std::uint32_t tally;  // kNone while every demonstration used `lead`
  };
  // Distinct unit steps through an edge, in order of first use.
  struct Vote {
    std::uint32_t step;
    std::uint32_t count;
  };

  std::uint32_t find_edge(std::uint32_t node, UnitId unit) const {
    std::uint32_t e = nodes_[node].first;
    while (e != kNone && edges_[e].unit != unit) e = edges_[e].sibling;
    return e;
  }

  void add_edge(std::uint32_t node, UnitId unit, std::uint32_t demo, std::uint32_t step) {
    edges_.push_back(Edge{unit, 1, demo, nodes_[node].first, step, kNone});
    nodes_[node].first = static_cast<std::uint32_t>(edges_.size() - 1);
  }

  // A second demonstration takes edge e: the tail it started moves one node down.
  void split_tail(std::uint32_t e, std::uint32_t depth) {
    std::uint32_t demo = edges_[e].to;
    auto child = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{kNone, 0, depth});
    edges_[e].to = child;
    auto rest = log_.demonstration(demo);
    if (depth == rest.size()) {
      end_at(child, demo);
    } else {
      add_edge(child, log_.unit_of(rest[depth]), demo, rest[depth]);
    }
  }

  void end_at(std::uint32_t node, std::uint32_t demo) {
    ++nodes_[node].ends;
    ends_.push_back({node, demo});
  }

  void vote(std::uint32_t e, std::uint32_t step) {
    Edge& edge = edges_[e];
    if (edge.tally == kNone) {
      if (step == edge.lead) return;
      edge.tally = static_cast<std::uint32_t>(tallies_.size());
      tallies_.push_back({Vote{edge.lead, edge.count}, Vote{step, 1}});
      return;
    }
    auto& votes = tallies_[edge.tally];
    for (auto& v : votes) {
      if (v.step == step) {
        ++v.count;
        return;
      }
    }
    votes.push_back(Vote{step, 1});
  }

  // The amounts most demonstrations used; ties go to the earliest.
  std::uint32_t most_common(const Edge& edge) const {
    if (edge.tally == kNone) return edge.lead;
    const Vote* best = nullptr;
    for (const auto& v : tallies_[edge.tally]) {
      if (best == nullptr || v.count > best->count) best = &v;
    }
    return best->step;
  }

  const UnitLog& log_;
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<Vote>> tallies_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ends_;  // (node, demonstration)
};

PrefixIndex::PrefixIndex() : PrefixIndex(std::make_shared<const UnitLog>()) {}

PrefixIndex::PrefixIndex(std::shared_ptr<const UnitLog> demonstrations)
    : log_(std::move(demonstrations)) {
  Builder builder(*log_);
  for (std::size_t d = 0; d < log_->demonstration_count(); ++d) {
    builder.add(static_cast<std::uint32_t>(d));
  }
  builder.finish(*this);
}

std::optional<PrefixIndex::Cursor> PrefixIndex::step(Cursor at, UnitId unit) const {
  if (at.demo != Cursor::kNoDemo) {
    auto rest = log_->demonstration(at.demo);
    if (at.pos >= rest.size() || log_->unit_of(rest[at.pos]) != unit) return std::nullopt;
    return Cursor{0, at.demo, at.pos + 1};
  }
  auto list = edges(at.node);
  auto it = std::lower_bound(list.begin(), list.end(), unit,
                             [](const Edge& e, UnitId u) { return e.unit < u; });
  if (it == list.end() || it->unit != unit) return std::nullopt;
  if (it->count == 1) return Cursor{0, it->to, depth_[at.node] + 1};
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
  for (const Edge& e : edges(at.node)) out.push_back(PrefixEdge{e.unit, e.count, e.step});
  return out;
}

std::size_t PrefixIndex::ends(Cursor at) const {
  if (at.demo != Cursor::kNoDemo) {
    return at.pos == log_->demonstration(at.demo).size() ? 1 : 0;
  }
  return first_end_[at.node + 1] - first_end_[at.node];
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
    out.insert(out.end(), ending_.begin() + first_end_[node],
               ending_.begin() + first_end_[node + 1]);
    for (const Edge& e : edges(node)) {
      if (e.count == 1) {
        out.push_back(e.to);
      } else {
        pending.push_back(e.to);
      }
    }
  }
  return ascending(std::move(out), log_->demonstration_count());
}

}  // namespace precon
