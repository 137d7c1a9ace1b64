#include "present/parameters_json.hpp"

#include "precon/learn/model.hpp"
#include "precon/present/explain.hpp"

namespace precon::detail {
namespace {

using nlohmann::json;

json attributes_json(const Attributes& attributes) {
  json out = json::object();
  for (const auto& [key, value] : attributes) out[key] = value;
  return out;
}

json category_json(const Category& category) {
  json out = {{"shared", attributes_json(category.shared)}};
  if (!category.varying.empty()) {
    out["varying"] = category.varying;
    out["values"] = category.values;
  }
  if (!category.excluded.empty()) out["excluded"] = attributes_json(category.excluded);
  return out;
}

json test_json(const AttributeTest& test) {
  return {{"subject", test.subject},
          {"attribute", test.attribute},
          {"value", test.value},
          {"negated", test.negated}};
}

json tests_json(const std::vector<AttributeTest>& tests) {
  json out = json::array();
  for (const auto& test : tests) out.push_back(test_json(test));
  return out;
}

json list_json(const DecisionList& list) {
  json cases = json::array();
  for (const auto& c : list.cases)
    cases.push_back({{"when", tests_json(c.when)}, {"then", c.then}, {"support", c.support}});
  return {{"cases", cases},
          {"otherwise", list.otherwise},
          {"correct", list.correct},
          {"decisions", list.decisions}};
}

json parameter_json(const LearnedParameter& p) {
  json out = {{"behavior", p.behavior},
              {"name", p.name},
              {"kind", p.kind == ParameterKind::object ? "object" : "number"},
              {"uses", p.uses},
              {"seen", p.seen}};
  if (p.constant) out["constant"] = *p.constant;
  if (p.kind == ParameterKind::object) {
    out["category"] = category_json(p.category);
    out["available"] = p.available;
    out["any"] = p.any;
    // Not determined: how many other categories fit as well, and the first.
    if (p.alternatives > 0) {
      out["alternatives"] = p.alternatives;
      if (p.alternative) out["alternative"] = category_json(*p.alternative);
    }
    if (p.rule) out["rule"] = list_json(*p.rule);
    if (p.choice) {
      out["choice"] = {{"prefer", tests_json(p.choice->prefer)},
                       {"order_by", p.choice->order_by},
                       {"descending", p.choice->descending},
                       {"correct", p.choice->correct},
                       {"decisions", p.choice->decisions}};
    }
  } else {
    if (p.low) out["low"] = p.low->to_string();
    if (p.high) out["high"] = p.high->to_string();
    if (p.target) out["target"] = p.target->to_string();
    out["unit"] = p.unit;
  }
  return out;
}

}  // namespace

nlohmann::json parameters_json(const ParameterModel& model, const Task& header) {
  json parameters = json::array();
  for (const auto& p : model.parameters) parameters.push_back(parameter_json(p));
  json quantifiers = json::array();
  for (const auto& q : model.quantifiers) {
    quantifiers.push_back({{"behavior", q.behavior},
                           {"parameter", q.parameter},
                           {"category", category_json(q.category)},
                           {"demonstrations", q.demonstrations},
                           {"counts", q.counts}});
  }
  json choices = json::array();
  for (const auto& c : model.choices)
    choices.push_back({{"options", c.options}, {"rule", list_json(c.rule)}});
  return {{"lines", describe_parameters(model, header)},
          {"parameters", parameters},
          {"quantifiers", quantifiers},
          {"choices", choices}};
}

}  // namespace precon::detail

namespace precon {

std::string explain_text(const Model& model, const Constraints& c,
                         const ParameterModel& parameters) {
  std::string text = explain_text(model, c);
  if (!model.has_parameters()) return text;
  text += "parameters, the world and \"all of them\":\n";
  std::vector<std::string> lines = describe_parameters(parameters, model.header());
  if (lines.empty()) text += "  none\n";
  for (const auto& line : lines) text += "  " + line + "\n";
  return text;
}

nlohmann::json explain_json(const Model& model, const Constraints& c,
                            const ParameterModel& parameters) {
  nlohmann::json out = explain_json(model, c);
  if (model.has_parameters()) out["parameters"] = detail::parameters_json(parameters, model.header());
  return out;
}

}  // namespace precon
