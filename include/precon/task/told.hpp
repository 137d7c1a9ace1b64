// What the teacher told (issue 31): the facts the demonstrations cannot
// settle, answered by the person who gave them. A told fact is part of the
// task, like a demonstration: it is read from the task file (or a file given
// with --told), checked like every other input, kept in the model file, and
// used by everything that uses the constraint model (docs/constraints.md,
// "Told facts").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "precon/util/error.hpp"

namespace precon {

class Catalogue;

// A behavior ID where it was written (for messages; not compared).
struct ToldName {
  std::string id;
  Location where;
  friend bool operator==(const ToldName& a, const ToldName& b) { return a.id == b.id; }
};

// "What must be done before Y?" answered: `needs` is complete, every behavior
// that must come before Y (possibly none). What Y's needs need is implied.
struct ToldPreconditions {
  ToldName behavior;            // Y
  std::vector<ToldName> needs;  // in the order told, distinct
  friend bool operator==(const ToldPreconditions&, const ToldPreconditions&) = default;
};

struct ToldFacts {
  std::vector<ToldPreconditions> preconditions;  // one per behavior, in the order told
  std::vector<ToldName> required;                // done every time
  std::vector<ToldName> optional;                // may be left out

  [[nodiscard]] bool empty() const {
    return preconditions.empty() && required.empty() && optional.empty();
  }
  // Y's told preconditions, nullptr when nothing was told about them.
  [[nodiscard]] const ToldPreconditions* preconditions_of(std::string_view y) const;
  // Whether the told preconditions say x must come before y, directly or
  // through other told preconditions.
  [[nodiscard]] bool needs(std::string_view y, std::string_view x) const;
  [[nodiscard]] bool is_required(std::string_view y) const;
  [[nodiscard]] bool is_optional(std::string_view y) const;
  // How many answers these facts are: one per told behavior and list entry.
  [[nodiscard]] std::size_t size() const {
    return preconditions.size() + required.size() + optional.size();
  }
  friend bool operator==(const ToldFacts&, const ToldFacts&) = default;
};

// Throws InputError (with the fact's location) unless every named behavior
// is in the catalogue, no behavior is told twice (in one list, or required
// and optional), no behavior needs itself, and the told preconditions close
// no cycle ("P needs T, T needs P").
void validate_told(const ToldFacts& told, const Catalogue& catalogue);

// The facts of both; the same fact twice is kept once. Two answers to one
// question that differ (Y's preconditions, Y required in one and optional in
// the other) are an InputError naming both places.
[[nodiscard]] ToldFacts merge_told(const ToldFacts& a, const ToldFacts& b);

// "P needs Bo and T (told)", "P needs nothing first (told)".
[[nodiscard]] std::string describe(const ToldPreconditions& told);

}  // namespace precon
