#include "precon/learn/questions.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "learn/order_evidence.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/task/event_log.hpp"
#include "util/strings.hpp"

namespace precon {

const char* question_kind_name(QuestionKind kind) {
  switch (kind) {
    case QuestionKind::preconditions:
      return "preconditions";
    case QuestionKind::required:
      return "required";
    case QuestionKind::alternatives:
      return "alternatives";
    case QuestionKind::category:
      return "category";
  }
  return "preconditions";
}

double doubt(double p) { return std::max(0.0, 1 - std::abs(2 * p - 1)); }

namespace {

// "Ha and Tu", "L, M and N".
std::string listed(const std::vector<std::string>& names, const char* last) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? last : ", ";
    out += names[i];
  }
  return out;
}

}  // namespace

std::string Question::text() const {
  if (kind == QuestionKind::required) return "Is " + behavior + " needed every time?";
  if (kind == QuestionKind::category)
    return "Would " + object + " do as " + behavior + "'s " + parameter + "?";
  if (kind == QuestionKind::alternatives)
    return "Are " + listed(options, " and ") + " alternatives?";
  return "What must be done before " + behavior + "?";
}

std::vector<std::string> Question::evidence() const {
  std::vector<std::string> out;
  if (kind == QuestionKind::required) {
    out.push_back(behavior + " is in " + std::to_string(demonstrations) + " of " +
                  std::to_string(of) + " demonstrations");
    return out;
  }
  if (kind == QuestionKind::category) {
    out.push_back(behavior + "'s " + parameter + " was given " + listed(seen, " and ") +
                  " (the values seen)");
    for (std::size_t h = 0; h < hypotheses.size(); ++h)
      out.push_back(hypotheses[h] + ": probability " + strength_text(hypothesis_weights[h]) +
                    (hypothesis_takes[h] ? ", with " : ", without ") + object);
    out.push_back(object + " would do with probability " + strength_text(probability));
    return out;
  }
  if (kind == QuestionKind::alternatives) {
    std::string counts;
    for (std::size_t i = 0; i < option_instances.size(); ++i) {
      counts += i == 0 ? "" : i + 1 == option_instances.size() ? " and " : ", ";
      counts += option_instances[i] + " in " + std::to_string(option_demonstrations[i]);
    }
    out.push_back(counts + " of " + std::to_string(of) +
                  " demonstrations, never two of them in one, in the same place");
    out.push_back(learned_choice ? "the demonstrations make them a choice (" +
                                       listed(option_instances, " or ") + ")"
                                 : "not a choice of the model (an option is in another "
                                   "choice)");
    out.push_back("alternatives with probability " + strength_text(probability) +
                  ", independent with " + strength_text(1 - probability));
    return out;
  }
  if (candidates.empty())
    out.push_back("no demonstration did anything before " + behavior);
  for (const auto& c : candidates) {
    if (c.in_sequence) {
      out.push_back(c.behavior + " right before " + behavior + " in all " +
                    std::to_string(c.holds) + " demonstrations with " + instance +
                    " (a strict sequence, strength " + strength_text(c.strength) + ")");
      continue;
    }
    out.push_back(c.instance + " before " + instance + " in " + std::to_string(c.holds) +
                  " of " + std::to_string(c.together) + " demonstrations with both (" +
                  (c.required ? "required" : "a habit") + ", strength " +
                  strength_text(c.strength) + ")");
  }
  return out;
}

namespace {

// A later member Y of a generalized behavior: always done right after the
// member before it, which may be a habit. The answer decides that link
// (its strength is the strict sequence's) and, if it is cut, every order
// into the unit for Y too: the first member's candidates.
void inner_member_questions(const Model& model, const Constraints& c, InstanceId y,
                            const Question& first, std::vector<Question>& out) {
  const Instance& instance = c.instance(y);
  const Unit& unit = model.unit(instance.unit);
  const double link = c.sequence_strength(instance.unit);
  for (std::size_t m = 1; m < unit.members.size(); ++m) {
    if (model.told().preconditions_of(unit.members[m]) != nullptr) continue;
    Question q = first;
    q.behavior = unit.members[m];
    q.candidates.insert(
        q.candidates.begin(),
        QuestionCandidate{unit.members[m - 1], instance.id, instance.demonstrations,
                          instance.demonstrations, link,
                          link >= c.confidence().to_double(), true, true});
    q.score = doubt(link);
    q.decides = 1;
    out.push_back(std::move(q));
  }
}

// What the answer about Y decides of the order x before Y: its own
// evidence. An order that fixed positions imply (x always 1st) is as strong
// as they are, but not into an instance whose preconditions were told, so
// the answer overrides that strength; its doubt is that of the order's own
// counts and chance.
double decided_strength(const Constraints& c, const Precedence& p) {
  if (!p.by_position || !p.chance) return p.strength;
  return detail::order_strength(p.holds, p.together - p.holds, *p.chance, c.order_support());
}

// "What must be done before Y?" for Y's first occurrence: it decides every
// candidate order into it, each weighted by its doubt. Orders within Y's
// unit are its strict sequence, decided already.
std::vector<Question> precondition_questions(const Model& model, const Constraints& c) {
  const std::size_t n = c.instances().size();
  std::vector<std::vector<const Precedence*>> into(n);
  for (const auto* list : {&c.precedence(), &c.habitual()}) {
    for (const Precedence& p : *list) {
      if (c.instance(p.before).unit != c.instance(p.after).unit)
        into[p.after].push_back(&p);
    }
  }
  // The task graph's edges (drawn or left out): what the score counts.
  std::set<std::pair<InstanceId, InstanceId>> graph_edges;
  for (const Precedence& p : c.covering_candidates())
    graph_edges.emplace(p.before, p.after);
  auto covering = [&](InstanceId x, InstanceId y) {
    return graph_edges.count({x, y}) != 0;
  };
  std::vector<Question> out;
  for (InstanceId y = 0; y < n; ++y) {
    const Instance& instance = c.instance(y);
    if (instance.occurrence != 1 || instance.demonstrations == 0) continue;
    Question q;
    q.kind = QuestionKind::preconditions;
    q.behavior = model.unit(instance.unit).members.front();
    q.instance = instance.id;
    std::vector<const Precedence*> candidates = into[y];
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Precedence* a, const Precedence* b) {
                       return a->strength > b->strength;
                     });
    for (const Precedence* p : candidates) {
      const Instance& x = c.instance(p->before);
      const bool covers = covering(p->before, y);
      q.candidates.push_back(QuestionCandidate{
          model.unit(x.unit).members.back(), x.id, p->holds, p->together, p->strength,
          p->strength >= c.confidence().to_double(), covers});
      if (covers) q.score += doubt(decided_strength(c, *p));
      if (p->strength < 1) ++q.decides;
    }
    if (!instance.preconditions_told) out.push_back(q);
    inner_member_questions(model, c, y, q, out);
  }
  return out;
}

// "Is Y needed every time?": the probability that it is, by the rule of
// succession over the demonstrations that have it, (s + 1) / (n + 2).
std::vector<Question> required_questions(const Model& model, const Constraints& c) {
  const std::size_t everyone = c.demonstrations().size();
  std::vector<Question> out;
  for (const Instance& instance : c.instances()) {
    if (instance.occurrence != 1 || instance.required_told ||
        instance.demonstrations == 0)
      continue;
    // An option of told alternatives is optional: one of them each time.
    if (instance.choice && c.choices()[*instance.choice].told) continue;
    Question q;
    q.kind = QuestionKind::required;
    q.behavior = model.unit(instance.unit).members.front();
    q.instance = instance.id;
    q.demonstrations = instance.demonstrations;
    q.of = everyone;
    q.decides = 1;
    q.score = doubt(static_cast<double>(instance.demonstrations + 1) /
                    static_cast<double>(everyone + 2));
    out.push_back(std::move(q));
  }
  return out;
}

// "Are L and M alternatives?" about the options (instances, ascending).
Question alternatives_question(const Model& model, const Constraints& c,
                               const std::vector<InstanceId>& options, bool learned) {
  Question q;
  q.kind = QuestionKind::alternatives;
  q.of = c.demonstrations().size();
  q.learned_choice = learned;
  for (InstanceId o : options) {
    const Instance& instance = c.instance(o);
    q.options.push_back(model.unit(instance.unit).members.front());
    q.option_instances.push_back(instance.id);
    q.option_demonstrations.push_back(instance.demonstrations);
    q.demonstrations += instance.demonstrations;  // never two in one
  }
  q.behavior = q.options.front();
  q.instance = q.option_instances.front();
  q.probability = alternatives_probability(q.option_demonstrations, q.of);
  q.decides = 1;
  q.score = doubt(q.probability);
  return q;
}

// Every choice the demonstrations make (not told), and every other pair
// that could be one (Constraints::exclusive_pairs: never together, a place
// in common) outside a common learned choice. What was told is no longer a
// candidate: a told choice's options are in no pair, a told not_alternatives
// pair is not exclusive.
std::vector<Question> alternatives_questions(const Model& model, const Constraints& c) {
  std::vector<Question> out;
  for (const Choice& choice : c.choices())
    if (!choice.told) out.push_back(alternatives_question(model, c, choice.options, true));
  for (const auto& [a, b] : c.exclusive_pairs()) {
    const auto& ca = c.instance(a).choice;
    if (ca && ca == c.instance(b).choice) continue;
    out.push_back(alternatives_question(model, c, {a, b}, false));
  }
  return out;
}

// "Would red_toy do as Clean's toy?" for each object parameter whose
// category's consistent hypotheses disagree on an object (its
// LearnedParameter::ask, learned with the told objects, which are not asked
// again: every hypothesis takes them in or leaves them out).
std::vector<Question> category_questions(const Model& model) {
  std::vector<Question> out;
  if (!model.has_parameters()) return out;
  const Task& task = model.build_task();
  const ParameterModel parameters = learn_parameters(task);
  for (const LearnedParameter& learned : parameters.parameters) {
    if (!learned.ask) continue;
    const CategoryAsk& ask = *learned.ask;
    Question q;
    q.kind = QuestionKind::category;
    q.behavior = learned.behavior;
    q.instance = learned.behavior;
    q.parameter = learned.name;
    q.object = ask.object;
    q.seen = learned.seen;
    Attributes declared;
    if (const BehaviorSpec* spec = task.catalogue.find(learned.behavior)) {
      for (const ParameterSpec& p : spec->parameters)
        if (p.name == learned.name) declared = p.category;
    }
    const auto object = std::find_if(task.objects.begin(), task.objects.end(),
                                     [&](const WorldObject& o) { return o.name == ask.object; });
    for (std::size_t h = 0; h < ask.hypotheses.size(); ++h) {
      q.hypotheses.push_back(describe_category(task, ask.hypotheses[h], declared));
      q.hypothesis_weights.push_back(ask.weights[h]);
      q.hypothesis_takes.push_back(object != task.objects.end() &&
                                   in_category(object->attributes, ask.hypotheses[h]));
    }
    q.probability = ask.yes;
    q.decides = 1;
    q.score = doubt(ask.yes);
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace

double alternatives_probability(const std::vector<std::size_t>& counts, std::size_t n) {
  std::size_t with = 0;
  for (std::size_t k : counts) with += k;
  if (with > n || counts.empty()) return 0;
  auto lg = [](std::size_t x) { return std::lgamma(static_cast<double>(x)); };
  const std::size_t k = counts.size();
  // Exclusive: Gamma(k + 1) / Gamma(n + k + 1) * prod Gamma(n_i + 1) * Gamma(none + 1).
  double exclusive = lg(k + 1) - lg(n + k + 1) + lg(n - with + 1);
  // Independent: prod Beta(n_i + 1, n - n_i + 1).
  double independent = 0;
  for (std::size_t ni : counts) {
    exclusive += lg(ni + 1);
    independent += lg(ni + 1) + lg(n - ni + 1) - lg(n + 2);
  }
  return 1 / (1 + std::exp(independent - exclusive));
}

std::vector<Question> questions(const Model& model, const Constraints& c) {
  std::vector<Question> out = precondition_questions(model, c);
  for (auto* more : {&required_questions, &alternatives_questions}) {
    std::vector<Question> asked = (*more)(model, c);
    out.insert(out.end(), std::make_move_iterator(asked.begin()),
               std::make_move_iterator(asked.end()));
  }
  std::vector<Question> asked = category_questions(model);
  out.insert(out.end(), std::make_move_iterator(asked.begin()),
             std::make_move_iterator(asked.end()));
  std::stable_sort(out.begin(), out.end(), [](const Question& a, const Question& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.kind != b.kind) return a.kind < b.kind;
    if (a.behavior != b.behavior) return a.behavior < b.behavior;
    if (a.options != b.options) return a.options < b.options;
    return a.parameter < b.parameter;
  });
  return out;
}

ToldFacts category_answer(const Question& q, bool fits, const Location& where) {
  ToldFacts told;
  ToldObjects entry{ToldName{q.behavior + "." + q.parameter, where},
                    {ToldName{q.object, where}}};
  (fits ? told.fits : told.does_not_fit).push_back(std::move(entry));
  return told;
}

std::vector<ToldBreak> told_breaks(const Model& model, std::size_t limit,
                                   std::size_t* total) {
  const ToldFacts& told = model.told();
  std::vector<ToldBreak> out;
  std::size_t count = 0;
  if (total != nullptr) *total = 0;
  if (told.preconditions.empty() && told.required.empty() && told.alternatives.empty() &&
      told.does_not_fit.empty())
    return out;
  // A step given an object told not to fit its parameter (issue 36).
  const Task* task = told.does_not_fit.empty() ? nullptr : &model.build_task();
  const Catalogue& catalogue = model.catalogue();
  const EventLog& log = model.event_log();
  constexpr std::size_t kNever = static_cast<std::size_t>(-1);
  // Per behavior (catalogue index), the first step of this demonstration
  // that does it.
  std::vector<std::size_t> first(catalogue.behaviors().size(), kNever);
  auto index = [&](const std::string& id) { return *catalogue.index_of(id); };
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    auto steps = log.demonstration(d);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      std::uint32_t b = log.symbol(steps[i]).behavior;
      if (first[b] == kNever) first[b] = i;
    }
    auto report = [&](std::string fact, std::string what) {
      ++count;
      if (out.size() < limit)
        out.push_back(ToldBreak{d, log.line(d), std::move(fact), std::move(what)});
    };
    for (const auto& p : told.preconditions) {
      const std::size_t y = first[index(p.behavior.id)];
      if (y == kNever) continue;
      for (const auto& x : p.needs) {
        const std::size_t at = first[index(x.id)];
        if (at == kNever || at > y)
          report(p.behavior.id + " needs " + x.id, p.behavior.id + " at step " +
                                                       std::to_string(y + 1) +
                                                       " with no " + x.id + " before it");
      }
    }
    for (const auto& r : told.required) {
      if (first[index(r.id)] == kNever)
        report(r.id + " is needed every time", "no " + r.id);
    }
    for (const auto& group : told.alternatives) {
      std::vector<std::string> done;
      for (const auto& b : group.behaviors)
        if (first[index(b.id)] != kNever) done.push_back(b.id);
      if (done.size() < 2) continue;
      std::vector<std::string> all;
      for (const auto& b : group.behaviors) all.push_back(b.id);
      report(listed(all, " or ") + " are alternatives",
             (done.size() == 2 ? "both " : "") + listed(done, " and "));
    }
    if (task != nullptr && d < task->demonstrations.size()) {
      const auto& demo = task->demonstrations[d].steps;
      for (std::size_t i = 0; i < demo.size(); ++i) {
        for (const Argument& argument : demo[i].arguments) {
          const ToldObjects* out_of =
              told.does_not_fit.find(demo[i].behavior + "." + argument.name);
          if (out_of == nullptr) continue;
          for (const ToldName& object : out_of->objects) {
            if (object.id == argument.value)
              report(object.id + " would not do as " + demo[i].behavior + "'s " +
                         argument.name,
                     demo[i].behavior + "(" + argument.name + "=" + argument.value +
                         ") at step " + std::to_string(i + 1));
          }
        }
      }
    }
    for (std::uint32_t s : steps) first[log.symbol(s).behavior] = kNever;
  }
  if (total != nullptr) *total = count;
  return out;
}

}  // namespace precon
