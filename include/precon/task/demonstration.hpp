// Steps and demonstrations in step notation: "F(2) Sa(1) St St (1/4)".
//
// Private: include "precon/task/task.hpp", which includes this
// (docs/development.md, "The public API").
#pragma once
// IWYU pragma: private, include "precon/task/task.hpp"

#include <string>
#include <string_view>
#include <vector>

#include "precon/task/amount.hpp"
#include "precon/task/parameters.hpp"
#include "precon/util/error.hpp"

namespace precon {

// One primitive step: a behavior done once with an amount, and the
// behavior's parameters given values ("Clean(1, toy=blue_toy)"; none for a
// behavior without parameters, parameters.hpp).
struct Step {
  std::string behavior;
  Amount amount{1};
  Location where;  // where it was written, for error messages
  std::vector<Argument> arguments{};  // in the order written

  friend bool operator==(const Step& a, const Step& b) {
    return a.behavior == b.behavior && a.amount == b.amount && a.arguments == b.arguments;
  }
};

// A teacher's demonstration: the steps in the order they were done.
struct Demonstration {
  std::vector<Step> steps;
  Location where;
  std::string case_id{};  // the log's case it was read from ("" for none)
  // The states recorded before its steps (parameters.hpp), by step; empty
  // when none was recorded.
  std::vector<StepState> states{};
};

// True for letters, digits and '_' starting with a letter.
[[nodiscard]] bool is_valid_behavior_id(std::string_view id);

// Parses a whitespace-separated sequence of steps. `start` is where the
// text begins in its file; errors point at the offending character.
[[nodiscard]] std::vector<Step> parse_steps(std::string_view text,
                                            const Location& start = {});

// Parses exactly one step ("E(1)"); throws Error otherwise.
[[nodiscard]] Step parse_step(std::string_view text, const Location& start = {});

// Parses a demonstration of the plain-text form: steps with the states
// recorded before them in brackets, "[t1 t2 box] Put(toy=t1, place=box)
// [box.full=true] Put(toy=t2, place=shelf)" (docs/formats.md). A state after
// the last step is the one after it (StepState::step == the step count).
// `where` is `start`; without brackets it has parse_steps's steps.
[[nodiscard]] Demonstration parse_demonstration(std::string_view text,
                                                const Location& start = {});

// The arguments of a step as written after its amount, "toy=t1, distance=10"
// (a log's precon:arguments attribute); none for a blank text.
[[nodiscard]] std::vector<Argument> parse_arguments(std::string_view text,
                                                    const Location& start = {});
// "toy=t1, distance=10": what parse_arguments reads back.
[[nodiscard]] std::string format_arguments(const std::vector<Argument>& arguments);

// "F(2)"; a step notation that parse_step reads back.
[[nodiscard]] std::string format_step(std::string_view behavior, const Amount& amount);
// "F(2)" without arguments (as above), "Clean(1, toy=blue_toy)" with them.
[[nodiscard]] std::string format_step(const Step& step);
[[nodiscard]] std::string format_steps(const std::vector<Step>& steps);
// The steps with their states in brackets: what parse_demonstration reads back.
[[nodiscard]] std::string format_demonstration(const Demonstration& demo);

}  // namespace precon
