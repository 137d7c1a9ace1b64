// The check as it was before it streamed (issue 16), kept as the oracle of
// Checker: it builds its tables per call, tests every instance at every
// step and lists every demonstration an imitate check follows (cut here to
// the report's count and first few).
#include "tests/check_oracle.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include "learn/normalize.hpp"
#include "learn/prefix_index.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/catalogue.hpp"
#include "util/strings.hpp"

namespace precon::test {
namespace {

// A step after removal and aggregation, as a normalizer would see it.
struct Aggregated {
  std::string behavior;
  Amount total;
  std::size_t step = 0;  // 1-based, the first primitive step
  MemberRef ref;
};

// One occurrence of a unit in the checked sequence.
struct Occurrence {
  UnitId unit = 0;
  std::vector<Amount> amounts;       // per member done
  std::vector<std::size_t> members;  // per member done: its first step
  std::size_t step = 0;
  std::size_t position = 0;  // aggregated, 1-based
  std::size_t length = 0;    // aggregated steps it took
  bool stray = false;        // a later member without its start
};

class GeneralizeChecker {
 public:
  GeneralizeChecker(const Model& model, const Constraints& c)
      : model_(model), c_(c), habits_(c.instances().size()) {
    report_.findings = GeneralizeFindings{};
    for (const auto& h : c.habitual()) {
      habits_[h.before].push_back(h);
      habits_[h.after].push_back(h);
    }
  }

  CheckReport run(const std::vector<Step>& steps) {
    report_.steps = steps.size();
    std::vector<Aggregated> aggregated = aggregate(steps);
    std::vector<Occurrence> occurrences = group(aggregated);
    bool ends_in_unit = !occurrences.empty() && !occurrences.back().stray &&
                        occurrences.back().amounts.size() <
                            model_.unit(occurrences.back().unit).members.size();
    if (ends_in_unit) {
      // Not if the members after were done on their own before its start.
      const Occurrence& last = occurrences.back();
      std::size_t k = 0;
      for (const auto& o : occurrences) k += o.unit == last.unit && !o.stray ? 1 : 0;
      bool all_done = true;
      for (std::size_t m = last.amounts.size(); m < model_.unit(last.unit).members.size();
           ++m) {
        auto times =
            std::count_if(aggregated.begin(), aggregated.end(), [&](const Aggregated& a) {
              return a.ref.unit == last.unit && a.ref.member == m;
            });
        all_done = all_done && static_cast<std::size_t>(times) >= k;
      }
      ends_in_unit = !all_done;
    }
    if (ends_in_unit) {
      // Not complete, and the report says why: a generalized behavior is
      // still going on.
      const Occurrence& o = occurrences.back();
      report_.notes.push_back("the sequence ends inside " + chain(o.unit) + ": " +
                              model_.unit(o.unit).members[o.amounts.size()] +
                              " still to do");
    }
    done_.assign(c_.instances().size(), false);
    started_.assign(c_.instances().size(), 0);
    std::vector<std::size_t> seen(model_.units().size(), 0);
    for (std::size_t o = 0; o < occurrences.size(); ++o) {
      const Occurrence& occurrence = occurrences[o];
      if (occurrence.stray) {
        cover(occurrence.position, occurrence.length, occurrence.step, std::nullopt);
      } else {
        place(occurrence, ++seen[occurrence.unit], o + 1 == occurrences.size());
      }
    }
    for (InstanceId i = 0; i < c_.instances().size(); ++i) {
      if (!done_[i] && c_.instance(i).required)
        report_.generalize().missing.push_back(c_.instance(i).id);
    }
    note_missing_members(aggregated, seen, ends_in_unit ? &occurrences.back() : nullptr);
    note_choices();
    note_counts(seen);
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
    std::sort(report_.generalize().broken.begin(), report_.generalize().broken.end(),
              [](const BrokenConstraint& a, const BrokenConstraint& b) {
                return a.step < b.step;
              });
    return report_;
  }

 private:
  std::vector<Aggregated> aggregate(const std::vector<Step>& steps) {
    std::vector<Aggregated> out;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const Step& step = steps[s];
      auto where = model_.locate(step.behavior);
      if (!where) {
        if (const Removal* r = model_.removal(step.behavior)) {
          report_.notes.push_back("step " + std::to_string(s + 1) + ": " + step.behavior +
                                  " was removed as irrelevant (in " +
                                  std::to_string(r->demonstrations) + " of " +
                                  std::to_string(r->of) + " demonstrations); ignored");
        } else {
          report_.generalize().extra.emplace_back(step.behavior, s + 1);
          report_.notes.push_back("step " + std::to_string(s + 1) + ": " + step.behavior +
                                  " was never demonstrated");
        }
        continue;
      }
      if (!out.empty() && out.back().behavior == step.behavior) {
        out.back().total += step.amount;
      } else {
        out.push_back(Aggregated{step.behavior, step.amount, s + 1, *where});
      }
    }
    return out;
  }

  std::string chain(UnitId u) const {
    std::string out;
    for (const auto& m : model_.unit(u).members) out += (out.empty() ? "" : " → ") + m;
    return out;
  }

  // A required instance of a generalized behavior started but with a member
  // never done (in it or on its own later): that member is missing, unless
  // the sequence ends inside this very occurrence.
  void note_missing_members(const std::vector<Aggregated>& agg,
                            const std::vector<std::size_t>& seen,
                            const Occurrence* ongoing) {
    for (UnitId u = 0; u < model_.units().size(); ++u) {
      const std::vector<std::string>& members = model_.unit(u).members;
      if (members.size() < 2) continue;
      for (std::size_t k = 1; k <= seen[u]; ++k) {
        auto id = c_.instance_of(u, k);
        if (!id || !c_.instance(*id).required) continue;
        if (ongoing != nullptr && ongoing->unit == u && k == seen[u]) continue;
        for (std::size_t m = 0; m < members.size(); ++m) {
          auto times = std::count_if(agg.begin(), agg.end(), [&](const Aggregated& a) {
            return a.ref.unit == u && a.ref.member == m;
          });
          if (static_cast<std::size_t>(times) >= k) continue;
          const std::string& name = c_.instance(*id).id;
          std::string suffix =
              name.find('#') == std::string::npos ? "" : "#" + std::to_string(k);
          report_.generalize().missing.push_back(members[m] + suffix);
        }
      }
    }
  }

  std::vector<Occurrence> group(const std::vector<Aggregated>& agg) {
    std::vector<Occurrence> out;
    for (std::size_t i = 0; i < agg.size();) {
      const Aggregated& a = agg[i];
      const Unit& unit = model_.unit(a.ref.unit);
      if (a.ref.member != 0) {
        // A later member without its start: outside its strict sequence.
        broke(ConstraintKind::strict_sequence, chain(a.ref.unit), a.step,
              a.behavior + " is only ever done right after " +
                  unit.members[a.ref.member - 1],
              c_.sequence_strength(a.ref.unit));
        out.push_back(
            Occurrence{a.ref.unit, {a.total}, {a.step}, a.step, i + 1, 1, true});
        ++i;
        continue;
      }
      Occurrence o{a.ref.unit, {a.total}, {a.step}, a.step, i + 1, 1, false};
      std::size_t j = i + 1;
      while (o.amounts.size() < unit.members.size() && j < agg.size() &&
             agg[j].ref.unit == a.ref.unit && agg[j].ref.member == o.amounts.size()) {
        o.amounts.push_back(agg[j].total);
        o.members.push_back(agg[j].step);
        ++o.length;
        ++j;
      }
      if (o.amounts.size() < unit.members.size() && j < agg.size()) {
        broke(ConstraintKind::strict_sequence, chain(a.ref.unit), agg[j].step,
              agg[j].behavior + " where " + unit.members[o.amounts.size()] +
                  " always follows " + unit.members[o.amounts.size() - 1],
              c_.sequence_strength(a.ref.unit));
      }
      out.push_back(std::move(o));
      i = j;
    }
    return out;
  }

  // Fixed positions another step took: position..position+length-1.
  void cover(std::size_t position, std::size_t length, std::size_t step,
             std::optional<InstanceId> self) {
    for (const auto& f : c_.fixed_positions()) {
      if (done_[f.instance] || f.instance == self) continue;
      if (f.position >= position && f.position < position + length) {
        const std::string rule =
            c_.instance(f.instance).id + " always " + ordinal(f.position);
        broke(ConstraintKind::fixed_position, rule, step,
              "step " + std::to_string(step) + " takes position " +
                  std::to_string(f.position) + " before " + c_.instance(f.instance).id +
                  " was done",
              c_.fixed_strength());
      }
    }
  }

  void place(const Occurrence& o, std::size_t k, bool last) {
    const Unit& unit = model_.unit(o.unit);
    auto id = c_.instance_of(o.unit, k);
    if (!id) {
      report_.generalize().extra.emplace_back(unit.id + "#" + std::to_string(k), o.step);
      report_.notes.push_back("step " + std::to_string(o.step) + ": " + unit.id +
                              " is done at most " + times_word(c_.max_count(o.unit)) +
                              " in the demonstrations; this is the " + ordinal(k));
      cover(o.position, o.length, o.step, std::nullopt);
      return;
    }
    const std::string& name = c_.instance(*id).id;
    note_habits(*id, o.step);
    for (InstanceId x = 0; x < c_.instances().size(); ++x) {
      if (x == *id) continue;
      if (!done_[x] && c_.precedes(x, *id) && c_.instance(x).required) {
        // x is in every demonstration, so it must still come: too late now.
        broke(
            ConstraintKind::precedence, c_.instance(x).id + " before " + name, o.step,
            name + " at step " + std::to_string(o.step) + " before " + c_.instance(x).id,
            c_.pair(x, *id).strength);
      }
      if (done_[x] && c_.precedes(*id, x)) {
        // An optional instance breaks the order only by arriving late.
        broke(ConstraintKind::precedence, name + " before " + c_.instance(x).id, o.step,
              name + " at step " + std::to_string(o.step) + " after " +
                  c_.instance(x).id + " (step " + std::to_string(started_[x]) + ")",
              c_.pair(*id, x).strength);
      }
    }
    if (auto p = c_.fixed_position(*id); p && *p != o.position) {
      broke(ConstraintKind::fixed_position, name + " always " + ordinal(*p), o.step,
            name + " is " + ordinal(o.position) + " here", c_.fixed_strength());
    }
    cover(o.position, o.length, o.step, id);
    done_[*id] = true;
    started_[*id] = o.step;
    check_amounts(o, c_.instance(*id), last);
  }

  // Any total the demonstrations reached is accepted (a note when it is not
  // the usual one); beyond that range it is a difference, at the member's step.
  void check_amounts(const Occurrence& o, const Instance& instance, bool last) {
    const Unit& unit = model_.unit(o.unit);
    const auto& targets = instance.totals;
    for (std::size_t m = 0; m < o.amounts.size() && m < targets.size(); ++m) {
      const Amount& actual = o.amounts[m];
      if (actual == targets[m]) continue;
      // Below every total seen, the last step may still be going on.
      bool pending = last && m + 1 == o.amounts.size() && actual < instance.lowest[m];
      bool seen = instance.lowest[m] <= actual && actual <= instance.highest[m];
      if (seen && !pending) {
        const BehaviorSpec* spec = model_.catalogue().find(unit.members[m]);
        const std::string measure = spec != nullptr ? spec->unit : "";
        report_.notes.push_back("step " + std::to_string(o.members[m]) + ": " +
                                unit.members[m] + ": " +
                                format_quantity(actual, measure) + ", usually " +
                                format_quantity(targets[m], measure));
        continue;
      }
      report_.generalize().amounts.push_back(AmountDifference{
          instance.id, unit.members[m], targets[m], actual, o.members[m], pending});
    }
  }

  // A habitual order the step does not keep: a note, not a mistake.
  void note_habits(InstanceId id, std::size_t step) {
    for (const Precedence& h : habits_[id]) {
      bool broken =
          (h.after == id && !done_[h.before] && c_.instance(h.before).required) ||
          (h.before == id && done_[h.after]);
      if (!broken) continue;
      const std::string strength = two_decimals(h.strength);
      report_.notes.push_back("step " + std::to_string(step) + ": breaks " +
                              c_.describe(h) + ", a habit (" + std::to_string(h.holds) +
                              " of " + std::to_string(h.together) + ", strength " +
                              strength + " < " + confidence_text() + "); not a mistake");
    }
  }

  static std::string two_decimals(double value) {
    char text[16];
    std::snprintf(text, sizeof text, "%.2f", value);
    return text;
  }

  std::string confidence_text() const {
    return two_decimals(c_.confidence().to_double());
  }

  // A required choice with no option done is missing; two options done is
  // what no demonstration did (a note).
  void note_choices() {
    for (const Choice& choice : c_.choices()) {
      std::size_t done = 0;
      for (InstanceId o : choice.options) done += done_[o] ? 1 : 0;
      if (done == 0 && choice.required)
        report_.generalize().missing.push_back(c_.describe(choice));
      if (done > 1) {
        report_.notes.push_back("both of " + c_.describe(choice) +
                                " done; each demonstration does one of them");
      }
    }
  }

  // A count the demonstrations had but not the usual one: a note.
  void note_counts(const std::vector<std::size_t>& seen) {
    for (UnitId u = 0; u < seen.size(); ++u) {
      if (seen[u] == 0 || seen[u] == c_.count(u) || seen[u] > c_.max_count(u)) continue;
      if (c_.count(u) == 0) continue;
      report_.notes.push_back(model_.unit(u).id + " done " + times_word(seen[u]) +
                              ", usually " + times_word(c_.count(u)));
    }
  }

  // A constraint broken: a mistake when its strength reaches the confidence,
  // else a note.
  void broke(ConstraintKind kind, const std::string& constraint, std::size_t step,
             const std::string& message, double strength) {
    if (!reported_.insert(std::string(to_string(kind)) + ":" + constraint).second) return;
    if (strength < c_.confidence().to_double()) {
      report_.notes.push_back("step " + std::to_string(step) + ": " + message + " (" +
                              constraint + ", strength " + two_decimals(strength) +
                              " < " + confidence_text() + "); not a mistake");
      return;
    }
    report_.generalize().broken.push_back(
        BrokenConstraint{kind, constraint, step, message, strength});
  }

  void note_error(std::size_t step) {
    if (!report_.first_error || step < *report_.first_error) report_.first_error = step;
  }

  const Model& model_;
  const Constraints& c_;
  CheckReport report_;
  std::vector<bool> done_;
  std::vector<std::size_t> started_;             // per instance: its step
  std::vector<std::vector<Precedence>> habits_;  // per instance: its habitual pairs
  std::set<std::string> reported_;
};

// The thesis's histories, read the way a normalizer reads the sequence:
// removed behaviors ignored, repeats aggregated, members grouped into units,
// then the units followed down the demonstrations' prefix tree. Amounts are
// not compared: the histories are sequences of units (Section 3.4).
class ImitateChecker {
 public:
  explicit ImitateChecker(const Model& model)
      : model_(model), index_(model.prefix_index()), at_(PrefixIndex::root()) {
    report_.findings = ImitateFindings{};
  }

  CheckReport run(const std::vector<Step>& steps) {
    report_.steps = steps.size();
    for (std::size_t s = 0; s < steps.size() && report_.consistent; ++s) {
      if (steps[s].behavior == last_) continue;  // aggregated with the one before
      take(steps[s], s);
    }
    if (report_.consistent) report_.imitate().followed = steps.size();
    report_.complete = report_.consistent && !member_ && index_.ends(at_) > 0;
    // The whole list, then cut to the report's count and first few.
    std::vector<std::size_t> from = index_.demonstrations_from(at_);
    report_.imitate().demonstrations = from.size();
    for (std::size_t i = 0; i < from.size() && i < kFirstDemonstrations; ++i)
      report_.imitate().first_demonstrations.push_back(from[i] + 1);
    return report_;
  }

 private:
  void take(const Step& step, std::size_t s) {
    auto where = model_.locate(step.behavior);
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
    last_ = step.behavior;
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

  const Model& model_;
  const PrefixIndex& index_;
  PrefixIndex::Cursor at_;
  std::vector<UnitId> history_;
  UnitId unit_ = 0;
  std::optional<std::size_t> member_;  // the member expected next, in a unit
  std::string last_;                   // the behavior of the last step matched
  CheckReport report_;
};

}  // namespace

CheckReport oracle_check(const std::shared_ptr<const Model>& model, const Constraints& c,
                         const std::vector<Step>& steps, Mode mode) {
  return mode == Mode::generalize ? GeneralizeChecker(*model, c).run(steps)
                                  : ImitateChecker(*model).run(steps);
}

}  // namespace precon::test
