// The scene of a task file: the tracked objects on the table and what touching
// each of them means (docs/sensing.md). Geometry and time are measurements,
// so they are doubles; the amount a contact makes stays an exact Amount.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"

namespace precon {

// Defaults of the scene's knobs (docs/sensing.md).
inline constexpr double kDefaultMinContact = 1.0;   // seconds
inline constexpr double kDefaultHysteresis = 0.25;  // leave at radius * 1.25
inline constexpr double kDefaultMaxGap = 0.3;       // seconds

struct SceneObject {
  std::string name;            // "flour_bowl"
  std::array<double, 3> at{};  // metres; z is 0 for a 2-D object
  bool has_z = false;          // declared as [x, y, z]
  double radius = 0;           // metres, > 0
  std::string behavior;        // what one contact does: "F"
  Amount amount{1};            // ... with this amount
  Location where;              // where it was declared
};

struct Scene {
  double min_contact = kDefaultMinContact;  // shorter contacts are pass-overs
  double hysteresis = kDefaultHysteresis;   // enter at r, leave at r * (1 + h)
  double max_gap = kDefaultMaxGap;          // a shorter absence keeps a contact
  std::vector<SceneObject> objects;         // in declaration order
  std::array<double, 3> home{};             // where generated tracks start and rest
  Location where;                           // the `scene:` key

  // The first declared object whose contact makes this step; nullptr if none.
  [[nodiscard]] const SceneObject* object_for(const Step& step) const;
  // The radius at which a contact with `object` ends.
  [[nodiscard]] double exit_radius(const SceneObject& object) const {
    return object.radius * (1 + hysteresis);
  }
};

// Distance of a hand position to an object's center: in the table plane for
// a 2-D object (the hand's height does not matter), in space for a 3-D one
// when the hand has a height too.
[[nodiscard]] double distance_to(const SceneObject& object,
                                 const std::array<double, 3>& hand, bool hand_has_z);

}  // namespace precon
