#include "formats/declare/declare.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "formats/event_log/log_export.hpp"
#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "util/strings.hpp"
#include "util/utf8.hpp"

namespace precon {
namespace {

// A character of an activity name that Declare4Py's .decl parser keeps: its
// `activity` line must match ^\w+ [\w ]+$ (Python's \w: letters, digits and
// '_'). A conservative part of \w: ASCII letters and digits, '_', and the
// letters of Latin-1 Supplement and Latin Extended-A and -B (U+00C0 to
// U+024F but for the signs x and /).
bool declare_word_char(char32_t c) {
  if (c < 0x80) {
    char ch = static_cast<char>(c);
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
           (ch >= '0' && ch <= '9') || ch == '_';
  }
  return c >= 0xC0 && c <= 0x24F && c != 0xD7 && c != 0xF7;
}

// Whether Declare4Py reads `activity NAME` as that activity: word characters
// and single spaces inside, none at the ends.
bool declare_name(const std::string& name) {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  for (std::size_t i = 0; i < name.size();) {
    detail::Utf8Char ch = detail::decode_utf8(name, i);
    if (ch.length == 0) return false;
    if (ch.code != U' ' && !declare_word_char(ch.code)) return false;
    i += ch.length;
  }
  return true;
}

std::string of_demonstrations(std::size_t k, std::size_t n) {
  return std::to_string(k) + " of " + std::to_string(n) + " " +
         plural(n, "demonstration");
}

enum class Template {
  existence,
  absence,
  exactly,
  init,
  precedence,
  response,
  chain_response,
  chain_precedence
};

// One Declare constraint over activities (indices into DeclLog::names).
struct DeclConstraint {
  Template kind = Template::existence;
  std::size_t n = 0;  // cardinality templates' number
  std::uint32_t a = 0;
  std::uint32_t b = 0;
};

// The demonstrations as the exported logs give them to Declare: one trace a
// demonstration, one event a step (a run of steps of one behavior is as many
// events), named by activity.
class DeclLog {
 public:
  explicit DeclLog(const Model& model) {
    const auto& behaviors = model.catalogue().behaviors();
    std::map<std::string, std::uint32_t> index;
    for (const BehaviorSpec& spec : behaviors) {
      auto [it, added] = index.emplace(activity_name(model, spec.id),
                                       static_cast<std::uint32_t>(names_.size()));
      if (added) names_.push_back(it->first);
      of_behavior_.emplace(spec.id, it->second);
    }
    const EventLog& log = model.event_log();
    std::vector<std::uint32_t> of_symbol(log.symbol_count());
    for (std::uint32_t s = 0; s < log.symbol_count(); ++s)
      of_symbol[s] = of_behavior_.at(behaviors.at(log.symbol(s).behavior).id);
    traces_.resize(log.demonstration_count());
    for (std::size_t d = 0; d < traces_.size(); ++d)
      for (std::uint32_t s : log.demonstration(d)) traces_[d].push_back(of_symbol[s]);
  }

  [[nodiscard]] std::uint32_t activity(const std::string& behavior) const {
    return of_behavior_.at(behavior);
  }
  [[nodiscard]] const std::string& name(std::uint32_t activity) const {
    return names_.at(activity);
  }
  [[nodiscard]] std::size_t activities() const { return names_.size(); }
  [[nodiscard]] const std::vector<std::vector<std::uint32_t>>& traces() const {
    return traces_;
  }

  // The first demonstration (0-based) whose trace breaks `c` by the
  // templates' LTLf semantics; nullopt when every one satisfies it.
  [[nodiscard]] std::optional<std::size_t> first_breaking(const DeclConstraint& c) const {
    for (std::size_t d = 0; d < traces_.size(); ++d)
      if (!holds(c, traces_[d])) return d;
    return std::nullopt;
  }

  // Each activity's fewest and most events in a trace.
  [[nodiscard]] std::pair<std::vector<std::size_t>, std::vector<std::size_t>> counts()
      const {
    std::vector<std::size_t> low(names_.size(), SIZE_MAX), high(names_.size(), 0);
    std::vector<std::size_t> count(names_.size(), 0);
    for (const auto& trace : traces_) {
      std::fill(count.begin(), count.end(), 0);
      for (std::uint32_t a : trace) ++count[a];
      for (std::size_t a = 0; a < names_.size(); ++a) {
        low[a] = std::min(low[a], count[a]);
        high[a] = std::max(high[a], count[a]);
      }
    }
    if (traces_.empty()) std::fill(low.begin(), low.end(), 0);
    return {low, high};
  }

 private:
  static bool holds(const DeclConstraint& c, const std::vector<std::uint32_t>& t) {
    auto count = static_cast<std::size_t>(std::count(t.begin(), t.end(), c.a));
    auto first = [&](std::uint32_t x) {
      return static_cast<std::size_t>(std::find(t.begin(), t.end(), x) - t.begin());
    };
    auto last = [&](std::uint32_t x) {
      auto it = std::find(t.rbegin(), t.rend(), x);
      return it == t.rend() ? t.size() : static_cast<std::size_t>(t.rend() - it - 1);
    };
    switch (c.kind) {
      case Template::existence:
        return count >= c.n;
      case Template::absence:
        return count < c.n;
      case Template::exactly:
        return count == c.n;
      case Template::init:
        return !t.empty() && t.front() == c.a;
      case Template::precedence:  // no b before the first a
        return first(c.b) == t.size() || first(c.a) < first(c.b);
      case Template::response:  // every a eventually followed by b
        return last(c.a) == t.size() || (last(c.b) != t.size() && last(c.b) > last(c.a));
      case Template::chain_response:  // every a directly followed by b
        for (std::size_t i = 0; i < t.size(); ++i)
          if (t[i] == c.a && (i + 1 == t.size() || t[i + 1] != c.b)) return false;
        return true;
      case Template::chain_precedence:  // every b directly after an a
        for (std::size_t i = 0; i < t.size(); ++i)
          if (t[i] == c.b && (i == 0 || t[i - 1] != c.a)) return false;
        return true;
    }
    return false;
  }

  std::vector<std::string> names_;
  std::map<std::string, std::uint32_t> of_behavior_;
  std::vector<std::vector<std::uint32_t>> traces_;
};

// Kept apart from the other sources of a unity batch.
namespace declare_parameters {

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// One Absence1 constraint: no event of `activity` outside what was learned
// of one parameter: one of `values`, or (a number) from `low` to `high`.
struct DataCondition {
  std::string activity;
  std::string condition;  // Declare4Py's activation condition
  std::string words;      // the comment above it
  std::string behavior;
  std::string parameter;
  std::vector<std::string> values{};
  std::optional<Amount> low{};
  std::optional<Amount> high{};

  // Whether an argument's value is outside it (what activates it).
  [[nodiscard]] bool outside(const Argument& a) const {
    if (!low) return std::find(values.begin(), values.end(), a.value) == values.end();
    std::optional<Amount> n = a.number ? a.number : attribute_number(a.value);
    return !n || *n < *low || *high < *n;
  }
};

// "A.toy is not blue_toy": the events whose attribute is not `value`.
// Declare4Py reads the words after "is not" up to an "and" or "or" that
// starts one, so a value starting so (orange_toy) is a list instead, of
// two items: one item in parentheses would be a Python string, and "in" a
// test of its substrings.
std::string other_than(const std::string& attribute, const std::string& value) {
  auto starts = [&](std::string_view word) {
    if (value.size() < word.size()) return false;
    for (std::size_t i = 0; i < word.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(value[i])) != word[i]) return false;
    return true;
  };
  if (starts("and") || starts("or"))
    return "A." + attribute + " not in (" + value + ", " + value + ")";
  return "A." + attribute + " is not " + value;
}

// A number as Declare4Py's condition reads it: the text is evaluated as
// Python, where "21/2" is 10.5 (the float an XES attribute holds).
std::string number_text(const Amount& a) { return a.to_string(); }

// The behaviors with parameters, their activities, and what each
// parameter's events may hold.
class DeclParameters {
 public:
  DeclParameters(const Model& model, const DeclLog& log, const ParameterModel* parameters,
                 const Task* header)
      : parameters_(parameters), header_(header) {
    if (parameters == nullptr || header == nullptr) return;
    std::vector<bool> kept(log.activities(), false);
    for (const Unit& unit : model.units())
      for (const std::string& member : unit.members) kept[log.activity(member)] = true;
    for (const BehaviorSpec& spec : header->catalogue.behaviors()) {
      if (spec.parameters.empty() || model.catalogue().find(spec.id) == nullptr) continue;
      std::uint32_t a = log.activity(spec.id);
      if (!kept[a] || !declare_name(log.name(a))) continue;
      behaviors_.push_back({&spec, log.name(a)});
    }
  }

  // `bind ACTIVITY: p, q` for each, then each attribute's domain: the
  // objects its category admits (an enumeration), a number's range.
  [[nodiscard]] std::string bindings() const {
    std::string out;
    // By attribute, in first-bound order: Declare4Py's attributes are
    // global, one domain each, so a name two behaviors bind has the union.
    std::vector<std::string> order;
    std::map<std::string, std::vector<std::string>> objects;
    std::map<std::string, std::pair<Amount, Amount>> ranges;
    std::map<std::string, bool> mixed;
    for (const auto& [spec, activity] : behaviors_) {
      std::vector<std::string> names;
      for (const ParameterSpec& p : spec->parameters) {
        names.push_back(p.name);
        if (std::find(order.begin(), order.end(), p.name) == order.end())
          order.push_back(p.name);
        const LearnedParameter* learned = parameters_->find(spec->id, p.name);
        if (p.kind == ParameterKind::object) {
          mixed[p.name] = mixed[p.name] || ranges.count(p.name) != 0;
          std::vector<std::string>& values = objects[p.name];
          for (const std::string& v : domain(p, learned))
            if (std::find(values.begin(), values.end(), v) == values.end())
              values.push_back(v);
          continue;
        }
        mixed[p.name] = mixed[p.name] || objects.count(p.name) != 0;
        if (learned == nullptr || !learned->low || !learned->high) continue;
        auto [it, added] =
            ranges.emplace(p.name, std::make_pair(*learned->low, *learned->high));
        if (!added) {
          it->second.first = std::min(it->second.first, *learned->low);
          it->second.second = std::max(it->second.second, *learned->high);
        }
      }
      out += "bind " + activity + ": " + joined(names) + "\n";
    }
    for (const std::string& name : order) {
      if (mixed[name]) continue;  // an object for one behavior, a number for another
      if (auto it = objects.find(name); it != objects.end() && !it->second.empty()) {
        out += name + ": " + joined(it->second) + "\n";
      } else if (auto r = ranges.find(name); r != ranges.end()) {
        std::string range = range_domain(r->second.first, r->second.second);
        if (!range.empty()) out += name + ": " + range + "\n";
      }
    }
    return out;
  }

  // An Absence1 of the events outside what was learned, per parameter
  // learned, in catalogue order.
  [[nodiscard]] std::vector<DataCondition> conditions() const {
    std::vector<DataCondition> out;
    for (const auto& [spec, activity] : behaviors_) {
      for (const ParameterSpec& p : spec->parameters) {
        const LearnedParameter* learned = parameters_->find(spec->id, p.name);
        if (learned == nullptr) continue;
        std::string subject = spec->id + "'s " + p.name;
        std::string steps =
            "in " + std::to_string(learned->uses) + " " + plural(learned->uses, "step");
        std::string evidence = " (" + steps + ")";
        DataCondition d;
        d.activity = activity;
        d.behavior = spec->id;
        d.parameter = p.name;
        if (learned->constant) {
          d.words = subject + ": always " + *learned->constant + evidence;
          if (p.kind == ParameterKind::number) {
            d.condition = "A." + p.name + " != " + *learned->constant;
            d.low = d.high = attribute_number(*learned->constant);
            if (!d.low) continue;  // not a number Declare4Py can compare
          } else {
            d.condition = other_than(p.name, *learned->constant);
            d.values = {*learned->constant};
          }
          out.push_back(std::move(d));
          continue;
        }
        if (p.kind == ParameterKind::number) {
          if (!learned->low || !learned->high) continue;
          std::string low = number_text(*learned->low);
          std::string high = number_text(*learned->high);
          d.condition = "A." + p.name + " < " + low + " or A." + p.name + " > " + high;
          d.words = subject + ": from " + low + " to " + high +
                    (p.unit.empty() ? "" : " " + p.unit) + evidence;
          d.low = learned->low;
          d.high = learned->high;
          out.push_back(std::move(d));
          continue;
        }
        std::vector<std::string> values = domain_of_category(*learned);
        if (values.empty()) continue;
        d.condition = values.size() == 1
                          ? other_than(p.name, values.front())
                          : "A." + p.name + " not in (" + joined(values) + ")";
        d.words = subject + ": one of " + joined(values) + " (" +
                  std::to_string(learned->seen.size()) + " of " +
                  std::to_string(values.size()) + " seen, " + steps + ")";
        d.values = std::move(values);
        out.push_back(std::move(d));
      }
    }
    return out;
  }

  // The first demonstration (0-based) of the header's, when it has them,
  // with a step `d` activates: one whose argument is outside it.
  [[nodiscard]] std::optional<std::size_t> first_breaking(const DataCondition& d) const {
    for (std::size_t k = 0; k < header_->demonstrations.size(); ++k)
      for (const Step& step : header_->demonstrations[k].steps) {
        if (step.behavior != d.behavior) continue;
        for (const Argument& a : step.arguments)
          if (a.name == d.parameter && d.outside(a)) return k;
      }
    return std::nullopt;
  }

  // What Declare cannot say of them: a value another argument or the world
  // chooses, which object is taken, "every", a behavior the world chooses.
  [[nodiscard]] std::vector<std::string> inexpressible() const {
    std::vector<std::string> notes;
    if (parameters_ == nullptr || behaviors_.empty()) return notes;
    for (const LearnedParameter& p : parameters_->parameters) {
      if (!listed(p.behavior)) continue;
      if (p.rule)
        notes.push_back("a rule: " + p.behavior + "'s " + p.name +
                        " chosen by the step's other arguments or the world (" +
                        std::to_string(p.rule->correct) + " of " +
                        std::to_string(p.rule->decisions) + " choices)");
      if (p.choice)
        notes.push_back("a choice of object: " + p.behavior + "'s " + p.name +
                        " taken by the objects' state (" +
                        std::to_string(p.choice->correct) + " of " +
                        std::to_string(p.choice->decisions) + " choices)");
    }
    for (const Quantifier& q : parameters_->quantifiers) {
      if (!listed(q.behavior)) continue;
      std::vector<std::string> counts;
      for (std::size_t k : q.counts) counts.push_back(std::to_string(k));
      notes.push_back("every: " + q.behavior + " once per " + q.parameter +
                      " of its category present, however many (" + joined(counts) +
                      " in the demonstrations: the counts above are theirs)");
    }
    for (const BehaviorChoice& choice : parameters_->choices)
      notes.push_back("a choice of behavior by the world: " + joined(choice.options) +
                      " (" + std::to_string(choice.rule.correct) + " of " +
                      std::to_string(choice.rule.decisions) + " choices)");
    return notes;
  }

 private:
  struct Bound {
    const BehaviorSpec* spec;
    std::string activity;
  };

  [[nodiscard]] bool listed(const std::string& behavior) const {
    return std::any_of(behaviors_.begin(), behaviors_.end(),
                       [&](const Bound& b) { return b.spec->id == behavior; });
  }

  // The objects a parameter may name: the task's objects in its declared
  // category; without objects, the values learned (or none).
  [[nodiscard]] std::vector<std::string> domain(const ParameterSpec& p,
                                                const LearnedParameter* learned) const {
    std::vector<std::string> out;
    for (const WorldObject& o : header_->objects)
      if (matches(o.attributes, p.category)) out.push_back(o.name);
    if (header_->objects.empty() && learned != nullptr) out = learned->seen;
    return out;
  }

  // The objects of the category learned: the task's objects in it; without
  // objects, the values seen.
  [[nodiscard]] std::vector<std::string> domain_of_category(
      const LearnedParameter& learned) const {
    if (header_->objects.empty()) return learned.seen;
    std::vector<std::string> out;
    for (const WorldObject& o : header_->objects)
      if (in_category(o.attributes, learned.category)) out.push_back(o.name);
    return out;
  }

  // "integer between 8 and 12", "float between 0.5 and 2.25"; "" for a
  // range Declare4Py's domain line cannot hold (a fraction like 1/3).
  [[nodiscard]] static std::string range_domain(const Amount& low, const Amount& high) {
    if (low.is_integer() && high.is_integer())
      return "integer between " + low.to_string() + " and " + high.to_string();
    std::string a = low.to_string();
    std::string b = high.to_string();
    if (a.find('/') != std::string::npos || b.find('/') != std::string::npos) return "";
    return "float between " + a + " and " + b;
  }

  const ParameterModel* parameters_ = nullptr;
  const Task* header_ = nullptr;
  std::vector<Bound> behaviors_;
};

}  // namespace declare_parameters
using declare_parameters::DataCondition;
using declare_parameters::DeclParameters;

class DeclWriter {
 public:
  DeclWriter(const Model& model, const Constraints& c, const ParameterModel* parameters,
             const Task* header)
      : model_(model),
        c_(c),
        log_(model),
        n_(model.demonstration_count()),
        parameters_(model, log_, parameters, header) {}

  std::string write() {
    header();
    activities();
    out_ += parameters_.bindings();
    sequences();
    counts();
    init();
    precedence();
    data_conditions();
    not_written();
    inexpressible();
    return out_;
  }

 private:
  void line(const std::string& text) { out_ += text + "\n"; }
  void comment(const std::string& text) { line("# " + text); }

  [[nodiscard]] std::string text(const DeclConstraint& k) const {
    const std::string& a = log_.name(k.a);
    switch (k.kind) {
      case Template::existence:
        return "Existence" + std::to_string(k.n) + "[" + a + "] | |";
      case Template::absence:
        return "Absence" + std::to_string(k.n) + "[" + a + "] | |";
      case Template::exactly:
        return "Exactly" + std::to_string(k.n) + "[" + a + "] | |";
      case Template::init:
        return "Init[" + a + "] | |";
      case Template::precedence:
        return "Precedence[" + a + ", " + log_.name(k.b) + "] | | |";
      case Template::response:
        return "Response[" + a + ", " + log_.name(k.b) + "] | | |";
      case Template::chain_response:
        return "Chain Response[" + a + ", " + log_.name(k.b) + "] | | |";
      case Template::chain_precedence:
        return "Chain Precedence[" + a + ", " + log_.name(k.b) + "] | | |";
    }
    return "";
  }

  [[nodiscard]] bool writable(std::uint32_t activity) const {
    return declare_name(log_.name(activity));
  }

  // Writes `k` when every demonstration's trace satisfies it, else
  // `fallback` (when given and satisfied, after a note why), else records
  // it for not_written().
  // `group`, when given, is the comment the constraint is written under
  // (written only with it).
  // A told constraint is written even when a demonstration breaks it: a
  // model never hides what the teacher said (learn warns about the
  // demonstration); its comment names the demonstration.
  void emit(const DeclConstraint& k, const DeclConstraint* fallback = nullptr,
            const std::string& group = "", bool told = false) {
    auto broken = log_.first_breaking(k);
    if (!broken || told) {
      if (!group.empty())
        comment(group + (broken ? "; demonstration " + std::to_string(*broken + 1) +
                                      " breaks it, and it is written as told"
                                : std::string()));
      line(text(k));
      return;
    }
    if (fallback != nullptr && !log_.first_breaking(*fallback)) {
      comment(text(k) + " is broken event by event (demonstration " +
              std::to_string(*broken + 1) + "); what holds:");
      line(text(*fallback));
      return;
    }
    skipped_.emplace_back(text(k), *broken);
  }

  void header() {
    std::string title = model_.header().name.empty() ? "task" : model_.header().name;
    comment("precon: the learned constraints of " + title +
            " in Declare (docs/formats.md, \"Declare\")");
    comment("learned from " + std::to_string(n_) + " " + plural(n_, "demonstration") +
            "; each constraint's support is the comment above it");
    comment(
        "counted as Declare counts, one event a step as in the exported logs: "
        "every demonstration satisfies every constraint written, but a told one "
        "it breaks (said above it)");
  }

  void activities() {
    std::vector<bool> listed(log_.activities(), false);
    for (const Unit& unit : model_.units()) {
      for (const std::string& member : unit.members) {
        std::uint32_t a = log_.activity(member);
        if (listed[a]) continue;
        listed[a] = true;
        if (writable(a)) {
          line("activity " + log_.name(a));
        } else {
          comment("not an activity Declare4Py reads (letters, digits, _ and spaces): " +
                  log_.name(a) + " (" + member + "); its constraints are left out");
        }
      }
    }
    for (const Removal& r : model_.removed()) {
      comment("removed as irrelevant, not an activity here: " + r.behavior + " (in " +
              of_demonstrations(r.demonstrations, r.of) + ")");
    }
  }

  // A generalized behavior: each member's events directly followed by the
  // next member's (Chain Response) and each next member's directly after
  // one (Chain Precedence), together what Chain Succession says (which
  // Declare4Py cannot check). A member done in several steps in a row
  // breaks the chain event by event; then Response and Precedence.
  void sequences() {
    for (const Unit& unit : model_.units()) {
      if (unit.members.size() < 2) continue;
      bool any = false;
      for (std::size_t m = 0; m + 1 < unit.members.size(); ++m) {
        std::uint32_t a = log_.activity(unit.members[m]);
        std::uint32_t b = log_.activity(unit.members[m + 1]);
        if (!writable(a) || !writable(b) || a == b) continue;
        if (!any)
          comment(unit.id + ": its members always together, in this order (in " +
                  of_demonstrations(unit.demonstrations, n_) + ")");
        any = true;
        DeclConstraint response{Template::response, 0, a, b};
        DeclConstraint after{Template::precedence, 0, a, b};
        emit({Template::chain_response, 0, a, b}, &response);
        emit({Template::chain_precedence, 0, a, b}, &after);
      }
    }
  }

  // How many events of each activity a trace has: the fewest and most of
  // the demonstrations (a unit done once in "St(1) St(2)" is two events).
  void counts() {
    auto [low, high] = log_.counts();
    std::vector<bool> done(log_.activities(), false);
    for (const Unit& unit : model_.units()) {
      for (const std::string& member : unit.members) {
        std::uint32_t a = log_.activity(member);
        if (done[a] || !writable(a) || high[a] == 0) continue;
        done[a] = true;
        std::string times =
            low[a] == high[a]
                ? std::to_string(low[a]) + " " + plural(low[a], "event")
                : std::to_string(low[a]) + " to " + std::to_string(high[a]) + " events";
        comment(log_.name(a) + ": " + times + " (in " + of_demonstrations(n_, n_) + ")");
        if (low[a] == high[a]) {
          emit({Template::exactly, low[a], a, 0});
          continue;
        }
        if (low[a] > 0) emit({Template::existence, low[a], a, 0});
        emit({Template::absence, high[a] + 1, a, 0});
      }
    }
  }

  void init() {
    for (const FixedPosition& f : c_.fixed_positions()) {
      if (f.position != 1) continue;
      const Instance& instance = c_.instance(f.instance);
      std::uint32_t a = log_.activity(model_.unit(instance.unit).members.front());
      if (!writable(a)) continue;
      emit({Template::init, 0, a, 0}, nullptr,
           instance.id + " always first (in " + of_demonstrations(n_, n_) + ")");
    }
  }

  // Declare's Precedence[A, B] is "no B before the first A": exactly "the
  // first A before the first B", and implied by "the k-th A before the first
  // B". Orders onto a later occurrence have no Declare equivalent.
  void precedence() {
    std::vector<std::uint32_t> activities;
    std::map<std::uint32_t, std::size_t> index;
    auto id_of = [&](std::uint32_t activity) {
      auto [it, added] = index.emplace(activity, activities.size());
      if (added) activities.push_back(activity);
      return it->second;
    };
    std::vector<std::pair<std::pair<std::size_t, std::size_t>, const Precedence*>> edges;
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> seen;
    for (const Precedence& p : c_.precedence()) {
      const Instance& before = c_.instance(p.before);
      const Instance& after = c_.instance(p.after);
      if (after.occurrence != 1 || before.unit == after.unit) continue;
      std::uint32_t a = log_.activity(model_.unit(before.unit).members.back());
      std::uint32_t b = log_.activity(model_.unit(after.unit).members.front());
      if (a == b || !writable(a) || !writable(b)) continue;
      std::size_t x = id_of(a);
      std::size_t y = id_of(b);
      if (seen.emplace(std::make_pair(x, y), edges.size()).second)
        edges.push_back({{x, y}, &p});
    }
    // The relation is transitive already (U#1 precedes U#k): drop what two
    // others imply.
    std::size_t n = activities.size();
    std::size_t words = (n + 63) / 64;
    std::vector<std::vector<std::uint64_t>> succ(n, std::vector<std::uint64_t>(words));
    std::vector<std::vector<std::uint64_t>> pred(n, std::vector<std::uint64_t>(words));
    for (const auto& [e, p] : edges) {
      succ[e.first][e.second / 64] |= std::uint64_t{1} << (e.second % 64);
      pred[e.second][e.first / 64] |= std::uint64_t{1} << (e.first % 64);
    }
    for (const auto& [e, p] : edges) {
      bool implied = false;
      for (std::size_t w = 0; w < words && !implied; ++w)
        implied = (succ[e.first][w] & pred[e.second][w]) != 0;
      if (implied) continue;
      emit({Template::precedence, 0, activities[e.first], activities[e.second]}, nullptr,
           c_.describe(*p) + (p->told ? " (told by the teacher; in " : " (in ") +
               std::to_string(p->holds) + " of " + std::to_string(p->together) +
               " demonstrations with both)",
           p->told);
    }
  }

  // What precon learned but the log breaks event by event (a step of a
  // removed behavior between two members, say): not written, so that every
  // constraint written holds on the demonstrations.
  void not_written() {
    if (skipped_.empty()) return;
    comment("Not written, broken by a demonstration counted event by event:");
    for (const auto& [constraint, d] : skipped_)
      comment("  " + constraint + " (demonstration " + std::to_string(d + 1) + ")");
  }

  // What was learned of each parameter, as the events outside it: none.
  void data_conditions() {
    std::vector<DataCondition> conditions = parameters_.conditions();
    if (conditions.empty()) return;
    bool any = false;
    for (const DataCondition& d : conditions) {
      std::string text = "Absence1[" + d.activity + "] | " + d.condition + " |";
      // Learned from the demonstrations, it holds on them; checked all the
      // same, like every constraint written.
      if (auto broken = parameters_.first_breaking(d)) {
        skipped_.emplace_back(text, *broken);
        continue;
      }
      if (!any)
        comment("Parameters, as conditions on the events' attributes (docs/interop.md):");
      any = true;
      comment(d.words);
      line(text);
    }
  }

  void inexpressible() {
    std::vector<std::string> notes;
    for (const Precedence& p : c_.reduction()) {
      const Instance& before = c_.instance(p.before);
      const Instance& after = c_.instance(p.after);
      if (after.occurrence > 1 && before.unit != after.unit)
        notes.push_back("an order onto a later occurrence: " + c_.describe(p));
    }
    for (const FixedPosition& f : c_.fixed_positions()) {
      if (f.position != 1)
        notes.push_back("a fixed position: " + c_.instance(f.instance).id + " always " +
                        ordinal(f.position));
    }
    for (const Choice& choice : c_.choices())
      notes.push_back("a choice: " + c_.describe(choice));
    std::string amounts;
    for (const Instance& instance : c_.instances()) {
      if (!instance.planned) continue;
      std::string totals;
      for (const Amount& a : instance.totals)
        totals += (totals.empty() ? "" : "+") + a.to_string();
      amounts += (amounts.empty() ? "" : ", ") + instance.id + " " + totals;
    }
    if (!amounts.empty()) notes.push_back("the amounts (totals per member): " + amounts);
    for (std::string& note : parameters_.inexpressible())
      notes.push_back(std::move(note));
    if (notes.empty()) return;
    comment("No Declare equivalent (docs/formats.md, \"Declare\"):");
    for (const std::string& note : notes) comment("  " + note);
  }

  const Model& model_;
  const Constraints& c_;
  DeclLog log_;
  std::size_t n_;
  DeclParameters parameters_;
  std::vector<std::pair<std::string, std::size_t>> skipped_;  // text, demonstration
  std::string out_;
};

}  // namespace

std::string declare_model(const Model& model, const Constraints& c) {
  return DeclWriter(model, c, nullptr, nullptr).write();
}

std::string declare_model(const Model& model, const Constraints& c,
                          const ParameterModel& parameters, const Task& header) {
  return DeclWriter(model, c, &parameters, &header).write();
}

}  // namespace precon
