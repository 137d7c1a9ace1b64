#include "exec/evaluate.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <span>
#include <utility>

#include "learn/merge.hpp"
#include "learn/prefix_index.hpp"
#include "learn/shard.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/check.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/parameters.hpp"
#include "precon/util/error.hpp"
#include "util/strings.hpp"
#include "util/tuple_set.hpp"

#if defined(__GLIBC__)
#endif

namespace precon {

std::string_view to_string(RejectionKind kind) {
  switch (kind) {
    case RejectionKind::precedence:
      return "precedence";
    case RejectionKind::strict_sequence:
      return "strict_sequence";
    case RejectionKind::fixed_position:
      return "fixed_position";
    case RejectionKind::missing:
      return "missing";
    case RejectionKind::extra:
      return "extra";
    case RejectionKind::amount:
      return "amount";
    case RejectionKind::incomplete:
      return "incomplete";
    case RejectionKind::diverged:
      return "diverged";
  }
  throw InternalError("unknown rejection kind");
}

std::optional<RejectionKind> parse_rejection_kind(std::string_view text) {
  return parse_name(
      text, {RejectionKind::precedence, RejectionKind::strict_sequence,
             RejectionKind::fixed_position, RejectionKind::missing, RejectionKind::extra,
             RejectionKind::amount, RejectionKind::incomplete, RejectionKind::diverged});
}

std::string_view to_string(Sufficiency s) {
  switch (s) {
    case Sufficiency::enough:
      return "enough";
    case Sufficiency::show_more:
      return "show_more";
    case Sufficiency::plateau:
      return "plateau";
  }
  throw InternalError("unknown sufficiency");
}

std::string_view to_string(Trend t) {
  switch (t) {
    case Trend::rises:
      return "rises";
    case Trend::flat:
      return "flat";
    case Trend::falls:
      return "falls";
  }
  throw InternalError("unknown trend");
}

Amount ModeSummary::acceptance() const {
  return Amount(static_cast<std::int64_t>(accepted), static_cast<std::int64_t>(of));
}

Amount CurvePoint::acceptance(Mode mode) const {
  return Amount(static_cast<std::int64_t>(accepted[mode]),
                static_cast<std::int64_t>(checked.size()));
}

std::vector<std::size_t> evenly_spaced(std::size_t n, std::size_t k) {
  std::vector<std::size_t> out;
  if (n <= k) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  // n > k, so consecutive values differ by at least 1: no duplicates.
  for (std::size_t i = 0; i < k; ++i) out.push_back(i * n / k);
  return out;
}

std::vector<std::size_t> curve_sizes(std::size_t n, std::size_t points) {
  std::vector<std::size_t> out;
  if (n < 2) return out;
  if (n - 1 <= points) {
    for (std::size_t size = 1; size < n; ++size) out.push_back(size);
    return out;
  }
  // Rounded to the nearest: N-2 > points-1, so the values strictly increase.
  const std::size_t steps = points - 1;
  for (std::size_t i = 0; i < points; ++i)
    out.push_back(1 + (i * (n - 2) + steps / 2) / steps);
  return out;
}

Task task_with(const Task& task, const std::vector<std::size_t>& keep) {
  // The whole task's catalogue, so that a behavior only the held-out
  // demonstration has is still known (and its amounts allowed).
  Task out = header_of(task);
  out.demonstrations.reserve(keep.size());
  for (std::size_t d : keep) out.demonstrations.push_back(task.demonstrations.at(d));
  return out;
}

namespace {

std::optional<RejectionKind> kind_of(ConstraintKind kind) {
  return parse_rejection_kind(to_string(kind));
}

// "St#2 total 5"; a generalized behavior's member is named: "B+E: E total 2".
std::string amount_constraint(const AmountDifference& a) {
  bool own = a.instance == a.behavior || a.instance.starts_with(a.behavior + "#");
  return a.instance + (own ? "" : ": " + a.behavior) + " total " + a.target.to_string();
}

// The check's "step 3: E(2) fits no demonstration ..." without "step 3: ",
// so that held-out demonstrations leaving at different steps for the same
// reason count together.
std::string without_step(const std::string& leaves) {
  if (!leaves.starts_with("step ")) return leaves;
  auto colon = leaves.find(": ");
  return colon == std::string::npos ? leaves : leaves.substr(colon + 2);
}

// "does E before Sa" for the broken "Sa before E"; "does not do B 5th" for
// "B always 5th": what the demonstration did, not the rule it broke.
std::string did_instead(RejectionKind kind, const std::string& constraint) {
  constexpr std::string_view kBefore = " before ";
  constexpr std::string_view kAlways = " always ";
  if (kind == RejectionKind::precedence) {
    auto at = constraint.find(kBefore);
    if (at != std::string::npos)
      return "does " + constraint.substr(at + kBefore.size()) + " before " +
             constraint.substr(0, at);
  }
  if (kind == RejectionKind::fixed_position) {
    auto at = constraint.find(kAlways);
    if (at != std::string::npos)
      return "does not do " + constraint.substr(0, at) + " " +
             constraint.substr(at + kAlways.size());
  }
  return "breaks " + constraint;
}

std::vector<std::string> split_on(const std::string& text, std::string_view separator) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (auto at = text.find(separator); at != std::string::npos;
       at = text.find(separator, from)) {
    out.push_back(text.substr(from, at - from));
    from = at + separator.size();
  }
  out.push_back(text.substr(from));
  return out;
}

// Whether `part` ("P+W+R", "St", "St#2") names `behavior`.
bool names(const std::string& part, const std::string& behavior) {
  for (const auto& member : split_on(part, "+")) {
    if (member == behavior || member.starts_with(behavior + "#")) return true;
  }
  return false;
}

// "does St at step 1 without F right before it" for "F → St" broken there,
// "does X at step 2 inside A → B" for an interruption by another behavior.
std::string did_in_sequence(const BrokenConstraint& b, const std::vector<Step>& steps) {
  if (b.step == 0 || b.step > steps.size()) return "breaks " + b.constraint;
  const std::string& done = steps[b.step - 1].behavior;
  const std::string at = "does " + done + " at step " + std::to_string(b.step);
  std::vector<std::string> parts = split_on(b.constraint, " → ");
  for (std::size_t i = 1; i < parts.size(); ++i) {
    if (names(parts[i], done))
      return at + " without " + parts[i - 1] + " right before it";
  }
  return at + " inside " + b.constraint;
}

// "does St in total 3 where the others did 1".
std::string did_amount(const AmountDifference& a) {
  bool own = a.instance == a.behavior || a.instance.starts_with(a.behavior + "#");
  return "does " + (own ? a.instance : a.behavior + " (in " + a.instance + ")") +
         " in total " + a.actual.to_string() + " where the others did " +
         a.target.to_string();
}

void add_reason(std::vector<Rejection>& reasons, RejectionKind kind, std::string what,
                std::string did) {
  Rejection r{kind, std::move(what), std::move(did)};
  if (std::find(reasons.begin(), reasons.end(), r) == reasons.end())
    reasons.push_back(std::move(r));
}

std::vector<Rejection> reasons_of(const CheckReport& report,
                                  const std::vector<Step>& steps,
                                  std::vector<Rejection> out = {}) {
  if (const auto* found = std::get_if<ImitateFindings>(&report.findings)) {
    if (!report.consistent)
      add_reason(out, RejectionKind::diverged, without_step(found->leaves),
                 "leaves the demonstrated histories");
  } else {
    const GeneralizeFindings& r = report.generalize();
    for (const auto& b : r.broken) {
      auto kind = kind_of(b.kind);
      if (!kind) throw InternalError("a constraint kind without a rejection kind");
      add_reason(out, *kind, b.constraint,
                 *kind == RejectionKind::strict_sequence
                     ? did_in_sequence(b, steps)
                     : did_instead(*kind, b.constraint));
    }
    for (const auto& [what, step] : r.extra)
      add_reason(out, RejectionKind::extra, what, "does " + what);
    for (const auto& m : r.missing)
      add_reason(out, RejectionKind::missing, m, "does no " + m);
    // Pending ones too: a whole demonstration that ends below a target is
    // short of it.
    for (const auto& a : r.amounts)
      add_reason(out, RejectionKind::amount, amount_constraint(a), did_amount(a));
  }
  if (out.empty()) {
    add_reason(out, RejectionKind::incomplete, "ends before the task is complete",
               "ends before the task is complete");
  }
  return out;
}

// The model's demonstrations `keep` (0-based, in that order) as a task of
// its own, straight from the event log: the whole task's header (so that a
// behavior only a left-out demonstration has is still known, and its
// amounts allowed) and each symbol interned where it is first used, as
// event_log_of interns the task's steps. Learning it is learning
// task_with(model.build_task(), keep), without a Step per step.
// A quantified behavior's object left out or done twice (check_arguments),
// as a reason of its own: the rule broken, "Put for every toy" ("Put once
// for every toy"), the same for every held-out demonstration that breaks it
// (summarize counts them together), and what it did ("leaves duck out").
// The other argument problems are the predictions' (eval's parameters
// section), not the acceptance's.
std::optional<Rejection> quantifier_reason(const ArgumentProblem& problem) {
  const bool left_out = problem.kind == ArgumentProblemKind::left_out;
  if (!left_out && problem.kind != ArgumentProblemKind::done_twice) return std::nullopt;
  // The message ends in check's "... is done for every yellow toy".
  constexpr std::string_view kEvery = "every ";
  const auto at = problem.message.rfind(kEvery);
  const std::string category = at == std::string::npos
                                   ? problem.parameter
                                   : problem.message.substr(at + kEvery.size());
  if (left_out)
    return Rejection{RejectionKind::missing, problem.behavior + " for every " + category,
                     "leaves " + problem.value + " out"};
  return Rejection{RejectionKind::extra, problem.behavior + " once for every " + category,
                   "does " + problem.behavior + " for " + problem.value + " twice"};
}

// How generalize judges `demo` when the fold learned quantifiers: its
// counts of a quantified behavior are the fold's quantifiers' in the
// demonstration's own scene (Checker::quantify), so one that does every
// object of the category is accepted whatever their number, and one that
// leaves one out (or does one twice) is rejected for it.
Verdict judge_quantified(const std::shared_ptr<const Model>& model,
                         const std::shared_ptr<const Constraints>& c,
                         const ParameterModel& parameters, const Task& header,
                         const Demonstration& demo) {
  Checker checker(model, c, Mode::generalize);
  checker.quantify(parameters);
  CheckReport r = checker.check(demo.steps);
  std::vector<Rejection> problems;
  for (const ArgumentProblem& p :
       check_arguments(parameters, header, demo.steps, demo.states)) {
    std::optional<Rejection> reason = quantifier_reason(p);
    if (!reason) continue;
    if (p.kind == ArgumentProblemKind::left_out) {
      r.complete = false;
    } else {
      r.consistent = false;
      if (!r.first_error || p.step + 1 < *r.first_error) r.first_error = p.step + 1;
    }
    if (std::find(problems.begin(), problems.end(), *reason) == problems.end())
      problems.push_back(std::move(*reason));
  }
  Verdict v;
  v.accepted = r.consistent && r.complete;
  v.first_error = r.first_error;
  if (!v.accepted) v.reasons = reasons_of(r, demo.steps, std::move(problems));
  return v;
}

LoggedTask logged_with(const Model& model, const std::vector<std::size_t>& keep) {
  const EventLog& log = model.event_log();
  LoggedTask out{model.header(), {}};
  std::size_t steps = 0;
  for (std::size_t d : keep) steps += log.demonstration(d).size();
  out.log.reserve_steps(steps, keep.size());
  constexpr std::uint32_t kUnseen = 0xFFFFFFFFu;
  std::vector<std::uint32_t> symbols(log.symbol_count(), kUnseen);
  for (std::size_t d : keep) {
    for (std::uint32_t s : log.demonstration(d)) {
      std::uint32_t& symbol = symbols[s];
      if (symbol == kUnseen)
        symbol = out.log.intern(log.symbol(s).behavior, log.symbol(s).amount);
      out.log.push(symbol);
    }
    out.log.end_demonstration(log.line(d));
  }
  return out;
}

// Demonstration d as steps, located as Model::build_task locates them:
// only the ones checked are ever built.
std::vector<Step> steps_of(const Model& model, std::size_t d) {
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  std::vector<Step> steps;
  steps.reserve(log.demonstration(d).size());
  for (std::uint32_t s : log.demonstration(d)) {
    const Symbol& symbol = log.symbol(s);
    steps.push_back(Step{behaviors[symbol.behavior].id, symbol.amount,
                         Location{model.header().source, log.line(d), 0}});
  }
  return steps;
}

// Demonstrations [from, to) of the model as a task of their own (see
// logged_with).
LoggedTask logged_range(const Model& model, std::size_t from, std::size_t to) {
  std::vector<std::size_t> keep;
  for (std::size_t d = from; d < to; ++d) keep.push_back(d);
  return logged_with(model, keep);
}

std::vector<std::string> removed_behaviors(const std::vector<Removal>& removed) {
  std::vector<std::string> out;
  for (const auto& r : removed) out.push_back(r.behavior);
  return out;
}

// What a unit log is written from: each unit's ID and members (the counts
// of demonstrations are the log's, not its input).
bool same_units(const std::vector<Unit>& a, const std::vector<Unit>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const Unit& x, const Unit& y) {
                      return x.id == y.id && x.members == y.members;
                    });
}

bool same_behaviors(const Catalogue& a, const Catalogue& b) {
  return std::equal(
      a.behaviors().begin(), a.behaviors().end(), b.behaviors().begin(),
      b.behaviors().end(),
      [](const BehaviorSpec& x, const BehaviorSpec& y) { return x.id == y.id; });
}

// The model's demonstrations cut into blocks (at every held-out
// demonstration and every size of the learning curve), each learned as a
// shard of learn/shard.hpp: a fold is a run of whole blocks, and learning
// it is assembling their shards (assemble_shards gives exactly what
// Model::learn gives for the blocks' demonstrations in order), so what a
// block contributes to normalization is found once, not once per fold:
// relevance's counts always; its neighbour table, unit log and constraint
// statistics under the plan and units of all the demonstrations, which are
// the fold's unless the fold removes other behaviors or finds other units
// (a behavior at relevance's threshold, a generalized behavior only the
// held-out demonstration broke), when the fold's blocks are counted again
// under its own. With the model's own units a block's unit log is the
// model's cut at the block (a view), and the choice evidence and the
// options' places of the folds that are the first few demonstrations or
// all but one are read off sightings made in one pass over the model
// (learn/normalize.hpp's ChoiceSightings, util/tuple_set.hpp's
// TupleSightings). What is left per fold is the plan, the views of the
// prefix index and instances, and the constraints.
// A fold's model, and its demonstrations as instances when they are known
// without counting them again (Constraints::learn with them given).
struct FoldModel {
  Model model;
  std::optional<InstanceLog> instances;
  // With the instances: where the optional ones stand in its blocks.
  std::optional<Constraints::ChoicePlaces> places;
};

class Blocks {
 public:
  // `cuts`: increasing, the first 0 and the last the number of
  // demonstrations; block i is [cuts[i], cuts[i+1]).
  // `model` is the model of all the demonstrations (`shared`, shared);
  // `options`, the constraints' (model_constraints).
  Blocks(const std::shared_ptr<const Model>& shared, std::vector<std::size_t> cuts,
         const ConstraintOptions& options = {})
      : model_(*shared), cuts_(std::move(cuts)) {
    const Model& model = model_;
    for (std::size_t i = 0; i + 1 < cuts_.size(); ++i) {
      shards_.push_back(logged_range(model, cuts_[i], cuts_[i + 1]));
      // Without its choice evidence, read when first needed (plan_of).
      relevance_.push_back(relevance_counts_of(shards_.back()));
    }
    std::vector<std::size_t> every(shards_.size());
    for (std::size_t b = 0; b < every.size(); ++b) every[b] = b;
    all_ = plan_of(every);
    if (!all_) return;
    for (const auto& shard : shards_) neighbours_.push_back(neighbours_of(shard, *all_));
    ShardNeighbours merged = neighbours_.front();
    for (std::size_t i = 1; i < neighbours_.size(); ++i)
      merge_neighbours(merged, neighbours_[i]);
    units_ = units_of(merged, *all_);
    same_units_.resize(units_.size());
    for (UnitId u = 0; u < same_units_.size(); ++u) same_units_[u] = u;
    // The blocks' unit logs: views of the model's when it has these units
    // and removals (assembling the blocks is learning their
    // demonstrations, so the model's demonstrations cut at the blocks are
    // theirs), written otherwise. Each block's statistics counted over its
    // own.
    const bool model_units =
        same_units(model.units(), units_) &&
        removed_behaviors(model.removed()) == removed_behaviors(all_->removed);
    const std::shared_ptr<const UnitLog> model_log(shared, &model.unit_log());
    for (std::size_t b = 0; b < shards_.size(); ++b) {
      if (model_units) {
        unit_logs_.push_back(
            ShardUnitLog{{}, *UnitLog::range(model_log, cuts_[b], cuts_[b + 1])});
      } else {
        unit_logs_.push_back(unit_log_of(shards_[b], *all_, units_));
      }
      statistics_.push_back(Constraints::count(units_, unit_logs_[b].log));
      if (model_units) unit_logs_[b].containing = containing_of(statistics_[b]);
    }
    // All the blocks with those units: the model itself when it has them,
    // assembled from them otherwise.
    std::shared_ptr<const Model> whole = shared;
    if (!model_units) {
      std::vector<const LoggedTask*> shards;
      std::vector<const ShardUnitLog*> logs;
      for (std::size_t b = 0; b < shards_.size(); ++b) {
        shards.push_back(&shards_[b]);
        logs.push_back(&unit_logs_[b]);
      }
      whole = std::make_shared<const Model>(assemble_shards(*all_, units_, shards, logs));
    }
    // Kept with the model they are part of.
    whole_unit_log_ = std::shared_ptr<const UnitLog>(whole, &whole->unit_log());
    whole_index_ = std::shared_ptr<const PrefixIndex>(whole, &whole->prefix_index());
    edge_steps_ =
        std::make_shared<const PrefixIndex::EdgeSteps>(whole_index_->edge_steps());
    first_few_.emplace(whole_index_, edge_steps_);
    // Their constraints, from the blocks' statistics added up (which is
    // counting them at once, without a pass over the pairs again).
    whole_statistics_ = summed(every);
    auto constraints = std::make_shared<const Constraints>(
        Constraints::learn(*whole, whole_statistics_, options));
    if (whole == shared) model_constraints_ = constraints;
    whole_instances_ =
        std::shared_ptr<const InstanceLog>(constraints, &constraints->demonstrations());
    whole_required_ = constraints->required_instances();
  }

  // The model's constraints under the options given, when the blocks
  // learned them (their units are the model's); null otherwise.
  [[nodiscard]] const std::shared_ptr<const Constraints>& model_constraints() const {
    return model_constraints_;
  }

  // The block that starts at demonstration d.
  [[nodiscard]] std::size_t starting_at(std::size_t d) const {
    auto at = std::lower_bound(cuts_.begin(), cuts_.end(), d);
    if (at == cuts_.end() || *at != d) throw InternalError("no block starts there");
    return static_cast<std::size_t>(at - cuts_.begin());
  }

  // The model Model::learn gives for the demonstrations of blocks `chosen`
  // (increasing) in order, as eval learned each fold before (logged_with);
  // with its demonstrations as instances when they are a view of the whole
  // model's.
  [[nodiscard]] FoldModel learn(const std::vector<std::size_t>& chosen) const {
    std::optional<ShardPlan> plan = plan_of(chosen);
    if (!plan || !all_)
      return {Model::learn(logged_with(model_, demonstrations_of(chosen))), std::nullopt,
              std::nullopt};
    const bool same_removed =
        removed_behaviors(plan->removed) == removed_behaviors(all_->removed);
    std::vector<ShardNeighbours> own_neighbours;
    own_neighbours.reserve(same_removed ? 0 : chosen.size());  // references are kept
    auto neighbours = [&](std::size_t b) -> const ShardNeighbours& {
      if (same_removed) return neighbours_[b];
      own_neighbours.push_back(neighbours_of(shards_[b], *plan));
      return own_neighbours.back();
    };
    ShardNeighbours merged = neighbours(chosen.front());
    for (std::size_t i = 1; i < chosen.size(); ++i)
      merge_neighbours(merged, neighbours(chosen[i]));
    std::vector<Unit> units = units_of(merged, *plan);
    const bool reuse = same_removed && same_units(units, units_);
    std::vector<ShardUnitLog> own_logs;
    own_logs.reserve(reuse ? 0 : chosen.size());  // pointers into it are kept
    std::vector<const LoggedTask*> shards;
    std::vector<const ShardUnitLog*> logs;
    for (std::size_t b : chosen) {
      shards.push_back(&shards_[b]);
      if (reuse) {
        logs.push_back(&unit_logs_[b]);
      } else {
        own_logs.push_back(unit_log_of(shards_[b], *plan, units));
        logs.push_back(&own_logs.back());
      }
    }
    if (!reuse)
      return {assemble_shards(*plan, std::move(units), shards, logs), std::nullopt,
              std::nullopt};
    // The fold's demonstrations normalize as they do in the whole log: when
    // they are all but one or the first few, its unit log is a view of the
    // whole one's and its prefix index the whole one's restricted to them.
    const std::optional<PrefixIndex::Subset> subset = subset_of(chosen);
    Model fold = subset ? viewed(*plan, std::move(units), chosen, *subset)
                        : assemble_shards(*plan, std::move(units), shards, logs);
    ConstraintStatistics statistics = statistics_of(chosen);
    std::optional<InstanceLog> instances;
    std::optional<Constraints::ChoicePlaces> places;
    if (subset && same_instances(statistics)) {
      instances = instances_of(*subset, chosen);
      places = places_of(chosen);
    }
    return {fold.with_constraint_statistics(std::move(statistics)), std::move(instances),
            std::move(places)};
  }

  [[nodiscard]] std::size_t size() const { return shards_.size(); }

  // The demonstrations (0-based, increasing) of blocks `chosen`.
  [[nodiscard]] std::vector<std::size_t> demonstrations_of(
      const std::vector<std::size_t>& chosen) const {
    std::vector<std::size_t> out;
    for (std::size_t b : chosen) {
      for (std::size_t d = cuts_[b]; d < cuts_[b + 1]; ++d) out.push_back(d);
    }
    return out;
  }

 private:
  // What assemble_shards gives for blocks `chosen`, the demonstrations of
  // `subset`, without a pass over their steps: the units' counts of
  // demonstrations added up, the unit log a view of the whole one's (its
  // symbols numbered as the whole log numbers them, which no output
  // shows), the prefix index restricted from the whole one's, and the
  // event log, which a fold is never asked for, made if it ever is.
  [[nodiscard]] Model viewed(const ShardPlan& plan, std::vector<Unit> units,
                             const std::vector<std::size_t>& chosen,
                             const PrefixIndex::Subset& subset) const {
    for (auto& unit : units) unit.demonstrations = 0;
    for (std::size_t b : chosen) {
      for (std::size_t u = 0; u < units.size(); ++u)
        units[u].demonstrations += unit_logs_[b].containing[u];
    }
    const std::size_t n = model_.demonstration_count();
    const std::optional<std::uint32_t> left_out = subset.left_out();
    const std::size_t count = left_out ? n - 1 : cuts_[chosen.size()];
    std::shared_ptr<const UnitLog> log =
        UnitLog::view(whole_unit_log_, count, left_out ? *left_out : count);
    // Both views of the whole index: all but one, its path subtracted
    // (O(its length)); the first few, the curve's demonstrations added in
    // order since the last point (O(their paths)), a pass over the whole
    // index only if a point came out of order.
    PrefixIndex index = [&] {
      if (left_out)
        return PrefixIndex::subtracted(whole_index_, *edge_steps_, *left_out,
                                       std::move(log));
      if (count < first_few_->added())
        return whole_index_->restricted(*edge_steps_, subset, std::move(log));
      first_few_->add_up_to(count);
      return first_few_->index(std::move(log));
    }();
    auto events = [model = model_, left_out, count] {
      std::vector<std::size_t> keep;
      for (std::size_t d = 0; d < count + (left_out ? 1 : 0); ++d) {
        if (d != left_out) keep.push_back(d);
      }
      return logged_with(model, keep).log;
    };
    return Model::assemble(plan.header, std::move(events), std::move(units), plan.removed,
                           std::move(index));
  }

  // The plan of round 1 for blocks `chosen`, with the model's own header:
  // every block has the model's catalogue, which a catalogue rebuilt from
  // the blocks lists in the same order (checked) but without what only the
  // model's keeps (the units of measure, the parameters). nullopt if it
  // were another order: then the fold is learned at once. The choice
  // evidence is read only when the plain rule removes something (in most
  // generated logs no fold does), and then all of the fold's: some blocks'
  // alone could keep a behavior as an alternative that the others' would
  // show is not one.
  [[nodiscard]] std::optional<ShardPlan> plan_of(
      const std::vector<std::size_t>& chosen) const {
    // First by the plain rule (no evidence: no choices), then, when that
    // removes something, with the evidence.
    ShardPlan plan = planned(chosen, [](const Catalogue&) { return ChoiceEvidence{}; });
    if (!plan.removed.empty()) {
      plan = planned(chosen, [&](const Catalogue& catalogue) {
        return choices_of(chosen, catalogue);
      });
    }
    if (!same_behaviors(plan.header.catalogue, model_.catalogue())) return std::nullopt;
    plan.header = model_.header();
    return plan;
  }

  // The choice evidence of blocks `chosen` over `catalogue`. Over another
  // catalogue than the model's the plan is not used (plan_of learns such a
  // fold at once): none then. The first few demonstrations' and all but
  // one's are read off the model's sightings (one pass over its event log);
  // any other run of blocks is the union of its blocks' evidence.
  [[nodiscard]] ChoiceEvidence choices_of(const std::vector<std::size_t>& chosen,
                                          const Catalogue& catalogue) const {
    if (!same_behaviors(catalogue, model_.catalogue())) return {};
    if (const auto subset = subset_of(chosen)) {
      if (const auto left_out = subset->left_out()) return sightings().without(*left_out);
      return sightings().first(cuts_[chosen.size()]);
    }
    if (!block_choices_read_) {
      for (std::size_t b = 0; b < shards_.size(); ++b)
        relevance_[b].choices = shard_choices(shards_[b], relevance_[b].containing);
      block_choices_read_ = true;
    }
    ChoiceEvidence out;
    for (std::size_t b : chosen)
      out.merge(implied_choices(relevance_[b], model_.catalogue()));
    return out;
  }

  // The model's choice evidence by demonstration, over the behaviors some
  // demonstration lacks and some does (a fold's candidates are among them).
  [[nodiscard]] const ChoiceSightings& sightings() const {
    if (!sightings_) {
      std::vector<std::size_t> containing(model_.catalogue().behaviors().size(), 0);
      for (const auto& r : relevance_) {
        for (std::size_t b = 0; b < containing.size() && b < r.containing.size(); ++b)
          containing[b] += r.containing[b];
      }
      sightings_.emplace(model_.event_log(),
                         choice_candidates(containing, model_.demonstration_count()));
    }
    return *sightings_;
  }

  // plan_shards over the relevance of blocks `chosen`, in order: read in
  // place for the first blocks and for all but one (that one moved to the
  // end while planning, and back: moves, where a copy per block would copy
  // its header, a Task), copied otherwise.
  [[nodiscard]] ShardPlan planned(const std::vector<std::size_t>& chosen,
                                  const ChoicesOf& choices) const {
    const std::size_t missing = first_missing(chosen);
    const std::span<const ShardRelevance> all(relevance_);
    if (missing == chosen.size()) return plan_shards(all.first(chosen.size()), choices);
    if (chosen.size() + 1 == relevance_.size()) {
      const auto at = relevance_.begin() + static_cast<std::ptrdiff_t>(missing);
      std::rotate(at, at + 1, relevance_.end());
      struct Back {  // also when plan_shards throws
        std::vector<ShardRelevance>& relevance;
        std::ptrdiff_t at;
        ~Back() {
          std::rotate(relevance.begin() + at, relevance.end() - 1, relevance.end());
        }
      } back{relevance_, static_cast<std::ptrdiff_t>(missing)};
      return plan_shards(all.first(chosen.size()), choices);
    }
    std::vector<ShardRelevance> relevance;
    relevance.reserve(chosen.size());
    for (std::size_t b : chosen) relevance.push_back(relevance_[b]);
    return plan_shards(relevance, choices);
  }

  // Per unit, how many of the demonstrations counted do it (their votes for
  // each count but none).
  [[nodiscard]] std::vector<std::size_t> containing_of(
      const ConstraintStatistics& statistics) const {
    std::vector<std::size_t> out(units_.size(), 0);
    for (std::size_t u = 0; u < out.size() && u < statistics.count_votes.size(); ++u) {
      const auto& votes = statistics.count_votes[u];
      for (std::size_t k = 1; k < votes.size(); ++k) out[u] += votes[k];
    }
    return out;
  }

  // The first i with chosen[i] != i (blocks `chosen` increasing): its size
  // when they are the first blocks.
  [[nodiscard]] static std::size_t first_missing(const std::vector<std::size_t>& chosen) {
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      if (chosen[i] != i) return i;
    }
    return chosen.size();
  }

  // The constraint statistics of blocks `chosen` with the units of all the
  // demonstrations: their blocks' added up (detail::statistics_of_union,
  // what merging two models from their statistics does), which is counting
  // them at once. Adding up is associative (counts add, the amounts' votes
  // stay in order of their first demonstration, the position is the first
  // part's), so the curve's folds, the first blocks, are a running sum, and
  // a leave-one-out fold is the sum of the blocks before and after its own:
  // two parts, not every block, per fold.
  [[nodiscard]] ConstraintStatistics statistics_of(
      const std::vector<std::size_t>& chosen) const {
    const std::size_t missing = first_missing(chosen);
    if (missing == chosen.size() && !chosen.empty()) return first_blocks(chosen.size());
    const bool all_but_one = chosen.size() + 1 == shards_.size() && missing > 0;
    if (all_but_one) {
      if (auto out = all_but_block(missing)) return std::move(*out);
    }
    return summed(chosen);
  }

  // Every block of `chosen` added up at once.
  [[nodiscard]] ConstraintStatistics summed(
      const std::vector<std::size_t>& chosen) const {
    std::vector<detail::StatisticsPart> parts;
    std::size_t start = 0;
    const std::size_t first = cuts_[chosen.front()];
    for (std::size_t b : chosen) {
      parts.push_back(block_part(b, start, first));
      start += cuts_[b + 1] - cuts_[b];
    }
    return detail::statistics_of_union(units_.size(), parts);
  }

  // Block b as a part of a union that starts at demonstration `first`,
  // with its counts at that demonstration's positions (no model).
  [[nodiscard]] detail::StatisticsPart block_part(std::size_t b, std::size_t start,
                                                  std::size_t first) const {
    return {nullptr, same_units_, statistics_[b], start, at_positions(b, first)};
  }

  // A sum of blocks as the first part of a union (no model: the first
  // part's positions are the union's, and no part is counted again from a
  // unit log: each gives its counts at the first positions).
  [[nodiscard]] detail::StatisticsPart sum_part(ConstraintStatistics sum) const {
    return {nullptr, same_units_, std::move(sum), 0, {}};
  }

  // The first k blocks (k >= 1): the running sum carried on from the last
  // call, started again only when asked for fewer.
  [[nodiscard]] ConstraintStatistics first_blocks(std::size_t k) const {
    if (prefix_blocks_ == 0 || k < prefix_blocks_) {
      prefix_ = summed({0});
      prefix_blocks_ = 1;
    }
    for (; prefix_blocks_ < k; ++prefix_blocks_) {
      const std::size_t b = prefix_blocks_;
      std::vector<detail::StatisticsPart> parts;
      parts.push_back(sum_part(std::move(prefix_)));
      parts.push_back(block_part(b, cuts_[b], 0));
      prefix_ = detail::statistics_of_union(units_.size(), parts);
    }
    return prefix_;
  }

  // Every block but j (j >= 1, so the first demonstration is the model's):
  // the first j blocks and the sum of those after j, whose positions are
  // counted at the first demonstration's. nullopt when the blocks after j
  // were not summed (j's block is not one demonstration).
  [[nodiscard]] std::optional<ConstraintStatistics> all_but_block(std::size_t j) const {
    if (j + 1 == shards_.size()) return first_blocks(j);
    if (!suffixes_summed_) sum_suffixes();
    const auto found = suffixes_.find(j);
    if (found == suffixes_.end()) return std::nullopt;
    std::vector<detail::StatisticsPart> parts;
    parts.push_back(sum_part(first_blocks(j)));
    parts.push_back({nullptr, same_units_, found->second.statistics, cuts_[j],
                     found->second.at_first});
    return detail::statistics_of_union(units_.size(), parts);
  }

  // The sums of the blocks after each block of one demonstration (a
  // held-out one's), from the last block back: each without positions (an
  // empty first part gives none), with how many of its demonstrations have
  // each instance where the model's first demonstration has it, which
  // at_positions counts once per block.
  void sum_suffixes() const {
    suffixes_summed_ = true;
    // Instances by unit and occurrence, as many of each as any block has.
    std::vector<std::size_t> start(units_.size(), 0);
    std::size_t instances = 0;
    for (std::size_t u = 0; u < units_.size(); ++u) {
      std::size_t most = 0;
      for (const auto& st : statistics_) {
        if (u < st.count_votes.size() && !st.count_votes[u].empty())
          most = std::max(most, st.count_votes[u].size() - 1);
      }
      start[u] = instances;
      instances += most;
    }
    std::vector<std::size_t> at_first(instances, 0);
    std::optional<ConstraintStatistics> after;
    for (std::size_t j = shards_.size() - 1; j >= 1; --j) {
      if (after && cuts_[j + 1] - cuts_[j] == 1)
        suffixes_.emplace(j, Suffix{*after, in_order_of(*after, at_first, start)});
      std::vector<detail::StatisticsPart> parts;
      parts.push_back({nullptr, {}, ConstraintStatistics{}, 0, {}});
      parts.push_back({nullptr, same_units_, statistics_[j], 0, {}});
      if (after)
        parts.push_back(
            {nullptr, same_units_, std::move(*after), cuts_[j + 1] - cuts_[j], {}});
      after = detail::statistics_of_union(units_.size(), parts);
      const std::vector<std::size_t>& at = at_positions(j, 0);
      const auto& votes = statistics_[j].count_votes;
      std::size_t i = 0;
      for (std::size_t u = 0; u < votes.size(); ++u) {
        for (std::size_t k = 1; k < votes[u].size(); ++k)
          at_first[start[u] + k - 1] += at[i++];
      }
    }
  }

  // Counts by (unit, occurrence) at `start`, in the order of `sum`'s
  // instances.
  [[nodiscard]] static std::vector<std::size_t> in_order_of(
      const ConstraintStatistics& sum, const std::vector<std::size_t>& counts,
      const std::vector<std::size_t>& start) {
    std::vector<std::size_t> out;
    for (std::size_t u = 0; u < sum.count_votes.size(); ++u) {
      for (std::size_t k = 1; k < sum.count_votes[u].size(); ++k)
        out.push_back(counts[start[u] + k - 1]);
    }
    return out;
  }

  // Per instance of block b (in its statistics' order: each unit's, one per
  // time a demonstration does it), how many of the block's demonstrations
  // have it at the position demonstration r has it: the one count of the
  // statistics that does not add up, counted once per block and first
  // demonstration (a fold's is the model's first or second) rather than in
  // a pass over every block per fold.
  [[nodiscard]] const std::vector<std::size_t>& at_positions(std::size_t b,
                                                             std::size_t r) const {
    const std::pair<std::size_t, std::size_t> key{b, r};
    if (auto found = at_positions_.find(key); found != at_positions_.end())
      return found->second;
    std::vector<std::vector<std::size_t>> reference(units_.size());
    const auto r_block = static_cast<std::size_t>(
        std::upper_bound(cuts_.begin(), cuts_.end(), r) - cuts_.begin() - 1);
    std::size_t at = 1;
    for (std::uint32_t s : unit_logs_[r_block].log.demonstration(r - cuts_[r_block])) {
      const UnitId u = unit_logs_[r_block].log.unit_of(s);
      reference[u].push_back(at);
      at += units_[u].members.size();
    }
    const auto& votes = statistics_[b].count_votes;
    std::vector<std::size_t> base(votes.size(), 0);
    std::size_t instances = 0;
    for (std::size_t u = 0; u < votes.size(); ++u) {
      base[u] = instances;
      instances += votes[u].empty() ? 0 : votes[u].size() - 1;
    }
    std::vector<std::size_t> out(instances, 0);
    std::vector<std::size_t> done(units_.size(), 0);
    const UnitLog& log = unit_logs_[b].log;
    for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
      at = 1;
      for (std::uint32_t s : log.demonstration(d)) {
        const UnitId u = log.unit_of(s);
        const std::size_t k = done[u]++;
        if (k < reference[u].size() && reference[u][k] == at) ++out[base[u] + k];
        at += units_[u].members.size();
      }
      for (std::uint32_t s : log.demonstration(d)) done[log.unit_of(s)] = 0;
    }
    return at_positions_.emplace(key, std::move(out)).first->second;
  }

  // Whether a fold with these statistics has the whole model's instances:
  // as many of each unit (Constraints numbers them by unit, then
  // occurrence), so that, with the same units, each of its demonstrations
  // is the same instances as in the whole model.
  [[nodiscard]] bool same_instances(const ConstraintStatistics& fold) const {
    auto most = [](const ConstraintStatistics& s, std::size_t u) -> std::size_t {
      if (u >= s.count_votes.size() || s.count_votes[u].empty()) return 0;
      return s.count_votes[u].size() - 1;
    };
    for (std::size_t u = 0; u < units_.size(); ++u) {
      if (most(fold, u) != most(whole_statistics_, u)) return false;
    }
    return true;
  }

  // Where the optional instances stand in blocks `chosen`, with the
  // instances the whole model requires: for the first few demonstrations
  // and all but one, read off the whole model's places by demonstration
  // (one pass over its instances); otherwise each block's once (the first
  // fold that asks), then their union.
  [[nodiscard]] Constraints::ChoicePlaces places_of(
      const std::vector<std::size_t>& chosen) const {
    if (const auto subset = subset_of(chosen)) {
      if (const auto left_out = subset->left_out())
        return {whole_required_, place_sightings().without(*left_out)};
      return {whole_required_, place_sightings().before(cuts_[chosen.size()])};
    }
    if (block_places_.empty()) {
      for (std::size_t b = 0; b < shards_.size(); ++b)
        block_places_.push_back(Constraints::places_of(*whole_instances_, whole_required_,
                                                       cuts_[b], cuts_[b + 1]));
    }
    Constraints::ChoicePlaces out = block_places_[chosen.front()];
    for (std::size_t i = 1; i < chosen.size(); ++i) out.merge(block_places_[chosen[i]]);
    return out;
  }

  [[nodiscard]] const detail::TupleSightings<3>& place_sightings() const {
    if (!place_sightings_) {
      // Dense over the instances and the start or end (ChoicePlaces::kNone).
      static_assert(Constraints::ChoicePlaces::kNone == detail::TupleSightings<3>::kLast);
      place_sightings_.emplace(static_cast<std::uint32_t>(whole_required_.size()));
      Constraints::for_each_place(
          *whole_instances_, whole_required_, 0, whole_instances_->size(),
          [&](std::size_t d, std::uint32_t i, std::uint32_t before, std::uint32_t after) {
            place_sightings_->see({i, before, after}, d);
          });
      place_sightings_->finish();
    }
    return *place_sightings_;
  }

  // The fold's demonstrations as instances: the whole model's, its first
  // few or all but one, as a view (no pass over the steps).
  [[nodiscard]] InstanceLog instances_of(const PrefixIndex::Subset& subset,
                                         const std::vector<std::size_t>& chosen) const {
    if (const auto out = subset.left_out())
      return InstanceLog::subset(whole_instances_, whole_instances_->size(), *out);
    return InstanceLog::subset(whole_instances_, cuts_[chosen.size()]);
  }

  // Blocks `chosen` (increasing) as a subset of the demonstrations: the
  // first blocks, or all but a block of one demonstration.
  [[nodiscard]] std::optional<PrefixIndex::Subset> subset_of(
      const std::vector<std::size_t>& chosen) const {
    const std::size_t missing = first_missing(chosen);
    if (missing == chosen.size()) return PrefixIndex::Subset::first(cuts_[chosen.size()]);
    const bool one_out =
        chosen.size() + 1 == shards_.size() && cuts_[missing + 1] - cuts_[missing] == 1;
    if (!one_out) return std::nullopt;
    return PrefixIndex::Subset::without(cuts_[missing]);
  }

  const Model& model_;
  std::vector<std::size_t> cuts_;
  std::vector<LoggedTask> shards_;
  // Each block's relevance; its choices once choices_of has read them.
  mutable std::vector<ShardRelevance> relevance_;
  // The model's choice evidence by demonstration, made when a fold's plan
  // first reads it.
  mutable std::optional<ChoiceSightings> sightings_;
  mutable bool block_choices_read_ = false;
  // Rounds 2 and 3 of every block under the plan of all of them.
  std::optional<ShardPlan> all_;
  std::vector<Unit> units_;
  // Each unit its own number: the blocks' units are the union's.
  std::vector<UnitId> same_units_;
  std::vector<ShardNeighbours> neighbours_;
  std::vector<ShardUnitLog> unit_logs_;
  // Each block's constraint statistics with those units.
  std::vector<ConstraintStatistics> statistics_;
  // All the blocks with those units (the model's normalization), and what
  // restricting its prefix index to a fold needs.
  std::shared_ptr<const UnitLog> whole_unit_log_;
  std::shared_ptr<const PrefixIndex> whole_index_;
  std::shared_ptr<const PrefixIndex::EdgeSteps> edge_steps_;
  // The curve's folds, the first few demonstrations, added in order.
  mutable std::optional<PrefixIndex::FirstFew> first_few_;
  // Its constraint statistics and demonstrations as instances, what a
  // fold with the same instances views.
  ConstraintStatistics whole_statistics_;
  std::shared_ptr<const InstanceLog> whole_instances_;
  std::vector<char> whole_required_;  // per instance of the whole model
  mutable std::vector<Constraints::ChoicePlaces> block_places_;  // per block, when asked
  mutable std::optional<detail::TupleSightings<3>> place_sightings_;  // the whole's
  std::shared_ptr<const Constraints> model_constraints_;
  // The running sum of the first prefix_blocks_ blocks' statistics.
  mutable ConstraintStatistics prefix_;
  mutable std::size_t prefix_blocks_ = 0;
  // By block j of one demonstration: the blocks after j added up, and per
  // instance how many of their demonstrations have it where the first
  // demonstration has it.
  struct Suffix {
    ConstraintStatistics statistics;
    std::vector<std::size_t> at_first;
  };
  mutable std::map<std::size_t, Suffix> suffixes_;
  mutable bool suffixes_summed_ = false;
  // at_positions by (block, first demonstration), counted when first asked.
  mutable std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>>
      at_positions_;
};

// A model learned from some of the demonstrations, and its constraints:
// what the others are judged against.
//
// For a task with parameters, also what the fold's demonstrations teach of
// them (learn_parameters on the fold's own: a quantifier the others show),
// with which generalize judges a quantified behavior's count.
class Fold {
 public:
  Fold(FoldModel learned, const ConstraintOptions& options)
      : model_(std::make_shared<const Model>(std::move(learned.model))),
        constraints_(constraints_of(model_, std::move(learned.instances),
                                    learned.places ? &*learned.places : nullptr,
                                    options)) {}
  Fold(FoldModel learned, const ConstraintOptions& options, const Task& task,
       const std::vector<std::size_t>& demonstrations)
      : Fold(std::move(learned), options) {
    parameters_ = learn_parameters(task_with(task, demonstrations));
    task_ = &task;
  }

  // Demonstration d of the model (`task_`'s, with its arguments, when there
  // are parameters).
  [[nodiscard]] ByMode<Verdict> judge(const Model& model, std::size_t d) const {
    ByMode<Verdict> out;
    const std::vector<Step> steps =
        task_ != nullptr ? task_->demonstrations.at(d).steps : steps_of(model, d);
    out.imitate = precon::judge(model_, *constraints_, steps, Mode::imitate);
    if (task_ != nullptr && !parameters_.quantifiers.empty()) {
      out.generalize = judge_quantified(model_, constraints_, parameters_, *task_,
                                        task_->demonstrations.at(d));
    } else {
      out.generalize = precon::judge(model_, *constraints_, steps, Mode::generalize);
    }
    return out;
  }
  [[nodiscard]] ConstraintCounts counts() const {
    return count_constraints(*model_, *constraints_);
  }

 private:
  // As LearnedTask learns them (from the model's statistics), the
  // instances given when they are known.
  static std::shared_ptr<const Constraints> constraints_of(
      const std::shared_ptr<const Model>& model, std::optional<InstanceLog> instances,
      const Constraints::ChoicePlaces* places, const ConstraintOptions& options) {
    const ConstraintStatistics* statistics = model->constraint_statistics();
    if (!instances || statistics == nullptr)
      return LearnedTask(model).constraints(options);
    return std::make_shared<const Constraints>(
        Constraints::learn(*model, *statistics, options, std::move(*instances), places));
  }

  std::shared_ptr<const Model> model_;
  std::shared_ptr<const Constraints> constraints_;
  ParameterModel parameters_;
  const Task* task_ = nullptr;  // with parameters only
};

// Where the blocks are cut: at each held-out demonstration and after it,
// and at each curve size.
std::vector<std::size_t> cuts_for(std::size_t n, const std::vector<std::size_t>& held,
                                  const std::vector<std::size_t>& sizes) {
  std::vector<std::size_t> out{0, n};
  for (std::size_t d : held) {
    out.push_back(d);
    out.push_back(d + 1);
  }
  out.insert(out.end(), sizes.begin(), sizes.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Those checked at a curve point of size n: the later ones, evenly spaced.
std::vector<std::size_t> later(std::size_t total, std::size_t n, std::size_t limit) {
  std::vector<std::size_t> out = evenly_spaced(total - n, limit);
  for (auto& d : out) d += n;
  return out;
}

class Evaluation {
 public:
  Evaluation(LearnedTask& learned, const EvaluateOptions& options)
      : learned_(learned),
        shared_(learned.shared_model()),
        model_(*shared_),
        options_(options) {
    report_.demonstrations = model_.demonstration_count();
  }

  EvaluationReport run() {
    const std::size_t n = report_.demonstrations;
    std::vector<std::size_t> held = evenly_spaced(n, options_.max_held_out);
    std::vector<std::size_t> sizes = curve_sizes(n, options_.max_curve_points);
    total_ = held.size() + sizes.size();
    tick();
    blocks_.emplace(shared_, cuts_for(n, held, sizes), options_.constraints);
    // The model's constraints: the blocks' when they learned them (from
    // their statistics), the learned task's otherwise.
    std::shared_ptr<const Constraints> constraints = blocks_->model_constraints();
    if (!constraints) constraints = learned_.constraints(options_.constraints);
    report_.constraints = count_constraints(model_, *constraints);
    for (std::size_t d : held) leave_out(d);
    for (Mode mode : {Mode::imitate, Mode::generalize})
      report_.modes[mode] = summarize(report_.held_out, mode);
    for (std::size_t size : sizes) add_point(size);
    judge_sufficiency();
    return std::move(report_);
  }

 private:
  void tick() {
    if (options_.progress) options_.progress(done_, total_);
  }

  // The fold of blocks `chosen`; with what its demonstrations teach of
  // parameters when the task has them.
  [[nodiscard]] Fold fold_of(const std::vector<std::size_t>& chosen) {
    FoldModel learned = blocks_->learn(chosen);
    if (!model_.has_parameters()) return Fold(std::move(learned), options_.constraints);
    if (!task_) task_ = model_.build_task();
    return Fold(std::move(learned), options_.constraints, *task_,
                blocks_->demonstrations_of(chosen));
  }

  void leave_out(std::size_t d) {
    // Every block but d's own.
    const std::size_t own = blocks_->starting_at(d);
    std::vector<std::size_t> chosen;
    for (std::size_t b = 0; b < blocks_->size(); ++b) {
      if (b != own) chosen.push_back(b);
    }
    Fold fold = fold_of(chosen);
    report_.held_out.push_back(HeldOut{d, fold.judge(model_, d)});
    ++done_;
    tick();
  }

  void add_point(std::size_t size) {
    // The blocks before the one that starts at `size`.
    std::vector<std::size_t> chosen(blocks_->starting_at(size));
    for (std::size_t b = 0; b < chosen.size(); ++b) chosen[b] = b;
    Fold fold = fold_of(chosen);
    CurvePoint point;
    point.demonstrations = size;
    point.checked = later(report_.demonstrations, size, options_.max_held_out);
    for (std::size_t d : point.checked) {
      ByMode<Verdict> v = fold.judge(model_, d);
      for (Mode mode : {Mode::imitate, Mode::generalize})
        point.accepted[mode] += v[mode].accepted ? 1 : 0;
    }
    point.constraints = fold.counts();
    report_.curve.push_back(std::move(point));
    ++done_;
    tick();
  }

  // A rejected held-out demonstration is one that changed what was learned;
  // whether more would keep doing so is read off the trend.
  void judge_sufficiency() {
    const auto& curve = report_.curve;
    const std::size_t n = report_.demonstrations;
    while (report_.half + 1 < curve.size() &&
           curve[report_.half + 1].demonstrations <= n / 2)
      ++report_.half;
    const ModeSummary& g = report_.modes.generalize;
    const Amount from = curve[report_.half].acceptance(Mode::generalize);
    const Amount to = curve.back().acceptance(Mode::generalize);
    report_.trend = to > from ? Trend::rises : to < from ? Trend::falls : Trend::flat;
    report_.still_rising = report_.trend == Trend::rises;
    report_.changed_by_last = curve.back().constraints != report_.constraints;
    if (g.accepted == g.of && !report_.changed_by_last) {
      report_.sufficiency = Sufficiency::enough;
    } else if (report_.still_rising || report_.changed_by_last) {
      report_.sufficiency = Sufficiency::show_more;
    } else {
      report_.sufficiency = Sufficiency::plateau;
    }
  }

  LearnedTask& learned_;
  std::shared_ptr<const Model> shared_;
  const Model& model_;
  const EvaluateOptions& options_;
  std::optional<Blocks> blocks_;
  // The model's task with its arguments and scenes (parameters only).
  std::optional<Task> task_;
  EvaluationReport report_;
  std::size_t done_ = 0;
  std::size_t total_ = 0;
};

void require_two(std::size_t demonstrations, const std::string& source) {
  if (demonstrations >= 2) return;
  throw InputError("eval needs at least 2 demonstrations (" +
                   (source.empty() ? std::string("the task") : source) + " has " +
                   std::to_string(demonstrations) + ")");
}

void check_limits(const EvaluateOptions& options) {
  if (options.max_held_out < 1)
    throw InputError("eval: the number of held-out demonstrations must be at least 1");
  if (options.max_curve_points < 2)
    throw InputError("eval: the learning curve needs at least 2 points");
}

}  // namespace

Verdict judge(const std::shared_ptr<const Model>& model, const Constraints& c,
              const std::vector<Step>& steps, Mode mode) {
  CheckReport r = check(model, c, steps, mode);
  Verdict v;
  v.accepted = r.consistent && r.complete;
  v.first_error = r.first_error;
  if (!v.accepted) v.reasons = reasons_of(r, steps);
  return v;
}

ConstraintCounts count_constraints(const Model& model, const Constraints& c) {
  ConstraintCounts out;
  out.precedence = c.reduction().size();
  out.fixed_positions = c.fixed_positions().size();
  for (const auto& unit : model.units()) {
    if (unit.members.size() > 1) ++out.generalized;
  }
  return out;
}

ModeSummary summarize(const std::vector<HeldOut>& held_out, Mode mode) {
  ModeSummary out;
  out.of = held_out.size();
  std::map<std::pair<RejectionKind, std::string>, std::vector<std::size_t>> by_reason;
  for (const auto& h : held_out) {
    const Verdict& v = h.verdicts[mode];
    if (v.accepted) {
      ++out.accepted;
      continue;
    }
    for (const auto& r : v.reasons)
      by_reason[{r.kind, r.constraint}].push_back(h.demonstration);
  }
  for (auto& [key, demonstrations] : by_reason)
    // What each one did may differ (its own amount): a count has none.
    out.rejected_by.push_back(
        RejectionCount{{key.first, key.second, {}}, demonstrations});
  // The map's order breaks ties (kind, then constraint): stable_sort keeps it.
  std::stable_sort(out.rejected_by.begin(), out.rejected_by.end(),
                   [](const RejectionCount& a, const RejectionCount& b) {
                     return a.demonstrations.size() > b.demonstrations.size();
                   });
  return out;
}

EvaluationReport evaluate(LearnedTask& learned, const EvaluateOptions& options) {
  const Model& model = learned.model();
  check_limits(options);
  require_two(model.demonstration_count(), model.header().source);
  return Evaluation(learned, options).run();
}

EvaluationReport evaluate(const Task& task, const EvaluateOptions& options) {
  check_limits(options);
  require_two(task.demonstrations.size(), task.source);
  LearnedTask learned(std::make_shared<const Model>(Model::learn(task)));
  return evaluate(learned, options);
}

namespace detail {
std::vector<std::optional<ConstraintStatistics>> fold_statistics(
    const std::shared_ptr<const Model>& model, const std::vector<std::size_t>& held,
    const std::vector<std::size_t>& sizes, const std::vector<FoldAsked>& folds) {
  const Blocks blocks(model, cuts_for(model->demonstration_count(), held, sizes));
  std::vector<std::optional<ConstraintStatistics>> out;
  for (const FoldAsked& fold : folds) {
    // As Evaluation's leave_out and add_point choose the blocks.
    std::vector<std::size_t> chosen;
    const std::size_t at = blocks.starting_at(fold.demonstration);
    for (std::size_t b = 0; b < (fold.leave_out ? blocks.size() : at); ++b) {
      if (!fold.leave_out || b != at) chosen.push_back(b);
    }
    const FoldModel learned = blocks.learn(chosen);
    const ConstraintStatistics* statistics = learned.model.constraint_statistics();
    out.push_back(statistics ? std::optional(*statistics) : std::nullopt);
  }
  return out;
}
}  // namespace detail

}  // namespace precon
