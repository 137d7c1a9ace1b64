// The learner of parameters before stop 44 numbered its worlds, kept as the
// reference of tests/parameters_speed_test.cpp (parameters_reference.cpp).
#pragma once

#include "precon/learn/parameters.hpp"
#include "precon/task/task.hpp"

namespace precon::reference {

// What precon::learn_parameters learned at main 70c93c9, the same way.
[[nodiscard]] ParameterModel learn_parameters(const Task& task);

}  // namespace precon::reference
