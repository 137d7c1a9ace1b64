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
// (no attribute known). Numbers are found by binary search of the names.
class Numbering {
 public:
  explicit Numbering(const CategoryObjects& objects) {
    for (const auto& [name, attributes] : objects) {
      names_.emplace_back(name);
      attributes_.push_back(&attributes);
    }
  }
  [[nodiscard]] std::size_t number(std::string_view name) const {
    auto it = std::lower_bound(names_.begin(), names_.end(), name);
    return it == names_.end() || *it != name
               ? kUnknown
               : static_cast<std::size_t>(it - names_.begin());
  }
  // The numbers of `names`, walking the objects' names along each run of
  // ascending names (a world map gives its objects in order: one walk).
  [[nodiscard]] std::vector<std::size_t> numbers(
      const std::vector<std::string_view>& names) const {
    std::vector<std::size_t> out;
    out.reserve(names.size());
    std::size_t at = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0 && names[i] < names[i - 1]) at = 0;  // a new run
      while (at < names_.size() && names_[at] < names[i]) ++at;
      out.push_back(at < names_.size() && names_[at] == names[i] ? at : kUnknown);
    }
    return out;
  }
  [[nodiscard]] const std::vector<const Attributes*>& attributes() const {
    return attributes_;
  }

 private:
  std::vector<std::string_view> names_;  // ascending, as the map keeps them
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
  const bool numbered = !evidence.world_numbers.empty();
  if (numbered) {
    draws.worlds = evidence.world_numbers;
  } else {
    for (const auto& names : evidence.worlds) draws.worlds.push_back(numbering.numbers(names));
  }
  std::vector<std::size_t> seen;  // by index into evidence.seen
  for (const auto& value : evidence.seen) seen.push_back(numbering.number(value));
  for (const auto& [world, value] : evidence.draws) {
    const auto& numbers = draws.worlds[world];
    const std::size_t taken = seen[value];
    bool present = false;
    if (taken != kUnknown) {
      present = std::find(numbers.begin(), numbers.end(), taken) != numbers.end();
    } else if (!numbered) {
      const auto& names = evidence.worlds[world];
      present =
          std::find(names.begin(), names.end(), evidence.seen[value]) != names.end();
    }
    draws.world.push_back(world);
    draws.absent.push_back(present ? 0 : 1);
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

// The objects known outside the category, by number, and whether one of no
// known attribute is.
struct Outside {
  std::vector<char> known;
  bool unknown = false;
  // Whether a hypothesis of these members is consistent: it takes in none
  // of them.
  [[nodiscard]] bool kept_out_by(const Members& members) const {
    if (unknown && members.unknown) return false;
    for (std::size_t n = 0; n < known.size(); ++n) {
      if (known[n] != 0 && members.admitted[n] != 0) return false;
    }
    return true;
  }
};

// Hypothesis `index` of these members scored: by the draws' product, or
// for "every" (no draws to weigh) unscored.
Scored scored(std::size_t index, Members members, const Draws& draws, bool every) {
  Scored out{index, std::move(members), {}, 0};
  if (!every) {
    out.product = product_of(out.members, draws);
    out.log_product = logarithm(out.product);
  }
  return out;
}

// The values the hypotheses must take in: those seen, then the told fits
// not seen (of the objects: one of no known attribute would leave nothing
// shared).
std::vector<std::string> members_known(const CategoryEvidence& evidence,
                                       const CategoryObjects& objects) {
  std::vector<std::string> out = evidence.seen;
  for (std::string_view fit : evidence.fits) {
    if (objects.contains(fit) && std::find(out.begin(), out.end(), fit) == out.end())
      out.emplace_back(fit);
  }
  return out;
}

// The widened hypotheses, for asking (docs/parameters.md, "Asking the
// teacher"): each consistent hypothesis (`consistent`, indices into
// `hypotheses`) widened by one step, what one more value seen unlike the
// others in one attribute would make of it: its narrowed attribute taken to
// one more of the objects' values of it; or an attribute of `shared` taken
// to its value and one more (when it narrows none yet), or dropped. In that
// order, attributes by name, values ascending; appended to `hypotheses` and
// `consistent`. A widened hypothesis takes in every member of the one it
// widens, so only consistent ones are widened; it is kept when it is
// consistent and its members are none of the hypotheses' already weighed
// (it is there for the objects they leave out, not to weigh a set of theirs
// again), scored as the others are.
void add_widened(std::vector<Category>& hypotheses, std::vector<Scored>& consistent,
                 const Numbering& numbering, const Outside& outside, const Draws& draws,
                 bool every) {
  auto add = [&](Category widened) {
    Members members = members_of(widened, numbering);
    if (!outside.kept_out_by(members)) return;
    if (std::any_of(consistent.begin(), consistent.end(), [&](const Scored& s) {
          return s.members.admitted == members.admitted;
        }))
      return;
    consistent.push_back(scored(hypotheses.size(), std::move(members), draws, every));
    hypotheses.push_back(std::move(widened));
  };
  // The objects' values of `key` that are not among `values`, ascending.
  auto other_values = [&](const std::string& key,
                          const std::vector<std::string>& values) {
    std::set<std::string_view> others;
    for (const Attributes* attributes : numbering.attributes()) {
      auto it = attributes->find(key);
      if (it != attributes->end() &&
          std::find(values.begin(), values.end(), it->second) == values.end())
        others.insert(it->second);
    }
    return others;
  };
  auto one_more = [](Category c, const std::string& key, std::vector<std::string> values,
                     std::string_view other) {
    c.varying = key;
    c.values = std::move(values);
    c.values.emplace_back(other);
    std::sort(c.values.begin(), c.values.end());
    return c;
  };
  const std::size_t base = consistent.size();
  for (std::size_t c = 0; c < base; ++c) {
    const Category from = hypotheses[consistent[c].index];  // a copy: hypotheses grows
    if (!from.varying.empty()) {
      for (std::string_view other : other_values(from.varying, from.values))
        add(one_more(from, from.varying, from.values, other));
    }
    for (const auto& [key, value] : from.shared) {
      Category dropped = from;
      dropped.shared.erase(key);
      if (from.varying.empty()) {
        for (std::string_view other : other_values(key, {value}))
          add(one_more(dropped, key, {value}, other));
      }
      add(std::move(dropped));
    }
  }
}

// The posterior of the consistent hypotheses and the object that splits it
// most evenly; none when they agree on every object.
std::optional<CategoryAsk> ask_of(const std::vector<Category>& hypotheses,
                                  const std::vector<Scored>& consistent,
                                  const CategoryObjects& objects) {
  if (consistent.size() < 2) return std::nullopt;
  // Distinct member sets, each with its likelihood (1 / product), relative
  // to the likeliest so that the exponent stays in range.
  long double least = consistent.front().log_product;
  for (const auto& scored : consistent) least = std::min(least, scored.log_product);
  std::vector<const Scored*> distinct;
  std::vector<long double> weight;
  for (const auto& scored : consistent) {
    const long double w = std::exp(least - scored.log_product);
    if (w == 0) continue;  // no mass left to ask about
    auto same = std::find_if(distinct.begin(), distinct.end(), [&](const Scored* d) {
      return d->members.admitted == scored.members.admitted;
    });
    if (same == distinct.end()) {
      distinct.push_back(&scored);
      weight.push_back(w);
    } else {
      weight[static_cast<std::size_t>(same - distinct.begin())] += w;
    }
  }
  if (distinct.size() < 2) return std::nullopt;
  long double total = 0;
  for (long double w : weight) total += w;
  std::optional<CategoryAsk> ask;
  long double best = 2;
  std::size_t n = 0;
  for (auto it = objects.begin(); it != objects.end(); ++it, ++n) {
    long double yes = 0;
    std::size_t admitting = 0;
    for (std::size_t h = 0; h < distinct.size(); ++h) {
      if (distinct[h]->members.admitted[n] == 0) continue;
      yes += weight[h];
      ++admitting;
    }
    if (admitting == 0 || admitting == distinct.size()) continue;  // all agree
    yes /= total;
    const long double off = std::fabs(yes - 0.5L);
    if (off < best) {  // the first by name among equals
      best = off;
      if (!ask) ask.emplace();
      ask->object = it->first;
      ask->yes = static_cast<double>(yes);
    }
  }
  if (!ask) return std::nullopt;
  // Likeliest first; among equals, the stated order.
  std::vector<std::size_t> order(distinct.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
  for (std::size_t i : order) {
    ask->hypotheses.push_back(hypotheses[distinct[i]->index]);
    ask->weights.push_back(static_cast<double>(weight[i] / total));
  }
  return ask;
}

}  // namespace

CategorySearch search_category(const CategoryEvidence& evidence,
                               const CategoryObjects& objects) {
  const std::vector<std::string> known = members_known(evidence, objects);
  std::vector<Category> hypotheses = hypotheses_of(known, objects);
  CategorySearch found;
  if (known.size() < 2) {  // one value: a constant, nothing to weigh or ask
    found.category = std::move(hypotheses.front());
    return found;
  }
  const Numbering numbering(objects);
  // Known outside, by number; a value seen is in the category whatever else
  // says it is outside.
  Outside outside;
  outside.known.assign(numbering.attributes().size(), 0);
  for (std::size_t number : numbering.numbers(evidence.outside)) {
    if (number == kUnknown) {
      outside.unknown = true;
    } else {
      outside.known[number] = 1;
    }
  }
  for (const auto& value : evidence.seen) {
    if (const std::size_t number = numbering.number(value); number != kUnknown)
      outside.known[number] = 0;
  }
  for (std::string_view value : evidence.fits) {
    if (const std::size_t number = numbering.number(value); number != kUnknown)
      outside.known[number] = 0;
  }
  const Draws draws = evidence.every ? Draws{} : read_draws(evidence, numbering);
  std::vector<Scored> consistent;
  for (std::size_t h = 0; h < hypotheses.size(); ++h) {
    Members members = members_of(hypotheses[h], numbering);
    if (outside.kept_out_by(members))
      consistent.push_back(scored(h, std::move(members), draws, evidence.every));
  }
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
  // The learned category is the data's; the question also weighs what the
  // values seen share by chance (`best` is not read from here on).
  // Weighed by the draws' product, or for "every" by the objects present and
  // not done; choices a preference explains (no draws) weigh none of them.
  if (evidence.every || !draws.world.empty())
    add_widened(hypotheses, consistent, numbering, outside, draws, evidence.every);
  found.ask = ask_of(hypotheses, consistent, objects);
  return found;
}

}  // namespace precon::detail
