// What the teacher told (issue 31): the facts the demonstrations cannot
// settle, answered by the person who gave them. A told fact is part of the
// task, like a demonstration: it is read from the task file (or a file given
// with --told), checked like every other input, kept in the model file, and
// used by everything that uses the constraint model (docs/constraints.md,
// "Told facts").
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"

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

// The behavior a told entry is about.
[[nodiscard]] inline const std::string& told_id(const ToldName& name) { return name.id; }
[[nodiscard]] inline const std::string& told_id(const ToldPreconditions& told) {
  return told.behavior.id;
}

// Told entries in the order told, indexed by behavior: find() is a hash
// lookup, not a scan, so that learning (a lookup per chain member and per
// behavior) stays linear with thousands of facts. It reads as a const
// std::vector and changes only through what keeps the index in step
// (construction and assignment from a vector, push_back, emplace_back,
// clear): an entry cannot be changed in place. A value: a copy has its own
// index (positions, not pointers), and equality is the entries'.
template <typename Entry>
class ToldList {
 public:
  using value_type = Entry;
  using const_iterator = typename std::vector<Entry>::const_iterator;

  ToldList() = default;
  // Implicit: a list of entries is a ToldList (told.required = names).
  ToldList(std::vector<Entry> entries)  // NOLINT(google-explicit-constructor)
      : entries_(std::move(entries)) {
    reindex();
  }
  ToldList(std::initializer_list<Entry> entries) : entries_(entries) { reindex(); }

  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  // NOLINTNEXTLINE(google-explicit-constructor): reads as the vector it is.
  operator const std::vector<Entry>&() const { return entries_; }
  [[nodiscard]] const_iterator begin() const { return entries_.begin(); }
  [[nodiscard]] const_iterator end() const { return entries_.end(); }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] const Entry& operator[](std::size_t i) const { return entries_[i]; }
  [[nodiscard]] const Entry& front() const { return entries_.front(); }
  [[nodiscard]] const Entry& back() const { return entries_.back(); }

  // The first entry about `id` (the one validate_told keeps: a second is an
  // error), nullptr when there is none.
  [[nodiscard]] const Entry* find(std::string_view id) const {
    auto it = index_.find(id);
    return it == index_.end() ? nullptr : &entries_[it->second];
  }

  void push_back(Entry entry) {
    entries_.push_back(std::move(entry));
    index_last();
  }
  template <typename... Args>
  const Entry& emplace_back(Args&&... args) {
    entries_.emplace_back(std::forward<Args>(args)...);
    index_last();
    return entries_.back();
  }
  void clear() {
    entries_.clear();
    index_.clear();
  }

  friend bool operator==(const ToldList& a, const ToldList& b) {
    return a.entries_ == b.entries_;
  }

 private:
  void index_last() {
    try {
      index_.emplace(told_id(entries_.back()), entries_.size() - 1);  // keeps the first
    } catch (...) {
      entries_.pop_back();  // neither changes
      throw;
    }
  }
  void reindex() {
    index_.clear();
    index_.reserve(entries_.size());
    for (std::size_t i = 0; i < entries_.size(); ++i)
      index_.emplace(told_id(entries_[i]), i);
  }

  std::vector<Entry> entries_;
  StringMap<std::size_t> index_;  // each behavior's first entry
};

// "Are L and M alternatives?" answered, for a group of two or more
// behaviors: in `alternatives`, one of them each time and never two of them
// (an exclusive choice); in `not_alternatives`, none of them excludes
// another (each judged alone, never a choice).
struct ToldGroup {
  std::vector<ToldName> behaviors;  // in the order told, distinct, two or more
  Location where;                   // where the group starts
  friend bool operator==(const ToldGroup& a, const ToldGroup& b) {
    return a.behaviors == b.behaviors;
  }
};

// "Would red_toy do as Clean's toy?" answered (issue 36), for one object
// parameter: `parameter` is "BEHAVIOR.PARAMETER" ("Clean.toy"), `objects` the
// objects told (in `fits`: they would do; in `does_not_fit`: they would not).
struct ToldObjects {
  ToldName parameter;             // "Clean.toy", where it was written
  std::vector<ToldName> objects;  // in the order told, distinct
  friend bool operator==(const ToldObjects&, const ToldObjects&) = default;
};

[[nodiscard]] inline const std::string& told_id(const ToldObjects& told) {
  return told.parameter.id;
}

struct ToldFacts {
  ToldList<ToldPreconditions> preconditions;  // one per behavior, in the order told
  ToldList<ToldName> required;                // done every time
  ToldList<ToldName> optional;                // may be left out
  std::vector<ToldGroup> alternatives;        // exclusive choices; a behavior in one
  std::vector<ToldGroup> not_alternatives;    // groups of which no two are a choice
  ToldList<ToldObjects> fits;                 // objects in a parameter's category
  ToldList<ToldObjects> does_not_fit;         // objects outside it

  [[nodiscard]] bool empty() const {
    return preconditions.empty() && required.empty() && optional.empty() &&
           alternatives.empty() && not_alternatives.empty() && fits.empty() &&
           does_not_fit.empty();
  }
  // Whether any object is told about a parameter (fits or does_not_fit).
  [[nodiscard]] bool has_objects() const { return !fits.empty() || !does_not_fit.empty(); }
  // Y's told preconditions, nullptr when nothing was told about them.
  // These lookups are hash lookups (ToldList's index).
  [[nodiscard]] const ToldPreconditions* preconditions_of(std::string_view y) const {
    return preconditions.find(y);
  }
  // Whether the told preconditions say x must come before y, directly or
  // through other told preconditions: a walk over what y needs (each told
  // behavior once).
  [[nodiscard]] bool needs(std::string_view y, std::string_view x) const;
  [[nodiscard]] bool is_required(std::string_view y) const {
    return required.find(y) != nullptr;
  }
  [[nodiscard]] bool is_optional(std::string_view y) const {
    return optional.find(y) != nullptr;
  }
  // The told alternatives `id` is one of, nullptr when none (a scan: the
  // groups are few, one per told choice).
  [[nodiscard]] const ToldGroup* alternatives_of(std::string_view id) const;
  // Whether a told not_alternatives group has both a and b.
  [[nodiscard]] bool told_not_alternatives(std::string_view a, std::string_view b) const;
  // How many answers these facts are: one per told behavior, list entry,
  // group and told object.
  [[nodiscard]] std::size_t size() const {
    std::size_t objects = 0;
    for (const auto* list : {&fits, &does_not_fit})
      for (const ToldObjects& told : *list) objects += told.objects.size();
    return preconditions.size() + required.size() + optional.size() +
           alternatives.size() + not_alternatives.size() + objects;
  }
  friend bool operator==(const ToldFacts&, const ToldFacts&) = default;
};

// Throws InputError (with the fact's location) unless every named behavior
// is in the catalogue, no behavior is told twice (in one list, or required
// and optional), no behavior needs itself, the told preconditions close
// no cycle ("P needs T, T needs P"), every alternatives group has two or more
// distinct behaviors, no behavior is in two alternatives groups or told
// required and one of alternatives, no group is told twice, and no pair is
// told both alternatives and not; and every fits/does_not_fit key names an
// object parameter of its behavior ("Clean.toy"), is told once in each, and
// no object is told both in and out of one parameter's category.
void validate_told(const ToldFacts& told, const Catalogue& catalogue);

// When the task declares its objects (`declared` not empty, by name,
// ascending): every object told fits or does_not_fit is one of them.
void validate_told_objects(const ToldFacts& told, const std::vector<std::string>& declared);

// The facts of both; the same fact twice is kept once. Two answers to one
// question that differ (Y's preconditions, Y required in one and optional in
// the other; L and M alternatives in one and not in the other; L one of two
// different alternatives groups; an object told to fit a parameter in one
// and not to in the other) are an InputError naming both places. The objects
// told of one parameter are joined.
[[nodiscard]] ToldFacts merge_told(const ToldFacts& a, const ToldFacts& b);

// "P needs Bo and T (told)", "P needs nothing first (told)".
[[nodiscard]] std::string describe(const ToldPreconditions& told);
// "Ha or Tu (told)", "L and M are not alternatives (told)".
[[nodiscard]] std::string describe_alternatives(const ToldGroup& group);
[[nodiscard]] std::string describe_not_alternatives(const ToldGroup& group);
// "red_toy and blue_toy would do as Clean's toy (told)", "car would not do as
// Clean's toy (told)".
[[nodiscard]] std::string describe_objects(const ToldObjects& told, bool fits);

}  // namespace precon
