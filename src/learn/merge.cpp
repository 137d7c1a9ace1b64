#include "learn/merge.hpp"

#include <algorithm>
#include <memory>
#include <optional>

#include "learn/normalize.hpp"
#include "learn/shard.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "task/step_reading.hpp"

namespace precon {
namespace {

// Appends `model`'s demonstrations to `out`, each step's symbol translated
// once: what with_demonstrations' validate() and event_log_of do per step
// (the catalogue grows in order of first appearance, or is checked), a
// table lookup per step here.
void append_log(LoggedTask& out, const Model& model) {
  const EventLog& log = model.event_log();
  const auto& behaviors = model.catalogue().behaviors();
  Catalogue& catalogue = out.header.catalogue;
  auto translate = [&](std::uint32_t s, std::size_t d) {
    const Symbol& from = log.symbol(s);
    Step step{behaviors[from.behavior].id, from.amount,
              Location{model.header().source, log.line(d), log.line(d) > 0 ? 1 : 0}};
    if (out.header.catalogue_given) {
      detail::check_against_catalogue(step, catalogue);
    } else {
      catalogue.allow(step.behavior, step.amount);
    }
    auto behavior = static_cast<std::uint32_t>(*catalogue.index_of(step.behavior));
    return out.log.intern(behavior, step.amount);
  };
  append_translated(out.log, log, translate,
                    [&](std::size_t d) { out.log.end_demonstration(log.line(d), log.case_id(d)); });
}

// The objects of two parts of one task: `first`'s, then those only
// `second` declares. An object both declare with other attributes makes
// them two tasks (Error).
std::vector<WorldObject> merged_objects(const Task& first, const Task& second) {
  std::vector<WorldObject> out = first.objects;
  for (const WorldObject& object : second.objects) {
    auto same = std::find_if(out.begin(), out.end(), [&](const WorldObject& o) {
      return o.name == object.name;
    });
    if (same == out.end()) {
      out.push_back(object);
    } else if (same->attributes != object.attributes) {
      throw InputError("not the same task: object '" + object.name + "' has other " +
                       "attributes in " + (second.source.empty() ? "the second" : second.source) +
                       " than in " + (first.source.empty() ? "the first" : first.source),
                       object.where);
    }
  }
  return out;
}

// `second`'s arguments and states after `first`'s, its demonstrations
// numbered after `first`'s `offset`: the union's, in the log's order.
LogParameters merged_parameters(const LogParameters& first, const LogParameters& second,
                                std::size_t offset) {
  LogParameters out = first;
  for (LogParameters::StepArguments step : second.arguments) {
    step.demonstration += offset;
    out.arguments.push_back(std::move(step));
  }
  for (LogParameters::DemonstrationStates states : second.states) {
    states.demonstration += offset;
    out.states.push_back(std::move(states));
  }
  return out;
}

// The two models' demonstrations as one task: `first`'s then `second`'s,
// told facts merged, the catalogue rebuilt when none was given, the objects
// joined and the arguments and states kept (checked again as learning them
// at once checks them: without a catalogue, the parameters are inferred
// from all of them).
LoggedTask combined_log(const Model& first, const Model& second) {
  check_same_task(first.header(), second.header());
  ToldFacts told = merge_told(first.told(), second.told());
  LoggedTask out{first.header(), EventLog{}};
  out.header.objects = merged_objects(first.header(), second.header());
  if (!out.header.catalogue_given) out.header.catalogue = Catalogue{};
  if (out.header.name.empty()) out.header.name = second.header().name;
  out.log.reserve_steps(first.event_log().step_count() + second.event_log().step_count(),
                        first.demonstration_count() + second.demonstration_count());
  append_log(out, first);
  append_log(out, second);
  if (!out.header.catalogue_given) {
    out.header.catalogue =
        detail::keep_names(out.header.catalogue, first.catalogue(), second.catalogue());
  }
  out.header.told = std::move(told);
  validate_told(out.header.told, out.header.catalogue);
  out.parameters =
      merged_parameters(first.parameters(), second.parameters(), first.demonstration_count());
  validate_parameters(out);
  return out;
}

// The neighbour table (shard.hpp) that `model`'s units imply over
// `catalogue`: within a unit each member's neighbours, kNone at its ends.
// Where the demonstrations' own table has a neighbour at a unit's end, that
// neighbour has another on its side too, in this model and so in any union:
// the units of two tables joined are those of the two models' tables joined.
ShardNeighbours neighbours_of_units(const Model& model, const Catalogue& catalogue) {
  const std::size_t n = catalogue.behaviors().size();
  ShardNeighbours table{std::vector<int>(n, ShardNeighbours::kUnset),
                        std::vector<int>(n, ShardNeighbours::kUnset),
                        std::vector<char>(n, 0)};
  for (const Unit& unit : model.units()) {
    std::vector<int> at;
    for (const std::string& member : unit.members)
      at.push_back(static_cast<int>(*catalogue.index_of(member)));
    for (std::size_t m = 0; m < at.size(); ++m) {
      const auto b = static_cast<std::size_t>(at[m]);
      table.seen[b] = 1;
      table.prev[b] = m > 0 ? at[m - 1] : ShardNeighbours::kNone;
      table.next[b] = m + 1 < at.size() ? at[m + 1] : ShardNeighbours::kNone;
    }
  }
  return table;
}

// Per unit of `model`, its place among the union's units (`places`: by
// ID, which is the members joined); nullopt when one is not there (the
// union splits or joins it: its unit log would be rewritten).
std::optional<std::vector<UnitId>> places_of_units(const Model& model,
                                                   const StringMap<UnitId>& places) {
  std::vector<UnitId> out;
  for (const Unit& unit : model.units()) {
    auto it = places.find(unit.id);
    if (it == places.end()) return std::nullopt;
    out.push_back(it->second);
  }
  return out;
}

// One of the merged models, with where its units and demonstrations go.
using Part = detail::StatisticsPart;

// The parts' unit logs one after the other, each symbol's unit translated:
// what normalizing the combined demonstrations writes, since no unit step
// crosses a demonstration's end.
std::shared_ptr<UnitLog> concatenated_unit_log(const std::vector<Part>& parts) {
  auto out = std::make_shared<UnitLog>();
  std::size_t steps = 0;
  std::size_t demonstrations = 0;
  for (const Part& part : parts) {
    steps += part.model->unit_log().step_count();
    demonstrations += part.model->demonstration_count();
  }
  out->reserve_steps(steps, demonstrations);
  for (const Part& part : parts) {
    const UnitLog& log = part.model->unit_log();
    append_translated(
        *out, log,
        [&](std::uint32_t s, std::size_t) {
          UnitStep step = log.symbol(s);
          step.unit = part.units[step.unit];
          return out->intern(step);
        },
        [&](std::size_t) { out->end_demonstration(); });
  }
  return out;
}

// Where each unit's instances start among the union's (units in order, an
// instance per time some demonstration does the unit), and how many it has.
struct InstanceLayout {
  std::vector<std::size_t> start;  // per unit of the union
  std::vector<std::size_t> most;   // per unit of the union
  std::size_t count = 0;
};

InstanceLayout union_layout(std::size_t units, const std::vector<Part>& parts) {
  InstanceLayout layout{std::vector<std::size_t>(units, 0),
                        std::vector<std::size_t>(units, 0), 0};
  for (const Part& part : parts) {
    const auto& votes = part.statistics.count_votes;
    for (std::size_t u = 0; u < votes.size(); ++u) {
      std::size_t& most = layout.most[part.units[u]];
      most = std::max(most, votes[u].empty() ? 0 : votes[u].size() - 1);
    }
  }
  for (std::size_t u = 0; u < units; ++u) {
    layout.start[u] = layout.count;
    layout.count += layout.most[u];
  }
  return layout;
}

// Per instance of a part, the union's.
std::vector<std::size_t> instance_places(const Part& part, const InstanceLayout& layout) {
  std::vector<std::size_t> places;
  const auto& votes = part.statistics.count_votes;
  for (std::size_t u = 0; u < votes.size(); ++u) {
    for (std::size_t k = 1; k < votes[u].size(); ++k)
      places.push_back(layout.start[part.units[u]] + k - 1);
  }
  return places;
}

// How many of `part`'s demonstrations have each union instance at
// `position` (aggregated, 1-based; 0 for none): the one count of the
// statistics that does not add up, as a demonstration's own position is
// not kept. One pass over the part's unit log.
std::vector<std::size_t> at_positions(const Part& part, const InstanceLayout& layout,
                                      const std::vector<std::size_t>& position) {
  if (part.model == nullptr)
    throw InternalError("a part without its model nor its counts at the first positions");
  const UnitLog& log = part.model->unit_log();
  const auto& units = part.model->units();
  std::vector<std::size_t> out(layout.count, 0);
  std::vector<std::size_t> done(units.size(), 0);
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    std::size_t at = 1;
    auto steps = log.demonstration(d);
    for (std::uint32_t s : steps) {
      const UnitId u = log.unit_of(s);
      const std::size_t instance = layout.start[part.units[u]] + done[u]++;
      if (position[instance] == at) ++out[instance];
      at += units[u].members.size();
    }
    for (std::uint32_t s : steps) done[log.unit_of(s)] = 0;
  }
  return out;
}

// The constraint statistics of the union from the parts': every count adds
// up (the amounts' first demonstration moved by the part's start, holds and
// adjacency over the union's instances), and the position in the first
// demonstration is the first part's.
ConstraintStatistics merged_statistics(std::size_t units, const std::vector<Part>& parts) {
  const InstanceLayout layout = union_layout(units, parts);
  const std::size_t n = layout.count;
  ConstraintStatistics out;
  out.count_votes.assign(units, {});
  for (std::size_t u = 0; u < units; ++u) out.count_votes[u].assign(layout.most[u] + 1, 0);
  out.instances.assign(n, {});
  out.holds.assign(n * n, 0);
  out.adjacent.assign(n * n, 0);
  std::vector<std::size_t> position(n, 0);
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const Part& part = parts[p];
    const ConstraintStatistics& st = part.statistics;
    out.demonstrations += st.demonstrations;
    for (std::size_t u = 0; u < st.count_votes.size(); ++u) {
      for (std::size_t k = 0; k < st.count_votes[u].size(); ++k)
        out.count_votes[part.units[u]][k] += st.count_votes[u][k];
    }
    const std::vector<std::size_t> places = instance_places(part, layout);
    std::vector<char> same_known(n, 1);
    for (std::size_t i = 0; i < places.size(); ++i) {
      const auto& from = st.instances[i];
      auto& into = out.instances[places[i]];
      if (p == 0 && from.position) {
        into.position = from.position;
        position[places[i]] = *from.position;
      }
      into.support += from.support;
      // The part's own count is of its first demonstration's position.
      if (position[places[i]] != 0 && from.position == into.position) {
        into.same_position += from.same_position;
      } else {
        same_known[places[i]] = 0;
      }
      for (ConstraintStatistics::AmountVote vote : from.amounts) {
        vote.first += part.first_demonstration;
        auto same = std::find_if(into.amounts.begin(), into.amounts.end(),
                                 [&](const auto& v) { return v.amounts == vote.amounts; });
        if (same != into.amounts.end()) {
          same->count += vote.count;
        } else {
          into.amounts.push_back(std::move(vote));  // later than every earlier part's
        }
      }
      for (std::size_t j = 0; j < places.size(); ++j) {
        out.holds[places[i] * n + places[j]] += st.holds[i * places.size() + j];
        out.adjacent[places[i] * n + places[j]] += st.adjacent[i * places.size() + j];
      }
    }
    const bool recount = std::any_of(places.begin(), places.end(), [&](std::size_t i) {
      return position[i] != 0 && same_known[i] == 0;
    });
    if (!recount) continue;
    std::vector<std::size_t> counted;
    if (part.at_first_positions.empty()) {
      counted = at_positions(part, layout, position);
    } else {
      if (part.at_first_positions.size() != places.size())
        throw InternalError("counts at the first positions of another part");
      counted.assign(n, 0);
      for (std::size_t i = 0; i < places.size(); ++i)
        counted[places[i]] = part.at_first_positions[i];
    }
    for (std::size_t i : places) {
      if (position[i] != 0 && same_known[i] == 0)
        out.instances[i].same_position += counted[i];
    }
  }
  return out;
}

// The union's removed behaviors: from the parts' counts when the plain rule
// removes none; else, as relevance then reads which demonstrations make
// each choice, which no count keeps, from the parts' relevance (one pass
// over each event log, as sharded learning's first round).
std::vector<Removal> union_removals(const Model& first, const Model& second,
                                    const LoggedTask& combined) {
  const Catalogue& catalogue = combined.header.catalogue;
  std::vector<std::size_t> containing(catalogue.behaviors().size(), 0);
  for (const Model* model : {&first, &second}) {
    for (const Unit& unit : model->units()) {
      for (const std::string& member : unit.members)
        containing[*catalogue.index_of(member)] += unit.demonstrations;
    }
    for (const Removal& removal : model->removed())
      containing[*catalogue.index_of(removal.behavior)] += removal.demonstrations;
  }
  const std::size_t demonstrations =
      first.demonstration_count() + second.demonstration_count();
  std::vector<Removal> removed =
      removals_of(containing, demonstrations, catalogue, combined.header.threshold, nullptr,
                  &combined.header.told);
  if (removed.empty()) return removed;
  std::vector<ShardRelevance> relevance;
  for (const Model* model : {&first, &second})
    relevance.push_back(relevance_of(LoggedTask{model->header(), model->event_log()}));
  return plan_shards(relevance).removed;
}

// True when `model` keeps what the union keeps: it removed the behaviors
// the union removes that it demonstrates, and no other.
bool keeps_the_same(const Model& model, const std::vector<Removal>& removed) {
  StringMap<char> in_union;
  for (const Removal& r : removed) in_union.emplace(r.behavior, 1);
  for (const Removal& r : model.removed())
    if (!in_union.contains(r.behavior)) return false;
  return std::all_of(removed.begin(), removed.end(),
                     [&](const Removal& r) { return !model.locate(r.behavior); });
}

// A part that does not keep what the union keeps, or whose units the union
// splits: its demonstrations normalized again under the union's plan and
// units (sharded learning's round 3, over this part alone), as the model of
// those demonstrations alone, whose statistics then add up with the rest.
std::unique_ptr<Model> normalized_again(const Model& model, const ShardPlan& plan,
                                        const std::vector<Unit>& units) {
  const LoggedTask shard{model.header(), model.event_log()};
  const ShardUnitLog unit_log = unit_log_of(shard, plan, units);
  const LoggedTask* shards[] = {&shard};
  const ShardUnitLog* unit_logs[] = {&unit_log};
  return std::make_unique<Model>(assemble_shards(plan, units, shards, unit_logs));
}

// merge_models from what the models learned, without normalizing the
// union's demonstrations again: the relevance counts are the units' and
// removals' counts, the generalized behaviors those of the parts' neighbour
// tables joined, the unit logs concatenated and the constraint statistics
// added. A part that keeps what the union keeps gives its own neighbour
// table (its units'), unit log and statistics; one that does not (the
// union removes a behavior it kept, or keeps one it removed: its runs
// change) gives its demonstrations' table under the union's plan, and one
// whose units the union splits or joins is normalized again under the
// union's units (normalized_again): that part's demonstrations are read
// again, the other's are not.
Model merged_from_statistics(const Model& first, const Model& second,
                             LoggedTask& combined, std::size_t* replanned = nullptr) {
  std::vector<Removal> removed = union_removals(first, second, combined);
  const Catalogue& catalogue = combined.header.catalogue;
  ShardPlan plan{combined.header, removed,
                 first.demonstration_count() + second.demonstration_count()};
  const Model* models[] = {&first, &second};
  const bool keeps[] = {keeps_the_same(first, removed), keeps_the_same(second, removed)};
  auto own_table = [&](std::size_t i) {
    const Model& model = *models[i];
    return keeps[i] ? neighbours_of_units(model, catalogue)
                    : neighbours_of(LoggedTask{model.header(), model.event_log()}, plan);
  };
  ShardNeighbours table = own_table(0);
  merge_neighbours(table, own_table(1));
  std::vector<Unit> units = units_of(table, plan);
  StringMap<UnitId> unit_places;
  for (UnitId u = 0; u < units.size(); ++u) unit_places.emplace(units[u].id, u);
  std::vector<std::unique_ptr<Model>> again;
  std::vector<Part> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const Model* model = models[i];
    std::optional<std::vector<UnitId>> places;
    if (keeps[i]) places = places_of_units(*model, unit_places);
    if (!places) {
      again.push_back(normalized_again(*model, plan, units));
      model = again.back().get();
      places.emplace(units.size());
      for (UnitId u = 0; u < units.size(); ++u) (*places)[u] = u;
    }
    parts.push_back(Part{model, std::move(*places), Constraints::count(*model), start, {}});
    start += model->demonstration_count();
  }
  if (replanned != nullptr) *replanned = again.size();
  for (const Part& part : parts) {
    for (std::size_t u = 0; u < part.units.size(); ++u)
      units[part.units[u]].demonstrations += part.model->units()[u].demonstrations;
  }
  ConstraintStatistics statistics = merged_statistics(units.size(), parts);
  std::shared_ptr<UnitLog> unit_log = concatenated_unit_log(parts);
  Model merged = Model::assemble(
      std::move(combined),
      CompactNormalized{std::move(units), std::move(unit_log), std::move(removed)});
  return merged.with_constraint_statistics(std::move(statistics));
}

}  // namespace

namespace detail {
ConstraintStatistics statistics_of_union(std::size_t units,
                                         const std::vector<StatisticsPart>& parts) {
  return precon::merged_statistics(units, parts);
}

Catalogue keep_names(const Catalogue& rebuilt, const Catalogue& a, const Catalogue& b) {
  const Catalogue* from[] = {&a, &b};
  return with_names(rebuilt, from);
}
}  // namespace detail
using detail::keep_names;

Task combine_tasks(const Task& first, const Task& second) {
  check_same_task(first, second);
  // Told facts are kept and merged; two answers to one question that differ
  // are an error naming both (before any demonstration is copied).
  ToldFacts told = merge_told(first.told, second.told);
  // The objects first: `second`'s demonstrations are checked against them.
  Task with_objects = first;
  with_objects.objects = merged_objects(first, second);
  Task out = with_demonstrations(with_objects, second.demonstrations);
  if (!out.catalogue_given)
    out.catalogue = keep_names(out.catalogue, first.catalogue, second.catalogue);
  if (out.name.empty()) out.name = second.name;
  out.told = std::move(told);
  validate_told(out.told, out.catalogue);
  return out;
}

Task with_demonstrations(const Task& task, std::vector<Demonstration> more) {
  Task out = task;
  out.demonstrations.reserve(out.demonstrations.size() + more.size());
  for (auto& demo : more) out.demonstrations.push_back(std::move(demo));
  // Without a catalogue it is what the demonstrations use, in order of first
  // appearance: rebuilding it from all of them is what learning at once does.
  if (!out.catalogue_given) out.catalogue = Catalogue{};
  validate(out);
  if (!out.catalogue_given) out.catalogue = keep_names(out.catalogue, task.catalogue, {});
  return out;
}

Model merge_models(const Model& first, const Model& second) {
  // combine_tasks on the models' event logs: the same task, learned the same
  // way, without a Step per step (the Python module's tree of merges).
  LoggedTask combined = combined_log(first, second);
  return merged_from_statistics(first, second, combined);
}

namespace detail {
Model merge_from_statistics(const Model& first, const Model& second,
                            std::size_t* replanned) {
  LoggedTask combined = combined_log(first, second);
  return merged_from_statistics(first, second, combined, replanned);
}
}  // namespace detail

Model add_demonstrations(const Model& model, std::vector<Demonstration> more) {
  return Model::learn(with_demonstrations(model.build_task(), std::move(more)));
}

}  // namespace precon
