// A task as the teacher gave it: the catalogue and the demonstrations.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/parameters.hpp"
#include "precon/task/told.hpp"

namespace precon {

// The thesis's relevance threshold (Section 3.3): 50%.
inline const Amount kDefaultThreshold{1, 2};

struct Task {
  std::string name;
  Amount threshold = kDefaultThreshold;
  Catalogue catalogue;
  // False when the file gave no catalogue: then every behavior seen is
  // declared, with the amounts seen as its allowed amounts.
  bool catalogue_given = false;
  std::vector<Demonstration> demonstrations;
  // What the teacher told beyond the demonstrations (told.hpp).
  ToldFacts told;
  // The objects of the world the behaviors' parameters are about, in
  // declaration order (parameters.hpp); empty for a task of the thesis.
  std::vector<WorldObject> objects{};
  std::string source;  // the file it came from, for messages
};

// The task without its demonstrations: name, threshold, catalogue, told
// facts, objects, source.
[[nodiscard]] Task header_of(const Task& task);

// Checks the demonstrations against the catalogue (or, without one, builds
// the catalogue from them), their arguments and states against the
// behaviors' parameters and the task's objects (without a catalogue, the
// parameters are inferred from the arguments as amounts are; each number
// argument gets its Argument::number), then the told facts against it.
// Throws Error with the step's (argument's, state's, fact's) location
// (docs/formats.md, "What is checked").
void validate(Task& task);

// The told objects (fits, does_not_fit) against the task's `objects`, by
// name, when it declares some (validate_told_objects of told.hpp): what
// every reader of told facts checks once the objects are known.
void validate_told_objects(const ToldFacts& told, const std::vector<WorldObject>& objects);

// A step someone gives a front end to check or to record (check's STEPS and
// --file, run --helper, serve's and the web's record, interactive), against
// the task's catalogue as validate() checks a demonstration's steps. When
// the task file declares the catalogue (catalogue_given), a behavior it does
// not have or an amount the behavior cannot do in one step is an InputError
// at the step's `where`: a typo, never a step. Without one, the catalogue is
// only what the demonstrations did, so an amount they never did is returned
// as a note and the step goes on as given (a behavior they never did is
// noted by the check and the session themselves: nullopt). Its arguments
// are checked as a demonstration's (parameters.hpp; docs/formats.md, "What
// is checked": each one declared, given once, of its parameter's kind, a
// declared object in the parameter's category), but a parameter it leaves
// out is not an error here: choosing it is execution's (exec/parameters.hpp).
[[nodiscard]] std::optional<std::string> validate_step(const Task& task, const Step& step);

}  // namespace precon
