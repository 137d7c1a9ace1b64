#include "precon/exec/tie_break.hpp"

#include <string>

#include "learn/unit_log.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/exec/policy.hpp"
#include "precon/learn/model.hpp"

namespace precon {

namespace {

// The options the plan made, without those it keeps open for the world
// (Option::open): all of them when it keeps none.
std::vector<Option> planned_of(const std::vector<Option>& options) {
  std::vector<Option> out;
  for (const Option& o : options) {
    if (!o.open) out.push_back(o);
  }
  return out.empty() ? options : out;
}

}  // namespace

Option choose_in_world(const Model& model, const std::vector<Option>& options,
                       const TieBreak& tie, const ParameterModel* parameters,
                       const WorldState& world) {
  const std::vector<Option> planned = planned_of(options);
  if (parameters == nullptr || parameters->choices.empty())
    return planned[choose(planned, tie)];
  std::vector<std::string> behaviors;
  for (const Option& o : options) behaviors.push_back(model.unit(o.unit).members.front());
  auto taken = choose_behavior(*parameters, behaviors, world);
  if (!taken) return planned[choose(planned, tie)];
  std::vector<Option> narrowed;
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (behaviors[i] == *taken) narrowed.push_back(options[i]);
  }
  return narrowed[choose(narrowed, tie)];
}

std::size_t tie_break(std::uint64_t seed, const std::vector<UnitId>& history,
                      std::size_t n) {
  TieBreak tie(seed);
  for (UnitId u : history) tie.advance(u);
  return tie.pick(n);
}

}  // namespace precon
