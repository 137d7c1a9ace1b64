// What `precon web`'s page shows, as JSON: the task (catalogue, explain,
// task graph), its demonstrations grouped into variants, one unit's graph,
// and one session's view (docs/protocol.md, "Over HTTP: precon web").
#include <algorithm>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>

#include "formats/json/json.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/hash.hpp"
#include "present/describe.hpp"
#include "serve/web_internal.hpp"
#include "util/symbols_key.hpp"

namespace precon::detail {
namespace {

using nlohmann::json;

// At most this many variants' step texts in a view's "agreeing".
constexpr std::size_t kAgreeingShown = 20;

json behaviors_json(const Model& model) {
  json out = json::array();
  for (const auto& spec : model.catalogue().behaviors()) {
    json b = {{"id", spec.id}, {"name", spec.name}};
    if (!spec.unit.empty()) b["unit"] = spec.unit;
    json amounts = json::array();
    for (const auto& a : model.allowed_amounts(spec.id))
      amounts.push_back(amount_json(a));
    b["amounts"] = amounts;
    // Only a behavior with parameters has the key (/api/task of a task
    // without them stays as it was): the page's choices of objects.
    if (!spec.parameters.empty()) {
      json parameters = json::array();
      for (const ParameterSpec& p : spec.parameters) {
        json parameter = {
            {"name", p.name},
            {"kind", p.kind == ParameterKind::object ? "object" : "number"}};
        if (p.kind == ParameterKind::object) parameter["category"] = p.category;
        if (!p.unit.empty()) parameter["unit"] = p.unit;
        parameters.push_back(std::move(parameter));
      }
      b["parameters"] = std::move(parameters);
    }
    out.push_back(std::move(b));
  }
  return out;
}

// The demonstrations grouped by their exact sequence of steps: a model of
// 100,000 demonstrations usually has far fewer variants, and the page shows
// those. Made before the server listens, so it reads the compact logs: keys
// are views of the event log, each distinct step's text is made once, and
// the unit sequence is a view of the unit log.
std::vector<Variant> group_variants(const Model& model) {
  const EventLog& log = model.event_log();
  const UnitLog& units = model.unit_log();
  const auto& catalogue = model.catalogue().behaviors();
  bool aligned = units.demonstration_count() == log.demonstration_count();
  std::vector<std::string> text(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    const Symbol& symbol = log.symbol(s);
    text[s] = format_step(catalogue.at(symbol.behavior).id, symbol.amount);
  }
  std::vector<std::size_t> used_by(catalogue.size(), 0);  // the variant + 1
  std::vector<Variant> variants;
  const std::vector<std::uint32_t> group = detail::group_sequences(
      log.demonstration_count(), [&](std::size_t d) { return log.demonstration(d); });
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    if (group[d] < variants.size()) {
      ++variants[group[d]].count;
      continue;
    }
    auto steps = log.demonstration(d);
    Variant v;
    v.count = 1;
    v.first = d + 1;
    std::size_t length = steps.empty() ? 0 : steps.size() - 1;
    for (std::uint32_t s : steps) length += text[s].size();
    v.steps.reserve(length);
    // At most one allocation each: a log of 100,000 variants had six.
    v.behaviors.reserve(std::min(steps.size(), catalogue.size()));
    for (std::uint32_t s : steps) {
      if (!v.steps.empty()) v.steps += ' ';
      v.steps += text[s];
      const std::uint32_t b = log.symbol(s).behavior;
      if (used_by[b] == variants.size() + 1) continue;
      used_by[b] = variants.size() + 1;
      v.behaviors.push_back(b);
    }
    if (aligned) v.unit_steps = units.demonstration(d);
    variants.push_back(std::move(v));
  }
  // Most frequent first; stable, so ties keep the order they were first shown.
  std::stable_sort(variants.begin(), variants.end(),
                   [](const Variant& a, const Variant& b) { return a.count > b.count; });
  return variants;
}

json variant_json(const Model& model, const Variant& v) {
  json units = json::array();
  for (std::uint32_t s : v.unit_steps)
    units.push_back(model.unit(model.unit_log().unit_of(s)).id);
  json out = {
      {"steps", v.steps}, {"count", v.count}, {"units", units}, {"first", v.first}};
  // The case ID beside the index, when the log has them (a CSV's, an XES
  // trace's concept:name): what the user's own tools call it.
  if (std::string_view id = model.event_log().case_id(v.first - 1); !id.empty())
    out["first_case"] = id;
  return out;
}

std::string lower(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

// The units the session has done, then the one in progress.
std::vector<UnitId> units_so_far(const SessionState& state) {
  std::vector<UnitId> units = state.history;
  if (state.in_progress) units.push_back(state.in_progress->unit);
  return units;
}

bool starts_with(const std::vector<UnitId>& sequence, const std::vector<UnitId>& prefix) {
  return sequence.size() >= prefix.size() &&
         std::equal(prefix.begin(), prefix.end(), sequence.begin());
}

// A variant's unit sequence begins with `prefix`.
bool starts_with(const UnitLog& log, std::span<const std::uint32_t> unit_steps,
                 const std::vector<UnitId>& prefix) {
  if (unit_steps.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (log.unit_of(unit_steps[i]) != prefix[i]) return false;
  }
  return true;
}

// A node of the task graph not done: allowed when everything before it is
// done -- only while the session is in progress. Once it has ended, nothing
// is allowed any more: what a done session did not do was left out (an
// optional step, the option not taken), and a diverged or stuck one can do
// nothing.
std::string_view open_node_state(Outcome outcome, bool ready) {
  if (outcome == Outcome::done) return "skipped";
  if (outcome != Outcome::in_progress) return "waiting";
  return ready ? "allowed" : "waiting";
}

}  // namespace

UnitGraphs::UnitGraphs(std::shared_ptr<const Model> model)
    : model_(std::move(model)), built_(model_->units().size()), graphs_(built_.size()) {}

const PreconditionGraph& UnitGraphs::graph(UnitId unit) {
  if (unit >= graphs_.size()) throw InternalError("UnitGraphs: no such unit");
  std::call_once(built_[unit], [&] {
    graphs_[unit] =
        std::make_unique<const PreconditionGraph>(build_graph(model_->unit_log(), unit));
  });
  return *graphs_[unit];
}

std::string session_status(Outcome outcome, const json& check) {
  if (outcome == Outcome::done && check.is_object() && !check.value("consistent", true))
    return "done_with_mistakes";
  return std::string(to_string(outcome));
}

TaskViews::TaskViews(const std::shared_ptr<LearnedTask>& task, Mode mode,
                     const ConstraintOptions& options)
    : model_(task->shared_model()), graphs_(std::make_shared<UnitGraphs>(model_)) {
  const Model& m = *model_;
  std::shared_ptr<const Constraints> constraints = task->constraints(options);
  precedence_ = precedence_graph_json(m, *constraints);
  json explain = explain_json(m, *constraints);
  for (const auto& instance : explain.value("instances", json::array())) {
    if (!instance.contains("id") || !instance.contains("unit")) continue;
    auto unit = m.unit_by_id(instance["unit"].get<std::string>());
    if (!unit) continue;
    instances_[instance["id"].get<std::string>()] = {
        *unit, instance.value("occurrence", std::size_t{1})};
  }
  variants_ = std::async(std::launch::async, [model = model_] {
                return group_variants(*model);
              }).share();
  json units = json::array();
  for (const auto& u : m.units()) units.push_back(u.id);
  json reply = {{"ok", true},
                {"task", m.header().name},
                {"mode", std::string(to_string(mode))},
                {"demonstrations", m.demonstration_count()},
                {"behaviors", behaviors_json(m)},
                {"units", units},
                {"explain", std::move(explain)},
                {"precedence", precedence_}};
  task_reply_ = reply.dump(-1, ' ', false, json::error_handler_t::replace);
  // A view now, while the server starts listening, builds what a first page
  // would wait for: the checker's indexes and the first unit's graph (one
  // graph, not every unit's: UnitGraphs). Only a warm-up: a request finds
  // the same objects built or builds them itself, so a failure here (no
  // memory) is left to that request to report.
  warm_ = std::async(std::launch::async, [this, task, mode, options] {
    try {
      ServeSession warm(task, mode, 0, options);
      (void)view(warm);
    } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): see above
    }
  });
}

json TaskViews::variants_reply(std::size_t offset, std::size_t limit,
                               const std::string& filter) const {
  limit = std::min(limit, kMaxVariants);
  // The behaviors the filter names by ID or by name.
  std::vector<std::uint32_t> named;
  const auto& catalogue = model_->catalogue().behaviors();
  std::string wanted = lower(filter);
  for (std::size_t b = 0; b < catalogue.size(); ++b) {
    if (catalogue[b].id == filter ||
        (!wanted.empty() && lower(catalogue[b].name) == wanted))
      named.push_back(static_cast<std::uint32_t>(b));
  }
  auto keeps = [&](const Variant& v) {
    if (filter.empty() || v.steps.find(filter) != std::string::npos) return true;
    return std::any_of(named.begin(), named.end(), [&](std::uint32_t b) {
      return std::find(v.behaviors.begin(), v.behaviors.end(), b) != v.behaviors.end();
    });
  };
  json items = json::array();
  std::size_t matching = 0;
  for (const auto& v : variants()) {
    if (!keeps(v)) continue;
    if (matching >= offset && items.size() < limit)
      items.push_back(variant_json(*model_, v));
    ++matching;
  }
  return {{"ok", true},
          {"total_demonstrations", model_->demonstration_count()},
          {"distinct", variants().size()},
          {"offset", offset},
          {"limit", limit},
          {"matching", matching},
          {"items", std::move(items)}};
}

json TaskViews::graph_reply(const std::string& unit) const {
  UnitId id = find_unit(*model_, unit, "unit");
  return {{"ok", true}, {"unit", unit_json(*model_, graphs_->graph(id))}};
}

json TaskViews::view(ServeSession& serve) const {
  json state = serve.handle({{"op", "state"}});
  json next = serve.handle({{"op", "next"}});
  json check = serve.handle({{"op", "check"}});
  const Session& session = std::as_const(serve).session();
  const SessionState& s = session.state();
  std::optional<UnitId> unit;
  if (s.in_progress) {
    unit = s.in_progress->unit;
  } else if (auto proposal = session.next()) {
    unit = proposal->unit;
  }
  json view = {{"ok", true},
               {"state", std::move(state)},
               {"next", std::move(next)},
               {"unit", nullptr},
               {"graph", nullptr},
               {"matched", json::array()},
               {"check", check.value("check", json(nullptr))}};
  view["status"] = session_status(s.outcome, view["check"]);
  if (unit) {
    view["unit"] = model_->unit(*unit).id;
    const PreconditionGraph& graph = graphs_->graph(*unit);
    view["graph"] = unit_json(*model_, graph);
    std::vector<Branch> branches = graph.branches();
    for (std::size_t i = 0; i < branches.size(); ++i)
      if (starts_with(branches[i].history, s.history)) view["matched"].push_back(i);
  }
  // The task graph: each instance is done once its unit was done that often;
  // allowed when everything before it is done.
  std::map<UnitId, std::size_t> done_count;
  for (UnitId u : s.history) ++done_count[u];
  std::map<std::string, bool> done;
  for (const auto& node : precedence_.value("nodes", json::array())) {
    std::string id = node.get<std::string>();
    bool is_done = false;
    if (id == "START") {
      is_done = true;
    } else if (id == "END") {
      is_done = s.outcome == Outcome::done;
    } else if (auto it = instances_.find(id); it != instances_.end()) {
      is_done = done_count[it->second.first] >= it->second.second;
    }
    done[id] = is_done;
  }
  std::map<std::string, bool> ready;
  for (const auto& [id, is_done] : done) ready[id] = true;
  for (const auto& edge : precedence_.value("edges", json::array())) {
    if (!edge.is_array() || edge.size() != 2) continue;
    std::string from = edge[0].get<std::string>();
    std::string to = edge[1].get<std::string>();
    if (!done[from]) ready[to] = false;
  }
  json states = json::object();
  for (const auto& [id, is_done] : done)
    states[id] =
        is_done ? std::string_view("done") : open_node_state(s.outcome, ready[id]);
  view["precedence_states"] = std::move(states);
  // The demonstrations that agree with what was done so far.
  std::vector<UnitId> so_far = units_so_far(s);
  std::size_t agreeing = 0;
  json first = json::array();
  for (const auto& v : variants()) {
    if (!starts_with(model_->unit_log(), v.unit_steps, so_far)) continue;
    agreeing += v.count;
    if (first.size() < kAgreeingShown) first.push_back(v.steps);
  }
  view["agreeing"] = {{"count", agreeing}, {"first", std::move(first)}};
  return view;
}

}  // namespace precon::detail
