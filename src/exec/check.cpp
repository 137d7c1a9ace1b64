#include "precon/exec/check.hpp"

#include <algorithm>
#include <set>

#include "precon/exec/policy.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/normalize.hpp"
#include "precon/learn/prefix_index.hpp"
#include "precon/util/strings.hpp"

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
  std::string behavior;
  Amount total;
  std::size_t step = 0;  // 1-based, the first primitive step
  MemberRef ref;
};

// One occurrence of a unit in the checked sequence.
struct Occurrence {
  UnitId unit = 0;
  std::vector<Amount> amounts;  // per member done
  std::size_t step = 0;
  std::size_t position = 0;  // aggregated, 1-based
  std::size_t length = 0;    // aggregated steps it took
  bool stray = false;        // a later member without its start
};

class GeneralizeChecker {
 public:
  GeneralizeChecker(const Model& model, const Constraints& c) : model_(model), c_(c) {
    report_.mode = Mode::generalize;
  }

  CheckReport run(const std::vector<Step>& steps) {
    report_.steps = steps.size();
    std::vector<Aggregated> aggregated = aggregate(steps);
    std::vector<Occurrence> occurrences = group(aggregated);
    bool ends_in_unit = !occurrences.empty() && !occurrences.back().stray &&
                        occurrences.back().amounts.size() <
                            model_.unit(occurrences.back().unit).members.size();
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
      if (!done_[i]) report_.missing.push_back(c_.instance(i).id);
    }
    bool pending =
        ends_in_unit || std::any_of(report_.amounts.begin(), report_.amounts.end(),
                                    [](const AmountDifference& a) { return a.pending; });
    report_.consistent =
        report_.broken.empty() && report_.extra.empty() &&
        std::none_of(report_.amounts.begin(), report_.amounts.end(),
                     [](const AmountDifference& a) { return !a.pending; });
    report_.complete = report_.missing.empty() && !pending;
    for (const auto& b : report_.broken) note_error(b.step);
    for (const auto& e : report_.extra) note_error(e.second);
    for (const auto& a : report_.amounts) {
      if (!a.pending) note_error(a.step);
    }
    std::sort(report_.broken.begin(), report_.broken.end(),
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
          report_.extra.emplace_back(step.behavior, s + 1);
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

  std::vector<Occurrence> group(const std::vector<Aggregated>& agg) {
    std::vector<Occurrence> out;
    for (std::size_t i = 0; i < agg.size();) {
      const Aggregated& a = agg[i];
      const Unit& unit = model_.unit(a.ref.unit);
      if (a.ref.member != 0) {
        // A later member without its start: outside its strict sequence.
        broke(ConstraintKind::strict_sequence, chain(a.ref.unit), a.step,
              a.behavior + " is only ever done right after " +
                  unit.members[a.ref.member - 1]);
        out.push_back(Occurrence{a.ref.unit, {a.total}, a.step, i + 1, 1, true});
        ++i;
        continue;
      }
      Occurrence o{a.ref.unit, {a.total}, a.step, i + 1, 1, false};
      std::size_t j = i + 1;
      while (o.amounts.size() < unit.members.size() && j < agg.size() &&
             agg[j].ref.unit == a.ref.unit && agg[j].ref.member == o.amounts.size()) {
        o.amounts.push_back(agg[j].total);
        ++o.length;
        ++j;
      }
      if (o.amounts.size() < unit.members.size() && j < agg.size()) {
        broke(ConstraintKind::strict_sequence, chain(a.ref.unit), agg[j].step,
              agg[j].behavior + " where " + unit.members[o.amounts.size()] +
                  " always follows " + unit.members[o.amounts.size() - 1]);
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
                  " was done");
      }
    }
  }

  void place(const Occurrence& o, std::size_t k, bool last) {
    const Unit& unit = model_.unit(o.unit);
    auto id = c_.instance_of(o.unit, k);
    if (!id) {
      report_.extra.emplace_back(unit.id + "#" + std::to_string(k), o.step);
      report_.notes.push_back("step " + std::to_string(o.step) + ": " + unit.id +
                              " is done " + times_word(c_.count(o.unit)) +
                              " in the demonstrations; this is the " + ordinal(k));
      cover(o.position, o.length, o.step, std::nullopt);
      return;
    }
    const std::string& name = c_.instance(*id).id;
    const std::size_t everyone = c_.demonstrations().size();
    for (InstanceId x = 0; x < c_.instances().size(); ++x) {
      if (x == *id) continue;
      if (!done_[x] && c_.precedes(x, *id) && c_.instance(x).demonstrations == everyone) {
        // x is in every demonstration, so it must still come: too late now.
        broke(
            ConstraintKind::precedence, c_.instance(x).id + " before " + name, o.step,
            name + " at step " + std::to_string(o.step) + " before " + c_.instance(x).id);
      }
      if (done_[x] && c_.precedes(*id, x)) {
        // An optional instance breaks the order only by arriving late.
        broke(ConstraintKind::precedence, name + " before " + c_.instance(x).id, o.step,
              name + " at step " + std::to_string(o.step) + " after " +
                  c_.instance(x).id + " (step " + std::to_string(started_[x]) + ")");
      }
    }
    if (auto p = c_.fixed_position(*id); p && *p != o.position) {
      broke(ConstraintKind::fixed_position, name + " always " + ordinal(*p), o.step,
            name + " is " + ordinal(o.position) + " here");
    }
    cover(o.position, o.length, o.step, id);
    done_[*id] = true;
    started_[*id] = o.step;
    const auto& targets = c_.instance(*id).totals;
    for (std::size_t m = 0; m < o.amounts.size() && m < targets.size(); ++m) {
      if (o.amounts[m] == targets[m]) continue;
      bool pending = last && m + 1 == o.amounts.size() && o.amounts[m] < targets[m];
      report_.amounts.push_back(AmountDifference{name, unit.members[m], targets[m],
                                                 o.amounts[m], o.step, pending});
    }
  }

  void broke(ConstraintKind kind, const std::string& constraint, std::size_t step,
             const std::string& message) {
    if (!reported_.insert(std::string(to_string(kind)) + ":" + constraint).second) return;
    report_.broken.push_back(BrokenConstraint{kind, constraint, step, message});
  }

  void note_error(std::size_t step) {
    if (!report_.first_error || step < *report_.first_error) report_.first_error = step;
  }

  const Model& model_;
  const Constraints& c_;
  CheckReport report_;
  std::vector<bool> done_;
  std::vector<std::size_t> started_;  // per instance: its step
  std::set<std::string> reported_;
};

// 1-based, as the report numbers them.
std::vector<std::size_t> demonstrations_starting_with(
    const Model& model, const std::vector<UnitId>& history) {
  const PrefixIndex& index = model.prefix_index();
  auto at = index.find(history);
  if (!at) return {};
  std::vector<std::size_t> out = index.demonstrations_from(*at);
  for (auto& d : out) ++d;
  return out;
}

}  // namespace

CheckReport check_generalize(const Model& model, const Constraints& c,
                             const std::vector<Step>& steps) {
  return GeneralizeChecker(model, c).run(steps);
}

CheckReport check_imitate(const std::shared_ptr<const Model>& model,
                          const std::vector<Step>& steps) {
  CheckReport report;
  report.mode = Mode::imitate;
  report.steps = steps.size();
  auto policy = std::make_shared<const ImitatePolicy>(model);
  Session session(model, policy, 0);
  std::vector<UnitId> history;
  for (const auto& step : steps) {
    history = session.state().history;
    if (session.record(step, Actor::helper) == Outcome::diverged) break;
  }
  const SessionState& state = session.state();
  report.notes = state.warnings;
  if (state.divergence) {
    report.consistent = false;
    report.followed = state.divergence->step;
    report.first_error = state.divergence->step + 1;
    report.leaves = "step " + std::to_string(state.divergence->step + 1) + ": " +
                    state.divergence->message;
  } else {
    history = state.history;
    report.followed = steps.size();
  }
  report.demonstrations = demonstrations_starting_with(*model, history);
  report.complete = state.outcome == Outcome::done;
  return report;
}

CheckReport check(const std::shared_ptr<const Model>& model, const Constraints& c,
                  const std::vector<Step>& steps, Mode mode) {
  return mode == Mode::generalize ? check_generalize(*model, c, steps)
                                  : check_imitate(model, steps);
}

}  // namespace precon
