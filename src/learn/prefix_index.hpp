// The prefix index: every demonstrated history as a path in one tree, so that
// the units applicable after a history are found by walking it once instead
// of scanning every precondition graph (Section 3.4 done fast).
//
// A unit u is applicable after history h exactly when h is a complete branch
// of u's graph, that is when some demonstration begins with h then u; the
// branch's final count is the number of such demonstrations.
//
// Only prefixes shared by two or more demonstrations are nodes. Past the
// point where a demonstration parts from all others, its tail is a reference
// into the stored sequence (demonstration, position), so the index has a few
// nodes per demonstration rather than one per step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "learn/normalize.hpp"

namespace precon {

// One unit that may follow a position, with the demonstrations through it.
struct PrefixEdge {
  UnitId unit = 0;
  std::size_t count = 0;  // demonstrations that continue with it
  std::uint32_t step =
      0;  // their most common unit step (tie: earliest); a UnitLog symbol
};

class PrefixIndex {
 public:
  // A position in the tree: a node, or a place in a single demonstration's tail.
  struct Cursor {
    std::uint32_t node = 0;
    std::uint32_t demo = kNoDemo;  // kNoDemo at a node
    std::uint32_t pos = 0;         // steps of `demo` walked
    static constexpr std::uint32_t kNoDemo = 0xFFFFFFFFu;
  };

  PrefixIndex();
  explicit PrefixIndex(std::shared_ptr<const UnitLog> demonstrations);
  // The same, built by two threads from `two_threads_from` demonstrations
  // on (the one above: kTwoThreadsFrom where the machine has a second core;
  // tests: 2, so that a small log takes the way a large one does). Every
  // array is the one thread's.
  PrefixIndex(std::shared_ptr<const UnitLog> demonstrations,
              std::size_t two_threads_from);
  // Below this many demonstrations a thread costs about what it saves
  // (a build of 16 k demonstrations takes about 2 ms).
  static constexpr std::size_t kTwoThreadsFrom = 16384;
  // How many builds in this process were split between two threads (for
  // tests: that the way was taken).
  [[nodiscard]] static std::size_t builds_in_two();

  [[nodiscard]] static Cursor root() { return Cursor{}; }
  // The position after `history`, or nullopt when no demonstration begins with it.
  [[nodiscard]] std::optional<Cursor> find(std::span<const UnitId> history) const;
  [[nodiscard]] std::optional<Cursor> step(Cursor at, UnitId unit) const;
  // The units that may follow, in unit order.
  [[nodiscard]] std::vector<PrefixEdge> next(Cursor at) const;
  // Demonstrations that end exactly here.
  [[nodiscard]] std::size_t ends(Cursor at) const;
  // The demonstrations (0-based, ascending) that begin with the history that
  // leads to `at`.
  [[nodiscard]] std::vector<std::size_t> demonstrations_from(Cursor at) const;
  // How many they are: demonstrations_from(at).size() without listing them.
  [[nodiscard]] std::size_t count(Cursor at) const;
  // The first `limit` of them (demonstrations_from(at) cut to `limit`),
  // found without listing the rest: near the root a prefix is shared by most
  // of the log, and a check reports only the first few.
  [[nodiscard]] std::vector<std::size_t> first_demonstrations(Cursor at,
                                                              std::size_t limit) const;
  [[nodiscard]] const UnitLog& demonstrations() const { return *log_; }
  // Nodes (shared prefixes) in the tree.
  [[nodiscard]] std::size_t node_count() const;

  // The index's arrays as a binary model file stores them (docs/formats.md,
  // "Binary model file"): per node its first edge, first end, depth and first
  // demonstration (plus one past the last for the two firsts), and each edge
  // as four words: unit, count, step, to.
  struct Stored {
    std::vector<std::uint32_t> first_edge;
    std::vector<std::uint32_t> edges;
    std::vector<std::uint32_t> first_end;
    std::vector<std::uint32_t> ending;
    std::vector<std::uint32_t> depth;
    std::vector<std::uint32_t> first;
  };
  [[nodiscard]] Stored stored() const;
  // The index `stored` describes over `demonstrations`, not built again.
  // Its structure is checked (InputError "the prefix index ...") so that no
  // walk can leave it: a tree whose nodes come after their parents, every
  // index in range, edges in unit order and each demonstration once, ending
  // at a node or in a tail; whether it is the index of these demonstrations
  // is the checksum's to say.
  [[nodiscard]] static PrefixIndex from_stored(
      std::shared_ptr<const UnitLog> demonstrations, Stored stored);

  // Some of the demonstrations, renumbered in their order: all but one, or
  // the first few (eval's folds: exec/evaluate.cpp).
  class Subset {
   public:
    [[nodiscard]] static Subset without(std::size_t demonstration);
    [[nodiscard]] static Subset first(std::size_t count);
    [[nodiscard]] bool keeps(std::uint32_t d) const;
    // d's number among the kept demonstrations (d kept).
    [[nodiscard]] std::uint32_t renumbered(std::uint32_t d) const;
    // Of ascending demonstration numbers: how many are kept, and the first
    // kept one (Cursor::kNoDemo for none).
    [[nodiscard]] std::size_t kept(std::span<const std::uint32_t> ascending) const;
    [[nodiscard]] std::uint32_t first_kept(
        std::span<const std::uint32_t> ascending) const;
    // The demonstration left out, for all but one.
    [[nodiscard]] std::optional<std::uint32_t> left_out() const;

   private:
    Subset(bool without, std::uint32_t at) : without_(without), at_(at) {}
    bool without_;
    std::uint32_t at_;  // the demonstration left out, or how many are kept
  };
  // Per edge whose demonstrations take more than one unit step there, those
  // demonstrations grouped by step (groups in order of first use, each
  // ascending): what naming an edge's most common step again for a subset
  // needs, which no count gives. Edge e's groups are [first_group[e],
  // first_group[e + 1]); group g's demonstrations [first_demo[g],
  // first_demo[g + 1]) of `demos`.
  struct EdgeSteps {
    std::vector<std::uint32_t> first_group;
    std::vector<std::uint32_t> step;  // per group: its UnitLog symbol
    std::vector<std::uint32_t> first_demo;
    std::vector<std::uint32_t> demos;
  };
  // One more build of this index, noting the groups.
  [[nodiscard]] EdgeSteps edge_steps() const;
  // The index of `subset`'s demonstrations, whose unit log `demonstrations`
  // is (their units in order; symbols numbered as it numbers them), made
  // from this one in one pass over its nodes and edges rather than by
  // partitioning the demonstrations again: a prefix is a node when two kept
  // demonstrations share it, the counts are the kept ones, and a node's
  // subtree kept by one demonstration becomes its tail. Equal to
  // PrefixIndex(demonstrations) in every array. `steps` is edge_steps().
  [[nodiscard]] PrefixIndex restricted(
      const EdgeSteps& steps, Subset subset,
      std::shared_ptr<const UnitLog> demonstrations) const;
  // restricted(steps, Subset::without(left_out), demonstrations) as a view
  // of `whole` (no view itself) rather than a copy: only the nodes that
  // `left_out` passes differ (their counts one less, the first one that only
  // one other demonstration shares becoming that one's tail, the chain
  // below it gone), so those few are kept beside `whole` and every other
  // node is read from it, its demonstrations after `left_out` numbered one
  // lower. O(the length of its path), not a pass over the index (eval's
  // leave-one-out folds). `demonstrations` is UnitLog::view(whole's log,
  // n - 1, left_out). Every answer is restricted()'s; a cursor of the view
  // is for the view only. stored(), edge_steps() and restricted() of a view
  // read it as a plain index first (a pass over it).
  [[nodiscard]] static PrefixIndex subtracted(
      std::shared_ptr<const PrefixIndex> whole, const EdgeSteps& steps,
      std::uint32_t left_out, std::shared_ptr<const UnitLog> demonstrations);

  // The indexes of the first demonstrations of `whole` (no view), grown by
  // adding them in order (eval's learning curve): each added costs O(its
  // path in nodes), counting the demonstrations through each node, and index() is
  // restricted(steps, Subset::first(added()), demonstrations) as a view of
  // `whole` with those counts (a copy of one word per node), not a pass
  // over the index.
  class FirstFew {
   public:
    FirstFew(std::shared_ptr<const PrefixIndex> whole,
             std::shared_ptr<const EdgeSteps> steps);
    // Adds the demonstrations from added() up to `count`.
    void add_up_to(std::size_t count);
    [[nodiscard]] std::size_t added() const { return added_; }
    // `demonstrations` is UnitLog::view(whole's log, added(), added()).
    [[nodiscard]] PrefixIndex index(std::shared_ptr<const UnitLog> demonstrations) const;

   private:
    std::shared_ptr<const PrefixIndex> whole_;
    std::shared_ptr<const EdgeSteps> steps_;
    std::vector<std::uint32_t> kept_;    // per node of whole_: the added ones through it
    std::vector<std::uint32_t> parent_;  // per node (the root's: 0)
    std::vector<std::uint32_t> last_node_;  // per demonstration: where it ends or parts
    std::size_t added_ = 0;
    std::size_t nodes_ = 1;  // those with two or more, and the root
  };

 private:
  // An edge to a node when count >= 2; with count 1 it starts the tail of
  // demonstration `to` at the node's depth.
  struct Edge {
    UnitId unit;
    std::uint32_t count;
    std::uint32_t step;
    std::uint32_t to;
  };
  class Builder;
  struct Unchecked {};
  // Empty arrays over `demonstrations`, for from_stored to fill.
  PrefixIndex(std::shared_ptr<const UnitLog> demonstrations, Unchecked);
  void check_structure() const;
  // The empty index of a subset of `count` demonstrations, its arrays
  // reserved for `nodes` nodes and at most this index's edges and ends
  // (restricted() and without() fill it).
  [[nodiscard]] PrefixIndex subset_shell(std::shared_ptr<const UnitLog> demonstrations,
                                         std::size_t count, std::size_t nodes) const;
  // restricted() for all demonstrations but `left_out`: only its path
  // changes, so one pass copies the rest.
  [[nodiscard]] PrefixIndex without(const EdgeSteps& steps, std::uint32_t left_out,
                                    std::shared_ptr<const UnitLog> demonstrations) const;

  [[nodiscard]] std::span<const Edge> edges(std::uint32_t node) const {
    return {edges_.data() + first_edge_[node], edges_.data() + first_edge_[node + 1]};
  }

  // What a demonstration's path through the index is, for taking it away:
  // the nodes it passes (the root first), the edges into them, where the
  // nodes that go begin (the first only one other demonstration shares;
  // path.size() for none), and the smallest other demonstration through
  // each node of the path.
  struct Path {
    std::vector<std::uint32_t> nodes;
    std::vector<std::uint32_t> into;
    std::size_t cut = 0;
    std::vector<std::uint32_t> first;
  };
  [[nodiscard]] Path path_of(std::uint32_t left_out) const;

  // A subtracted() or FirstFew view's own nodes (prefix_index.cpp).
  struct Overlay;
  // The walks read a node through these, the overlay's where it has the
  // node, so that a view answers as its plain index would; numbers are
  // the whole index's (number() renumbers a demonstration for the view).
  [[nodiscard]] const PrefixIndex& tree() const { return base_ ? *base_ : *this; }
  // A node's edges: the whole index's or the overlay's, or made for a
  // FirstFew view (then owned here).
  class EdgeList {
   public:
    explicit EdgeList(std::span<const Edge> edges) : edges_(edges) {}
    explicit EdgeList(std::vector<Edge> own) : own_(std::move(own)), edges_(own_) {}
    EdgeList(const EdgeList&) = delete;
    EdgeList& operator=(const EdgeList&) = delete;
    [[nodiscard]] const Edge* begin() const { return edges_.data(); }
    [[nodiscard]] const Edge* end() const { return edges_.data() + edges_.size(); }

   private:
    std::vector<Edge> own_;  // its buffer stays where it is when moved
    std::span<const Edge> edges_;
  };
  [[nodiscard]] EdgeList edges_at(std::uint32_t node) const;
  // Whether a node of tree() is one of this index's.
  [[nodiscard]] bool has_node(std::uint32_t node) const;
  [[nodiscard]] std::span<const std::uint32_t> ends_at(std::uint32_t node) const;
  [[nodiscard]] std::uint32_t first_at(std::uint32_t node) const;
  [[nodiscard]] std::uint32_t number(std::uint32_t d) const;
  // A view as the plain index it stands for.
  [[nodiscard]] PrefixIndex materialized() const;

  std::shared_ptr<const UnitLog> log_;
  std::vector<std::uint32_t>
      first_edge_;           // node n's edges: [first_edge_[n], first_edge_[n+1])
  std::vector<Edge> edges_;  // per node, ordered by unit
  // The demonstrations that end at node n: [first_end_[n], first_end_[n+1]).
  std::vector<std::uint32_t> first_end_;
  std::vector<std::uint32_t> ending_;
  std::vector<std::uint32_t> depth_;  // per node: the length of its prefix
  // Per node: the first (smallest) demonstration through it, which orders
  // the search of first_demonstrations.
  std::vector<std::uint32_t> first_;
  // For a view: the whole index it reads and its own nodes
  // (the arrays above then empty).
  std::shared_ptr<const PrefixIndex> base_;
  std::shared_ptr<const Overlay> overlay_;
};

}  // namespace precon
