// The category search (learn/category_search.hpp; docs/parameters.md, "An
// object parameter: the category", states the hypotheses and the
// preference in words).
//
// Exact where it decides: two hypotheses are equally likely exactly when
// the products of their members present over the draws are equal, which is
// decided on the products' prime factors; only which of two unequal products
// is smaller is read from their logarithms.
#include "learn/category_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

namespace precon::detail {
namespace {

constexpr std::size_t kUnknown = std::numeric_limits<std::size_t>::max();

const Attributes& attributes_of(const CategoryObjects& objects, std::string_view name) {
  static const Attributes kNone;
  auto it = objects.find(name);
  return it == objects.end() ? kNone : it->second;
}

Attributes shared_by(const std::vector<std::string>& seen, const CategoryObjects& objects) {
  if (seen.empty()) return {};
  Attributes shared = attributes_of(objects, seen.front());
  for (std::size_t i = 1; i < seen.size(); ++i) {
    const Attributes& next = attributes_of(objects, seen[i]);
    for (auto it = shared.begin(); it != shared.end();) {
      auto other = next.find(it->first);
      it = (other == next.end() || other->second != it->second) ? shared.erase(it)
                                                                : std::next(it);
    }
  }
  return shared;
}

// `shared` alone, then one narrowing for each attribute every value seen has
// and does not share, by attribute name (the stated order).
std::vector<Category> hypotheses_of(const std::vector<std::string>& seen,
                                    const CategoryObjects& objects) {
  std::vector<Category> hypotheses{Category{shared_by(seen, objects), {}, {}, {}}};
  if (seen.size() < 2) return hypotheses;
  const Attributes shared = hypotheses.front().shared;  // a copy: hypotheses grows
  for (const auto& entry : attributes_of(objects, seen.front())) {
    const std::string& key = entry.first;
    if (shared.contains(key)) continue;
    std::set<std::string> values;
    const bool everyone = std::all_of(seen.begin(), seen.end(), [&](const std::string& name) {
      const Attributes& attributes = attributes_of(objects, name);
      auto it = attributes.find(key);
      if (it == attributes.end()) return false;
      values.insert(it->second);
      return true;
    });
    if (everyone) {
      hypotheses.push_back(
          Category{shared, key, std::vector<std::string>(values.begin(), values.end()), {}});
    }
  }
  return hypotheses;
}

// The objects, numbered in name order; a name not among them is kUnknown
// (no attribute known).
class Numbering {
 public:
  explicit Numbering(const CategoryObjects& objects) {
    for (const auto& entry : objects) attributes_.push_back(&entry.second);
    objects_ = &objects;
  }
  [[nodiscard]] std::size_t number(std::string_view name) const {
    auto it = objects_->find(name);
    return it == objects_->end()
               ? kUnknown
               : static_cast<std::size_t>(std::distance(objects_->begin(), it));
  }
  [[nodiscard]] const std::vector<const Attributes*>& attributes() const {
    return attributes_;
  }

 private:
  const CategoryObjects* objects_ = nullptr;
  std::vector<const Attributes*> attributes_;
};

// Which objects a hypothesis admits, by number, and whether it admits an
// object of no known attribute.
struct Members {
  std::vector<char> admitted;
  bool unknown = false;
  [[nodiscard]] bool admits(std::size_t number) const {
    return number == kUnknown ? unknown : admitted[number] != 0;
  }
};

Members members_of(const Category& category, const Numbering& numbering) {
  Members members;
  for (const Attributes* attributes : numbering.attributes())
    members.admitted.push_back(in_category(*attributes, category) ? 1 : 0);
  members.unknown = in_category(Attributes{}, category);
  return members;
}

// A product of counts, as the exponents of its prime factors.
using Factors = std::map<std::size_t, std::size_t>;

void multiply(Factors& product, std::size_t count, std::size_t times) {
  for (std::size_t p = 2; p * p <= count; ++p) {
    while (count % p == 0) {
      product[p] += times;
      count /= p;
    }
  }
  if (count > 1) product[count] += times;
}

long double logarithm(const Factors& product) {
  long double sum = 0;
  for (const auto& [prime, exponent] : product)
    sum += static_cast<long double>(exponent) * std::log(static_cast<long double>(prime));
  return sum;
}

// The draws, read once: each one's world and whether its value was among
// the objects present there (if not, it counts as present all the same).
struct Draws {
  std::vector<std::vector<std::size_t>> worlds;  // object numbers
  std::vector<std::size_t> world;                // by draw
  std::vector<char> absent;                      // by draw
};

Draws read_draws(const CategoryEvidence& evidence, const Numbering& numbering) {
  Draws draws;
  for (const auto& names : evidence.worlds) {
    std::vector<std::size_t> numbers;
    numbers.reserve(names.size());
    for (std::string_view name : names) numbers.push_back(numbering.number(name));
    draws.worlds.push_back(std::move(numbers));
  }
  for (const auto& [world, value] : evidence.draws) {
    const auto& names = evidence.worlds[world];
    draws.world.push_back(world);
    draws.absent.push_back(std::find(names.begin(), names.end(), value) == names.end() ? 1
                                                                                      : 0);
  }
  return draws;
}

// The product over the draws of the hypothesis' members present: the
// smaller, the likelier the teacher's choices (each a choice among them).
Factors product_of(const Members& members, const Draws& draws) {
  std::vector<std::size_t> present(draws.worlds.size(), 0);
  for (std::size_t w = 0; w < draws.worlds.size(); ++w) {
    for (std::size_t number : draws.worlds[w]) present[w] += members.admits(number) ? 1 : 0;
  }
  std::map<std::size_t, std::size_t> histogram;  // members present -> draws
  for (std::size_t d = 0; d < draws.world.size(); ++d)
    ++histogram[present[draws.world[d]] + (draws.absent[d] ? 1 : 0)];
  Factors product;
  for (const auto& [count, times] : histogram) multiply(product, count, times);
  return product;
}

struct Scored {
  std::size_t index = 0;  // into the hypotheses
  Members members;
  Factors product;
  long double log_product = 0;
};

}  // namespace

CategorySearch search_category(const CategoryEvidence& evidence,
                               const CategoryObjects& objects) {
  std::vector<Category> hypotheses = hypotheses_of(evidence.seen, objects);
  const Numbering numbering(objects);
  std::vector<std::size_t> outside;
  for (std::string_view name : evidence.outside) {
    // A value seen is in the category whatever else says it is outside.
    if (std::find(evidence.seen.begin(), evidence.seen.end(), name) == evidence.seen.end())
      outside.push_back(numbering.number(name));
  }
  const Draws draws = evidence.every ? Draws{} : read_draws(evidence, numbering);
  std::vector<Scored> consistent;
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    Members members = members_of(hypotheses[h], numbering);
    if (std::any_of(outside.begin(), outside.end(),
                    [&](std::size_t number) { return members.admits(number); }))
      continue;
    Scored scored{h, std::move(members), {}, 0};
    if (!evidence.every) {
      scored.product = product_of(scored.members, draws);
      scored.log_product = logarithm(scored.product);
    }
    consistent.push_back(std::move(scored));
  }
  CategorySearch found;
  if (consistent.empty()) {
    found.category = hypotheses.front();
    return found;
  }
  // The stated order breaks ties: the earliest of the likeliest.
  const Scored* best = &consistent.front();
  for (const auto& scored : consistent) {
    if (scored.product != best->product && scored.log_product < best->log_product)
      best = &scored;
  }
  found.category = hypotheses[best->index];
  for (const auto& scored : consistent) {
    if (&scored == best || scored.product != best->product ||
        scored.members.admitted == best->members.admitted)
      continue;
    if (!found.alternative) found.alternative = hypotheses[scored.index];
    ++found.alternatives;
  }
  return found;
}

}  // namespace precon::detail
