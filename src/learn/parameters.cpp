// What the demonstrations say of the behaviors' parameters, the world's
// state and "all of them" (learn/parameters.hpp; docs/parameters.md, "What
// is learned", states each principle below in words).
//
// Deterministic: everything is kept in ordered containers or sorted before a
// choice, and every tie is broken by a stated order. Exact: numbers are
// Amounts. Bounded: the strings are numbered once in their sorted order
// (Names), the worlds before the steps are made once as arrays of those
// numbers (a new one where a state is recorded, Worlds), the steps'
// arguments are numbered once (Steps), and the searches are over the
// attributes present (their bounds are said where they are made).
#include "precon/learn/parameters.hpp"

#include <algorithm>
#include <compare>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "learn/category_search.hpp"
#include "learn/parameter_words.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "util/short_hash.hpp"
#include "util/strings.hpp"

namespace precon {

bool in_category(const Attributes& attributes, const Category& category) {
  if (!matches(attributes, category.shared)) return false;
  if (!category.varying.empty()) {
    auto it = attributes.find(category.varying);
    if (it == attributes.end()) return false;
    if (std::find(category.values.begin(), category.values.end(), it->second) ==
        category.values.end()) {
      return false;
    }
  }
  for (const auto& [key, value] : category.excluded) {
    auto it = attributes.find(key);
    if (it != attributes.end() && it->second == value) return false;
  }
  return true;
}

const LearnedParameter* ParameterModel::find(std::string_view behavior,
                                             std::string_view parameter) const {
  for (const auto& learned : parameters) {
    if (learned.behavior == behavior && learned.name == parameter) return &learned;
  }
  return nullptr;
}

const Quantifier* ParameterModel::quantifier(std::string_view behavior) const {
  for (const auto& q : quantifiers) {
    if (q.behavior == behavior) return &q;
  }
  return nullptr;
}

// Internal names kept apart from the other sources of a unity batch.
namespace parameter_learning {

using detail::either;
using detail::with_article;

using ObjectTable = std::map<std::string, Attributes, std::less<>>;

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kNoWorld = std::numeric_limits<std::size_t>::max();

const Argument* argument_of(std::span<const Argument> arguments, std::string_view name) {
  for (const auto& argument : arguments) {
    if (argument.name == name) return &argument;
  }
  return nullptr;
}

// The demonstrations as the learners read them: each step's behavior (its
// catalogue index; kNone for one not in the catalogue) and arguments, each
// demonstration's states. From a task's demonstrations, or from a model's
// event log and parameters as they are: the task a model builds of them
// (Model::build_task) copies every argument and state, and that copy and
// its freeing cost a tenth of the path from a task file to what is learned.
class Demos {
 public:
  explicit Demos(const Task& task) {
    step_first_.reserve(task.demonstrations.size() + 1);
    states_.reserve(task.demonstrations.size());
    const auto& specs = task.catalogue.behaviors();
    // A catalogue of a few behaviors is searched in order: faster than a
    // hash of each step's behavior.
    auto index_of = [&](std::string_view id) {
      if (specs.size() <= kFewBehaviors) {
        for (std::size_t b = 0; b < specs.size(); ++b) {
          if (specs[b].id == id) return static_cast<std::uint32_t>(b);
        }
        return kNone;
      }
      const auto index = task.catalogue.index_of(id);
      return index ? static_cast<std::uint32_t>(*index) : kNone;
    };
    for (const auto& demo : task.demonstrations) {
      step_first_.push_back(behaviors_.size());
      states_.push_back(demo.states);
      for (const auto& step : demo.steps) {
        behaviors_.push_back(index_of(step.behavior));
        arguments_.push_back(step.arguments);
      }
    }
    step_first_.push_back(behaviors_.size());
  }
  // `parameters` of the log's steps; the log's symbols name `catalogue`'s
  // behaviors by their index.
  Demos(const Catalogue& catalogue, const EventLog& log,
        const LogParameters& parameters) {
    const std::size_t demos = log.demonstration_count();
    step_first_.reserve(demos + 1);
    behaviors_.reserve(log.step_count());
    for (std::size_t d = 0; d < demos; ++d) {
      step_first_.push_back(behaviors_.size());
      for (std::uint32_t s : log.demonstration(d)) {
        const std::uint32_t b = log.symbol(s).behavior;
        behaviors_.push_back(b < catalogue.behaviors().size() ? b : kNone);
      }
    }
    step_first_.push_back(behaviors_.size());
    arguments_.resize(behaviors_.size());
    for (const auto& given : parameters.arguments) {
      if (given.demonstration >= demos || given.step >= steps(given.demonstration))
        throw InternalError(
            "learn_parameters: arguments of a step the log does not have");
      arguments_[step_first_[given.demonstration] + given.step] = given.arguments;
    }
    states_.resize(demos);
    for (const auto& given : parameters.states) {
      if (given.demonstration >= demos)
        throw InternalError(
            "learn_parameters: states of a demonstration the log does not have");
      states_[given.demonstration] = given.states;
    }
  }
  [[nodiscard]] std::size_t size() const { return step_first_.size() - 1; }
  [[nodiscard]] std::size_t steps(std::size_t demo) const {
    return step_first_[demo + 1] - step_first_[demo];
  }
  [[nodiscard]] std::uint32_t behavior(std::size_t demo, std::size_t step) const {
    return behaviors_[step_first_[demo] + step];
  }
  [[nodiscard]] std::span<const Argument> arguments(std::size_t demo,
                                                    std::size_t step) const {
    return arguments_[step_first_[demo] + step];
  }
  [[nodiscard]] std::span<const StepState> states(std::size_t demo) const {
    return states_[demo];
  }
  [[nodiscard]] bool has_states() const {
    return std::any_of(states_.begin(), states_.end(),
                       [](std::span<const StepState> s) { return !s.empty(); });
  }

 private:
  static constexpr std::size_t kFewBehaviors = 16;
  std::vector<std::size_t> step_first_;               // by demonstration, into the steps'
  std::vector<std::uint32_t> behaviors_;              // by step
  std::vector<std::span<const Argument>> arguments_;  // by step
  std::vector<std::span<const StepState>> states_;    // by demonstration
};

// ---------------------------------------------------------------------------
// Numbers instead of strings. Every learner below compares objects,
// attributes and values; they are numbered once (Names), the worlds are
// arrays of numbers (Worlds) and so are the steps' arguments (Steps), and
// the strings come back only in what is learned.

// The strings the learners compare (objects, attributes, values, argument
// values, parameter names), numbered in their sorted order: numbers compare
// as their strings do, so every stated order of tests (by subject,
// attribute and value) is the order of their numbers. Each is read as a
// number once.
class Names {
 public:
  Names() : slots_(kFirstSlots) {}
  // Before seal(): a string the learners may compare, its number (as first
  // met, until seal()) kept on `tape` in the order it is read.
  void add(std::string_view name, std::vector<std::uint32_t>& tape) {
    const std::uint64_t hash = hash_of(name);
    Slot& slot = slots_[slot_of(name, hash)];
    if (slot.id == kNone) {
      slot = Slot{hash, static_cast<std::uint32_t>(names_.size())};
      names_.push_back(name);
      if (2 * names_.size() > slots_.size()) grow();
      tape.push_back(static_cast<std::uint32_t>(names_.size() - 1));
      return;
    }
    tape.push_back(slot.id);
  }
  // Numbers the strings in their sorted order, on the tapes too.
  void seal(std::initializer_list<std::vector<std::uint32_t>*> tapes) {
    std::vector<std::uint32_t> order(names_.size());
    std::iota(order.begin(), order.end(), 0U);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return names_[a] < names_[b]; });
    std::vector<std::uint32_t> rank(names_.size());
    std::vector<std::string_view> sorted(names_.size());
    numbers_.reserve(names_.size());
    for (std::uint32_t r = 0; r < order.size(); ++r) {
      rank[order[r]] = r;
      sorted[r] = names_[order[r]];
      numbers_.push_back(attribute_number(sorted[r]));
    }
    names_ = std::move(sorted);
    for (auto& slot : slots_) {
      if (slot.id != kNone) slot.id = rank[slot.id];
    }
    for (auto* tape : tapes) {
      for (auto& id : *tape) id = rank[id];
    }
  }
  // kNone for a string no object, attribute or argument has.
  [[nodiscard]] std::uint32_t id(std::string_view name) const {
    return slots_[slot_of(name, hash_of(name))].id;
  }
  [[nodiscard]] std::string text(std::uint32_t id) const { return std::string(names_[id]); }
  [[nodiscard]] std::string_view view(std::uint32_t id) const { return names_[id]; }
  [[nodiscard]] const std::optional<Amount>& number(std::uint32_t id) const {
    return numbers_[id];
  }
  [[nodiscard]] std::size_t size() const { return names_.size(); }

 private:
  // An open-addressed table of the numbers (linear probing, at most half
  // full): every string of the task is looked up once, and a node per
  // string and a division per lookup cost more than the lookups themselves.
  struct Slot {
    std::uint64_t hash = 0;
    std::uint32_t id = kNone;
  };
  static constexpr std::size_t kFirstSlots = 1024;  // a power of 2
  // The task's strings are short: perf, std::hash was a third of names_of.
  static std::uint64_t hash_of(std::string_view name) {
    return detail::short_string_hash(name);
  }
  // The slot of `name`: its own, or the empty one where it would go.
  [[nodiscard]] std::size_t slot_of(std::string_view name, std::uint64_t hash) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t at = hash & mask;; at = (at + 1) & mask) {
      const Slot& slot = slots_[at];
      if (slot.id == kNone || (slot.hash == hash && names_[slot.id] == name)) return at;
    }
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    const std::size_t mask = slots_.size() - 1;
    for (const Slot& slot : old) {
      if (slot.id == kNone) continue;
      std::size_t at = slot.hash & mask;
      while (slots_[at].id != kNone) at = (at + 1) & mask;
      slots_[at] = slot;
    }
  }

  std::vector<Slot> slots_;
  std::vector<std::string_view> names_;  // by number; views into the task
  std::vector<std::optional<Amount>> numbers_;
};

// The numbers of the task's strings, in the order they are read (so that
// each string is looked up once): the declared objects (each its name, then
// its attributes' keys and values), the recorded states (likewise, each
// object of each state of each demonstration) and the steps' argument
// values.
struct Tapes {
  std::vector<std::uint32_t> declared;
  std::vector<std::uint32_t> states;
  std::vector<std::size_t> state_first;  // by state (of every demonstration), into states
  std::vector<std::size_t> demo_first;   // by demonstration: its first state's index
  std::vector<std::uint32_t> arguments;
  std::vector<std::uint32_t> parameters;  // unread: the names only
};

Names names_of(const Task& task, const Demos& demos, Tapes& tapes) {
  // The tapes' lengths first (sizes, no string read): each made once.
  std::size_t declared = 0;
  std::size_t states = 0;
  std::size_t on_states = 0;
  std::size_t arguments = 0;
  for (const auto& object : task.objects) declared += 1 + 2 * object.attributes.size();
  for (std::size_t d = 0; d < demos.size(); ++d) {
    states += demos.states(d).size();
    for (const auto& state : demos.states(d)) {
      for (const auto& object : state.objects) on_states += 1 + 2 * object.attributes.size();
    }
    for (std::size_t i = 0; i < demos.steps(d); ++i)
      arguments += demos.arguments(d, i).size();
  }
  tapes.declared.reserve(declared);
  tapes.states.reserve(on_states);
  tapes.state_first.reserve(states);
  tapes.demo_first.reserve(demos.size());
  tapes.arguments.reserve(arguments);
  Names names;
  auto add_attributes = [&](const Attributes& attributes, std::vector<std::uint32_t>& tape) {
    for (const auto& [key, value] : attributes) {
      names.add(key, tape);
      names.add(value, tape);
    }
  };
  for (const auto& object : task.objects) {
    names.add(object.name, tapes.declared);
    add_attributes(object.attributes, tapes.declared);
  }
  for (const auto& behavior : task.catalogue.behaviors()) {
    for (const auto& spec : behavior.parameters) names.add(spec.name, tapes.parameters);
  }
  for (std::size_t d = 0; d < demos.size(); ++d) {
    tapes.demo_first.push_back(tapes.state_first.size());
    for (const auto& state : demos.states(d)) {
      tapes.state_first.push_back(tapes.states.size());
      for (const auto& recorded : state.objects) {
        names.add(recorded.object, tapes.states);
        add_attributes(recorded.attributes, tapes.states);
      }
    }
    for (std::size_t i = 0; i < demos.steps(d); ++i) {
      for (const auto& argument : demos.arguments(d, i))
        names.add(argument.value, tapes.arguments);
    }
  }
  names.seal({&tapes.declared, &tapes.states, &tapes.arguments, &tapes.parameters});
  return names;
}

// One attribute of an object, numbered.
struct Pair {
  std::uint32_t key = 0;
  std::uint32_t value = 0;
};
using PairSpan = std::span<const Pair>;

// The value of `key` in `attributes` (sorted by key), or kNone.
std::uint32_t value_in(PairSpan attributes, std::uint32_t key) {
  for (const Pair& pair : attributes) {
    if (pair.key == key) return pair.value;
    if (pair.key > key) break;
  }
  return kNone;
}

// `base` with `count` recorded attributes over it (their keys replace
// base's; on a tape, key and value, by key), sorted by key, appended to
// `out`.
void overlay(PairSpan base, const std::uint32_t* recorded, std::size_t count,
             std::vector<Pair>& out) {
  auto from = base.begin();
  for (std::size_t k = 0; k < count; ++k) {
    const Pair pair{recorded[2 * k], recorded[2 * k + 1]};
    while (from != base.end() && from->key < pair.key) out.push_back(*from++);
    if (from != base.end() && from->key == pair.key) ++from;
    out.push_back(pair);
  }
  out.insert(out.end(), from, base.end());
}

// A (subject, attribute, value) test or fact, numbered: ordered as their
// strings are.
struct Triple {
  std::uint32_t subject = 0;
  std::uint32_t attribute = 0;
  std::uint32_t value = 0;
  friend auto operator<=>(const Triple&, const Triple&) = default;
  friend bool operator==(const Triple&, const Triple&) = default;
};
struct TripleHash {
  std::size_t operator()(const Triple& t) const {
    std::uint64_t h = t.subject;
    h = h * 0x9E3779B97F4A7C15ULL + t.attribute;
    h = h * 0x9E3779B97F4A7C15ULL + t.value;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

AttributeTest test_of(const Names& names, const Triple& t) {
  return AttributeTest{names.text(t.subject), names.text(t.attribute), names.text(t.value),
                       false};
}

// The worlds before the steps (as state_before() computes them), made once
// for every learner: one world a stretch of steps between two recorded
// states, so a world is made anew only where a state is recorded. A world
// is a run of entries (its objects present, by number), each a run of
// attributes (by key): arrays of numbers, no map. Memory: the scenes and the
// states, as objects x attributes.
class Worlds {
 public:
  Worlds(const Task& task, const Demos& demos, const Names& names, const Tapes& tapes)
      : names_(names) {
    number_declared(task, tapes.declared);
    world_first_.push_back(0);
    entry_first_.push_back(0);
    std::optional<std::size_t> unrecorded;
    for (std::size_t d = 0; d < demos.size(); ++d) {
      offsets_.push_back(at_.size());
      if (!demos.states(d).empty()) {
        add_demonstration(demos.states(d), demos.steps(d), tapes.states.data(),
                          tapes.state_first.data() + tapes.demo_first[d]);
        continue;
      }
      // Every demonstration that records none has the same world: every
      // declared object, made once.
      if (!unrecorded) {
        unrecorded = size();
        add_declared_world();
      }
      scenes_.push_back(*unrecorded);
      at_.insert(at_.end(), demos.steps(d), *unrecorded);
    }
    find_origins();
  }

  // The first entry of the same object with the same attributes as
  // `entry`, through the worlds in their order: what is known of one holds
  // of the other (an object's entry most often has the attributes of its
  // entry in the world before).
  [[nodiscard]] std::uint32_t origin(std::uint32_t entry) const { return origin_[entry]; }

  // The number of the world before step `step` of demonstration `demo`.
  [[nodiscard]] std::size_t index(std::size_t demo, std::size_t step) const {
    return at_[offsets_[demo] + step];
  }
  [[nodiscard]] std::size_t scene(std::size_t demo) const { return scenes_[demo]; }
  [[nodiscard]] std::size_t size() const { return world_first_.size() - 1; }

  // World `world`'s objects: the entries [first, end), by object number.
  [[nodiscard]] std::uint32_t first(std::size_t world) const {
    return world_first_[world];
  }
  [[nodiscard]] std::uint32_t end(std::size_t world) const {
    return world_first_[world + 1];
  }
  [[nodiscard]] std::uint32_t object(std::uint32_t entry) const {
    return entry_object_[entry];
  }
  [[nodiscard]] PairSpan attributes(std::uint32_t entry) const {
    return {pairs_.data() + entry_first_[entry], pairs_.data() + entry_first_[entry + 1]};
  }
  // The entry of `object` in world `world`, or kNone when it is absent.
  [[nodiscard]] std::uint32_t find(std::size_t world, std::uint32_t object) const {
    const auto begin = entry_object_.begin() + first(world);
    const auto stop = entry_object_.begin() + end(world);
    auto it = std::lower_bound(begin, stop, object);
    if (it == stop || *it != object) return kNone;
    return static_cast<std::uint32_t>(it - entry_object_.begin());
  }
  [[nodiscard]] std::size_t entries() const { return entry_object_.size(); }

  // The facts of world `world` ("bowl_2's empty is true"), numbered in the
  // stated order of tests (object, attribute, value) over every world,
  // ascending: made once, the first time a learner tests a world.
  [[nodiscard]] std::span<const std::uint32_t> facts(std::size_t world) const {
    if (fact_tests_.empty() && !pairs_.empty()) number_facts();
    const std::uint32_t from = entry_first_[first(world)];
    const std::uint32_t to = entry_first_[end(world)];
    return {facts_.data() + from, facts_.data() + to};
  }
  [[nodiscard]] std::size_t fact_count() const {
    if (fact_tests_.empty() && !pairs_.empty()) number_facts();
    return fact_tests_.size();
  }
  [[nodiscard]] AttributeTest fact_test(std::uint32_t fact) const {
    return test_of(names_, fact_tests_[fact]);
  }

 private:
  // The worlds of a demonstration that records states (its state s on
  // `tape` from `first[s]` on): its scene, then one world a stretch of steps
  // between two recorded states.
  void add_demonstration(std::span<const StepState> states, std::size_t steps,
                         const std::uint32_t* tape, const std::size_t* first) {
    scenes_.push_back(size());
    if (states.front().step == 0) {
      add_world_from(kNoWorld, states.front(), tape + first[0]);
    } else {
      add_declared_world();
    }
    std::size_t next = 0;
    for (std::size_t i = 0; i < steps; ++i) {
      // The states recorded before step i, applied in their order to one
      // new world (a scene's other states at step 0 are not read, as
      // state_before() does not read them).
      const std::size_t before = size() - 1;
      bool made = false;
      while (next < states.size() && states[next].step <= i) {
        if (states[next].step != 0) {
          // Several states before one step: each over the one before it
          // (the worlds between are never before a step).
          add_world_from(made ? size() - 1 : before, states[next], tape + first[next]);
          made = true;
        }
        ++next;
      }
      at_.push_back(size() - 1);
    }
  }
  // The declared objects (the first declaration of a name), by number.
  void number_declared(const Task& task, const std::vector<std::uint32_t>& tape) {
    declared_.assign(names_.size(), kNone);
    const std::uint32_t* at = tape.data();
    for (const auto& object : task.objects) {
      const std::uint32_t id = *at++;
      const std::size_t count = object.attributes.size();
      const std::uint32_t* attributes = at;
      at += 2 * count;
      if (declared_[id] != kNone) continue;
      declared_[id] = static_cast<std::uint32_t>(declared_first_.size());
      declared_first_.push_back(static_cast<std::uint32_t>(declared_pairs_.size()));
      declared_objects_.push_back(id);
      overlay({}, attributes, count, declared_pairs_);
    }
    declared_first_.push_back(static_cast<std::uint32_t>(declared_pairs_.size()));
    std::sort(declared_objects_.begin(), declared_objects_.end());
  }
  [[nodiscard]] PairSpan declared_attributes(std::uint32_t object) const {
    const std::uint32_t d = declared_[object];
    if (d == kNone) return {};
    return {declared_pairs_.data() + declared_first_[d],
            declared_pairs_.data() + declared_first_[d + 1]};
  }
  void add_entry(std::uint32_t object) {
    entry_object_.push_back(object);
    entry_first_.push_back(static_cast<std::uint32_t>(pairs_.size()));
  }
  void close_world() {
    // Numbered in 32 bits: far beyond what fits in memory as strings.
    if (pairs_.size() >= kNone || entries() >= kNone)
      throw InputError("the worlds of the demonstrations hold more than 2^32 - 1 facts");
    world_first_.push_back(static_cast<std::uint32_t>(entries()));
  }
  void add_declared_world() {
    for (std::uint32_t object : declared_objects_) {
      const PairSpan attributes = declared_attributes(object);
      pairs_.insert(pairs_.end(), attributes.begin(), attributes.end());
      add_entry(object);
    }
    close_world();
  }
  // A new world: world `base` (none: empty) with `state` applied, each
  // object it records taking its attributes over those it had (or, entering,
  // its declared ones).
  void add_world_from(std::size_t base, const StepState& state, const std::uint32_t* tape) {
    // The recorded objects by number; one recorded twice, in its order.
    recorded_.clear();
    for (const auto& object : state.objects) {
      const std::size_t count = object.attributes.size();
      recorded_.push_back(Recorded{tape[0], tape + 1, count});
      tape += 1 + 2 * count;
    }
    std::stable_sort(recorded_.begin(), recorded_.end(),
                     [](const Recorded& a, const Recorded& b) { return a.object < b.object; });
    std::uint32_t from = base == kNoWorld ? 0 : first(base);
    const std::uint32_t stop = base == kNoWorld ? 0 : end(base);
    auto copy_entry = [&](std::uint32_t entry) {
      const PairSpan attributes = this->attributes(entry);
      scratch_.assign(attributes.begin(), attributes.end());
      pairs_.insert(pairs_.end(), scratch_.begin(), scratch_.end());
      add_entry(entry_object_[entry]);
    };
    for (std::size_t r = 0; r < recorded_.size();) {
      const std::uint32_t object = recorded_[r].object;
      while (from < stop && entry_object_[from] < object) copy_entry(from++);
      if (from < stop && entry_object_[from] == object) {
        const PairSpan had = attributes(from++);
        current_.assign(had.begin(), had.end());
      } else {
        const PairSpan declared = declared_attributes(object);
        current_.assign(declared.begin(), declared.end());
      }
      for (; r < recorded_.size() && recorded_[r].object == object; ++r) {
        scratch_.clear();
        overlay(current_, recorded_[r].attributes, recorded_[r].count, scratch_);
        current_.swap(scratch_);
      }
      pairs_.insert(pairs_.end(), current_.begin(), current_.end());
      add_entry(object);
    }
    while (from < stop) copy_entry(from++);
    close_world();
  }
  void find_origins() {
    origin_.resize(entries());
    std::vector<std::uint32_t> last(names_.size(), kNone);  // by object: its entry
    for (std::uint32_t e = 0; e < entries(); ++e) {
      const std::uint32_t before = std::exchange(last[entry_object_[e]], e);
      origin_[e] = e;
      if (before == kNone) continue;
      const PairSpan now = attributes(e);
      const PairSpan then = attributes(before);
      if (std::equal(now.begin(), now.end(), then.begin(), then.end(),
                     [](const Pair& a, const Pair& b) {
                       return a.key == b.key && a.value == b.value;
                     }))
        origin_[e] = origin_[before];
    }
  }
  void number_facts() const {
    std::unordered_map<Triple, std::uint32_t, TripleHash> ids;
    facts_.resize(pairs_.size());
    for (std::uint32_t e = 0; e < entries(); ++e) {
      const std::uint32_t object = entry_object_[e];
      if (const std::uint32_t same = origin_[e]; same != e) {
        std::copy_n(facts_.begin() + entry_first_[same], entry_first_[e + 1] - entry_first_[e],
                    facts_.begin() + entry_first_[e]);
        continue;
      }
      for (std::uint32_t p = entry_first_[e]; p < entry_first_[e + 1]; ++p) {
        const Triple fact{object, pairs_[p].key, pairs_[p].value};
        facts_[p] = ids.try_emplace(fact, static_cast<std::uint32_t>(ids.size()))
                        .first->second;
      }
    }
    fact_tests_.resize(ids.size());
    for (const auto& [fact, id] : ids) fact_tests_[id] = fact;
    std::vector<std::uint32_t> order(ids.size());
    std::iota(order.begin(), order.end(), 0U);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return fact_tests_[a] < fact_tests_[b];
    });
    std::vector<std::uint32_t> rank(ids.size());
    std::vector<Triple> sorted(ids.size());
    for (std::uint32_t r = 0; r < order.size(); ++r) {
      rank[order[r]] = r;
      sorted[r] = fact_tests_[order[r]];
    }
    fact_tests_ = std::move(sorted);
    // Within a world the facts are by object then attribute: ascending.
    for (auto& fact : facts_) fact = rank[fact];
  }

  const Names& names_;
  std::vector<std::uint32_t> declared_;        // by name: index of declaration
  std::vector<std::uint32_t> declared_first_;  // by declaration, into declared_pairs_
  std::vector<Pair> declared_pairs_;
  std::vector<std::uint32_t> declared_objects_;  // sorted
  std::vector<std::uint32_t> world_first_;       // by world, into the entries
  std::vector<std::uint32_t> entry_object_;      // by entry
  std::vector<std::uint32_t> entry_first_;       // by entry, into pairs_
  std::vector<Pair> pairs_;
  std::vector<std::uint32_t> origin_;         // by entry
  mutable std::vector<std::uint32_t> facts_;  // by pair
  mutable std::vector<Triple> fact_tests_;    // by fact number
  std::vector<std::size_t> scenes_;           // by demonstration
  std::vector<std::size_t> offsets_;          // by demonstration, into at_
  std::vector<std::size_t> at_;               // by step
  // Buffers of add_world_from.
  struct Recorded {
    std::uint32_t object = 0;
    const std::uint32_t* attributes = nullptr;  // on the tape
    std::size_t count = 0;
  };
  std::vector<Recorded> recorded_;
  std::vector<Pair> current_;
  std::vector<Pair> scratch_;
};

// The steps, numbered once: each step's behavior (its catalogue index), and
// for each behavior the steps that do it, in the demonstrations' order,
// with the value given to each of its parameters (its first argument of
// that name; kNone without one) and the world before it.
class Steps {
 public:
  struct Occurrence {
    std::size_t demo = 0;
    std::size_t world = 0;
  };
  Steps(const Task& task, const Demos& demos, const Tapes& tapes, const Worlds& worlds) {
    const auto& behaviors = task.catalogue.behaviors();
    occurrences_.resize(behaviors.size());
    values_.resize(behaviors.size());
    const std::uint32_t* value = tapes.arguments.data();
    for (std::size_t d = 0; d < demos.size(); ++d) {
      demo_first_.push_back(behavior_of_.size());
      for (std::size_t i = 0; i < demos.steps(d); ++i) {
        const std::uint32_t b = demos.behavior(d, i);
        if (b == kNone) {
          behavior_of_.push_back(kNone);
          value += demos.arguments(d, i).size();
          continue;
        }
        behavior_of_.push_back(b);
        occurrences_[b].push_back(Occurrence{d, worlds.index(d, i)});
        const auto& parameters = behaviors[b].parameters;
        const std::size_t at = values_[b].size();
        values_[b].resize(at + parameters.size(), kNone);
        for (const auto& argument : demos.arguments(d, i)) {
          const std::uint32_t id = *value++;
          for (std::size_t p = 0; p < parameters.size(); ++p) {
            if (parameters[p].name != argument.name) continue;
            if (values_[b][at + p] == kNone) values_[b][at + p] = id;
            break;
          }
        }
      }
    }
    demo_first_.push_back(behavior_of_.size());
  }
  [[nodiscard]] const std::vector<Occurrence>& of(std::size_t behavior) const {
    return occurrences_[behavior];
  }
  // The value occurrence `occurrence` of `behavior` gives its parameter
  // `parameter` (of `parameters` declared), or kNone.
  [[nodiscard]] std::uint32_t value(std::size_t behavior, std::size_t occurrence,
                                    std::size_t parameter, std::size_t parameters) const {
    return values_[behavior][occurrence * parameters + parameter];
  }
  // The catalogue index of demonstration `demo`'s steps (kNone: not in it).
  [[nodiscard]] std::span<const std::uint32_t> behaviors(std::size_t demo) const {
    return {behavior_of_.data() + demo_first_[demo], behavior_of_.data() + demo_first_[demo + 1]};
  }

 private:
  std::vector<std::vector<Occurrence>> occurrences_;  // by behavior
  std::vector<std::vector<std::uint32_t>> values_;    // by behavior: occurrence x parameter
  std::vector<std::uint32_t> behavior_of_;            // by step
  std::vector<std::size_t> demo_first_;               // by demonstration, into behavior_of_
};

// What every learner reads: the task, its names, worlds and steps.
struct Numbered {
  const Task& task;  // the header: catalogue, objects, told facts
  const Demos& demos;
  const Names& names;
  const Worlds& worlds;
  const Steps& steps;
  // By name number: its position among the universe's objects (kUnknownObject
  // for a name no object of it has), as the category search numbers them.
  const std::vector<std::size_t>& in_universe;
};

// The objects a category is judged against: the task's declared ones, or,
// without a declaration, every object of the scenes and recorded states
// (with the attributes first recorded for it).
ObjectTable universe_of(const Task& task, const Demos& demos) {
  ObjectTable table;
  if (!task.objects.empty()) {
    for (const auto& object : task.objects) table.emplace(object.name, object.attributes);
    return table;
  }
  for (std::size_t d = 0; d < demos.size(); ++d) {
    for (const auto& state : demos.states(d)) {
      for (const auto& recorded : state.objects)
        table.emplace(recorded.object, recorded.attributes);
    }
  }
  // An object only named by a step: no attribute known.
  const auto& behaviors = task.catalogue.behaviors();
  for (std::uint32_t b = 0; b < behaviors.size(); ++b) {
    for (const auto& spec : behaviors[b].parameters) {
      if (spec.kind != ParameterKind::object) continue;
      for (std::size_t d = 0; d < demos.size(); ++d) {
        for (std::size_t i = 0; i < demos.steps(d); ++i) {
          if (demos.behavior(d, i) != b) continue;
          if (const Argument* given = argument_of(demos.arguments(d, i), spec.name))
            table.try_emplace(given->value);
        }
      }
    }
  }
  return table;
}

constexpr std::size_t kUnknownObject = std::numeric_limits<std::size_t>::max();

// Numbered::in_universe: the universe is sorted by name, as the search's
// objects are numbered.
std::vector<std::size_t> universe_numbers(const Names& names,
                                          const ObjectTable& universe) {
  std::vector<std::size_t> out(names.size(), kUnknownObject);
  std::size_t position = 0;
  for (const auto& entry : universe) {
    if (const std::uint32_t id = names.id(entry.first); id != kNone) out[id] = position;
    ++position;
  }
  return out;
}

const Attributes& attributes_in(const ObjectTable& table, std::string_view name) {
  static const Attributes kNoAttributes;
  auto it = table.find(name);
  return it == table.end() ? kNoAttributes : it->second;
}

// ---------------------------------------------------------------------------
// Categories: searched among the hypotheses the demonstrations leave
// (learn/category_search.hpp), from the values given, the objects present
// where each was given, and, for "every", the objects of a scene not done.

// What the teacher told of the parameter (fits, does_not_fit: issue 36),
// as views into the task's told facts.
void add_told(detail::CategoryEvidence& evidence, const Task& task, const BehaviorSpec& behavior,
              std::size_t parameter) {
  if (!task.told.has_objects()) return;
  const std::string key = behavior.id + "." + behavior.parameters[parameter].name;
  if (const ToldObjects* fits = task.told.fits.find(key)) {
    for (const ToldName& object : fits->objects) evidence.fits.emplace_back(object.id);
  }
  if (const ToldObjects* out = task.told.does_not_fit.find(key)) {
    for (const ToldName& object : out->objects) evidence.outside.emplace_back(object.id);
  }
}

// The names are views into the task (Names), as CategoryEvidence asks.
detail::CategoryEvidence category_evidence(const Numbered& n, std::size_t b,
                                           std::size_t parameter, bool every) {
  detail::CategoryEvidence evidence;
  evidence.every = every;
  const std::size_t parameters = n.task.catalogue.behaviors()[b].parameters.size();
  const auto& occurrences = n.steps.of(b);
  constexpr std::size_t kUnseen = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> seen_at(n.names.size(), kUnseen);  // -> evidence.seen
  // A world -> evidence.worlds (kUnseen: not yet).
  std::vector<std::size_t> numbered(every ? 0 : n.worlds.size(), kUnseen);
  // Worlds of the same objects are one world of the evidence (the search
  // reads only which objects are present): by a hash of their objects, the
  // evidence's worlds and a world of each.
  std::unordered_multimap<std::uint64_t, std::pair<std::size_t, std::size_t>> by_objects;
  auto objects_hash = [&](std::size_t world) {
    std::uint64_t h = 0;
    for (std::uint32_t e = n.worlds.first(world); e < n.worlds.end(world); ++e)
      h = (h ^ n.worlds.object(e)) * 0x100000001B3ULL;
    return h;
  };
  auto same_objects = [&](std::size_t x, std::size_t y) {
    const std::uint32_t size = n.worlds.end(x) - n.worlds.first(x);
    if (n.worlds.end(y) - n.worlds.first(y) != size) return false;
    for (std::uint32_t k = 0; k < size; ++k) {
      if (n.worlds.object(n.worlds.first(x) + k) !=
          n.worlds.object(n.worlds.first(y) + k))
        return false;
    }
    return true;
  };
  // The evidence's worlds by their numbers among the universe; each one's
  // world, for their names should a value given be outside the universe.
  std::vector<std::size_t> world_of;
  bool outside_universe = false;
  auto evidence_world = [&](std::size_t world) {
    const std::uint64_t h = objects_hash(world);
    for (auto [it, stop] = by_objects.equal_range(h); it != stop; ++it) {
      if (same_objects(it->second.second, world)) return it->second.first;
    }
    const std::size_t index = evidence.world_numbers.size();
    by_objects.emplace(h, std::pair{index, world});
    world_of.push_back(world);
    auto& numbers = evidence.world_numbers.emplace_back();
    numbers.reserve(n.worlds.end(world) - n.worlds.first(world));
    for (std::uint32_t e = n.worlds.first(world); e < n.worlds.end(world); ++e)
      numbers.push_back(n.in_universe[n.worlds.object(e)]);
    return index;
  };
  // every: the demonstration (+ 1) in which each object was done.
  std::vector<std::size_t> done_in(every ? n.names.size() : 0, 0);
  // every: the objects already said outside (the search reads a set).
  std::vector<char> said_outside(every ? n.names.size() : 0, 0);
  std::size_t o = 0;
  for (std::size_t d = 0; d < n.demos.size(); ++d) {
    for (; o < occurrences.size() && occurrences[o].demo == d; ++o) {
      const std::uint32_t given = n.steps.value(b, o, parameter, parameters);
      if (given == kNone) continue;
      if (seen_at[given] == kUnseen) {
        seen_at[given] = evidence.seen.size();
        evidence.seen.push_back(n.names.text(given));
        outside_universe = outside_universe || n.in_universe[given] == kUnknownObject;
      }
      if (every) {
        done_in[given] = d + 1;
        continue;
      }
      const std::size_t world = occurrences[o].world;
      if (numbered[world] == kUnseen) numbered[world] = evidence_world(world);
      evidence.draws.emplace_back(numbered[world], seen_at[given]);
    }
    if (!every) continue;
    const std::size_t scene = n.worlds.scene(d);
    for (std::uint32_t e = n.worlds.first(scene); e < n.worlds.end(scene); ++e) {
      const std::uint32_t object = n.worlds.object(e);
      if (done_in[object] == d + 1 || said_outside[object] != 0) continue;
      said_outside[object] = 1;
      evidence.outside.push_back(n.names.view(object));
    }
  }
  if (outside_universe) {
    // The search finds such a value among the names present (a task not
    // validated: its values are not all objects of it).
    for (const std::size_t world : world_of) {
      auto& objects = evidence.worlds.emplace_back();
      for (std::uint32_t e = n.worlds.first(world); e < n.worlds.end(world); ++e)
        objects.push_back(n.names.view(n.worlds.object(e)));
    }
    evidence.world_numbers.clear();
  }
  add_told(evidence, n.task, n.task.catalogue.behaviors()[b], parameter);
  return evidence;
}

std::size_t count_in(const ObjectTable& universe, const Category& category) {
  return static_cast<std::size_t>(std::count_if(
      universe.begin(), universe.end(),
      [&](const auto& entry) { return in_category(entry.second, category); }));
}

// A category numbered, tested on a world's entries as in_category() tests
// attributes: a string no object has can be no object's attribute.
class NumberedCategory {
 public:
  NumberedCategory(const Category& category, const Names& names) {
    for (const auto& [key, value] : category.shared) {
      const Pair pair{names.id(key), names.id(value)};
      if (pair.key == kNone || pair.value == kNone) never_ = true;
      shared_.push_back(pair);
    }
    if (!category.varying.empty()) {
      varying_ = names.id(category.varying);
      if (varying_ == kNone) never_ = true;
      for (const auto& value : category.values) {
        if (const std::uint32_t id = names.id(value); id != kNone) values_.push_back(id);
      }
      if (values_.empty()) never_ = true;
    }
    for (const auto& [key, value] : category.excluded) {
      const Pair pair{names.id(key), names.id(value)};
      if (pair.key != kNone && pair.value != kNone) excluded_.push_back(pair);
    }
  }
  [[nodiscard]] bool contains(PairSpan attributes) const {
    if (never_) return false;
    // Both sorted by key: one pass.
    auto it = attributes.begin();
    for (const Pair& wanted : shared_) {
      while (it != attributes.end() && it->key < wanted.key) ++it;
      if (it == attributes.end() || it->key != wanted.key || it->value != wanted.value)
        return false;
    }
    if (varying_ != kNone) {
      const std::uint32_t value = value_in(attributes, varying_);
      if (value == kNone ||
          std::find(values_.begin(), values_.end(), value) == values_.end())
        return false;
    }
    for (const Pair& pair : excluded_) {
      if (value_in(attributes, pair.key) == pair.value) return false;
    }
    return true;
  }
  [[nodiscard]] bool shares_key(std::uint32_t key) const {
    return std::any_of(shared_.begin(), shared_.end(),
                       [&](const Pair& p) { return p.key == key; });
  }

 private:
  bool never_ = false;
  std::vector<Pair> shared_;  // sorted by key (a map's order)
  std::uint32_t varying_ = kNone;
  std::vector<std::uint32_t> values_;
  std::vector<Pair> excluded_;
};

// Whether the worlds' entries are of a category, each object's attributes
// tested once (Worlds::origin).
class Members {
 public:
  Members(const Worlds& worlds, const NumberedCategory& category)
      : worlds_(worlds), category_(category), known_(worlds.entries(), kUnknown) {}
  [[nodiscard]] bool contains(std::uint32_t entry) {
    signed char& known = known_[worlds_.origin(entry)];
    if (known == kUnknown)
      known = category_.contains(worlds_.attributes(entry)) ? 1 : 0;
    return known == 1;
  }

 private:
  static constexpr signed char kUnknown = -1;
  const Worlds& worlds_;
  const NumberedCategory& category_;
  std::vector<signed char> known_;  // by entry (its origin)
};

// ---------------------------------------------------------------------------
// Decision lists, over tests numbered in the order docs/parameters.md states:
// tests of the step's own arguments before tests of the world
// (Worlds::facts), each by subject, attribute and value.

// The decisions of one rule: for each, the tests true of its own step
// (`holds`, ascending), its world (whose facts are tests too, shared by the
// decisions made in it) and the value chosen.
struct Decisions {
  std::vector<std::uint32_t> target;    // by decision
  std::vector<std::size_t> world;       // by decision; kNoWorld: not tested
  std::vector<std::uint32_t> holds;     // every decision's, one after another
  std::vector<std::uint32_t> first{0};  // by decision, into holds
  const Worlds* worlds = nullptr;       // set when the world is tested
  [[nodiscard]] std::size_t size() const { return target.size(); }
  [[nodiscard]] std::span<const std::uint32_t> holds_of(std::size_t i) const {
    return {holds.data() + first[i], holds.data() + first[i + 1]};
  }
  void close(std::uint32_t chosen, std::size_t in_world) {
    target.push_back(chosen);
    world.push_back(in_world);
    first.push_back(static_cast<std::uint32_t>(holds.size()));
  }
};

// The tests of a rule: its argument tests (sorted), then, when it tests the
// world, every world fact.
struct Tests {
  const Names& names;
  std::vector<Triple> arguments;
  const Worlds* worlds = nullptr;
  [[nodiscard]] std::uint32_t offset() const {
    return static_cast<std::uint32_t>(arguments.size());
  }
  [[nodiscard]] std::size_t size() const {
    return arguments.size() + (worlds ? worlds->fact_count() : 0);
  }
  [[nodiscard]] AttributeTest at(std::uint32_t test) const {
    return test < offset() ? test_of(names, arguments[test])
                           : worlds->fact_test(test - offset());
  }
};

// The argument tests of a rule, numbered as first made (each decision's
// holds name them so); then in the stated order (number_tests).
class TestTable {
 public:
  std::uint32_t id(const Triple& test) {
    auto [it, added] = ids_.try_emplace(test, static_cast<std::uint32_t>(made_.size()));
    if (added) made_.push_back(test);
    return it->second;
  }
  [[nodiscard]] const std::vector<Triple>& made() const { return made_; }

 private:
  std::unordered_map<Triple, std::uint32_t, TripleHash> ids_;
  std::vector<Triple> made_;
};

// Renumbers the argument tests of `decisions` (as `table` made them) in the
// stated order, each decision's ascending and once.
Tests number_tests(const Names& names, Decisions& decisions, const TestTable& table) {
  const std::vector<Triple>& made = table.made();
  std::vector<std::uint32_t> order(made.size());
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return made[a] < made[b]; });
  Tests tests{names, {}, decisions.worlds};
  tests.arguments.reserve(made.size());
  std::vector<std::uint32_t> rank(made.size());
  for (std::uint32_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = r;
    tests.arguments.push_back(made[order[r]]);
  }
  std::uint32_t out = 0;
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    const std::uint32_t begin = decisions.first[i];
    const std::uint32_t stop = decisions.first[i + 1];
    for (std::uint32_t k = begin; k < stop; ++k) decisions.holds[k] = rank[decisions.holds[k]];
    std::sort(decisions.holds.begin() + begin, decisions.holds.begin() + stop);
    decisions.first[i] = out;
    for (std::uint32_t k = begin; k < stop; ++k) {
      if (k > begin && decisions.holds[k] == decisions.holds[k - 1]) continue;
      decisions.holds[out++] = decisions.holds[k];
    }
  }
  decisions.first[decisions.size()] = out;
  decisions.holds.resize(out);
  return tests;
}

// Targets numbered by first appearance.
class Targets {
 public:
  explicit Targets(const Names& names) : names_(names), ids_(names.size(), kNone) {}
  std::uint32_t id(std::uint32_t value) {
    if (ids_[value] == kNone) {
      ids_[value] = static_cast<std::uint32_t>(values_.size());
      values_.push_back(value);
    }
    return ids_[value];
  }
  // Their names, by number.
  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> texts;
    texts.reserve(values_.size());
    for (std::uint32_t value : values_) texts.push_back(names_.text(value));
    return texts;
  }

 private:
  const Names& names_;
  std::vector<std::uint32_t> ids_;  // by name
  std::vector<std::uint32_t> values_;
};

// Greedy, a case at a time, each case one test: the first test (in the
// stated order) whose decisions all have one target and whose removal leaves
// one target for the rest (the list ends there: `otherwise`); else the test
// with one target covering the most decisions. Kept only when it reproduces
// every decision, has fewer cases than targets, and has fewer entries (cases
// and `otherwise`) than decisions: simpler than listing them. Cost: the
// tests true of each decision are counted once, by target, and taken off as
// cases cover their decisions; each of at most targets - 1 rounds then reads
// the counts, O(tests x targets).
std::optional<DecisionList> learn_list(const Decisions& decisions, const Tests& tests,
                                       const std::vector<std::string>& targets) {
  auto world_of = [&](std::size_t i) -> std::span<const std::uint32_t> {
    return decisions.world[i] == kNoWorld ? std::span<const std::uint32_t>{}
                                          : decisions.worlds->facts(decisions.world[i]);
  };
  if (decisions.size() < 3 || targets.size() < 2) return std::nullopt;
  const std::size_t test_count = tests.size();
  if (test_count == 0) return std::nullopt;  // no case to make
  const std::uint32_t offset = tests.offset();
  const std::size_t target_count = targets.size();
  // Of the decisions not yet covered: by test, how many it holds in
  // (`covered`), how many of them by target, and how many targets those are.
  std::vector<std::size_t> covered(test_count, 0);
  std::vector<std::uint32_t> by_target(test_count * target_count, 0);
  std::vector<std::uint32_t> kinds(test_count, 0);
  auto count = [&](std::size_t i, int sign) {
    const std::uint32_t target = decisions.target[i];
    auto one = [&](std::size_t t) {
      std::uint32_t& n = by_target[t * target_count + target];
      if (sign > 0) {
        ++covered[t];
        if (n++ == 0) ++kinds[t];
      } else {
        --covered[t];
        if (--n == 0) --kinds[t];
      }
    };
    for (std::uint32_t t : decisions.holds_of(i)) one(t);
    for (std::uint32_t t : world_of(i)) one(offset + t);
  };
  for (std::size_t i = 0; i < decisions.size(); ++i) count(i, 1);
  auto only_target = [&](std::size_t t) {
    const std::uint32_t* row = by_target.data() + t * target_count;
    return static_cast<std::uint32_t>(std::find_if(row, row + target_count,
                                                   [](std::uint32_t n) { return n > 0; }) -
                                      row);
  };
  std::vector<char> alive(decisions.size(), 1);
  std::vector<std::size_t> left(target_count, 0);
  for (std::uint32_t target : decisions.target) ++left[target];
  DecisionList list;
  list.decisions = decisions.size();
  while (true) {
    const auto remaining = static_cast<std::size_t>(
        std::count_if(left.begin(), left.end(), [](std::size_t n) { return n > 0; }));
    if (remaining == 1) {
      const auto last = static_cast<std::size_t>(
          std::find_if(left.begin(), left.end(), [](std::size_t n) { return n > 0; }) -
          left.begin());
      list.otherwise = targets[last];
      break;
    }
    if (list.cases.size() + 1 >= target_count) return std::nullopt;
    std::optional<std::uint32_t> best;
    for (std::uint32_t t = 0; t < test_count; ++t) {
      if (covered[t] == 0 || kinds[t] != 1) continue;
      if (remaining == 2 && covered[t] == left[only_target(t)]) {  // it ends the list
        best = t;
        break;
      }
      if (!best || covered[t] > covered[*best]) best = t;
    }
    if (!best) return std::nullopt;
    const std::uint32_t chosen = *best;
    list.cases.push_back(
        DecisionCase{{tests.at(chosen)}, targets[only_target(chosen)], covered[chosen]});
    for (std::size_t i = 0; i < decisions.size(); ++i) {
      if (!alive[i]) continue;
      const auto own = decisions.holds_of(i);
      const auto world = world_of(i);
      if (chosen < offset
              ? std::binary_search(own.begin(), own.end(), chosen)
              : std::binary_search(world.begin(), world.end(), chosen - offset)) {
        alive[i] = 0;
        --left[decisions.target[i]];
        count(i, -1);
      }
    }
  }
  if (list.cases.size() + 1 >= decisions.size()) return std::nullopt;
  list.correct = decisions.size();
  return list;
}

// ---------------------------------------------------------------------------
// One behavior's parameter: the values its uses gave, in the demonstrations'
// order.

std::vector<std::uint32_t> uses_of(const Numbered& n, std::size_t behavior,
                                   std::size_t parameter) {
  const std::size_t count = n.task.catalogue.behaviors()[behavior].parameters.size();
  const auto& occurrences = n.steps.of(behavior);
  std::vector<std::uint32_t> uses;
  for (std::size_t o = 0; o < occurrences.size(); ++o) {
    const std::uint32_t value = n.steps.value(behavior, o, parameter, count);
    if (value != kNone) uses.push_back(value);
  }
  return uses;
}

std::vector<std::string> distinct_in_order(const Names& names,
                                           const std::vector<std::uint32_t>& uses) {
  std::vector<std::string> seen;
  std::vector<std::uint32_t> known;
  for (std::uint32_t use : uses) {
    if (std::find(known.begin(), known.end(), use) != known.end()) continue;
    known.push_back(use);
    seen.push_back(names.text(use));
  }
  return seen;
}

void learn_number(LearnedParameter& learned, const Names& names,
                  const std::vector<std::uint32_t>& uses, const ParameterSpec& spec) {
  learned.unit = spec.unit;
  Amount sum;
  std::int64_t count = 0;
  for (std::uint32_t use : uses) {
    const std::optional<Amount>& value = names.number(use);
    if (!value) continue;  // validate() rejects it; nothing to learn of it
    if (!learned.low || *value < *learned.low) learned.low = *value;
    if (!learned.high || *value > *learned.high) learned.high = *value;
    sum += *value;
    ++count;
  }
  if (count == 0) return;
  // The mean, exactly: sum / count.
  const std::int64_t g = std::gcd(sum.num(), count);
  std::int64_t den = 0;
  if (__builtin_mul_overflow(sum.den(), count / g, &den)) {
    throw InputError("the mean of the numbers given to " + learned.behavior + "'s " +
                     learned.name + " does not fit 64 bits");
  }
  learned.target = Amount(sum.num() / g, den);
}

// The rule naming one object or number parameter's value: the decisions
// are its uses, each with the tests true at its step (of the arguments
// declared before it, and, with `world`, of every object present) and the
// value given.
std::optional<DecisionList> learn_rule(const Numbered& n, std::size_t b,
                                       std::size_t parameter, bool world) {
  const auto& parameters = n.task.catalogue.behaviors()[b].parameters;
  const auto& occurrences = n.steps.of(b);
  Decisions decisions;
  if (world) decisions.worlds = &n.worlds;
  Targets targets(n.names);
  TestTable table;
  for (std::size_t o = 0; o < occurrences.size(); ++o) {
    const std::uint32_t given = n.steps.value(b, o, parameter, parameters.size());
    if (given == kNone) continue;
    const std::size_t at = occurrences[o].world;
    for (std::size_t q = 0; q < parameter; ++q) {
      if (parameters[q].kind != ParameterKind::object) continue;
      const std::uint32_t other = n.steps.value(b, o, q, parameters.size());
      if (other == kNone) continue;
      const std::uint32_t entry = n.worlds.find(at, other);
      if (entry == kNone) continue;
      const std::uint32_t subject = n.names.id(parameters[q].name);
      for (const Pair& pair : n.worlds.attributes(entry))
        decisions.holds.push_back(table.id(Triple{subject, pair.key, pair.value}));
    }
    decisions.close(targets.id(given), world ? at : kNoWorld);
  }
  const Tests tests = number_tests(n.names, decisions, table);
  return learn_list(decisions, tests, targets.names());
}

// ---------------------------------------------------------------------------
// Object choices: which of the objects of the category present the teacher
// took, where two or more were.

// Every decision's candidates (entries of its world), one after another.
struct ChoiceDecisions {
  std::vector<std::uint32_t> candidates;
  std::vector<std::uint32_t> first{0};  // by decision, into candidates
  std::vector<std::uint32_t> chosen;          // by decision: index among its candidates
  std::vector<std::uint32_t> first_not_used;  // by decision: likewise
  [[nodiscard]] std::size_t size() const { return chosen.size(); }
  [[nodiscard]] std::span<const std::uint32_t> of(std::size_t i) const {
    return {candidates.data() + first[i], candidates.data() + first[i + 1]};
  }
};

struct Preference {
  std::optional<Pair> prefer;
  std::uint32_t order_by = kNone;
  bool descending = false;
  [[nodiscard]] int parts() const {
    return (prefer ? 1 : 0) + (order_by == kNone ? 0 : 1);
  }
};

// The candidate `preference` takes, or nullopt when it takes none for
// certain: none meets the test, several are left with no order, an order
// attribute missing or not a number, or a tie. (So a learned choice never
// relies on a tie-break.)
std::optional<std::size_t> predict(const Numbered& n, std::span<const std::uint32_t> candidates,
                                   const Preference& preference) {
  std::optional<std::size_t> best;
  const Amount* best_key = nullptr;
  std::size_t left = 0;
  bool tie = false;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const PairSpan attributes = n.worlds.attributes(candidates[c]);
    if (preference.prefer &&
        value_in(attributes, preference.prefer->key) != preference.prefer->value)
      continue;
    ++left;
    if (preference.order_by == kNone) {
      best = c;
      continue;
    }
    const std::uint32_t value = value_in(attributes, preference.order_by);
    if (value == kNone) return std::nullopt;
    const std::optional<Amount>& key = n.names.number(value);
    if (!key) return std::nullopt;
    if (!best_key || (preference.descending ? *key > *best_key : *key < *best_key)) {
      best = c;
      best_key = &*key;
      tie = false;
    } else if (*key == *best_key) {
      tie = true;
    }
  }
  if (left == 0 || tie || (preference.order_by == kNone && left != 1)) return std::nullopt;
  return best;
}

ChoiceDecisions choice_decisions(const Numbered& n, std::size_t b, std::size_t parameter,
                                 const NumberedCategory& category, bool quantified) {
  const auto& parameters = n.task.catalogue.behaviors()[b].parameters;
  const auto& occurrences = n.steps.of(b);
  ChoiceDecisions decisions;
  // The objects of the category in a world, found once for the steps that
  // share the world (a stretch between two recorded states; every
  // demonstration that records none).
  std::size_t members_of = kNoWorld;
  std::vector<std::uint32_t> members;
  Members in_category(n.worlds, category);
  // The objects used in the demonstration so far: those marked with it.
  std::vector<std::size_t> used(n.names.size(), kNoWorld);
  for (std::size_t o = 0; o < occurrences.size(); ++o) {
    const std::uint32_t given = n.steps.value(b, o, parameter, parameters.size());
    if (given == kNone) continue;
    const std::size_t demo = occurrences[o].demo;
    if (const std::size_t index = occurrences[o].world; index != members_of) {
      members.clear();
      for (std::uint32_t e = n.worlds.first(index); e < n.worlds.end(index); ++e) {
        if (in_category.contains(e)) members.push_back(e);
      }
      members_of = index;
    }
    std::optional<std::uint32_t> chosen;
    std::optional<std::uint32_t> first_not_used;
    std::uint32_t count = 0;
    const std::size_t start = decisions.candidates.size();
    for (std::uint32_t member : members) {
      const std::uint32_t object = n.worlds.object(member);
      const bool was_used = used[object] == demo;
      if (quantified && was_used && object != given) continue;
      if (object == given) chosen = count;
      if (!first_not_used && !was_used) first_not_used = count;
      decisions.candidates.push_back(member);
      ++count;
    }
    used[given] = demo;
    if (!chosen || count < 2) {
      decisions.candidates.resize(start);
      continue;
    }
    decisions.first.push_back(static_cast<std::uint32_t>(decisions.candidates.size()));
    decisions.chosen.push_back(*chosen);
    decisions.first_not_used.push_back(first_not_used.value_or(0));
  }
  return decisions;
}

// The simplest preference (fewest parts; then the stated order: no test
// before a test, tests by attribute and value, then the order attribute by
// name, least before most) that reproduces every choice, kept when it
// reproduces more than taking the first object not used (by name) does.
// Search: (1 + tests on the candidates' non-number attributes) x (1 + 2 x
// their number attributes) preferences, each over every decision's
// candidates.
std::optional<ObjectChoice> learn_choice(const Numbered& n, std::size_t b,
                                         std::size_t parameter, const Category& category,
                                         bool quantified) {
  const NumberedCategory numbered(category, n.names);
  const ChoiceDecisions decisions = choice_decisions(n, b, parameter, numbered, quantified);
  if (decisions.size() == 0) return std::nullopt;
  // The candidates' attributes, each entry read once (the steps of one world
  // share them), each test and order attribute kept once.
  std::vector<char> read(n.worlds.entries(), 0);
  std::vector<char> ordered(n.names.size(), 0);
  // A value is most often of one attribute: the first one it was tested
  // with is kept by value, any other in a set.
  std::vector<std::uint32_t> tested_key(n.names.size(), kNone);
  std::unordered_set<std::uint64_t> tested;
  auto first_test = [&](const Pair& pair) {
    std::uint32_t& key = tested_key[pair.value];
    if (key == kNone) {
      key = pair.key;
      return true;
    }
    return key != pair.key &&
           tested.insert(std::uint64_t{pair.key} << 32 | pair.value).second;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> tests;
  std::vector<std::uint32_t> orders;
  for (std::uint32_t entry : decisions.candidates) {
    if (read[entry]) continue;
    read[entry] = 1;
    for (const Pair& pair : n.worlds.attributes(entry)) {
      if (n.names.number(pair.value)) {
        if (!ordered[pair.key]) orders.push_back(pair.key);
        ordered[pair.key] = 1;
      } else if (!numbered.shares_key(pair.key) && first_test(pair)) {
        tests.emplace_back(pair.key, pair.value);
      }
    }
  }
  std::sort(tests.begin(), tests.end());
  std::sort(orders.begin(), orders.end());
  std::vector<Preference> preferences;
  std::vector<std::optional<Pair>> prefers{std::nullopt};
  for (const auto& [key, value] : tests) prefers.emplace_back(Pair{key, value});
  for (const auto& prefer : prefers) {
    if (prefer) preferences.push_back(Preference{prefer, kNone, false});
    for (std::uint32_t order : orders) {
      preferences.push_back(Preference{prefer, order, false});
      preferences.push_back(Preference{prefer, order, true});
    }
  }
  std::stable_sort(
      preferences.begin(), preferences.end(),
      [](const Preference& a, const Preference& c) { return a.parts() < c.parts(); });
  std::size_t baseline = 0;
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    if (decisions.first_not_used[i] == decisions.chosen[i]) ++baseline;
  }
  if (baseline == decisions.size()) return std::nullopt;
  for (const auto& preference : preferences) {
    bool all = true;
    for (std::size_t i = 0; i < decisions.size() && all; ++i) {
      all = predict(n, decisions.of(i), preference) == decisions.chosen[i];
    }
    if (!all) continue;
    ObjectChoice choice;
    if (preference.prefer) {
      choice.prefer.push_back(AttributeTest{"", n.names.text(preference.prefer->key),
                                            n.names.text(preference.prefer->value), false});
    }
    if (preference.order_by != kNone) choice.order_by = n.names.text(preference.order_by);
    choice.descending = preference.descending;
    choice.correct = decisions.size();
    choice.decisions = decisions.size();
    return choice;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Quantifiers: in every demonstration the behavior was done once for each
// object of a category present in its scene, and for no other.

// "the others": a category narrowed to several values of its varying
// attribute, where one other value exists among the objects with its shared
// attributes, reads shorter as excluding that one.
Category as_exclusion(Category category, const ObjectTable& universe) {
  if (category.varying.empty() || category.values.size() < 2) return category;
  std::set<std::string> others;
  for (const auto& [name, attributes] : universe) {
    if (!matches(attributes, category.shared)) continue;
    auto it = attributes.find(category.varying);
    if (it == attributes.end()) return category;  // "not yellow" would take it in
    if (std::find(category.values.begin(), category.values.end(), it->second) ==
        category.values.end()) {
      others.insert(it->second);
    }
  }
  if (others.size() != 1) return category;
  category.excluded.emplace(category.varying, *others.begin());
  category.varying.clear();
  category.values.clear();
  return category;
}

std::optional<Quantifier> learn_quantifier(const Numbered& n, std::size_t b,
                                           std::size_t parameter,
                                           const ObjectTable& universe) {
  const auto& behavior = n.task.catalogue.behaviors()[b];
  const auto& occurrences = n.steps.of(b);
  const std::size_t demos = n.demos.size();
  // The objects done in each demonstration, one after another (the
  // occurrences are in the demonstrations' order), each marked with it.
  std::vector<std::uint32_t> done;
  std::vector<std::size_t> done_first(demos + 1, 0);
  std::vector<std::size_t> mark(n.names.size(), kNoWorld);
  std::vector<char> known(n.names.size(), 0);
  std::vector<std::string> seen;
  for (std::size_t o = 0; o < occurrences.size(); ++o) {
    const std::uint32_t given =
        n.steps.value(b, o, parameter, behavior.parameters.size());
    const std::size_t demo = occurrences[o].demo;
    if (given == kNone || mark[given] == demo) return std::nullopt;  // twice
    mark[given] = demo;
    done.push_back(given);
    ++done_first[demo + 1];
    if (!known[given]) {
      known[given] = 1;
      seen.push_back(n.names.text(given));
    }
  }
  std::size_t showing = 0;
  for (std::size_t d = 0; d < demos; ++d) {
    if (done_first[d + 1] > 0) ++showing;
    done_first[d + 1] += done_first[d];
  }
  if (showing < 2 || seen.size() < 2) return std::nullopt;
  // Judged against the universe, which holds every object of the scenes.
  Category category = as_exclusion(
      detail::search_category(category_evidence(n, b, parameter, true), universe).category,
      universe);
  const NumberedCategory numbered(category, n.names);
  Members in_category(n.worlds, numbered);
  Quantifier quantifier{behavior.id, behavior.parameters[parameter].name, category, demos,
                        {}};
  std::fill(mark.begin(), mark.end(), kNoWorld);
  for (std::size_t d = 0; d < demos; ++d) {
    for (std::size_t k = done_first[d]; k < done_first[d + 1]; ++k) mark[done[k]] = d;
    const std::size_t scene = n.worlds.scene(d);
    std::size_t present = 0;
    for (std::uint32_t e = n.worlds.first(scene); e < n.worlds.end(scene); ++e) {
      if (!in_category.contains(e)) continue;
      if (mark[n.worlds.object(e)] != d) return std::nullopt;  // one left out
      ++present;
    }
    if (present != done_first[d + 1] - done_first[d])
      return std::nullopt;  // one not of the category, or absent
    quantifier.counts.push_back(present);
  }
  return quantifier;
}

// ---------------------------------------------------------------------------
// Behavior choices: behaviors never done in the same demonstration, chosen
// by the world before the first step of the one done.

std::vector<std::vector<std::size_t>> exclusive_groups(const Numbered& n) {
  const std::size_t count = n.task.catalogue.behaviors().size();
  std::vector<char> together(count * count, 0);
  std::vector<char> occurs(count, 0);
  std::vector<std::size_t> present;
  for (std::size_t d = 0; d < n.demos.size(); ++d) {
    present.clear();
    for (std::uint32_t b : n.steps.behaviors(d)) {
      if (b != kNone) present.push_back(b);
    }
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    for (std::size_t a : present) {
      occurs[a] = 1;
      for (std::size_t b : present) together[a * count + b] = 1;
    }
  }
  // Greedy in catalogue order: a behavior joins the first group none of
  // whose members it was ever done with.
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t a = 0; a < count; ++a) {
    if (!occurs[a]) continue;
    bool placed = false;
    for (auto& group : groups) {
      if (std::none_of(group.begin(), group.end(),
                       [&](std::size_t b) { return together[a * count + b]; })) {
        group.push_back(a);
        placed = true;
        break;
      }
    }
    if (!placed) groups.push_back({a});
  }
  std::erase_if(groups, [](const auto& group) { return group.size() < 2; });
  return groups;
}

std::optional<BehaviorChoice> learn_behavior_choice(const Numbered& n,
                                                    const std::vector<std::size_t>& group) {
  const auto& behaviors = n.task.catalogue.behaviors();
  Decisions decisions;
  decisions.worlds = &n.worlds;
  // The behaviors as targets, numbered by first appearance.
  std::vector<std::uint32_t> target_of(behaviors.size(), kNone);
  std::vector<std::string> target_names;
  for (std::size_t d = 0; d < n.demos.size(); ++d) {
    const auto steps = n.steps.behaviors(d);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const std::uint32_t b = steps[i];
      if (b == kNone || std::find(group.begin(), group.end(), b) == group.end()) continue;
      if (target_of[b] == kNone) {
        target_of[b] = static_cast<std::uint32_t>(target_names.size());
        target_names.push_back(behaviors[b].id);
      }
      decisions.close(target_of[b], n.worlds.index(d, i));
      break;  // the first step of the one done
    }
  }
  const Tests tests = number_tests(n.names, decisions, TestTable{});
  std::optional<DecisionList> rule = learn_list(decisions, tests, target_names);
  if (!rule) return std::nullopt;
  std::vector<std::string> options;
  for (std::size_t b : group) options.push_back(behaviors[b].id);
  return BehaviorChoice{options, *rule};
}

// ---------------------------------------------------------------------------

void set_category(LearnedParameter& learned, detail::CategorySearch search) {
  learned.category = std::move(search.category);
  learned.alternatives = search.alternatives;
  learned.alternative = std::move(search.alternative);
  learned.ask = learned.constant ? std::nullopt : std::move(search.ask);
}

LearnedParameter learn_one(const Numbered& n, std::size_t b, std::size_t parameter,
                           const std::vector<std::uint32_t>& uses,
                           const ObjectTable& universe, const Quantifier* quantifier) {
  const BehaviorSpec& behavior = n.task.catalogue.behaviors()[b];
  const ParameterSpec& spec = behavior.parameters[parameter];
  LearnedParameter learned;
  learned.behavior = behavior.id;
  learned.name = spec.name;
  learned.kind = spec.kind;
  learned.uses = uses.size();
  learned.seen = distinct_in_order(n.names, uses);
  if (learned.seen.size() == 1) learned.constant = learned.seen.front();
  if (spec.kind == ParameterKind::number) {
    learn_number(learned, n.names, uses, spec);
    if (!learned.constant) learned.rule = learn_rule(n, b, parameter, false);
    if (!learned.constant && !learned.rule) learned.rule = learn_rule(n, b, parameter, true);
    return learned;
  }
  detail::CategoryEvidence evidence = category_evidence(n, b, parameter, quantifier != nullptr);
  set_category(learned, detail::search_category(evidence, universe));
  // Evidence: how many of the objects with the shared attributes were seen.
  learned.available = count_in(universe, Category{learned.category.shared, {}, {}, {}});
  learned.any = learned.available == learned.seen.size();
  if (learned.constant) return learned;
  // What the step itself says (an earlier argument), then which of the
  // qualifying objects, then the world naming the value; a quantified
  // parameter's value is "each one": no rule names it.
  learned.rule = learn_rule(n, b, parameter, false);
  if (!learned.rule) {
    learned.choice = learn_choice(n, b, parameter, learned.category, quantifier != nullptr);
    // Choices a preference explains were not made at random among the
    // category's objects: the objects not taken are then no evidence of a
    // narrower category, when the preference explains the choices among
    // every object with the shared attributes too (docs/parameters.md).
    const Category broad{learned.category.shared, {}, {}, {}};
    if (learned.choice && !quantifier && learned.category != broad) {
      if (auto explained = learn_choice(n, b, parameter, broad, false)) {
        evidence.draws.clear();
        set_category(learned, detail::search_category(evidence, universe));
        learned.choice = std::move(explained);
      }
    }
  }
  if (!learned.rule && !learned.choice && !quantifier) {
    learned.rule = learn_rule(n, b, parameter, true);
  }
  return learned;
}

ParameterModel learn(const Task& task, const Demos& demos) {
  ParameterModel model;
  const auto& behaviors = task.catalogue.behaviors();
  const bool any_parameter = std::any_of(behaviors.begin(), behaviors.end(),
                                         [](const BehaviorSpec& b) { return !b.parameters.empty(); });
  const bool states = demos.has_states();
  if (!any_parameter && !states) return model;
  Tapes tapes;
  const Names names = names_of(task, demos, tapes);
  const Worlds worlds(task, demos, names, tapes);
  const Steps steps(task, demos, tapes, worlds);
  const ObjectTable universe = any_parameter ? universe_of(task, demos) : ObjectTable{};
  const std::vector<std::size_t> in_universe = universe_numbers(names, universe);
  const Numbered numbered{task, demos, names, worlds, steps, in_universe};
  if (any_parameter) {
    for (std::size_t b = 0; b < behaviors.size(); ++b) {
      const BehaviorSpec& behavior = behaviors[b];
      for (std::size_t p = 0; p < behavior.parameters.size(); ++p) {
        if (behavior.parameters[p].kind != ParameterKind::object) continue;
        if (auto q = learn_quantifier(numbered, b, p, universe)) {
          model.quantifiers.push_back(std::move(*q));
          break;  // one quantifier a behavior
        }
      }
      for (std::size_t p = 0; p < behavior.parameters.size(); ++p) {
        const std::vector<std::uint32_t> uses = uses_of(numbered, b, p);
        if (uses.empty()) continue;
        const Quantifier* q = model.quantifier(behavior.id);
        if (q && q->parameter != behavior.parameters[p].name) q = nullptr;
        model.parameters.push_back(learn_one(numbered, b, p, uses, universe, q));
      }
    }
  }
  if (states) {
    for (const auto& group : exclusive_groups(numbered)) {
      if (auto choice = learn_behavior_choice(numbered, group)) {
        model.choices.push_back(std::move(*choice));
      }
    }
  }
  return model;
}
// ---------------------------------------------------------------------------
// Words (docs/parameters.md, "In words").

std::string noun_of(const Category& category) {
  auto kind = category.shared.find("kind");
  return kind == category.shared.end() ? "object" : kind->second;
}

std::string steps_words(std::size_t n) {
  return "in " + std::to_string(n) + (n == 1 ? " step" : " steps");
}

bool is_parameter(const Task& header, std::string_view behavior, std::string_view name) {
  const BehaviorSpec* spec = header.catalogue.find(behavior);
  if (!spec) return false;
  return std::any_of(spec->parameters.begin(), spec->parameters.end(),
                     [&](const ParameterSpec& p) { return p.name == name; });
}

std::string test_words(const AttributeTest& test, bool argument) {
  std::string subject = argument ? "the " + test.subject : test.subject;
  return subject + "'s " + test.attribute + (test.negated ? " is not " : " is ") +
         test.value;
}

std::string list_words(const DecisionList& list, const Task& header,
                       std::string_view behavior) {
  std::string text;
  for (const auto& item : list.cases) {
    std::vector<std::string> tests;
    for (const auto& test : item.when) {
      tests.push_back(test_words(test, is_parameter(header, behavior, test.subject)));
    }
    text += item.then + " when " + either(tests, "and") + ", ";
  }
  text += "else " + list.otherwise;
  text += " (" + std::to_string(list.correct) + " of " + std::to_string(list.decisions) +
          " choices)";
  return text;
}

std::string choice_words(const ObjectChoice& choice, const Category& category) {
  std::string before;
  std::vector<std::string> after;
  for (const auto& test : choice.prefer) {
    if (test.value == "true" && !test.negated) {
      before += test.attribute + " ";
    } else {
      after.push_back(test.attribute + (test.negated ? " is not " : " is ") + test.value);
    }
  }
  std::string text = "the " + before + noun_of(category);
  if (!after.empty()) text += " whose " + either(after, "and");
  if (!choice.order_by.empty()) {
    text += std::string(" with the ") + (choice.descending ? "most " : "least ") +
            choice.order_by;
  }
  return text + " (" + std::to_string(choice.correct) + " of " +
         std::to_string(choice.decisions) + " choices)";
}

// The target in words: exact when it has two decimals or fewer, else
// "about" it to the hundredth (the model keeps it exact).
std::string target_words(const Amount& target, const std::string& unit) {
  const std::int64_t den = target.den();
  const std::int64_t whole = target.num() / den;
  std::int64_t part = 0;
  std::int64_t rounded = 0;
  if (__builtin_mul_overflow(target.num() % den, std::int64_t{100}, &part) ||
      part % den == 0) {
    return format_quantity(target, unit);  // two decimals or fewer (or too fine to round)
  }
  const std::int64_t rest = part % den;
  const std::int64_t hundredths = part / den + (rest >= den - rest ? 1 : 0);
  if (__builtin_mul_overflow(whole, std::int64_t{100}, &rounded) ||
      __builtin_add_overflow(rounded, hundredths, &rounded)) {
    return format_quantity(target, unit);
  }
  return "about " + format_quantity(Amount(rounded, 100), unit);
}

std::string number_words(const LearnedParameter& learned) {
  if (learned.constant && learned.target) {
    return "always " + format_quantity(*learned.target, learned.unit) + " (" +
           steps_words(learned.uses) + ")";
  }
  if (!learned.target)
    return either(learned.seen, "or") + " (" + steps_words(learned.uses) + ")";
  return target_words(*learned.target, learned.unit) + " (seen " +
         learned.low->to_string() + "\u2013" +
         format_quantity(*learned.high, learned.unit) + ", " + steps_words(learned.uses) +
         ")";
}

// "; not determined: also fits any toy": the demonstrations fit another
// category as well (the first other in the stated order, and how many more).
std::string undetermined_words(const LearnedParameter& learned, const Task& header) {
  if (!learned.alternative) return "";
  const Category& other = *learned.alternative;
  const std::string noun = describe_category(header, other);
  std::string text = "; not determined: also fits " +
                     (other.varying.empty() && other.excluded.empty() ? "any " + noun
                                                                      : with_article(noun));
  if (learned.alternatives > 1)
    text += " and " + std::to_string(learned.alternatives - 1) + " more";
  return text;
}

std::string object_words(const LearnedParameter& learned, const Task& header) {
  if (learned.constant)
    return "always " + *learned.constant + " (" + steps_words(learned.uses) + ")";
  const std::string noun = describe_category(header, learned.category);
  const std::string head = learned.any ? "any " + noun : with_article(noun);
  return head + " (" + std::to_string(learned.seen.size()) + " of " +
         std::to_string(learned.available) + " " +
         plural_noun(noun_of(learned.category)) + " seen, " + steps_words(learned.uses) +
         undetermined_words(learned, header) + ")";
}

std::string quantifier_words(const Quantifier& q, const Task& header) {
  std::set<std::size_t> distinct(q.counts.begin(), q.counts.end());
  distinct.erase(0);
  const auto showing = static_cast<std::size_t>(std::count_if(
      q.counts.begin(), q.counts.end(), [](std::size_t c) { return c > 0; }));
  std::vector<std::string> counts;
  for (std::size_t c : distinct) counts.push_back(std::to_string(c));
  const std::string noun = noun_of(q.category);
  const bool one = distinct.size() == 1 && *distinct.begin() == 1;
  return q.behavior + ": every " + describe_category(header, q.category) + " (in " +
         std::to_string(showing) + " of " + std::to_string(q.demonstrations) +
         " demonstrations: " + either(counts, "and") + " " +
         (one ? noun : plural_noun(noun)) + ")";
}

std::vector<std::string> describe(const ParameterModel& model, const Task& header) {
  std::vector<std::string> lines;
  for (const auto& learned : model.parameters) {
    const std::string head = learned.behavior + "'s " + learned.name + ": ";
    lines.push_back(head + (learned.kind == ParameterKind::number
                                ? number_words(learned)
                                : object_words(learned, header)));
    if (learned.rule)
      lines.push_back(head + list_words(*learned.rule, header, learned.behavior));
    if (learned.choice)
      lines.push_back(head + choice_words(*learned.choice, learned.category));
  }
  for (const auto& q : model.quantifiers) lines.push_back(quantifier_words(q, header));
  for (const auto& choice : model.choices)
    lines.push_back(list_words(choice.rule, header, ""));
  return lines;
}

}  // namespace parameter_learning

ParameterModel learn_parameters(const Task& task) {
  return parameter_learning::learn(task, parameter_learning::Demos(task));
}

ParameterModel learn_parameters(const Model& model) {
  // A model learned from a task keeps it: read it as it is.
  if (const Task* task = model.task_learned_from()) return learn_parameters(*task);
  const Task& header = model.header();
  return parameter_learning::learn(
      header,
      parameter_learning::Demos(header.catalogue, model.event_log(), model.parameters()));
}

std::vector<std::string> describe_parameters(const ParameterModel& model,
                                             const Task& header) {
  return parameter_learning::describe(model, header);
}

namespace detail {

std::string with_article(const std::string& phrase) {
  const bool vowel = !phrase.empty() && std::string_view("aeiouAEIOU").find(phrase[0]) !=
                                            std::string_view::npos;
  return (vowel ? "an " : "a ") + phrase;
}

std::string either(const std::vector<std::string>& values, std::string_view word) {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += i + 1 == values.size() ? " " + std::string(word) + " " : ", ";
    text += values[i];
  }
  return text;
}

}  // namespace detail

namespace parameter_learning {

bool names_object(const Task& header, std::string_view value) {
  return std::any_of(header.objects.begin(), header.objects.end(),
                     [&](const WorldObject& o) { return o.name == value; });
}

// Whether a value reads as a word about its object ("blue", "big") rather
// than as a number, a truth value or the name of another object ("box": a
// relation).
bool adjectival(const Task& header, const std::string& value) {
  return !attribute_number(value) && !names_object(header, value) && value != "true" &&
         value != "false";
}

}  // namespace parameter_learning

std::string describe_category(const Task& header, const Category& category,
                              const Attributes& declared) {
  using parameter_learning::adjectival;
  Attributes shared = declared;
  for (const auto& [key, value] : category.shared) shared[key] = value;
  std::string noun = "object";
  std::vector<std::string> adjectives;
  std::vector<std::string> clauses;
  for (const auto& [key, value] : shared) {
    if (key == "kind") {
      noun = value;
    } else if (value == "true") {
      adjectives.push_back(key);
    } else if (value == "false") {
      clauses.push_back("that is not " + key);
    } else if (adjectival(header, value)) {
      adjectives.push_back(value);
    } else {
      clauses.push_back("whose " + key + " is " + value);
    }
  }
  if (!category.varying.empty()) {
    const bool words =
        std::all_of(category.values.begin(), category.values.end(),
                    [&](const std::string& v) { return adjectival(header, v); });
    clauses.push_back((words ? "that is " : "whose " + category.varying + " is ") +
                      detail::either(category.values, "or"));
  }
  for (const auto& [key, value] : category.excluded) {
    if (value == "true") {
      clauses.push_back("that is not " + key);
    } else if (adjectival(header, value)) {
      clauses.push_back("that is not " + value);
    } else {
      clauses.push_back("whose " + key + " is not " + value);
    }
  }
  std::string text;
  for (const auto& adjective : adjectives) text += adjective + " ";
  text += noun;
  for (std::size_t i = 0; i < clauses.size(); ++i)
    text += (i ? " and " : " ") + clauses[i];
  return text;
}

}  // namespace precon
