#include "precon/exec/check.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "exec/pair_marks.hpp"
#include "learn/normalize.hpp"
#include "learn/prefix_index.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/catalogue.hpp"
#include "util/strings.hpp"

namespace precon {

std::string_view to_string(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::precedence:
      return "precedence";
    case ConstraintKind::strict_sequence:
      return "strict_sequence";
    case ConstraintKind::fixed_position:
      return "fixed_position";
  }
  throw InternalError("unknown constraint kind");
}

std::optional<ConstraintKind> parse_constraint_kind(std::string_view text) {
  return parse_name(text, {ConstraintKind::precedence, ConstraintKind::strict_sequence,
                           ConstraintKind::fixed_position});
}

namespace {

// A step after removal and aggregation, as a normalizer would see it.
struct Aggregated {
  const std::string* behavior = nullptr;  // into the checked steps
  Amount total;
  std::size_t step = 0;  // 1-based, the first primitive step
  MemberRef ref;
  std::size_t last = 0;  // 1-based, the last primitive step added into it
};

// One occurrence of a unit in the checked sequence. Its members' totals and
// first steps are [first, first + length) of the checker's flat arrays (one
// array for all occurrences instead of two vectors each).
struct Occurrence {
  UnitId unit = 0;
  std::size_t first = 0;
  std::size_t length = 0;  // aggregated steps it took: members done
  std::size_t step = 0;
  std::size_t position = 0;  // aggregated, 1-based
  bool stray = false;        // a later member without its start
};

const std::string kNoUnit;

// a < b, without the 128-bit products when they share a denominator (the
// totals of a log mostly do).
bool less(const Amount& a, const Amount& b) {
  if (a.den() == b.den()) return a.num() < b.num();
  return a < b;
}

// Instance sets as bit masks, 64 to a word.
using Word = std::uint64_t;
constexpr std::size_t kWordBits = 64;

std::size_t words_for(std::size_t bits) { return (bits + kWordBits - 1) / kWordBits; }

bool test_bit(const Word* mask, std::size_t i) {
  return ((mask[i / kWordBits] >> (i % kWordBits)) & 1U) != 0;
}

void set_bit(Word* mask, std::size_t i) {
  mask[i / kWordBits] |= Word{1} << (i % kWordBits);
}

}  // namespace

// Against the constraint model. The tables are per model and constraints;
// the rest is the state of one check, reset by run(). A Checker's owns its
// model and constraints; the one-off check_generalize's lives only during
// the call that has them.
class Checker::Generalize {
 public:
  Generalize(std::shared_ptr<const Model> model, std::shared_ptr<const Constraints> c)
      : Generalize(*model, *c) {
    owner_ = std::move(model);
    c_owner_ = std::move(c);
  }
  Generalize(const Model& model, const Constraints& c)
      : model_(model),
        c_(c),
        instances_(c.instances().size()),
        words_(words_for(instances_)),
        habits_before_(instances_),
        habits_after_(instances_),
        habit_follow_(instances_ * words_, 0),
        habit_precede_(instances_ * words_, 0),
        must_follow_(instances_ * words_, 0),
        must_precede_(instances_ * words_, 0),
        required_(words_, 0),
        fixed_of_(instances_),
        fixed_strength_(c.fixed_strength()),
        sequence_strength_(model.units().size()),
        chains_(model.units().size()),
        habit_notes_(c.habitual().size()),
        done_(words_, 0),
        started_(instances_, 0),
        reported_orders_(instances_),
        reported_habits_(instances_),
        reported_sequences_(model.units().size()),
        reported_fixed_(c.fixed_positions().size()) {
    for (std::size_t i = 0; i < c.habitual().size(); ++i) {
      const Precedence& h = c.habitual()[i];
      habits_before_[h.after].emplace_back(h.before, i);
      habits_after_[h.before].emplace_back(h.after, i);
    }
    for (auto* table : {&habits_before_, &habits_after_}) {
      for (auto& of : *table) std::sort(of.begin(), of.end());
    }
    for (UnitId u = 0; u < model_.units().size(); ++u) {
      const Unit& unit = model_.unit(u);
      units_.push_back(&unit);
      member_at_.push_back(member_done_.size());
      member_done_.resize(member_done_.size() + unit.members.size(), 0);
      measures_.emplace_back();
      for (const auto& member : unit.members) {
        const BehaviorSpec* spec = model_.catalogue().find(member);
        measures_.back().push_back(spec != nullptr ? &spec->unit : &kNoUnit);
      }
      instances_of_.emplace_back();
      for (std::size_t k = 1; k <= c.max_count(u); ++k) {
        auto id = c.instance_of(u, k);
        if (!id) break;
        instances_of_.back().push_back(*id);
      }
    }
    // Per instance y: the required x that must come before it (too late once
    // y is done without them), and the x it must come before (broken when x
    // is already done).
    for (InstanceId x = 0; x < instances_; ++x) {
      const Instance& instance = c.instance(x);
      if (instance.required) set_bit(required_.data(), x);
      usual_.emplace_back();
      for (std::size_t m = 0; m < instance.totals.size(); ++m) {
        const std::string& measure =
            m < measures_[instance.unit].size() ? *measures_[instance.unit][m] : kNoUnit;
        usual_.back().push_back(", usually " +
                                format_quantity(instance.totals[m], measure));
      }
    }
    // The same for the habits, to tell at once that a step breaks none.
    for (const auto& h : c.habitual()) {
      if (c.instance(h.before).required)
        set_bit(&habit_follow_[h.after * words_], h.before);
      set_bit(&habit_precede_[h.before * words_], h.after);
    }
    for (InstanceId y = 0; y < instances_; ++y) {
      for (InstanceId x = 0; x < instances_; ++x) {
        if (x == y) continue;
        if (c.instance(x).required && c.precedes(x, y))
          set_bit(&must_follow_[y * words_], x);
        if (c.precedes(y, x)) set_bit(&must_precede_[y * words_], x);
      }
    }
    const auto& fixed = c.fixed_positions();
    for (std::size_t f = 0; f < fixed.size(); ++f) {
      if (!fixed_of_[fixed[f].instance]) fixed_of_[fixed[f].instance] = f;
      if (fixed[f].position >= fixed_at_.size()) fixed_at_.resize(fixed[f].position + 1);
      fixed_at_[fixed[f].position].push_back(f);
    }
    // A rule is its instance and position: reported once however many
    // entries say it.
    std::unordered_map<std::uint64_t, std::size_t> first_of_rule;
    for (std::size_t f = 0; f < fixed.size(); ++f) {
      const std::uint64_t rule =
          std::uint64_t{fixed[f].instance} * (fixed_at_.size() + 1) + fixed[f].position;
      fixed_rule_.push_back(first_of_rule.emplace(rule, f).first->second);
    }
  }

  // The members that are a quantified behavior, and the units that have
  // one: their amounts and counts are the world's (Checker::quantify).
  void quantify(const ParameterModel& parameters) {
    for (UnitId u = 0; u < units_.size(); ++u) {
      const std::vector<std::string>& members = units_[u]->members;
      for (std::size_t m = 0; m < members.size(); ++m) {
        if (parameters.quantifier(members[m]) == nullptr) continue;
        if (quantified_member_.empty()) {
          quantified_member_.assign(member_done_.size(), 0);
          quantified_unit_.assign(units_.size(), 0);
        }
        quantified_member_[member_at_[u] + m] = 1;
        quantified_unit_[u] = 1;
      }
    }
    if (quantified_unit_.empty()) return;
    counted_by_world_.assign(words_, 0);
    for (UnitId u = 0; u < units_.size(); ++u) {
      if (!quantified(u)) continue;
      for (std::size_t k = 1; k < instances_of_[u].size(); ++k)
        count_by_world(instances_of_[u][k]);
    }
  }

  CheckReport run(std::span<const LocatedStep> steps) {
    report_ = CheckReport{};
    report_.findings = GeneralizeFindings{};
    report_.notes = std::move(notes_room_);
    report_.generalize().broken = std::move(broken_room_);
    report_.steps = steps.size();
    reported_orders_.clear();
    reported_habits_.clear();
    reported_sequences_.clear();
    reported_fixed_.clear();
    steps_ = steps;
    aggregate(steps);
    group();
    count_members();
    const bool ends_in_unit = ends_inside_unit();
    if (ends_in_unit) {
      // Not complete, and the report says why: a generalized behavior is
      // still going on.
      const Occurrence& o = occurrences_.back();
      report_.notes.push_back("the sequence ends inside " + chain(o.unit) + ": " +
                              model_.unit(o.unit).members[o.length] + " still to do");
    }
    std::fill(done_.begin(), done_.end(), 0);
    seen_.assign(model_.units().size(), 0);
    for (std::size_t o = 0; o < occurrences_.size(); ++o) {
      const Occurrence& occurrence = occurrences_[o];
      if (occurrence.stray) {
        cover(occurrence, std::nullopt, *aggregated_[occurrence.position - 1].behavior);
      } else {
        place(occurrence, ++seen_[occurrence.unit], o + 1 == occurrences_.size());
      }
    }
    for (std::size_t w = 0; w < words_; ++w) {
      for (Word bits = required_[w] & ~done_[w]; bits != 0; bits &= bits - 1) {
        auto i = w * kWordBits + static_cast<std::size_t>(std::countr_zero(bits));
        report_.generalize().missing.push_back(c_.instance(i).id);
      }
    }
    note_missing_members(ends_in_unit);
    note_choices();
    note_counts();
    bool pending =
        ends_in_unit || std::any_of(report_.generalize().amounts.begin(),
                                    report_.generalize().amounts.end(),
                                    [](const AmountDifference& a) { return a.pending; });
    report_.consistent =
        report_.generalize().broken.empty() && report_.generalize().extra.empty() &&
        std::none_of(report_.generalize().amounts.begin(),
                     report_.generalize().amounts.end(),
                     [](const AmountDifference& a) { return !a.pending; });
    report_.complete = report_.generalize().missing.empty() && !pending;
    for (const auto& b : report_.generalize().broken) note_error(b.step);
    for (const auto& e : report_.generalize().extra) note_error(e.second);
    for (const auto& a : report_.generalize().amounts) {
      if (!a.pending) note_error(a.step);
    }
    // By step, then kind, then the constraint's text: a total order of the
    // findings themselves, so that the report is the same whatever the
    // standard library's sort does with ties (std::sort is not stable).
    std::sort(report_.generalize().broken.begin(), report_.generalize().broken.end(),
              [](const BrokenConstraint& a, const BrokenConstraint& b) {
                return std::tie(a.step, a.kind, a.constraint) <
                       std::tie(b.step, b.kind, b.constraint);
              });
    return std::move(report_);
  }

 private:
  bool done(InstanceId i) const { return test_bit(done_.data(), i); }

  // The second and later occurrences of a unit with a quantified behavior
  // are as many as the world has objects, however many the demonstrations
  // did: none of them is required, or must come before another while it is
  // not done, or has a fixed position (a world of one toy has no second
  // Pick+Put to put 4th). Done, each keeps its orders with the others.
  // Taken out of the tables, so that the checks of a task without a
  // quantifier are the same work as before.
  void count_by_world(InstanceId i) {
    set_bit(counted_by_world_.data(), i);
    required_[i / kWordBits] &= ~(Word{1} << (i % kWordBits));
    for (InstanceId y = 0; y < instances_; ++y) {
      must_follow_[y * words_ + i / kWordBits] &= ~(Word{1} << (i % kWordBits));
      habit_follow_[y * words_ + i / kWordBits] &= ~(Word{1} << (i % kWordBits));
    }
    fixed_of_[i].reset();
    for (auto& at : fixed_at_) {
      at.erase(std::remove_if(at.begin(), at.end(),
                              [&](std::size_t f) {
                                return c_.fixed_positions()[f].instance == i;
                              }),
               at.end());
    }
  }
  bool counted_by_world(InstanceId i) const {
    return !counted_by_world_.empty() && test_bit(counted_by_world_.data(), i);
  }

  bool quantified(UnitId u) const {
    return !quantified_unit_.empty() && quantified_unit_[u] != 0;
  }
  bool quantified(UnitId u, std::size_t member) const {
    return !quantified_member_.empty() && quantified_member_[member_at_[u] + member] != 0;
  }

  // f(x) for each instance x that doing `id` now breaks an order with, by
  // the masks `follow` (x not done yet: too late for it now) and `precede`
  // (x done already), in the order of x. The two are disjoint: one needs x
  // done, the other not.
  template <class F>
  void for_each_broken(const std::vector<Word>& follow, const std::vector<Word>& precede,
                       InstanceId id, F f) const {
    const Word* after = &follow[id * words_];
    const Word* before = &precede[id * words_];
    for (std::size_t w = 0; w < words_; ++w) {
      for (Word bits = (after[w] & ~done_[w]) | (before[w] & done_[w]); bits != 0;
           bits &= bits - 1)
        f(w * kWordBits + static_cast<std::size_t>(std::countr_zero(bits)));
    }
  }

  // Two located steps have the same behavior when they have the same place:
  // a place holds one behavior (the unit's member there).
  static bool same_place(const MemberRef& a, const MemberRef& b) {
    return a.unit == b.unit && a.member == b.member;
  }

  void aggregate(std::span<const LocatedStep> steps) {
    aggregated_.clear();
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const Step& step = *steps[s].step;
      const std::optional<MemberRef>& where = steps[s].where;
      if (!where) {
        if (const Removal* r = model_.removal(step.behavior)) {
          step_note(s + 1, {step.behavior, " was removed as irrelevant (in ",
                            std::to_string(r->demonstrations), " of ",
                            std::to_string(r->of), " demonstrations); ignored"});
        } else {
          report_.generalize().extra.emplace_back(step.behavior, s + 1);
          step_note(s + 1, {step.behavior, " was never demonstrated"});
        }
        continue;
      }
      if (!aggregated_.empty() && same_place(aggregated_.back().ref, *where)) {
        aggregated_.back().total += step.amount;
        aggregated_.back().last = s + 1;
      } else {
        aggregated_.push_back(Aggregated{&step.behavior, step.amount, s + 1, *where, s + 1});
      }
    }
  }

  // "B → E → V": unit u's strict sequence, made once per unit and checker.
  const std::string& chain(UnitId u) {
    std::string& out = chains_[u];
    if (out.empty()) {
      for (const auto& m : model_.unit(u).members) {
        if (!out.empty()) out += " → ";
        out += m;
      }
    }
    return out;
  }

  // Unit u's strict sequence broken at `step`: once per sequence checked,
  // told apart before its text is made (a sequence that breaks it breaks it
  // at many occurrences).
  void broke_sequence(UnitId u, std::size_t step,
                      std::initializer_list<std::string_view> message) {
    if (!reported_sequences_.mark(u)) return;
    record(ConstraintKind::strict_sequence, joined({chain(u)}), step, joined(message),
           sequence_strength(u));
  }

  // Starts an occurrence with its first member `a`, the i-th aggregated step.
  Occurrence start(const Aggregated& a, std::size_t i, bool stray) {
    Occurrence o{a.ref.unit, totals_.size(), 1, a.step, i + 1, stray};
    totals_.push_back(a.total);
    member_pieces_.push_back(i);
    return o;
  }

  void group() {
    const std::vector<Aggregated>& agg = aggregated_;
    occurrences_.clear();
    totals_.clear();
    member_pieces_.clear();
    for (std::size_t i = 0; i < agg.size();) {
      const Aggregated& a = agg[i];
      const Unit& unit = *units_[a.ref.unit];
      if (a.ref.member != 0) {
        // A later member without its start: outside its strict sequence.
        broke_sequence(a.ref.unit, a.step,
                       {*a.behavior, " is only ever done right after ",
                        unit.members[a.ref.member - 1]});
        occurrences_.push_back(start(a, i, true));
        ++i;
        continue;
      }
      Occurrence o = start(a, i, false);
      std::size_t j = i + 1;
      while (o.length < unit.members.size() && j < agg.size() &&
             agg[j].ref.unit == a.ref.unit && agg[j].ref.member == o.length) {
        totals_.push_back(agg[j].total);
        member_pieces_.push_back(j);
        ++o.length;
        ++j;
      }
      if (o.length < unit.members.size() && j < agg.size()) {
        broke_sequence(a.ref.unit, agg[j].step,
                       {*agg[j].behavior, " where ", unit.members[o.length],
                        " always follows ", unit.members[o.length - 1]});
      }
      occurrences_.push_back(o);
      i = j;
    }
  }

  // How the places of fixed positions count, where the `position`-th place
  // is not step `position` of the sequence: as the demonstrations were
  // normalized, a behavior done back to back is one place and an ignored
  // step none. "" where they agree, so that a message never puts a step
  // number and a place side by side without saying why they differ.
  std::string counting(std::size_t position) const {
    const std::size_t step = aggregated_[position - 1].step;
    if (step == position) return "";
    std::vector<std::string> repeated;
    std::size_t steps_before = 0;
    for (std::size_t i = 0; i + 1 < position; ++i) {
      const Aggregated& a = aggregated_[i];
      steps_before += a.last - a.step + 1;
      if (a.last != a.step &&
          std::find(repeated.begin(), repeated.end(), *a.behavior) == repeated.end())
        repeated.push_back(*a.behavior);
    }
    std::vector<std::string> why;
    if (!repeated.empty()) {
      why.push_back(join(repeated, ", ") +
                    (repeated.size() == 1 ? ", done back to back, counts as one step"
                                          : ", each done back to back, count as one step "
                                            "each"));
    }
    if (steps_before < step - 1 || repeated.empty())
      why.emplace_back("ignored steps do not count");
    return " (" + join(why, "; ") + ")";
  }

  // "3rd", or "3rd to 5th" for a generalized behavior's places.
  static std::string places(std::size_t position, std::size_t length) {
    return length <= 1 ? ordinal(position)
                       : ordinal(position) + " to " + ordinal(position + length - 1);
  }

  // Fixed positions that occurrence `o` (of `what`) took, o.position to
  // o.position + o.length - 1, in the order of fixed_positions().
  void cover(const Occurrence& o, std::optional<InstanceId> self,
             const std::string& what) {
    const std::size_t position = o.position;
    const std::size_t length = o.length;
    const std::size_t step = o.step;
    if (position >= fixed_at_.size()) return;
    covered_.clear();
    for (std::size_t p = position; p < position + length && p < fixed_at_.size(); ++p)
      covered_.insert(covered_.end(), fixed_at_[p].begin(), fixed_at_[p].end());
    if (covered_.size() > 1) std::sort(covered_.begin(), covered_.end());
    for (std::size_t index : covered_) {
      const FixedPosition& f = c_.fixed_positions()[index];
      if (done(f.instance) || f.instance == self) continue;
      if (!reported_fixed_.mark(fixed_rule_[index])) continue;
      // In places only, as the rule counts (with why they are not the step
      // numbers, when they are not).
      const std::string& fixed = c_.instance(f.instance).id;
      record(ConstraintKind::fixed_position, fixed_rule(index), step,
             what + " is " + places(position, length) + " here" + counting(position) +
                 ", taking " + fixed + "'s place before " + fixed + " was done",
             fixed_strength_);
    }
  }

  void place(const Occurrence& o, std::size_t k, bool last) {
    const Unit& unit = *units_[o.unit];
    const std::vector<InstanceId>& of = instances_of_[o.unit];
    auto id = k <= of.size() ? std::optional<InstanceId>(of[k - 1]) : std::nullopt;
    // One more object than any demonstration had: the quantifier's to judge.
    if (!id && quantified(o.unit)) return;
    if (!id) {
      report_.generalize().extra.emplace_back(unit.id + "#" + std::to_string(k), o.step);
      step_note(o.step, {unit.id, " is done at most ", times_word(c_.max_count(o.unit)),
                         " in the demonstrations; this is the ", ordinal(k)});
      cover(o, std::nullopt, unit.id + "#" + std::to_string(k));
      return;
    }
    note_habits(*id, o.step);
    // The orders it breaks, in the order of the other instance: a required x
    // not done yet that must come before it (x is in every demonstration,
    // so it must still come: too late now), or a done x it must come before
    // (an optional instance breaks an order only by arriving late).
    for_each_broken(must_follow_, must_precede_, *id, [&](std::size_t x) {
      // Each order once (as the other kinds are, by their marks), told apart
      // before its text is made: a sequence that breaks many orders breaks
      // each many times.
      const std::uint64_t order = done(x) ? std::uint64_t{*id} * instances_ + x
                                          : std::uint64_t{x} * instances_ + *id;
      if (!reported_orders_.mark(order)) return;
      const std::string& name = c_.instance(*id).id;
      const std::string& other = c_.instance(x).id;
      // Each text made in one string (a chain of + makes a temporary a
      // piece, and this is once per broken order of every sequence).
      std::string message = joined({name, " at step ", std::to_string(o.step)});
      if (!done(x)) {
        message += " before ";
        message += other;
        record(ConstraintKind::precedence, joined({other, " before ", name}), o.step,
               std::move(message), c_.pair(x, *id).strength);
      } else {
        message += " after ";
        message += other;
        message += " (step ";
        message += std::to_string(started_[x]);
        message += ')';
        record(ConstraintKind::precedence, joined({name, " before ", other}), o.step,
               std::move(message), c_.pair(*id, x).strength);
      }
    });
    if (auto f = fixed_of_[*id]; f && c_.fixed_positions()[*f].position != o.position &&
                                 reported_fixed_.mark(fixed_rule_[*f])) {
      record(ConstraintKind::fixed_position, fixed_rule(*f), o.step,
             c_.instance(*id).id + " is " + ordinal(o.position) + " here" +
                 counting(o.position),
             fixed_strength_);
    }
    cover(o, id, c_.instance(*id).id);
    set_bit(done_.data(), *id);
    started_[*id] = o.step;
    check_amounts(o, *id, last);
  }

  // Any total the demonstrations reached is accepted (a note when it is not
  // the usual one); beyond that range it is a difference, at the member's step.
  void check_amounts(const Occurrence& o, InstanceId id, bool last) {
    const Unit& unit = *units_[o.unit];
    const Instance& instance = c_.instance(id);
    const auto& targets = instance.totals;
    const bool counted = quantified(o.unit);  // once per occurrence, not per member
    for (std::size_t m = 0; m < o.length && m < targets.size(); ++m) {
      // Its steps are one per object present: its total is a count.
      if (counted && quantified(o.unit, m)) continue;
      const Amount& actual = totals_[o.first + m];
      if (actual == targets[m]) continue;
      // Below every total seen, the last step may still be going on.
      bool pending = last && m + 1 == o.length && less(actual, instance.lowest[m]);
      bool seen = !less(actual, instance.lowest[m]) && !less(instance.highest[m], actual);
      const Aggregated& piece = aggregated_[member_pieces_[o.first + m]];
      std::size_t step = piece.step;
      if (seen && !pending) {
        // A report of a long log has many such notes ("usually 2" made
        // once per instance).
        step_note(step, {unit.members[m], ": ",
                         format_quantity(actual, *measures_[o.unit][m]), usual_[id][m]});
        continue;
      }
      if (less(instance.highest[m], actual)) step = step_over(piece, instance.highest[m]);
      const BehaviorSpec* spec = model_.catalogue().find(unit.members[m]);
      report_.generalize().amounts.push_back(AmountDifference{
          instance.id, unit.members[m], targets[m], actual, step, pending,
          spec != nullptr && !spec->name.empty() ? spec->name : unit.members[m]});
    }
  }

  // The step whose amount took the piece's running total beyond `highest`:
  // the steps before it were still within what the demonstrations did, so
  // that is where the sequence went wrong.
  std::size_t step_over(const Aggregated& piece, const Amount& highest) const {
    Amount total;
    for (std::size_t s = piece.step; s <= piece.last; ++s) {
      const LocatedStep& located = steps_[s - 1];
      if (!located.where || !same_place(*located.where, piece.ref)) continue;
      total += located.step->amount;
      if (less(highest, total)) return s;
    }
    return piece.last;
  }

  // A habitual order the step does not keep: a note, not a mistake, at the
  // first step that breaks it. The habits it breaks are those of the
  // instances its masks pick (a required x of "x before it" not done yet,
  // a done x of "it before x"), noted in the order of c_.habitual().
  void note_habits(InstanceId id, std::size_t step) {
    broken_habits_.clear();
    for_each_broken(habit_follow_, habit_precede_, id, [&](std::size_t x) {
      broken_habits_.push_back(
          first_habit(done(x) ? habits_after_[id] : habits_before_[id], x));
    });
    if (broken_habits_.size() > 1)
      std::sort(broken_habits_.begin(), broken_habits_.end());
    for (std::size_t habit : broken_habits_) {
      const Precedence& h = c_.habitual()[habit];
      // Once per habit, like a broken constraint: its two ends may each
      // break it (the later one done first, then the earlier one after it).
      if (!reported_habits_.mark(std::uint64_t{h.before} * instances_ + h.after))
        continue;
      // Why a habit kept every time is still weak, in the teacher's terms.
      step_note(step, {habit_note(habit)});
    }
  }

  // The first habit (by index) with `other` in `of`, sorted (other, index):
  // one the masks say there is.
  static std::size_t first_habit(
      const std::vector<std::pair<std::size_t, std::size_t>>& of, std::size_t other) {
    return std::lower_bound(of.begin(), of.end(),
                            std::pair<std::size_t, std::size_t>{other, 0})
        ->second;
  }

  // "step N: " and the pieces as a note, in a string of its size (a report
  // of a long log has hundreds of thousands of them).
  void step_note(std::size_t step, std::initializer_list<std::string_view> pieces) {
    char digits[20];  // any 64-bit count
    const auto length = static_cast<std::size_t>(
        std::to_chars(digits, digits + sizeof digits, step).ptr - digits);
    std::size_t size = 7 + length;
    for (std::string_view piece : pieces) size += piece.size();
    std::string note = fresh(size);
    note.append("step ", 5).append(digits, length).append(": ", 2);
    for (std::string_view piece : pieces) note += piece;
    report_.notes.push_back(std::move(note));
  }

  // A string for a text of the report about `size` bytes long, its room
  // made: a recycled report's (cleared), else a new one. A check of many
  // sequences writes some fifty texts for each, and a malloc and a free
  // each was a fifth of its cost.
  std::string fresh(std::size_t size) {
    std::vector<std::string>& pool = size <= kSmallText ? spare_small_ : spare_large_;
    std::string out;
    if (!pool.empty()) {
      out = std::move(pool.back());
      pool.pop_back();
      out.clear();
    }
    // Rounded up to 64 bytes (less the terminator): a string given back
    // serves the next text of about its size without growing.
    out.reserve(size | 63);
    return out;
  }

 public:
  // Keeps the strings of a report done with for fresh() (at most
  // kMaxSpare of each size).
  void recycle(CheckReport&& report) {
    auto keep = [&](std::string& text) {
      std::vector<std::string>& pool =
          text.capacity() <= kSmallText ? spare_small_ : spare_large_;
      if (text.capacity() > 15 && pool.size() < kMaxSpare)
        pool.push_back(std::move(text));
    };
    for (std::string& note : report.notes) keep(note);
    // The lists too, emptied: the next report grows into their room.
    report.notes.clear();
    notes_room_ = std::move(report.notes);
    if (auto* found = std::get_if<GeneralizeFindings>(&report.findings)) {
      for (BrokenConstraint& b : found->broken) {
        keep(b.constraint);
        keep(b.message);
      }
      found->broken.clear();
      broken_room_ = std::move(found->broken);
    }
  }

 private:
  // "B always 5th": fixed position f's rule.
  std::string fixed_rule(std::size_t f) const {
    const FixedPosition& fixed = c_.fixed_positions()[f];
    return c_.instance(fixed.instance).id + " always " + ordinal(fixed.position);
  }

  // "breaks HABIT, a habit, not a mistake: WHY", which depends on the habit
  // only: Constraints::why_habit may weigh up to a thousand more
  // demonstrations to say how many would make it required, and a sequence
  // that breaks many habits breaks each in many sequences. Worked out once
  // per habit and checker, not once per sequence breaking it.
  const std::string& habit_note(std::size_t habit) {
    std::string& note = habit_notes_[habit];
    if (note.empty()) {
      const Precedence& h = c_.habitual()[habit];
      note = "breaks " + c_.describe(h) + ", a habit, not a mistake: " + c_.why_habit(h);
    }
    return note;
  }

  // The strength of unit u's strict sequence, once per unit and checker.
  double sequence_strength(UnitId u) {
    if (!sequence_strength_[u]) sequence_strength_[u] = c_.sequence_strength(u);
    return *sequence_strength_[u];
  }

  static std::string two_decimals(double value) {
    char text[16];
    std::snprintf(text, sizeof text, "%.2f", value);
    return text;
  }

  std::string confidence_text() const {
    return two_decimals(c_.confidence().to_double());
  }

  // How many times the sequence does each member (aggregated steps of it,
  // in an occurrence of its unit or on their own).
  void count_members() {
    std::fill(member_done_.begin(), member_done_.end(), 0);
    for (const Aggregated& a : aggregated_)
      ++member_done_[member_at_[a.ref.unit] + a.ref.member];
  }

  // Whether the sequence ends inside a generalized behavior: its last
  // occurrence stops before the end and the members after are not done
  // already (a helper may have done them on their own before its start).
  bool ends_inside_unit() const {
    if (occurrences_.empty() || occurrences_.back().stray) return false;
    const Occurrence& last = occurrences_.back();
    const std::size_t members = units_[last.unit]->members.size();
    if (last.length >= members) return false;
    const std::size_t k = static_cast<std::size_t>(std::count_if(
        occurrences_.begin(), occurrences_.end(),
        [&](const Occurrence& o) { return o.unit == last.unit && !o.stray; }));
    for (std::size_t m = last.length; m < members; ++m) {
      if (member_done_[member_at_[last.unit] + m] < k) return true;
    }
    return false;
  }

  // A required instance of a generalized behavior is done when its first
  // member starts it; a member the sequence never does (not in that
  // occurrence, nor later on its own) is a required step left out. That is
  // missing whatever the strength of the strict sequence: a weak sequence
  // lets others come between the members, not a member be skipped. The
  // members still to come of the occurrence the sequence ends inside are
  // pending (its note says so), not missing.
  void note_missing_members(bool ends_in_unit) {
    for (UnitId u = 0; u < units_.size(); ++u) {
      const std::vector<std::string>& members = units_[u]->members;
      if (members.size() < 2) continue;
      const std::vector<InstanceId>& of = instances_of_[u];
      for (std::size_t k = 1; k <= seen_[u] && k <= of.size(); ++k) {
        if (!c_.instance(of[k - 1]).required) continue;
        const bool ongoing =
            ends_in_unit && occurrences_.back().unit == u && k == seen_[u];
        if (ongoing) continue;
        for (std::size_t m = 0; m < members.size(); ++m) {
          if (member_done_[member_at_[u] + m] >= k) continue;
          const std::string& id = c_.instance(of[k - 1]).id;
          const auto hash = id.find('#');
          report_.generalize().missing.push_back(
              members[m] + (hash == std::string::npos ? "" : id.substr(hash)));
        }
      }
    }
  }

  // A required choice with no option done is missing; two options done is
  // what no demonstration did (a note).
  void note_choices() {
    for (const Choice& choice : c_.choices()) {
      std::size_t n = 0;
      for (InstanceId o : choice.options) n += done(o) ? 1 : 0;
      if (n == 0 && choice.required)
        report_.generalize().missing.push_back(c_.describe(choice));
      if (n > 1) {
        report_.notes.push_back("both of " + c_.describe(choice) +
                                " done; each demonstration does one of them");
      }
    }
  }

  // A count the demonstrations had but not the usual one: a note.
  void note_counts() {
    for (UnitId u = 0; u < seen_.size(); ++u) {
      if (seen_[u] == 0 || seen_[u] == c_.count(u) || seen_[u] > c_.max_count(u) ||
          quantified(u))
        continue;
      if (c_.count(u) == 0) continue;
      report_.notes.push_back(model_.unit(u).id + " done " + times_word(seen_[u]) +
                              ", usually " + times_word(c_.count(u)));
    }
  }

  // A constraint broken, known to be reported for the first time in this
  // sequence: a mistake when its strength reaches the confidence, else a
  // note. The texts are moved into the report, not copied.
  void record(ConstraintKind kind, std::string constraint, std::size_t step,
              std::string message, double strength) {
    if (strength < c_.confidence().to_double()) {
      step_note(step, {message, " (", constraint, ", strength ", two_decimals(strength),
                       " < ", confidence_text(), "); not a mistake"});
      return;
    }
    report_.generalize().broken.push_back(
        BrokenConstraint{kind, std::move(constraint), step, std::move(message), strength});
  }

  // The pieces in one string, its room made once.
  std::string joined(std::initializer_list<std::string_view> pieces) {
    std::size_t size = 0;
    for (std::string_view piece : pieces) size += piece.size();
    std::string out = fresh(size + 24);  // and what a message appends after
    for (std::string_view piece : pieces) out += piece;
    return out;
  }

  void note_error(std::size_t step) {
    if (!report_.first_error || step < *report_.first_error) report_.first_error = step;
  }

  // Per model and constraints.
  std::shared_ptr<const Model> owner_;          // null in a one-off check
  std::shared_ptr<const Constraints> c_owner_;  // the same
  const Model& model_;
  const Constraints& c_;
  std::size_t instances_;
  std::size_t words_;                            // per instance mask
  // Per instance: its habits' (other instance, index in c_.habitual()),
  // sorted, those "other before it" and those "it before other".
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> habits_before_;
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> habits_after_;
  std::vector<Word> habit_follow_;   // per instance: required x of "x before it" habits
  std::vector<Word> habit_precede_;  // per instance: x of "it before x" habits
  std::vector<std::vector<InstanceId>> instances_of_;  // per unit, by occurrence
  std::vector<Word> must_follow_;   // per instance: required x it must follow
  std::vector<Word> must_precede_;  // per instance: x it must come before
  std::vector<Word> required_;      // the required instances
  std::vector<std::optional<std::size_t>>
      fixed_of_;                         // per instance: its first fixed position
  std::vector<std::size_t> fixed_rule_;  // per fixed position: the first with its rule
  std::vector<std::vector<std::size_t>> fixed_at_;    // per position: fixed_positions()
  std::vector<const Unit*> units_;                    // model_.unit(u), without a call
  // Per unit: where its members start in member_done_.
  std::vector<std::size_t> member_at_;
  std::vector<std::vector<const std::string*>> measures_;  // per unit, member: its unit
  std::vector<std::vector<std::string>> usual_;  // per instance, member: ", usually 2"
  double fixed_strength_;                        // c_.fixed_strength()
  // Memos of what depends on the constraints only, filled as checks ask.
  std::vector<std::optional<double>> sequence_strength_;  // per unit
  std::vector<std::string> chains_;       // per unit: chain(u), "" until asked
  std::vector<std::string> habit_notes_;  // per habit: habit_note(), "" until asked

  // Per check.
  CheckReport report_;
  std::vector<Word> done_;
  std::vector<std::size_t> started_;      // per instance: its step (when done)
  std::vector<std::size_t> seen_;         // per unit: occurrences so far
  std::vector<std::size_t> member_done_;  // per unit and member: aggregated steps of it
  std::vector<Aggregated> aggregated_;
  std::vector<Occurrence> occurrences_;
  std::vector<Amount> totals_;             // per member done, of every occurrence
  std::vector<std::size_t> member_pieces_;  // the same members' aggregated_ index
  std::span<const LocatedStep> steps_;      // the checked steps, during run()
  std::vector<std::size_t> covered_;
  std::vector<std::size_t> broken_habits_;  // note_habits', by index
  // Recycled reports' strings for fresh(): of up to kSmallText bytes, and longer.
  static constexpr std::size_t kSmallText = 64;
  static constexpr std::size_t kMaxSpare = 4096;
  std::vector<std::string> spare_small_;
  std::vector<std::string> spare_large_;
  std::vector<std::string> notes_room_;        // a recycled report's notes, empty
  std::vector<BrokenConstraint> broken_room_;  // and its broken constraints
  // What was reported once: precedences (broken orders) and habits among
  // them by their instances, strict sequences by unit, fixed positions by
  // fixed_rule_.
  detail::PairMarks reported_orders_;
  detail::PairMarks reported_habits_;
  detail::Marks reported_sequences_;
  detail::Marks reported_fixed_;

  // Per model and constraints, last: Checker::quantify's, per unit and
  // member as member_done_ (empty: none).
  std::vector<char> quantified_member_;
  std::vector<char> quantified_unit_;   // per unit (empty: none)
  std::vector<Word> counted_by_world_;  // instances count_by_world took out (empty: none)
};

// The thesis's histories, read the way a normalizer reads the sequence:
// removed behaviors ignored, repeats aggregated, members grouped into units,
// then the units followed down the demonstrations' prefix tree. Amounts are
// not compared: the histories are sequences of units (Section 3.4).
class Checker::Imitate {
 public:
  explicit Imitate(std::shared_ptr<const Model> model)
      : owner_(std::move(model)), model_(*owner_), index_(model_.prefix_index()) {}

  CheckReport run(std::span<const LocatedStep> steps) {
    report_ = CheckReport{};
    at_ = PrefixIndex::root();
    history_.clear();
    unit_ = 0;
    member_.reset();
    last_.reset();
    report_.steps = steps.size();
    for (std::size_t s = 0; s < steps.size() && report_.consistent; ++s) {
      // Aggregated with the one before: the same place is the same behavior
      // (a step the model does not have never matched one).
      const auto& where = steps[s].where;
      if (where && last_ && where->unit == last_->unit && where->member == last_->member)
        continue;
      take(*steps[s].step, where, s);
    }
    if (report_.consistent) report_.imitate().followed = steps.size();
    report_.complete = report_.consistent && !member_ && index_.ends(at_) > 0;
    // A count and the first few: the tree knows both without listing every
    // demonstration through the node.
    report_.imitate().demonstrations = index_.count(at_);
    report_.imitate().first_demonstrations =
        index_.first_demonstrations(at_, kFirstDemonstrations);
    for (std::size_t& d : report_.imitate().first_demonstrations) ++d;
    return std::move(report_);
  }

 private:
  void take(const Step& step, const std::optional<MemberRef>& where, std::size_t s) {
    if (!where) {
      const Removal* r = model_.removal(step.behavior);
      report_.notes.push_back(
          "step " + std::to_string(s + 1) + ": " + step.behavior +
          (r != nullptr
               ? " was removed as irrelevant (in " + std::to_string(r->demonstrations) +
                     " of " + std::to_string(r->of) + " demonstrations); ignored"
               : " was never demonstrated; ignored"));
      return;
    }
    last_ = *where;
    if (member_) {
      const Unit& unit = model_.unit(unit_);
      if (where->unit != unit_ || where->member != *member_) {
        leave(s, step.behavior + " does not continue " + unit.id +
                     ", which is in progress: "
                     "expected " +
                     unit.members[*member_]);
        return;
      }
      next_member();
      return;
    }
    auto next = where->member == 0 ? index_.step(at_, where->unit) : std::nullopt;
    if (!next) {
      leave(s, step.behavior + " fits no demonstration after " +
                   model_.describe(history_) + ": expected " + expected());
      return;
    }
    at_ = *next;
    history_.push_back(where->unit);
    unit_ = where->unit;
    member_ = 0;
    next_member();
  }

  void next_member() {
    if (++*member_ == model_.unit(unit_).members.size()) member_.reset();
  }

  std::string expected() const {
    std::vector<PrefixEdge> edges = index_.next(at_);
    if (edges.empty()) return "nothing more (the task is complete)";
    std::string out = edges.size() == 1 ? "" : "one of ";
    for (std::size_t i = 0; i < edges.size(); ++i)
      out += (i == 0 ? "" : ", ") + model_.unit(edges[i].unit).members.front();
    return out;
  }

  void leave(std::size_t s, const std::string& message) {
    report_.consistent = false;
    report_.imitate().followed = s;
    report_.first_error = s + 1;
    report_.imitate().leaves = "step " + std::to_string(s + 1) + ": " + message;
  }

  std::shared_ptr<const Model> owner_;
  const Model& model_;
  const PrefixIndex& index_;
  PrefixIndex::Cursor at_;
  std::vector<UnitId> history_;
  UnitId unit_ = 0;
  std::optional<std::size_t> member_;  // the member expected next, in a unit
  std::optional<MemberRef> last_;      // the place of the last step matched
  CheckReport report_;
};

Checker::Checker(std::shared_ptr<const Model> model)
    : mode_(Mode::imitate), model_(model), imitate_(std::make_unique<Imitate>(model)) {}

Checker::Checker(std::shared_ptr<const Model> model,
                 std::shared_ptr<const Constraints> constraints, Mode mode)
    : mode_(mode), model_(model) {
  if (mode == Mode::generalize) {
    if (!constraints)
      throw std::invalid_argument("Checker: generalize needs constraints");
    generalize_ = std::make_unique<Generalize>(std::move(model), std::move(constraints));
  } else {
    imitate_ = std::make_unique<Imitate>(std::move(model));
  }
}

Checker::Checker(Checker&&) noexcept = default;
Checker& Checker::operator=(Checker&&) noexcept = default;
Checker::~Checker() = default;

std::optional<MemberRef> Checker::locate(std::string_view behavior) const {
  return model_->locate(behavior);
}

void Checker::quantify(const ParameterModel& parameters) {
  if (generalize_ && !parameters.quantifiers.empty()) generalize_->quantify(parameters);
}

CheckReport Checker::check(const std::vector<Step>& steps) {
  located_.clear();
  for (const Step& step : steps)
    located_.push_back(LocatedStep{&step, locate(step.behavior)});
  return check(std::span<const LocatedStep>(located_));
}

CheckReport Checker::check(std::span<const LocatedStep> steps) {
  return mode_ == Mode::generalize ? generalize_->run(steps) : imitate_->run(steps);
}

void Checker::recycle(CheckReport&& report) {
  if (generalize_) generalize_->recycle(std::move(report));
}

CheckReport check_generalize(const Model& model, const Constraints& c,
                             const std::vector<Step>& steps) {
  // The tables live only during this call, which has the model and `c`.
  Checker::Generalize one_off(model, c);
  std::vector<LocatedStep> located;
  located.reserve(steps.size());
  for (const Step& step : steps)
    located.push_back(LocatedStep{&step, model.locate(step.behavior)});
  return one_off.run(located);
}

CheckReport check_imitate(const std::shared_ptr<const Model>& model,
                          const std::vector<Step>& steps) {
  return Checker(model).check(steps);
}

CheckReport check(const std::shared_ptr<const Model>& model, const Constraints& c,
                  const std::vector<Step>& steps, Mode mode) {
  return mode == Mode::generalize ? check_generalize(*model, c, steps)
                                  : check_imitate(model, steps);
}

}  // namespace precon
