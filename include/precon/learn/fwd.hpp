// Declarations of the learning layer's types without their definitions (as
// <iosfwd> does for streams): a header that only names them includes this,
// and the file that uses them includes the header that defines them.
//
// Private: include "precon/learn/model.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/learn/model.hpp"

#include <cstdint>

namespace precon {

// A unit: a behavior, or a generalized behavior ("B+E+V"); an index into
// Model::units().
using UnitId = std::uint32_t;

struct Unit;
struct UnitStep;
class UnitLog;
struct Removal;
struct Repeat;
struct Normalized;
class PreconditionGraph;
class PrefixIndex;
class Model;
class Constraints;
struct ConstraintStatistics;
struct ConstraintOptions;
struct MemberRef;
struct ParameterModel;

// From the task layer, which learning reads.
class EventLog;
struct LoggedTask;

}  // namespace precon
