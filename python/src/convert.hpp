// Python values to precon's and back: exact amounts (fractions.Fraction), steps,
// and precon's errors as the package's exceptions (precon/_errors.py).
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "precon/exec/run.hpp"
#include "precon/task/amount.hpp"
#include "precon/task/demonstration.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"

namespace precon::python {

namespace py = pybind11;

// An amount from a Python value: an int, a fractions.Fraction (any
// numbers.Rational), a decimal.Decimal, a string ("2", "0.5", "1/4"), or a
// float only when it is exactly the short decimal it prints as (0.5, 2.0; not
// 0.1, which is 3602879701896397/36028797018963968): TypeError otherwise.
// Bad values (negative, zero denominators, too large) are InputError naming
// `what` and `where`.
[[nodiscard]] Amount to_amount(py::handle value, const std::string& what,
                               const Location& where = {});
// fractions.Fraction(num, den).
[[nodiscard]] py::object to_fraction(const Amount& amount);

// A step from a precon.Step, a step string ("E(1)") or a (behavior, amount)
// pair (amount optional: ("E",) is E(1)).
[[nodiscard]] Step to_step(py::handle value, const Location& where);
// A step's arguments from Python: None or a dict {name: value}, a value an
// object's name (str) or a number (int, Fraction, or a str such as "1/2").
[[nodiscard]] std::vector<Argument> to_arguments(py::handle value,
                                                 const std::string& behavior);
// {name: value}: an object's name as str, a number as fractions.Fraction.
[[nodiscard]] py::dict arguments_dict(const std::vector<Argument>& arguments);
// {attribute: value} (str: str).
[[nodiscard]] py::dict attributes_dict(const Attributes& attributes);
// {object: {attribute: value}}: the objects present and their attributes.
[[nodiscard]] py::dict world_dict(const WorldState& world);
// A scene or a state from Python, over `header`'s objects: a dict {object:
// {attribute: value} or None} (a value a str, an int, a Fraction or a bool),
// or a str in the state notation, "[duck box.open=true]" (the brackets
// optional). InputError for an object the task does not declare (when it
// declares objects), a bad name or value.
[[nodiscard]] StepState to_scene(const py::object& value, const Task& header);
// Steps from a string in step notation, or an iterable of steps as above.
[[nodiscard]] std::vector<Step> to_steps(py::handle value, const Location& where);
// Helper events from "K: STEP" strings or (K, step) pairs.
[[nodiscard]] std::vector<HelperEvent> to_helpers(py::handle value);

// Raises the package's exception for a precon error (InputError,
// PreconSystemError, InternalError); registered once by the module.
void register_errors();

}  // namespace precon::python
