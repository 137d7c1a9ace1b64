#include "precon/learn/constraints.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "learn/normalize.hpp"
#include "learn/order_evidence.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"
#include "util/tuple_set.hpp"

namespace precon {
namespace {

constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);

// Strict reachability (paths of length >= 1) over n nodes.
std::vector<std::vector<bool>> reachability(const std::vector<std::vector<bool>>& edge) {
  const std::size_t n = edge.size();
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (std::size_t s = 0; s < n; ++s) {
    std::vector<std::size_t> stack;
    for (std::size_t t = 0; t < n; ++t) {
      if (edge[s][t]) stack.push_back(t);
    }
    while (!stack.empty()) {
      std::size_t v = stack.back();
      stack.pop_back();
      if (reach[s][v]) continue;
      reach[s][v] = true;
      for (std::size_t t = 0; t < n; ++t) {
        if (edge[v][t] && !reach[s][t]) stack.push_back(t);
      }
    }
  }
  return reach;
}

}  // namespace

Amount Precedence::support() const {
  if (together == 0) return Amount{};
  return Amount(static_cast<std::int64_t>(holds), static_cast<std::int64_t>(together));
}

namespace {

// An option's value in (0, 1]; `expected` says what it is for the message,
// which names the option as its field (each front end spells it).
Amount parse_unit_fraction(const std::string& text, const char* field,
                           const std::string& expected) {
  auto value = Amount::parse(text);
  if (!value || value->is_zero() || *value > Amount(1)) {
    throw InputError("", FieldName{field},
                     ": expected " + expected + ", got '" + printable(text) + "'");
  }
  return *value;
}

}  // namespace

Amount parse_order_support(const std::string& text) {
  return parse_unit_fraction(text, kOrderSupportField,
                             "a fraction S with 0 < S <= 1 (such as 0.8 or 4/5)");
}

Amount parse_confidence(const std::string& text) {
  return parse_unit_fraction(text, kConfidenceField,
                             "a probability C with 0 < C <= 1 (such as 0.95 or 19/20)");
}

void InstanceLog::reserve(std::size_t steps, std::size_t demonstrations) {
  steps_.reserve(steps);
  starts_.reserve(demonstrations + 1);
}

InstanceLog InstanceLog::subset(std::shared_ptr<const InstanceLog> base,
                                std::size_t count, std::size_t skip) {
  if (!base || count > base->size() || (skip != kNoSkip && skip >= count))
    throw InternalError("an instance log subset outside its log");
  InstanceLog out;
  // The view's steps: its first `count`'s, less the one skipped (each of
  // base's demonstrations is a span into its flat steps, in order).
  std::size_t steps = 0;
  if (count > 0) {
    const auto first = (*base)[0];
    const auto last = (*base)[count - 1];
    steps = static_cast<std::size_t>(last.data() + last.size() - first.data());
  }
  if (skip != kNoSkip) steps -= (*base)[skip].size();
  out.count_ = count;
  out.skip_ = skip;
  out.steps_in_view_ = steps;
  out.base_ = std::move(base);
  return out;
}

namespace {

void check_options(const ConstraintOptions& options) {
  if (options.order_support.is_zero() || options.order_support > Amount(1)) {
    throw InputError("the order support must be in (0, 1]");
  }
  if (options.confidence.is_zero() || options.confidence > Amount(1)) {
    throw InputError("the confidence must be in (0, 1]");
  }
}

}  // namespace

// Statistics that do not fit the model (given through the API, or read from
// a model file) would index past what it has.
void Constraints::check_fits(const Model& model, const ConstraintStatistics& counts) {
  auto fail = [](const std::string& what) {
    throw InputError("the constraint statistics do not fit the model: " + what);
  };
  if (counts.demonstrations != model.unit_log().demonstration_count())
    fail("they count " + std::to_string(counts.demonstrations) +
         " demonstrations, the model has " +
         std::to_string(model.unit_log().demonstration_count()));
  if (counts.count_votes.size() != model.units().size())
    fail("one count per unit expected");
  std::size_t n = 0;
  for (UnitId u = 0; u < counts.count_votes.size(); ++u) {
    const auto& votes = counts.count_votes[u];
    if (!votes.empty()) n += votes.size() - 1;
  }
  if (counts.instances.size() != n) fail("one entry per instance expected");
  if (counts.holds.size() != n * n || counts.adjacent.size() != n * n)
    fail("one pair count per pair of instances expected");
  std::size_t i = 0;
  for (UnitId u = 0; u < counts.count_votes.size(); ++u) {
    const std::size_t members = model.unit(u).members.size();
    for (std::size_t k = 1; k < counts.count_votes[u].size(); ++k, ++i) {
      const auto& instance = counts.instances[i];
      std::size_t voted = 0;
      for (std::size_t v = 0; v < instance.amounts.size(); ++v) {
        const auto& vote = instance.amounts[v];
        if (vote.amounts.size() != members) fail("one amount per member expected");
        if (vote.first >= counts.demonstrations)
          fail("a first demonstration past the last");
        if (vote.count == 0 || (v > 0 && vote.first <= instance.amounts[v - 1].first))
          fail("the amounts of an instance come by first demonstration, each counted");
        voted += vote.count;
      }
      if (voted != instance.support)
        fail("every demonstration of an instance has amounts");
    }
  }
}

Constraints Constraints::learn(const Model& model, const ConstraintOptions& options,
                               ConstraintStatistics* counted) {
  if (const ConstraintStatistics* cached = model.constraint_statistics()) {
    if (counted != nullptr) *counted = *cached;
    return learn(model, *cached, options);
  }
  Constraints c = with_options(options);
  ConstraintStatistics counts = c.count_into(model);
  c.decide(model, counts);
  if (counted != nullptr) *counted = std::move(counts);
  return c;
}

Constraints Constraints::learn(const Model& model, const ConstraintStatistics& counts,
                               const ConstraintOptions& options) {
  Constraints c = with_options(options);
  check_fits(model, counts);
  c.make_instances(model.units(), counts);
  c.count_demonstrations(model.unit_log(), nullptr);
  c.decide(model, counts);
  return c;
}

Constraints Constraints::learn(const Model& model, const ConstraintStatistics& counts,
                               const ConstraintOptions& options,
                               InstanceLog demonstrations) {
  return learn(model, counts, options, std::move(demonstrations), nullptr);
}

Constraints Constraints::learn(const Model& model, const ConstraintStatistics& counts,
                               const ConstraintOptions& options,
                               InstanceLog demonstrations, const ChoicePlaces* places) {
  Constraints c = with_options(options);
  check_fits(model, counts);
  if (demonstrations.size() != model.unit_log().demonstration_count() ||
      demonstrations.step_count() != model.unit_log().step_count())
    throw InternalError("the instances given are not the model's demonstrations");
  c.make_instances(model.units(), counts);
  c.demonstrations_ = std::move(demonstrations);
  c.given_places_ = places;
  c.decide(model, counts);
  c.given_places_ = nullptr;
  return c;
}

std::vector<char> Constraints::required_instances() const {
  std::vector<char> out(instances_.size(), 0);
  for (std::size_t i = 0; i < instances_.size(); ++i)
    out[i] = static_cast<char>(instances_[i].required);
  return out;
}

namespace {

// Each optional instance's occurrence between the required ones around it:
// one pass, the occurrences since the last required one waiting for the
// next.
template <typename Note>
void places_in(std::span<const std::uint32_t> demo, const std::vector<char>& required,
               std::vector<std::uint32_t>& waiting, Note note) {
  constexpr std::uint32_t kNone = Constraints::ChoicePlaces::kNone;
  std::uint32_t before = kNone;
  waiting.clear();
  for (std::uint32_t i : demo) {
    if (required[i] == 0) {
      waiting.push_back(i);
      continue;
    }
    for (std::uint32_t w : waiting) note(w, before, i);
    waiting.clear();
    before = i;
  }
  for (std::uint32_t w : waiting) note(w, before, kNone);
}

}  // namespace

Constraints::ChoicePlaces Constraints::places_of(const InstanceLog& demonstrations,
                                                 std::vector<char> required,
                                                 std::size_t first, std::size_t last) {
  detail::TupleSet<3> seen;
  for_each_place(
      demonstrations, required, first, last,
      [&](std::size_t, std::uint32_t i, std::uint32_t before, std::uint32_t after) {
        seen.insert({i, before, after});
      });
  ChoicePlaces out;
  out.required = std::move(required);
  out.places = seen.flat();
  return out;
}

void Constraints::for_each_place(
    const InstanceLog& demonstrations, const std::vector<char>& required,
    std::size_t first, std::size_t last,
    const std::function<void(std::size_t, std::uint32_t, std::uint32_t, std::uint32_t)>&
        note) {
  std::vector<std::uint32_t> waiting;
  for (std::size_t d = first; d < last; ++d) {
    places_in(demonstrations[d], required, waiting,
              [&](std::uint32_t i, std::uint32_t before, std::uint32_t after) {
                note(d, i, before, after);
              });
  }
}

void Constraints::ChoicePlaces::merge(const ChoicePlaces& other) {
  if (other.required != required)
    throw InternalError("choice places found with other required instances");
  places = detail::merged_in_order<3>(places, other.places);
}

ConstraintStatistics Constraints::count(const Model& model) {
  if (const ConstraintStatistics* cached = model.constraint_statistics()) return *cached;
  Constraints c;
  return c.count_into(model);
}

ConstraintStatistics Constraints::count(const std::vector<Unit>& units,
                                        const UnitLog& log) {
  Constraints c;
  return c.count_into(units, log);
}

Constraints Constraints::with_options(const ConstraintOptions& options) {
  check_options(options);
  Constraints c;
  c.order_support_ = options.order_support;
  c.confidence_ = options.confidence;
  return c;
}

// The counting: the instances and the demonstrations as instances, kept,
// and the statistics returned.
ConstraintStatistics Constraints::count_into(const Model& model) {
  return count_into(model.units(), model.unit_log());
}

ConstraintStatistics Constraints::count_into(const std::vector<Unit>& units,
                                             const UnitLog& log) {
  ConstraintStatistics counts;
  count_units(log, counts);
  make_instances(units, counts);
  count_demonstrations(log, &counts);
  return counts;
}

// Everything else follows from the counts.
void Constraints::decide(const Model& model, const ConstraintStatistics& counts) {
  learn_amounts(counts);
  apply_told_requirements(model);
  collect_told_orders(model);
  learn_fixed_positions(counts);
  learn_pairs(counts);
  learn_choices(model);
  plan_instances();
  learn_precedence();
  weigh_evidence();
  index_precedence();
  classify(model);
}

// How many times each demonstration does each unit: the instances to make
// (up to the most times) and the target count.
void Constraints::count_units(const UnitLog& log, ConstraintStatistics& counts) {
  const std::size_t demos = log.demonstration_count();
  counts.demonstrations = demos;
  std::vector<std::size_t> done;  // per unit, in this demonstration
  std::vector<UnitId> touched;    // the units this demonstration does
  for (std::size_t d = 0; d < demos; ++d) {
    for (std::uint32_t symbol : log.demonstration(d)) {
      UnitId u = log.unit_of(symbol);
      if (u >= done.size()) done.resize(std::size_t{u} + 1, 0);
      if (done[u]++ == 0) touched.push_back(u);
    }
    for (UnitId u : touched) {
      if (u >= counts.count_votes.size()) counts.count_votes.resize(std::size_t{u} + 1);
      auto& votes = counts.count_votes[u];
      if (done[u] >= votes.size()) votes.resize(done[u] + 1, 0);
      ++votes[done[u]];
      done[u] = 0;
    }
    touched.clear();
  }
}

// An instance for every occurrence some demonstration has: the model
// represents each demonstration it learned from. The target: the most common
// count among the demonstrations that do the unit; ties to the smaller, so
// that a rare extra occurrence is not planned.
void Constraints::make_instances(const std::vector<Unit>& unit_list,
                                 const ConstraintStatistics& counts) {
  const std::size_t units = unit_list.size();
  counts_.assign(units, 0);
  min_counts_.assign(units, 0);
  by_unit_.assign(units, {});
  unit_sizes_.clear();
  for (const auto& unit : unit_list) unit_sizes_.push_back(unit.members.size());
  for (UnitId u = 0; u < units; ++u) {
    const std::vector<std::size_t> none;
    const auto& votes = u < counts.count_votes.size() ? counts.count_votes[u] : none;
    std::size_t doing = 0;
    std::size_t best_votes = 0;
    for (std::size_t k = 1; k < votes.size(); ++k) {
      doing += votes[k];
      if (votes[k] > best_votes) {
        counts_[u] = k;
        best_votes = votes[k];
      }
    }
    if (doing == counts.demonstrations) {
      for (std::size_t k = 1; k < votes.size() && min_counts_[u] == 0; ++k) {
        if (votes[k] > 0) min_counts_[u] = k;
      }
    }
    const Unit& unit = unit_list[u];
    const std::size_t max_count = votes.empty() ? 0 : votes.size() - 1;
    for (std::size_t k = 1; k <= max_count; ++k) {
      Instance instance;
      instance.unit = u;
      instance.occurrence = k;
      instance.id = max_count > 1 ? unit.id + "#" + std::to_string(k) : unit.id;
      by_unit_[u].push_back(instances_.size());
      instances_.push_back(std::move(instance));
    }
  }
}

// The pass over the demonstrations: each as its instances (kept flat for
// the planner) and, when `counts` is given, the counters per instance and per
// pair. A pair costs one increment per demonstration that has both, so a
// demonstration of k instances costs k^2 / 2.
void Constraints::count_demonstrations(const UnitLog& log, ConstraintStatistics* counts) {
  const std::size_t n = instances_.size();
  const std::size_t demos = log.demonstration_count();
  // Per symbol of the unit log and occurrence k (index k - 1): how many
  // demonstrations reached those amounts there, and the first that did.
  std::vector<std::vector<ConstraintStatistics::AmountVote>> votes_by_symbol;
  std::vector<std::size_t> first_position;
  if (counts != nullptr) {
    counts->instances.assign(n, {});
    first_position.assign(n, kAbsent);
    votes_by_symbol.assign(log.symbol_count(), {});
    counts->holds.assign(n * n, 0);
    counts->adjacent.assign(n * n, 0);
  }
  demonstrations_.reserve(log.step_count(), demos);
  std::vector<std::size_t> done(by_unit_.size(), 0);  // per unit, in this demonstration
  std::vector<InstanceId> sequence;
  for (std::size_t d = 0; d < demos; ++d) {
    sequence.clear();
    std::size_t position = 1;  // aggregated, of the next step
    for (std::uint32_t symbol : log.demonstration(d)) {
      const UnitId u = log.unit_of(symbol);
      const std::size_t k = done[u]++;
      if (k >= by_unit_[u].size())
        throw InputError(
            "the constraint statistics do not fit the model: demonstration " +
            std::to_string(d + 1) + " does a unit more times than counted");
      const InstanceId id = by_unit_[u][k];
      if (counts != nullptr) {
        auto& votes = votes_by_symbol[symbol];
        if (votes.size() <= k) votes.resize(k + 1);
        if (votes[k].count++ == 0) votes[k].first = d;
        ConstraintStatistics::InstanceCounts& at = counts->instances[id];
        ++at.support;
        if (d == 0) first_position[id] = position;
        if (first_position[id] == position) ++at.same_position;
        std::uint32_t* before = counts->holds.data() + id * n;
        for (InstanceId earlier : sequence) ++before[earlier];
        if (!sequence.empty()) ++counts->adjacent[id * n + sequence.back()];
      }
      position += unit_sizes_[u];
      sequence.push_back(id);
      demonstrations_.push(id);
    }
    demonstrations_.end_demonstration();
    for (InstanceId id : sequence) done[instances_[id].unit] = 0;
  }
  if (counts == nullptr) return;
  for (std::uint32_t s = 0; s < votes_by_symbol.size(); ++s) {
    const UnitStep& step = log.symbol(s);
    for (std::size_t k = 0; k < votes_by_symbol[s].size(); ++k) {
      ConstraintStatistics::AmountVote vote = votes_by_symbol[s][k];
      if (vote.count == 0) continue;
      vote.amounts = step.amounts;
      counts->instances[by_unit_[step.unit][k]].amounts.push_back(std::move(vote));
    }
  }
  for (InstanceId i = 0; i < n; ++i) {
    auto& instance = counts->instances[i];
    std::sort(instance.amounts.begin(), instance.amounts.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    if (first_position[i] != kAbsent) instance.position = first_position[i];
  }
}

// Each instance's support and amounts: the target totals are the most
// common (ties to the earliest demonstration), the range the smallest and
// largest per member.
void Constraints::learn_amounts(const ConstraintStatistics& counts) {
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    Instance& instance = instances_[i];
    const auto& seen = counts.instances[i];
    instance.demonstrations = seen.support;
    instance.required = instance.demonstrations == counts.demonstrations;
    std::size_t best = 0;
    for (const auto& vote : seen.amounts) {
      if (instance.totals.empty()) {
        instance.lowest = vote.amounts;
        instance.highest = vote.amounts;
      }
      for (std::size_t m = 0; m < vote.amounts.size() && m < instance.lowest.size();
           ++m) {
        instance.lowest[m] = std::min(instance.lowest[m], vote.amounts[m]);
        instance.highest[m] = std::max(instance.highest[m], vote.amounts[m]);
      }
      // By first demonstration: a later vote wins only with more.
      if (instance.totals.empty() || vote.count > best) {
        instance.totals = vote.amounts;
        best = vote.count;
      }
    }
  }
}

// Told required or optional (docs/constraints.md, "Told facts"): the first
// occurrence of the behavior's unit is required or not as told, whatever
// the demonstrations counted. A behavior the model has no unit for (never
// demonstrated, or removed as irrelevant) has no instance to tell about.
void Constraints::apply_told_requirements(const Model& model) {
  const ToldFacts& told = model.told();
  auto first_instance = [&](const std::string& behavior) -> Instance* {
    auto where = model.locate(behavior);
    if (!where || by_unit_[where->unit].empty()) return nullptr;
    return &instances_[by_unit_[where->unit].front()];
  };
  for (const auto& r : told.required) {
    if (Instance* i = first_instance(r.id)) {
      i->required = true;
      i->required_told = true;
    }
  }
  for (const auto& o : told.optional) {
    if (Instance* i = first_instance(o.id)) {
      i->required = false;
      i->required_told = true;
    }
  }
}

// "Y needs X" as an order of first occurrences, unit(X)#1 before unit(Y)#1;
// Y's first occurrence is then complete. Within one unit the strict sequence
// already orders the members.
void Constraints::collect_told_orders(const Model& model) {
  auto first_instance = [&](const std::string& behavior) -> std::optional<InstanceId> {
    auto where = model.locate(behavior);
    if (!where || by_unit_[where->unit].empty()) return std::nullopt;
    return by_unit_[where->unit].front();
  };
  for (const auto& p : model.told().preconditions) {
    auto y = first_instance(p.behavior.id);
    if (!y) continue;
    // What must come before a unit is what must come before its first
    // member; a later member's told needs are orders into the unit too.
    if (model.locate(p.behavior.id)->member == 0)
      instances_[*y].preconditions_told = true;
    for (const auto& need : p.needs) {
      auto x = first_instance(need.id);
      if (!x || *x == *y) continue;
      if (std::find(told_orders_.begin(), told_orders_.end(), std::pair{*x, *y}) ==
          told_orders_.end())
        told_orders_.emplace_back(*x, *y);
    }
  }
}

// An instance every demonstration has at the same position (1.3.3).
void Constraints::learn_fixed_positions(const ConstraintStatistics& counts) {
  for (InstanceId i = 0; i < instances_.size(); ++i) {
    // Told preconditions are complete: a position they do not imply is a habit.
    if (instances_[i].preconditions_told) continue;
    const auto& at = counts.instances[i];
    if (at.position && at.same_position == counts.demonstrations)
      fixed_.push_back(FixedPosition{i, *at.position});
  }
}

namespace {

// Where an instance stands in a demonstration: the required instances right
// around it (kAbsent for the start or the end).
using Place = std::pair<std::size_t, std::size_t>;

// Whether two lists in order share an element.
bool share_one(const std::vector<Place>& a, const std::vector<Place>& b) {
  auto x = a.begin();
  auto y = b.begin();
  while (x != a.end() && y != b.end()) {
    if (*x < *y) {
      ++x;
    } else if (*y < *x) {
      ++y;
    } else {
      return true;
    }
  }
  return false;
}

}  // namespace

// A choice's options become one choice: its demonstrations are those with
// any option (a told choice's options may have been done together).
void Constraints::add_choice(Choice choice, std::vector<bool>& grouped) {
  for (InstanceId o : choice.options) {
    grouped[o] = true;
    instances_[o].choice = choices_.size();
  }
  for (std::size_t d = 0; d < demonstrations_.size(); ++d) {
    const auto demo = demonstrations_[d];
    if (std::any_of(demo.begin(), demo.end(), [&](InstanceId i) {
          return std::binary_search(choice.options.begin(), choice.options.end(), i);
        }))
      ++choice.demonstrations;
  }
  choice.required = choice.demonstrations == demonstrations_.size();
  choices_.push_back(std::move(choice));
}

// Told alternatives (docs/constraints.md, "Told facts"): the first
// occurrences of their units are one choice, whatever the demonstrations
// did, and optional (one of them each time, never all). Options the model
// has no unit for are left out; fewer than two left make no choice.
void Constraints::add_told_choices(const Model& model, std::vector<bool>& grouped) {
  for (const ToldGroup& group : model.told().alternatives) {
    Choice choice;
    choice.told = true;
    for (const ToldName& name : group.behaviors) {
      auto where = model.locate(name.id);
      if (!where || by_unit_[where->unit].empty()) continue;
      InstanceId i = by_unit_[where->unit].front();
      if (grouped[i]) continue;  // two of its behaviors in one unit
      grouped[i] = true;
      choice.options.push_back(i);
    }
    for (InstanceId o : choice.options) grouped[o] = false;
    if (choice.options.size() < 2) continue;
    std::sort(choice.options.begin(), choice.options.end());
    for (InstanceId o : choice.options) instances_[o].required = false;
    add_choice(std::move(choice), grouped);
  }
}

// Two optional units done once, never in the same demonstration, at the
// same place: the demonstrations chose between them. Told alternatives
// come first; a told not_alternatives pair is never grouped.
// Per instance, the places of a single one (learn_choices), in order: from
// the places given when they were found with these required instances,
// else from a pass over the demonstrations.
std::vector<std::vector<Place>> Constraints::single_places(
    const std::vector<char>& is_single) const {
  const std::size_t n = instances_.size();
  auto place = [](std::uint32_t before, std::uint32_t after) {
    auto widen = [](std::uint32_t i) {
      return i == ChoicePlaces::kNone ? kAbsent : std::size_t{i};
    };
    return Place{widen(before), widen(after)};
  };
  const std::vector<char> required = required_instances();
  if (given_places_ != nullptr && given_places_->required == required) {
    std::vector<std::vector<Place>> out(n);
    const auto& given = given_places_->places;
    for (std::size_t k = 0; k + 2 < given.size(); k += 3) {
      if (given[k] < n && is_single[given[k]] != 0)
        out[given[k]].push_back(place(given[k + 1], given[k + 2]));
    }
    return out;  // in order: the triples are
  }
  detail::TupleSet<3> seen;
  std::vector<std::uint32_t> waiting;
  for (std::size_t d = 0; d < demonstrations_.size(); ++d) {
    places_in(demonstrations_[d], required, waiting,
              [&](std::uint32_t i, std::uint32_t before, std::uint32_t after) {
                if (is_single[i] != 0) seen.insert({i, before, after});
              });
  }
  std::vector<std::vector<Place>> out(n);
  for (const auto& [i, before, after] : seen.sorted())
    out[i].push_back(place(before, after));
  return out;
}

void Constraints::learn_choices(const Model& model) {
  const std::size_t n = instances_.size();
  std::vector<bool> grouped(n, false);
  add_told_choices(model, grouped);
  // Once per instance, as it is asked at every step.
  std::vector<char> is_single(n, 0);
  for (InstanceId i = 0; i < n; ++i)
    is_single[i] = static_cast<char>(!instances_[i].required &&
                                     by_unit_[instances_[i].unit].size() == 1 &&
                                     instances_[i].demonstrations > 0 && !grouped[i]);
  // Options grouped into a choice below are no longer single.
  auto single = [&](InstanceId i) { return is_single[i] != 0 && !grouped[i]; };
  if (std::none_of(is_single.begin(), is_single.end(), [](char c) { return c != 0; }))
    return;
  const std::vector<std::vector<Place>> places = single_places(is_single);
  const ToldFacts& told = model.told();
  auto told_apart = [&](InstanceId a, InstanceId b) {
    if (told.not_alternatives.empty()) return false;
    const auto& ma = model.unit(instances_[a].unit).members;
    const auto& mb = model.unit(instances_[b].unit).members;
    return std::any_of(ma.begin(), ma.end(), [&](const std::string& x) {
      return std::any_of(mb.begin(), mb.end(), [&](const std::string& y) {
        return told.told_not_alternatives(x, y);
      });
    });
  };
  auto compatible = [&](InstanceId a, InstanceId b) {
    if (pairs_[a][b].together > 0) return false;
    return share_one(places[a], places[b]) && !told_apart(a, b);
  };
  for (InstanceId a = 0; a < n; ++a) {
    if (!single(a)) continue;
    for (InstanceId b = a + 1; b < n; ++b)
      if (single(b) && compatible(a, b)) exclusive_pairs_.emplace_back(a, b);
  }
  auto exclusive = [&](InstanceId a, InstanceId b) {
    return std::binary_search(exclusive_pairs_.begin(), exclusive_pairs_.end(),
                              std::pair{std::min(a, b), std::max(a, b)});
  };
  for (InstanceId i = 0; i < n; ++i) {
    if (!single(i)) continue;
    Choice choice;
    choice.options.push_back(i);
    for (InstanceId j = i + 1; j < n; ++j) {
      if (!single(j)) continue;
      if (std::all_of(choice.options.begin(), choice.options.end(),
                      [&](InstanceId o) { return exclusive(o, j); }))
        choice.options.push_back(j);
    }
    if (choice.options.size() < 2) continue;
    add_choice(std::move(choice), grouped);
  }
}

// What the planner does: every required instance; an optional one when most
// demonstrations do it (for U#k, k up to the target count of U); of a choice,
// the most common option when most demonstrations make the choice at all.
void Constraints::plan_instances() {
  const std::size_t everyone = demonstrations_.size();
  for (auto& instance : instances_) {
    const Instance& first = instances_[by_unit_[instance.unit].front()];
    instance.planned =
        instance.required || (instance.occurrence <= counts_[instance.unit] &&
                              2 * first.demonstrations > everyone && !instance.choice);
  }
  for (const auto& choice : choices_) {
    if (2 * choice.demonstrations <= everyone) continue;
    InstanceId best = choice.options.front();
    for (InstanceId o : choice.options) {
      if (instances_[o].demonstrations > instances_[best].demonstrations) best = o;
    }
    instances_[best].planned = true;
  }
}

// Every pair's counts: in a demonstration with both, exactly one is first.
void Constraints::learn_pairs(const ConstraintStatistics& counts) {
  const std::size_t n = instances_.size();
  pairs_.assign(n, std::vector<Precedence>(n));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      Precedence& p = pairs_[x][y];
      p.before = x;
      p.after = y;
      if (x == y) continue;
      p.holds = counts.holds[y * n + x];
      p.together = p.holds + counts.holds[x * n + y];
      p.adjacent = counts.adjacent[y * n + x];
    }
  }
}

// The candidates: the orders kept by at least the support.
void Constraints::learn_precedence() {
  const std::size_t n = instances_.size();
  std::vector<Precedence> candidates;
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      const Precedence& p = pairs_[x][y];
      if (x != y && p.together > 0 && p.support() >= order_support_)
        candidates.push_back(p);
    }
  }
  close_consistently(std::move(candidates));
}

// The candidates as one strict partial order: strongest first (within a unit,
// then support, then how many demonstrations, then how often adjacent), each
// added with what it implies unless that closes a cycle or implies an order
// the demonstrations contradict (below the support). What is left out is
// reported as dropped.
void Constraints::close_consistently(std::vector<Precedence> candidates) {
  const std::size_t n = instances_.size();
  auto same_unit = [&](const Precedence& p) {
    return instances_[p.before].unit == instances_[p.after].unit;
  };
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](const Precedence& a, const Precedence& b) {
                     if (same_unit(a) != same_unit(b)) return same_unit(a);
                     auto order = a.support() <=> b.support();
                     if (order != 0) return order > 0;
                     if (a.holds != b.holds) return a.holds > b.holds;
                     return a.adjacent > b.adjacent;
                   });
  order_.assign(n, std::vector<bool>(n, false));
  auto contradicted = [&](InstanceId a, InstanceId b) {
    const Precedence& p = pairs_[a][b];
    return p.together > 0 && p.support() < order_support_;
  };
  // The told orders first, whatever the demonstrations did: the teacher
  // knows. Only a cycle through a strict sequence's members can refuse one
  // (two behaviors of one unit told the other way round across units).
  std::vector<Precedence> told;
  for (const auto& [x, y] : told_orders_) {
    Precedence p = pairs_[x][y];
    p.told = true;
    told.push_back(p);
  }
  candidates.insert(candidates.begin(), told.begin(), told.end());
  for (const Precedence& p : candidates) {
    if (order_[p.before][p.after]) continue;
    std::vector<InstanceId> down{p.before};
    std::vector<InstanceId> up{p.after};
    for (InstanceId a = 0; a < n; ++a) {
      if (order_[a][p.before]) down.push_back(a);
      if (order_[p.after][a]) up.push_back(a);
    }
    bool ok = !order_[p.after][p.before];
    for (std::size_t i = 0; i < down.size() && ok; ++i) {
      for (std::size_t j = 0; j < up.size() && ok; ++j) {
        ok =
            down[i] != up[j] && (same_unit(p) || p.told || !contradicted(down[i], up[j]));
      }
    }
    if (!ok) {
      dropped_.push_back(p);
      continue;
    }
    for (InstanceId a : down) {
      for (InstanceId b : up) order_[a][b] = true;
    }
  }
}

// Each order's strength (docs/constraints.md, "Evidence"): for a pair the
// order does not imply through others (a covering pair), the posterior that
// it is required given how often it held and how likely x would come first
// anyway in the rest of the order; for an implied pair, the strongest chain
// of covering pairs. Required: at least the confidence.
void Constraints::weigh_evidence() {
  const std::size_t n = instances_.size();
  std::vector<std::vector<double>> strength(n, std::vector<double>(n, 0));
  // The extensions of the whole order, counted once for every pair.
  const std::optional<double> extensions =
      detail::count_linear_extensions(order_, detail::kMaxDownsets);
  std::vector<std::vector<std::optional<double>>> chance(
      n, std::vector<std::optional<double>>(n));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!order_[x][y]) continue;
      bool covering = true;
      for (InstanceId z = 0; z < n && covering; ++z)
        covering = !(order_[x][z] && order_[z][y]);
      if (!covering) continue;
      if (instances_[x].unit == instances_[y].unit) {
        strength[x][y] = 1;
        continue;
      }
      // Into a told instance only the told orders (and what they imply
      // through the chains below) are required.
      if (instances_[y].preconditions_told) continue;
      // The rest of the order: the pair taken out for the count, then back.
      order_[x][y] = false;
      double p = detail::fraction_before(order_, x, y, extensions);
      order_[x][y] = true;
      const Precedence& pair = pairs_[x][y];
      strength[x][y] = detail::order_strength(pair.holds, pair.together - pair.holds, p,
                                              order_support_);
      chance[x][y] = p;
    }
  }
  for (const auto& [x, y] : told_orders_) {
    if (order_[x][y]) strength[x][y] = 1;
  }
  const std::vector<std::vector<bool>> by_position = orders_of_positions();
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (order_[x][y] && by_position[x][y])
        strength[x][y] = std::max(strength[x][y], fixed_strength());
    }
  }
  // Strongest chains: the max-min closure (Floyd-Warshall over a DAG).
  for (InstanceId z = 0; z < n; ++z) {
    for (InstanceId x = 0; x < n; ++x) {
      if (!order_[x][z]) continue;
      for (InstanceId y = 0; y < n; ++y) {
        if (order_[z][y])
          strength[x][y] =
              std::max(strength[x][y], std::min(strength[x][z], strength[z][y]));
      }
    }
  }
  const double confidence = confidence_.to_double();
  precedes_.assign(n, std::vector<bool>(n, false));
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!order_[x][y]) continue;
      pairs_[x][y].strength = strength[x][y];
      pairs_[x][y].chance = chance[x][y];
      pairs_[x][y].by_position = by_position[x][y];
      pairs_[x][y].told = std::find(told_orders_.begin(), told_orders_.end(),
                                    std::pair{x, y}) != told_orders_.end();
      Precedence p = pairs_[x][y];
      if (p.strength >= confidence) {
        precedence_.push_back(p);
        precedes_[x][y] = true;
      } else {
        habitual_.push_back(p);
      }
    }
  }
  std::stable_sort(
      habitual_.begin(), habitual_.end(),
      [](const Precedence& a, const Precedence& b) { return a.strength > b.strength; });
}

// The orders fixed positions imply: nothing comes before an instance always
// 1st, and one fixed at p comes before one fixed at q > p. The planner keeps
// them whatever the orders' own evidence, so their strength is at least the
// positions'. Not into an instance whose preconditions were told: they are
// complete.
std::vector<std::vector<bool>> Constraints::orders_of_positions() const {
  const std::size_t n = instances_.size();
  std::vector<std::vector<bool>> out(n, std::vector<bool>(n, false));
  for (const FixedPosition& x : fixed_) {
    if (x.position == 1) {
      for (InstanceId y = 0; y < n; ++y) out[x.instance][y] = y != x.instance;
    }
    for (const FixedPosition& y : fixed_) {
      if (x.position < y.position) out[x.instance][y.instance] = true;
    }
  }
  for (InstanceId y = 0; y < n; ++y) {
    if (!instances_[y].preconditions_told) continue;
    for (InstanceId x = 0; x < n; ++x) out[x][y] = false;
  }
  return out;
}

void Constraints::index_precedence() {
  const std::size_t n = instances_.size();
  predecessors_.assign(n, {});
  successors_.assign(n, {});
  for (InstanceId x = 0; x < n; ++x) {
    for (InstanceId y = 0; y < n; ++y) {
      if (!precedes_[x][y]) continue;
      successors_[x].push_back(y);
      predecessors_[y].push_back(x);
    }
  }
}

void Constraints::classify(const Model& model) {
  // The same instances in the same order is the same units in that order.
  bool identical = true;
  for (std::size_t d = 1; d < demonstrations_.size() && identical; ++d) {
    auto demo = demonstrations_[d];
    auto first = demonstrations_[0];
    identical = std::equal(demo.begin(), demo.end(), first.begin(), first.end());
  }
  if (identical) {
    class_ = "1.1";
    return;
  }
  bool ordered =
      std::any_of(precedence_.begin(), precedence_.end(), [&](const Precedence& p) {
        return instances_[p.before].unit != instances_[p.after].unit;
      });
  bool sequences = std::any_of(model.units().begin(), model.units().end(),
                               [](const Unit& u) { return u.members.size() > 1; });
  if (ordered) parts_.push_back("1.3.1");
  if (sequences) parts_.push_back("1.3.2");
  if (!fixed_.empty()) parts_.push_back("1.3.3");
  class_ = parts_.empty() ? "1.2" : "1.3";
}

std::optional<InstanceId> Constraints::instance_of(UnitId unit,
                                                   std::size_t occurrence) const {
  if (unit >= by_unit_.size() || occurrence == 0 || occurrence > by_unit_[unit].size())
    return std::nullopt;
  return by_unit_[unit][occurrence - 1];
}

std::size_t Constraints::size(InstanceId id) const {
  return unit_sizes_.at(instances_.at(id).unit);
}

bool Constraints::precedes(InstanceId before, InstanceId after) const {
  return precedes_.at(before).at(after);
}

std::optional<std::size_t> Constraints::fixed_position(InstanceId id) const {
  for (const auto& f : fixed_) {
    if (f.instance == id) return f.position;
  }
  return std::nullopt;
}

std::vector<Precedence> Constraints::reduction() const {
  auto reach = reachability(precedes_);
  std::vector<Precedence> out;
  for (const auto& p : precedence_) {
    bool implied = false;
    for (InstanceId c = 0; c < instances_.size() && !implied; ++c) {
      implied = c != p.after && precedes_[p.before][c] && reach[c][p.after];
    }
    if (!implied) out.push_back(p);
  }
  return out;
}

std::vector<Precedence> Constraints::covering_candidates() const {
  const std::size_t n = instances_.size();
  const std::size_t words = (n + 63) / 64;
  // succ[x] and pred[y] as bit rows: x -> y covers when no z has x -> z -> y.
  std::vector<std::uint64_t> succ(n * words, 0);
  std::vector<std::uint64_t> pred(n * words, 0);
  std::vector<const Precedence*> candidates;
  for (const auto* list : {&precedence_, &habitual_}) {
    for (const Precedence& p : *list) {
      if (instances_[p.before].unit == instances_[p.after].unit) continue;
      succ[p.before * words + p.after / 64] |= std::uint64_t{1} << (p.after % 64);
      pred[p.after * words + p.before / 64] |= std::uint64_t{1} << (p.before % 64);
      candidates.push_back(&p);
    }
  }
  std::vector<Precedence> out;
  for (const Precedence* p : candidates) {
    bool covering = true;
    for (std::size_t w = 0; w < words && covering; ++w)
      covering = (succ[p->before * words + w] & pred[p->after * words + w]) == 0;
    if (covering) out.push_back(*p);
  }
  std::sort(out.begin(), out.end(), [](const Precedence& a, const Precedence& b) {
    return std::pair(a.before, a.after) < std::pair(b.before, b.after);
  });
  return out;
}

double Constraints::pattern_strength(std::size_t kept_by) {
  return detail::order_strength(kept_by, 0, 0.5, Amount(1));
}

double Constraints::sequence_strength(UnitId unit) const {
  return pattern_strength(instances_.at(by_unit_.at(unit).front()).demonstrations);
}

double Constraints::fixed_strength() const {
  // Every fixed position is kept by every demonstration.
  return pattern_strength(demonstrations_.size());
}

std::optional<std::size_t> Constraints::more_to_require(const Precedence& p) const {
  constexpr std::size_t kMost = 1000;
  if (!p.chance || p.told) return std::nullopt;
  const double confidence = confidence_.to_double();
  const std::size_t against = p.together - p.holds;
  for (std::size_t more = 1; more <= kMost; ++more) {
    if (detail::order_strength(p.holds + more, against, *p.chance, order_support_) >=
        confidence)
      return more;
  }
  return std::nullopt;
}

std::string Constraints::why_habit(const Precedence& p) const {
  const std::string& x = instances_.at(p.before).id;
  const std::string kept =
      p.holds == p.together
          ? "kept in " + std::to_string(p.holds) + " of " + std::to_string(p.together)
          : "kept in only " + std::to_string(p.holds) + " of " +
                std::to_string(p.together);
  const std::string strength = "strength " + strength_text(p.strength) + " < " +
                               strength_text(confidence_.to_double());
  const Instance& after = instances_.at(p.after);
  if (after.preconditions_told) {
    return kept + ", but " + after.id +
           "'s preconditions were told and do not imply it (" + strength + ")";
  }
  if (!p.chance) {
    // Implied through other orders: its strength is their strongest chain's
    // weakest link; name the step between them.
    std::optional<InstanceId> through;
    double best = -1;
    for (InstanceId z = 0; z < instances_.size(); ++z) {
      if (!order_[p.before][z] || !order_[z][p.after]) continue;
      double link = std::min(pairs_[p.before][z].strength, pairs_[z][p.after].strength);
      if (link > best) {
        best = link;
        through = z;
      }
    }
    if (!through) return kept + " (" + strength + ")";
    const std::string& z = instances_[*through].id;
    return kept + ", but it follows from " + x + " before " + z + " and " + z +
           " before " + after.id + ", and is no surer than the weaker of them (" +
           strength + ")";
  }
  // p in whole percent, as a person reads a chance.
  const auto chance_permille = static_cast<std::int64_t>(std::lround(*p.chance * 1000));
  const std::string by_chance = chance_permille == 500
                                    ? "either order is as likely by chance"
                                    : "the other orders alone put " + x + " first " +
                                          percent(chance_permille, 1000) + " of the time";
  std::string out = kept + ", but " + by_chance + ", so " + std::to_string(p.together) +
                    (p.together == 1 ? " is" : " are") +
                    " too few to call it required (" + strength;
  if (auto more = more_to_require(p))
    out += "; " + std::to_string(*more) + " more keeping it would be enough";
  return out + ")";
}

std::vector<Precedence> Constraints::uncertain(std::size_t limit) const {
  const double confidence = confidence_.to_double();
  std::vector<Precedence> out;
  for (const auto& p : habitual_) {
    if (p.strength > 1 - confidence &&
        instances_[p.before].unit != instances_[p.after].unit)
      out.push_back(p);
  }
  std::stable_sort(out.begin(), out.end(), [](const Precedence& a, const Precedence& b) {
    return std::abs(a.strength - 0.5) < std::abs(b.strength - 0.5);
  });
  if (out.size() > limit) out.resize(limit);
  return out;
}

std::string Constraints::describe(const Choice& choice) const {
  std::string out;
  for (InstanceId o : choice.options)
    out += (out.empty() ? "" : " or ") + instances_.at(o).id;
  return out;
}

std::string Constraints::describe(const Precedence& p) const {
  return instances_.at(p.before).id + " before " + instances_.at(p.after).id;
}

}  // namespace precon
