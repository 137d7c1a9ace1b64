#include "precon/prefix_index.hpp"

#include <algorithm>
#include <map>

namespace precon {
namespace {

// One distinct amount vector seen on an edge: how often, and first in which
// demonstration.
struct Vote {
  std::vector<Amount> amounts;
  std::size_t count = 0;
  std::size_t first = 0;
};
// An edge sees few distinct amounts: a vector searched linearly beats a map,
// and the first vote is its insertion order (the earliest demonstration).
using AmountVotes = std::vector<Vote>;

void add_vote(AmountVotes& votes, const std::vector<Amount>& amounts, std::size_t demo) {
  for (auto& vote : votes) {
    if (vote.amounts == amounts) {
      ++vote.count;
      return;
    }
  }
  votes.push_back(Vote{amounts, 1, demo});
}

std::vector<Amount> most_common(AmountVotes& votes) {
  Vote* best = nullptr;
  for (auto& vote : votes) {
    bool better = best == nullptr || vote.count > best->count ||
                  (vote.count == best->count && vote.first < best->first);
    if (better) best = &vote;
  }
  return best == nullptr ? std::vector<Amount>{} : std::move(best->amounts);
}

}  // namespace

PrefixIndex::PrefixIndex(const std::vector<UnitSequence>& demonstrations) {
  nodes_.emplace_back();
  std::vector<std::vector<AmountVotes>> votes(1);  // per node, per edge
  for (std::size_t d = 0; d < demonstrations.size(); ++d) {
    std::size_t at = 0;
    for (const auto& step : demonstrations[d]) {
      auto& edges = nodes_[at].edges;
      auto it =
          std::lower_bound(edges.begin(), edges.end(), step.unit,
                           [](const PrefixEdge& e, UnitId u) { return e.unit < u; });
      std::size_t slot = static_cast<std::size_t>(it - edges.begin());
      if (it == edges.end() || it->unit != step.unit) {
        nodes_.emplace_back();
        votes.emplace_back();
        auto& fresh = nodes_[at].edges;  // nodes_ may have moved
        fresh.insert(fresh.begin() + static_cast<std::ptrdiff_t>(slot),
                     PrefixEdge{step.unit, 0, {}, nodes_.size() - 1});
        votes[at].insert(votes[at].begin() + static_cast<std::ptrdiff_t>(slot),
                         AmountVotes{});
      }
      PrefixEdge& edge = nodes_[at].edges[slot];
      ++edge.count;
      add_vote(votes[at][slot], step.amounts, d);
      at = edge.child;
    }
    ++nodes_[at].ends;
  }
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    for (std::size_t e = 0; e < nodes_[n].edges.size(); ++e) {
      nodes_[n].edges[e].targets = most_common(votes[n][e]);
    }
  }
}

std::optional<std::size_t> PrefixIndex::step(std::size_t node, UnitId unit) const {
  const auto& edges = nodes_[node].edges;
  auto it = std::lower_bound(edges.begin(), edges.end(), unit,
                             [](const PrefixEdge& e, UnitId u) { return e.unit < u; });
  if (it == edges.end() || it->unit != unit) return std::nullopt;
  return it->child;
}

std::optional<std::size_t> PrefixIndex::find(const std::vector<UnitId>& history) const {
  std::size_t at = root();
  for (UnitId unit : history) {
    auto next = step(at, unit);
    if (!next) return std::nullopt;
    at = *next;
  }
  return at;
}

}  // namespace precon
