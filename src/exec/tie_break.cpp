#include "precon/exec/tie_break.hpp"

#include <string>

#include "learn/unit_log.hpp"
#include "precon/exec/parameters.hpp"
#include "precon/exec/policy.hpp"
#include "precon/learn/model.hpp"

namespace precon {

Option choose_in_world(const Model& model, const std::vector<Option>& options,
                       const TieBreak& tie, const ParameterModel* parameters,
                       const WorldState& world, const std::vector<Option>& alternatives) {
  if (parameters == nullptr || parameters->choices.empty())
    return options[choose(options, tie)];
  std::vector<Option> all = options;
  all.insert(all.end(), alternatives.begin(), alternatives.end());
  std::vector<std::string> behaviors;
  for (const Option& o : all) behaviors.push_back(model.unit(o.unit).members.front());
  auto taken = choose_behavior(*parameters, behaviors, world);
  if (!taken) return options[choose(options, tie)];
  std::vector<Option> narrowed;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (behaviors[i] == *taken) narrowed.push_back(all[i]);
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
