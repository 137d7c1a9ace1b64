#include "task/scene.hpp"

#include <cmath>

namespace precon {

const SceneObject* Scene::object_for(const Step& step) const {
  for (const auto& o : objects) {
    if (o.behavior == step.behavior && o.amount == step.amount) return &o;
  }
  return nullptr;
}

double distance_to(const SceneObject& object, const std::array<double, 3>& hand,
                   bool hand_has_z) {
  double dx = hand[0] - object.at[0];
  double dy = hand[1] - object.at[1];
  double dz = object.has_z && hand_has_z ? hand[2] - object.at[2] : 0.0;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace precon
