// precon check from its specification (docs/constraints.md): the sequence
// normalized as a demonstration is, then every learned constraint tested on
// the whole of it, one at a time, in the most direct way. Slow on purpose:
// it is quadratic where the Checker is linear.
#include "tests/check_oracle.hpp"

#include <algorithm>
#include <regex>
#include <sstream>
#include <tuple>

#include "learn/normalize.hpp"
#include "learn/unit_log.hpp"
#include "util/strings.hpp"

namespace precon::test {
namespace {

// ---- the sequence, normalized ("read as a normalizer reads it") ------------

// One aggregated step: removed and undemonstrated behaviors left out, then
// consecutive steps of one behavior added into one.
struct Piece {
  MemberRef where;
  Amount total;
  std::size_t step = 0;  // 1-based: its first primitive step
  std::vector<std::pair<std::size_t, Amount>> parts;  // its primitive steps, amounts
};

struct Normalized {
  std::vector<Piece> pieces;
  std::vector<std::pair<std::string, std::size_t>> never_demonstrated;
};

Normalized oracle_normalize(const Model& model, const std::vector<Step>& steps) {
  Normalized out;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    auto where = model.locate(steps[s].behavior);
    if (!where) {
      if (model.removal(steps[s].behavior) == nullptr)
        out.never_demonstrated.emplace_back(steps[s].behavior, s + 1);
      continue;
    }
    if (!out.pieces.empty() && out.pieces.back().where.unit == where->unit &&
        out.pieces.back().where.member == where->member) {
      out.pieces.back().total += steps[s].amount;
    } else {
      out.pieces.push_back(Piece{*where, steps[s].amount, s + 1, {}});
    }
    out.pieces.back().parts.emplace_back(s + 1, steps[s].amount);
  }
  return out;
}

// The pieces grouped into units: a unit starts at its first member and takes
// the members that follow it in order; a later member without its start
// stands alone (`started` false).
struct Occurrence {
  UnitId unit = 0;
  std::size_t first = 0;    // index of its first piece
  std::size_t members = 0;  // pieces (members) it took
  bool started = false;
  std::size_t k = 0;                   // started: the how-manieth of its unit
  std::optional<InstanceId> instance;  // started and k within the count range
  std::size_t position() const { return first + 1; }
};

std::vector<Occurrence> group(const Model& model, const Constraints& c,
                              const std::vector<Piece>& pieces) {
  std::vector<Occurrence> out;
  std::vector<std::size_t> started(model.units().size(), 0);
  for (std::size_t i = 0; i < pieces.size();) {
    Occurrence o{pieces[i].where.unit, i, 1, pieces[i].where.member == 0};
    if (o.started) {
      const std::size_t size = model.unit(o.unit).members.size();
      while (o.members < size && i + o.members < pieces.size() &&
             pieces[i + o.members].where.unit == o.unit &&
             pieces[i + o.members].where.member == o.members)
        ++o.members;
      o.k = ++started[o.unit];
      o.instance = c.instance_of(o.unit, o.k);
    }
    i += o.members;
    out.push_back(o);
  }
  return out;
}

// Everything the rules below look at.
struct Sequence {
  const Model& model;
  const Constraints& c;
  Normalized normalized;
  std::vector<Occurrence> occurrences;

  const std::vector<Piece>& pieces() const { return normalized.pieces; }
  std::size_t step_of(const Occurrence& o) const { return pieces()[o.first].step; }
  // The occurrence that did instance i, if any.
  const Occurrence* done(InstanceId i) const {
    for (const auto& o : occurrences) {
      if (o.instance == i) return &o;
    }
    return nullptr;
  }
  // How many times member m of unit u was done, in its unit or alone.
  std::size_t times(UnitId u, std::size_t m) const {
    return static_cast<std::size_t>(std::count_if(
        pieces().begin(), pieces().end(),
        [&](const Piece& p) { return p.where.unit == u && p.where.member == m; }));
  }
  std::size_t started(UnitId u) const {
    return static_cast<std::size_t>(
        std::count_if(occurrences.begin(), occurrences.end(),
                      [&](const Occurrence& o) { return o.started && o.unit == u; }));
  }
  std::string chain(UnitId u) const {
    std::string out;
    for (const auto& m : model.unit(u).members) out += (out.empty() ? "" : " → ") + m;
    return out;
  }
};

// ---- each rule, over the whole sequence ------------------------------------

// A constraint broken counts as a finding only when its strength reaches the
// confidence; below it, it is a note.
void report_broken(const Sequence& s, CheckFindings& f, ConstraintKind kind,
                   std::string constraint, std::size_t step, double strength) {
  if (strength < s.c.confidence().to_double()) return;
  f.broken.push_back(OracleBroken{kind, std::move(constraint), step, strength});
}

// x before y: where the sequence breaks it, if it does: at y's step when x
// (required) was not done before y, or at x's step when x (optional) arrives
// after y.
std::optional<std::size_t> order_broken_at(const Sequence& s, const Precedence& p) {
  const Occurrence* y = s.done(p.after);
  if (y == nullptr) return std::nullopt;
  const Occurrence* x = s.done(p.before);
  bool late = x == nullptr || x->first > y->first;
  if (!late) return std::nullopt;
  if (s.c.instance(p.before).required) return s.step_of(*y);
  if (x != nullptr) return s.step_of(*x);
  return std::nullopt;
}

std::string order_text(const Sequence& s, const Precedence& p) {
  return s.c.instance(p.before).id + " before " + s.c.instance(p.after).id;
}

// A required order broken (where order_broken_at says).
void check_precedence(const Sequence& s, CheckFindings& f) {
  for (const Precedence& p : s.c.precedence()) {
    if (auto step = order_broken_at(s, p))
      report_broken(s, f, ConstraintKind::precedence, order_text(s, p), *step,
                    p.strength);
  }
}

// A habit (an order below the confidence) breaks as an order does, once:
// a note at that step.
void check_habits(const Sequence& s, CheckFindings& f) {
  for (const Precedence& h : s.c.habitual()) {
    if (auto step = order_broken_at(s, h)) f.habits.emplace_back(order_text(s, h), *step);
  }
}

// X always p-th: broken at the first step that takes position p before X is
// done (whatever it is), or at X done at another position.
void check_fixed_positions(const Sequence& s, CheckFindings& f) {
  for (const FixedPosition& fixed : s.c.fixed_positions()) {
    const std::string rule =
        s.c.instance(fixed.instance).id + " always " + ordinal(fixed.position);
    for (const Occurrence& o : s.occurrences) {
      bool self = o.instance == fixed.instance;
      bool takes =
          o.position() <= fixed.position && fixed.position < o.position() + o.members;
      if ((self && o.position() != fixed.position) || (!self && takes)) {
        report_broken(s, f, ConstraintKind::fixed_position, rule, s.step_of(o),
                      s.c.fixed_strength());
      }
      if (self || (!self && takes)) break;
    }
  }
}

// A generalized behavior's members back to back: broken at the first step
// that interrupts a started occurrence, or at a later member done alone.
void check_strict_sequences(const Sequence& s, CheckFindings& f) {
  for (UnitId u = 0; u < s.model.units().size(); ++u) {
    const std::size_t size = s.model.unit(u).members.size();
    if (size < 2) continue;
    for (const Occurrence& o : s.occurrences) {
      if (o.unit != u) continue;
      std::optional<std::size_t> step;
      if (!o.started)
        step = s.step_of(o);
      else if (o.members < size && o.first + o.members < s.pieces().size())
        step = s.pieces()[o.first + o.members].step;
      if (!step) continue;
      report_broken(s, f, ConstraintKind::strict_sequence, s.chain(u), *step,
                    s.c.sequence_strength(u));
      break;
    }
  }
}

// Beyond the most any demonstration did (U#k), or never demonstrated.
void check_extra(const Sequence& s, CheckFindings& f) {
  f.extra = s.normalized.never_demonstrated;
  for (const Occurrence& o : s.occurrences) {
    if (o.started && !o.instance)
      f.extra.emplace_back(s.model.unit(o.unit).id + "#" + std::to_string(o.k),
                           s.step_of(o));
  }
}

// The sequence ends inside a generalized behavior: its last occurrence
// started, took fewer members than the unit has, and some member after those
// has not been done (alone, earlier) as many times as the unit was started.
bool ends_inside(const Sequence& s) {
  if (s.occurrences.empty()) return false;
  const Occurrence& last = s.occurrences.back();
  const std::size_t size = s.model.unit(last.unit).members.size();
  if (!last.started || last.members == size) return false;
  for (std::size_t m = last.members; m < size; ++m) {
    if (s.times(last.unit, m) < s.started(last.unit)) return true;
  }
  return false;
}

// Required instances and choices not done; and of a required generalized
// behavior's k-th occurrence, a member done fewer than k times (unless the
// sequence ends inside that very occurrence: then it is still to do).
void check_missing(const Sequence& s, CheckFindings& f, bool inside) {
  for (InstanceId i = 0; i < s.c.instances().size(); ++i) {
    if (s.c.instance(i).required && s.done(i) == nullptr)
      f.missing.push_back(s.c.instance(i).id);
  }
  for (const Choice& choice : s.c.choices()) {
    bool made = std::any_of(choice.options.begin(), choice.options.end(),
                            [&](InstanceId o) { return s.done(o) != nullptr; });
    if (choice.required && !made) f.missing.push_back(s.c.describe(choice));
  }
  for (std::size_t n = 0; n < s.occurrences.size(); ++n) {
    const Occurrence& o = s.occurrences[n];
    const auto& members = s.model.unit(o.unit).members;
    if (!o.instance || members.size() < 2 || !s.c.instance(*o.instance).required)
      continue;
    if (inside && n + 1 == s.occurrences.size()) continue;
    const bool numbered = s.c.instance(*o.instance).id.find('#') != std::string::npos;
    for (std::size_t m = 0; m < members.size(); ++m) {
      if (s.times(o.unit, m) < o.k)
        f.missing.push_back(members[m] + (numbered ? "#" + std::to_string(o.k) : ""));
    }
  }
}

// The primitive step whose amount took the piece beyond `highest`: the
// sequence was right until then.
std::size_t step_over(const Piece& piece, const Amount& highest) {
  Amount total;
  for (const auto& [step, amount] : piece.parts) {
    total += amount;
    if (total > highest) return step;
  }
  return piece.parts.back().first;
}

// Each member's total against the range the demonstrations reached; the
// last step below every total seen is pending. A total over the range is
// wrong from the step that went over it.
void check_amounts(const Sequence& s, CheckFindings& f) {
  for (const Occurrence& o : s.occurrences) {
    if (!o.instance) continue;
    const Instance& instance = s.c.instance(*o.instance);
    for (std::size_t m = 0; m < o.members; ++m) {
      const Piece& piece = s.pieces()[o.first + m];
      const Amount& actual = piece.total;
      if (actual == instance.totals[m]) continue;
      bool last = o.first + m + 1 == s.pieces().size();
      bool pending = last && actual < instance.lowest[m];
      bool seen = instance.lowest[m] <= actual && actual <= instance.highest[m];
      if (seen && !pending) continue;  // a note: "usually ..."
      f.amounts.push_back(OracleAmount{instance.id, s.model.unit(o.unit).members[m],
                                       instance.totals[m], actual,
                                       actual > instance.highest[m]
                                           ? step_over(piece, instance.highest[m])
                                           : piece.step,
                                       pending});
    }
  }
}

void note_error(CheckFindings& f, std::size_t step) {
  if (!f.first_error || step < *f.first_error) f.first_error = step;
}

CheckFindings generalize(const Model& model, const Constraints& c,
                         const std::vector<Step>& steps) {
  Sequence s{model, c, oracle_normalize(model, steps), {}};
  s.occurrences = group(model, c, s.pieces());
  CheckFindings f;
  f.mode = Mode::generalize;
  f.steps = steps.size();
  check_precedence(s, f);
  check_habits(s, f);
  check_fixed_positions(s, f);
  check_strict_sequences(s, f);
  check_extra(s, f);
  const bool inside = ends_inside(s);
  check_missing(s, f, inside);
  check_amounts(s, f);
  bool pending = inside || std::any_of(f.amounts.begin(), f.amounts.end(),
                                       [](const OracleAmount& a) { return a.pending; });
  f.consistent = f.broken.empty() && f.extra.empty() &&
                 std::all_of(f.amounts.begin(), f.amounts.end(),
                             [](const OracleAmount& a) { return a.pending; });
  f.complete = f.missing.empty() && !pending;
  for (const auto& b : f.broken) note_error(f, b.step);
  for (const auto& e : f.extra) note_error(f, e.second);
  for (const auto& a : f.amounts) {
    if (!a.pending) note_error(f, a.step);
  }
  return f;
}

// ---- imitate: the longest prefix some demonstration starts with ------------

CheckFindings imitate(const Model& model, const std::vector<Step>& steps) {
  CheckFindings f;
  f.mode = Mode::imitate;
  f.steps = steps.size();
  std::vector<std::vector<UnitId>> demos;
  for (const UnitSequence& d : model.normalized().demonstrations) {
    std::vector<UnitId> units;
    for (const UnitStep& step : d) units.push_back(step.unit);
    demos.push_back(std::move(units));
  }
  auto begin_with = [&](const std::vector<UnitId>& history) {
    std::vector<std::size_t> out;
    for (std::size_t d = 0; d < demos.size(); ++d) {
      if (demos[d].size() >= history.size() &&
          std::equal(history.begin(), history.end(), demos[d].begin()))
        out.push_back(d + 1);
    }
    return out;
  };
  // Removed and undemonstrated behaviors are ignored alike here.
  const std::vector<Piece> pieces = oracle_normalize(model, steps).pieces;
  std::vector<UnitId> history;
  std::size_t in_unit = 0;  // members of the last unit still expected
  f.followed = steps.size();
  for (const Piece& p : pieces) {
    bool fits = false;
    if (in_unit > 0) {
      const std::size_t size = model.unit(history.back()).members.size();
      fits = p.where.unit == history.back() && p.where.member == size - in_unit;
      if (fits) --in_unit;
    } else if (p.where.member == 0) {
      history.push_back(p.where.unit);
      fits = !begin_with(history).empty();
      if (!fits)
        history.pop_back();
      else
        in_unit = model.unit(p.where.unit).members.size() - 1;
    }
    if (!fits) {
      f.consistent = false;
      f.leaves = true;
      f.followed = p.step - 1;
      f.first_error = p.step;
      break;
    }
  }
  std::vector<std::size_t> following = begin_with(history);
  f.demonstrations = following.size();
  following.resize(std::min(following.size(), kFirstDemonstrations));
  f.first_demonstrations = following;
  f.complete = f.consistent && in_unit == 0 &&
               std::any_of(demos.begin(), demos.end(),
                           [&](const std::vector<UnitId>& d) { return d == history; });
  return f;
}

}  // namespace

void CheckFindings::normalize() {
  std::sort(broken.begin(), broken.end(),
            [](const OracleBroken& a, const OracleBroken& b) {
              return std::tie(a.step, a.kind, a.constraint) <
                     std::tie(b.step, b.kind, b.constraint);
            });
  std::sort(missing.begin(), missing.end());
  std::sort(extra.begin(), extra.end());
  std::sort(habits.begin(), habits.end());
  std::sort(amounts.begin(), amounts.end(),
            [](const OracleAmount& a, const OracleAmount& b) {
              return std::tie(a.step, a.instance, a.behavior) <
                     std::tie(b.step, b.instance, b.behavior);
            });
}

CheckFindings oracle_check(const std::shared_ptr<const Model>& model,
                           const Constraints& c, const std::vector<Step>& steps,
                           Mode mode) {
  CheckFindings f =
      mode == Mode::generalize ? generalize(*model, c, steps) : imitate(*model, steps);
  f.normalize();
  return f;
}

CheckFindings findings_of(const CheckReport& r) {
  CheckFindings f{.mode = r.mode(),
                  .steps = r.steps,
                  .consistent = r.consistent,
                  .complete = r.complete,
                  .first_error = r.first_error};
  if (const auto* g = std::get_if<GeneralizeFindings>(&r.findings)) {
    for (const auto& b : g->broken)
      f.broken.push_back(OracleBroken{b.kind, b.constraint, b.step, b.strength});
    f.missing = g->missing;
    f.extra = g->extra;
    // "step N: breaks X before Y, a habit, not a mistake: why"
    static const std::regex habit(
        "^step ([0-9]+): breaks (.+?), a habit, not a mistake: ");
    for (const std::string& note : r.notes) {
      std::smatch m;
      if (std::regex_search(note, m, habit))
        f.habits.emplace_back(m[2].str(), std::stoul(m[1].str()));
    }
    for (const auto& a : g->amounts)
      f.amounts.push_back(
          OracleAmount{a.instance, a.behavior, a.target, a.actual, a.step, a.pending});
  } else {
    const ImitateFindings& i = r.imitate();
    f.followed = i.followed;
    f.demonstrations = i.demonstrations;
    f.first_demonstrations = i.first_demonstrations;
    f.leaves = !i.leaves.empty();
  }
  f.normalize();
  return f;
}

std::string describe(const CheckFindings& f) {
  std::ostringstream out;
  out << (f.mode == Mode::generalize ? "generalize" : "imitate") << " steps " << f.steps
      << " consistent " << f.consistent << " complete " << f.complete << " first_error "
      << (f.first_error ? std::to_string(*f.first_error) : "-");
  for (const auto& b : f.broken)
    out << "\n  broken " << to_string(b.kind) << " '" << b.constraint << "' at " << b.step
        << " (" << b.strength << ")";
  for (const auto& m : f.missing) out << "\n  missing " << m;
  for (const auto& e : f.extra) out << "\n  extra " << e.first << " at " << e.second;
  for (const auto& h : f.habits) out << "\n  habit " << h.first << " at " << h.second;
  for (const auto& a : f.amounts)
    out << "\n  amount " << a.instance << " " << a.behavior << " " << a.target.to_string()
        << " -> " << a.actual.to_string() << " at " << a.step
        << (a.pending ? " pending" : "");
  if (f.mode == Mode::imitate)
    out << "\n  followed " << f.followed << " of " << f.demonstrations << " leaves "
        << f.leaves;
  return out.str();
}

}  // namespace precon::test
