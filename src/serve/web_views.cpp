// What `precon web`'s page shows, as JSON: the task (catalogue, explain,
// task graph), its demonstrations grouped into variants, one unit's graph,
// and one session's view (docs/protocol.md, "Over HTTP: precon web").
#include <algorithm>
#include <string_view>
#include <unordered_map>
#include <utility>

#include "formats/json/json.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"
#include "precon/task/event_log.hpp"
#include "present/describe.hpp"
#include "serve/web_internal.hpp"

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
    out.push_back(std::move(b));
  }
  return out;
}

// The demonstrations grouped by their exact sequence of steps: a model of
// 100,000 demonstrations usually has far fewer variants, and the page shows
// those.
std::vector<Variant> group_variants(const Model& model) {
  const EventLog& log = model.event_log();
  const UnitLog& units = model.unit_log();
  const auto& catalogue = model.catalogue().behaviors();
  bool aligned = units.demonstration_count() == log.demonstration_count();
  std::vector<Variant> variants;
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    auto steps = log.demonstration(d);
    std::string key(reinterpret_cast<const char*>(steps.data()),
                    steps.size() * sizeof(std::uint32_t));
    auto [it, added] = index.emplace(std::move(key), variants.size());
    if (!added) {
      ++variants[it->second].count;
      continue;
    }
    Variant v;
    v.count = 1;
    v.first = d + 1;
    for (std::uint32_t s : steps) {
      const Symbol& symbol = log.symbol(s);
      if (!v.steps.empty()) v.steps += ' ';
      v.steps += format_step(catalogue.at(symbol.behavior).id, symbol.amount);
      if (std::find(v.behaviors.begin(), v.behaviors.end(), symbol.behavior) ==
          v.behaviors.end())
        v.behaviors.push_back(symbol.behavior);
    }
    if (aligned)
      for (std::uint32_t s : units.demonstration(d)) v.units.push_back(units.unit_of(s));
    variants.push_back(std::move(v));
  }
  // Most frequent first; stable, so ties keep the order they were first shown.
  std::stable_sort(variants.begin(), variants.end(),
                   [](const Variant& a, const Variant& b) { return a.count > b.count; });
  return variants;
}

json variant_json(const Model& model, const Variant& v) {
  json units = json::array();
  for (UnitId u : v.units) units.push_back(model.unit(u).id);
  return {{"steps", v.steps}, {"count", v.count}, {"units", units}, {"first", v.first}};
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

std::string session_status(Outcome outcome, const json& check) {
  if (outcome == Outcome::done && check.is_object() && !check.value("consistent", true))
    return "done_with_mistakes";
  return std::string(to_string(outcome));
}

TaskViews::TaskViews(const std::shared_ptr<LearnedTask>& task, Mode mode,
                     const ConstraintOptions& options)
    : model_(task->shared_model()) {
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
  variants_ = group_variants(m);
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
  // The model builds its graphs and the checker's indexes on first use: a
  // view now, before the server listens, so that the first page to open
  // does not wait for them (1.7 s at 100,000 demonstrations).
  ServeSession warm(task, mode, 0, options);
  (void)view(warm);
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
  for (const auto& v : variants_) {
    if (!keeps(v)) continue;
    if (matching >= offset && items.size() < limit)
      items.push_back(variant_json(*model_, v));
    ++matching;
  }
  return {{"ok", true},
          {"total_demonstrations", model_->demonstration_count()},
          {"distinct", variants_.size()},
          {"offset", offset},
          {"limit", limit},
          {"matching", matching},
          {"items", std::move(items)}};
}

json TaskViews::graph_reply(const std::string& unit) const {
  UnitId id = find_unit(*model_, unit, "unit");
  return {{"ok", true}, {"unit", unit_json(*model_, id)}};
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
    view["graph"] = unit_json(*model_, *unit);
    std::vector<Branch> branches = model_->graphs().at(*unit).branches();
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
    states[id] = is_done ? std::string_view("done") : open_node_state(s.outcome, ready[id]);
  view["precedence_states"] = std::move(states);
  // The demonstrations that agree with what was done so far.
  std::vector<UnitId> so_far = units_so_far(s);
  std::size_t agreeing = 0;
  json first = json::array();
  for (const auto& v : variants_) {
    if (!starts_with(v.units, so_far)) continue;
    agreeing += v.count;
    if (first.size() < kAgreeingShown) first.push_back(v.steps);
  }
  view["agreeing"] = {{"count", agreeing}, {"first", std::move(first)}};
  return view;
}

}  // namespace precon::detail
