#include "formats/json/json.hpp"

#include <utility>

#include "learn/normalize.hpp"
#include "learn/precondition_graph.hpp"
#include "learn/unit_log.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"

namespace precon {

nlohmann::json amount_json(const Amount& amount) {
  if (amount.is_integer()) return amount.num();
  if (amount.is_decimal()) return amount.to_double();
  return amount.to_string();
}

Amount amount_from_json(const nlohmann::json& value) {
  std::string text;
  if (value.is_number_unsigned() || value.is_number_integer()) {
    if (value.get<std::int64_t>() < 0) throw InputError("an amount cannot be negative");
    return Amount(value.get<std::int64_t>());
  }
  if (value.is_number_float()) {
    text = value.dump();  // shortest form that reads back, e.g. 0.5
  } else if (value.is_string()) {
    text = value.get<std::string>();
  } else {
    throw InputError("expected an amount (a number or a string such as \"1/3\")");
  }
  auto amount = Amount::parse(text);
  if (!amount) throw InputError("invalid amount '" + text + "'");
  return *amount;
}

namespace {

nlohmann::json unit_summary_json(const Model& model, UnitId id) {
  const Unit& unit = model.unit(id);
  double support = static_cast<double>(unit.demonstrations) /
                   static_cast<double>(model.demonstration_count());
  return {{"id", unit.id},
          {"members", unit.members},
          {"support", support},
          {"demonstrations", unit.demonstrations}};
}

}  // namespace

nlohmann::json unit_json(const Model& model, UnitId id) {
  return unit_json(model, model.graphs().at(id));
}

nlohmann::json unit_json(const Model& model, const PreconditionGraph& graph) {
  const UnitId id = graph.root();
  nlohmann::json branches = nlohmann::json::array();
  for (const auto& branch : graph.branches()) {
    nlohmann::json history = nlohmann::json::array();
    for (UnitId u : branch.history) history.push_back(model.unit(u).id);
    branches.push_back({{"history", history}, {"count", branch.count}});
  }
  nlohmann::json out = unit_summary_json(model, id);
  out["branches"] = std::move(branches);
  return out;
}

void add_removed_json(nlohmann::json& out, const Model& model) {
  nlohmann::json removed = nlohmann::json::array();
  nlohmann::json removed_details = nlohmann::json::array();
  for (const auto& r : model.removed()) {
    removed.push_back(r.behavior);
    removed_details.push_back(
        {{"behavior", r.behavior}, {"demonstrations", r.demonstrations}, {"of", r.of}});
  }
  out["removed"] = std::move(removed);
  out["removed_details"] = std::move(removed_details);
}

namespace {

template <typename UnitJson>
nlohmann::json units_json(const Model& model, UnitJson unit) {
  nlohmann::json units = nlohmann::json::array();
  for (UnitId u = 0; u < model.units().size(); ++u) units.push_back(unit(model, u));
  nlohmann::json out = {{"units", units}};
  add_removed_json(out, model);
  return out;
}

}  // namespace

nlohmann::json graph_json(const Model& model) {
  return units_json(model, [](const Model& m, UnitId u) { return unit_json(m, u); });
}

nlohmann::json learned_json(const Model& model) {
  return units_json(model, unit_summary_json);
}

nlohmann::json step_json(const ExecutedStep& step) {
  nlohmann::json out = {{"behavior", step.behavior},
                        {"amount", amount_json(step.amount)},
                        {"actor", std::string(to_string(step.actor))}};
  if (step.ignored) out["ignored"] = true;
  return out;
}

nlohmann::json told_json(const ToldFacts& told) {
  auto names = [](const auto& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const ToldName& n : list) out.push_back(n.id);
    return out;
  };
  nlohmann::json preconditions = nlohmann::json::array();
  for (const ToldPreconditions& p : told.preconditions)
    preconditions.push_back({{"behavior", p.behavior.id}, {"needs", names(p.needs)}});
  nlohmann::json out = {{"preconditions", std::move(preconditions)},
                        {"required", names(told.required)},
                        {"optional", names(told.optional)}};
  // Only when told: the JSON of facts without them stays as it was.
  auto groups = [&](const std::vector<ToldGroup>& list) {
    nlohmann::json g = nlohmann::json::array();
    for (const ToldGroup& group : list) g.push_back(names(group.behaviors));
    return g;
  };
  if (!told.alternatives.empty()) out["alternatives"] = groups(told.alternatives);
  if (!told.not_alternatives.empty())
    out["not_alternatives"] = groups(told.not_alternatives);
  // In the order told, as preconditions are: [{"parameter": "Clean.toy",
  // "objects": [...]}].
  auto objects = [&](const ToldList<ToldObjects>& list) {
    nlohmann::json o = nlohmann::json::array();
    for (const ToldObjects& entry : list)
      o.push_back({{"parameter", entry.parameter.id}, {"objects", names(entry.objects)}});
    return o;
  };
  if (!told.fits.empty()) out["fits"] = objects(told.fits);
  if (!told.does_not_fit.empty()) out["does_not_fit"] = objects(told.does_not_fit);
  return out;
}

nlohmann::json divergence_json(const Divergence& divergence) {
  return {{"step", divergence.step + 1}, {"message", divergence.message}};
}

nlohmann::json execution_json(const SessionState& state) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& step : state.steps) steps.push_back(step_json(step));
  nlohmann::json out = {{"outcome", std::string(to_string(state.outcome))},
                        {"steps", steps},
                        {"warnings", state.warnings}};
  if (state.divergence) out["divergence"] = divergence_json(*state.divergence);
  return out;
}

}  // namespace precon
