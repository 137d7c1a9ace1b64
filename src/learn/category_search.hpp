// The category of an object parameter, searched among the hypotheses the
// demonstrations leave (docs/parameters.md, "An object parameter: the
// category"). Independent of how the worlds are kept: plain names and
// Attributes in, a Category out.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/learn/parameters.hpp"

namespace precon::detail {

// The objects a category is judged against, by name (the task's declared
// ones, or those of its scenes and states).
using CategoryObjects = std::map<std::string, Attributes, std::less<>>;

// What the demonstrations show of one object parameter.
struct CategoryEvidence {
  // The distinct values given, in the order first seen: each is in the
  // category.
  std::vector<std::string> seen;
  // The worlds where a step gave a value: the names of the objects present.
  std::vector<std::vector<std::string_view>> worlds;
  // Or, instead of `worlds`, the same worlds' objects by their position
  // among the search's `objects` (SIZE_MAX for one not among them), from a
  // caller that has them numbered already (learn_parameters' worlds are
  // numbers): the search then reads these, without finding each name among
  // the objects' or a view made per object present. Only when every value
  // seen is among the objects (a value seen that is not is then in no
  // world); otherwise `worlds`.
  std::vector<std::vector<std::size_t>> world_numbers;
  // Each step that gave a value: its world (an index into `worlds`) and the
  // value (an index into `seen`), one chosen among the category's objects
  // present.
  std::vector<std::pair<std::size_t, std::size_t>> draws;
  // Objects known to be outside the category: for a quantified behavior
  // ("every"), those present in a demonstration's scene and not done in it.
  std::vector<std::string_view> outside;
  // Quantified: every object of the category present was done, so there is
  // no choice among them (`draws` are not read).
  bool every = false;
  // Objects the teacher told would do (issue 36, told `fits`): in the
  // category, and taken into the hypotheses as a value seen is, but no
  // choice (no draw). Those told not to do are in `outside`.
  std::vector<std::string_view> fits;
};

// The category chosen, and how many other hypotheses the evidence cannot
// tell from it (equally likely, with other members among the objects), the
// first of them in the stated order.
struct CategorySearch {
  Category category;
  std::size_t alternatives = 0;
  std::optional<Category> alternative;
  // What to ask the teacher where the consistent hypotheses disagree on an
  // object (docs/constraints.md, "Questions"); none when they all agree.
  std::optional<CategoryAsk> ask;
};

// The hypotheses: the attributes every value seen shares (`shared`), alone
// or with one more attribute that every value seen has, narrowed to the
// values seen of it; at most 1 + the attributes of the first value seen.
// Of those admitting no object of `outside`, the most likely (each draw a
// choice among the category's objects present in its world, all alike: the
// smallest product of the members present), then the fewest parts (no
// narrowing first), then the narrowing attribute by name. None consistent:
// `shared` alone. The hypotheses are built from the values seen and the
// told fits. `ask`: the consistent hypotheses (distinct in their members
// among `objects`), and, where draws or "every" weigh them, each consistent
// one widened by one step (its narrowed attribute taken to one more of the
// objects' values of it, or an attribute of `shared` taken to its value and
// one more, when none is narrowed, or dropped; kept when consistent and of
// other members than the rest: what a value shared by chance leaves out),
// weighted by their likelihood, the product's inverse, normalized (the
// posterior under equal priors); the object whose "yes" mass is closest to
// 1/2 (ties: the first by name) among those they disagree on. The category
// and `alternatives` are the unwidened hypotheses' alone. Cost: (1 + the
// attributes of the first value seen) x (1 + its attributes x the values
// of an attribute among the objects) hypotheses at most, each x (objects +
// objects present over the worlds + draws).
[[nodiscard]] CategorySearch search_category(const CategoryEvidence& evidence,
                                             const CategoryObjects& objects);

}  // namespace precon::detail
