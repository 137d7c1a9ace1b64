// Session: one execution step by step, for a robot's control loop.
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace precon::python {

void bind_session(py::module_& mod) {
  py::class_<PySession>(mod, "Session",
                        R"doc(One execution step by step, for a robot's control loop.

Made by ``model.session(seed, mode)``::

    session = model.session(seed=0)
    while (step := session.next()) is not None:
        robot.do(step)                    # your robot
        session.record(step, "robot")     # or what a helper did: record("E(1)", "helper")

``next()`` proposes the step to do now (the same again until ``record()``);
``record()`` reports a step done by the robot or a helper, fully or partly, and
returns the outcome; a step the model cannot place makes it "diverged" (never an
exception).)doc")
      .def(
          "next",
          [](const PySession& s) -> std::optional<Step> {
            auto proposal = s.session.next();
            if (!proposal) return std::nullopt;
            return std::move(proposal->step);
          },
          "The step to do now (a Step, with its arguments chosen in the session's world), "
          "or None when the execution is over.")
      .def(
          "record",
          [](PySession& s, const py::handle& step, const std::string& actor) {
            auto who = parse_actor(actor);
            if (!who)
              throw InputError("actor: expected robot or helper, got '" + actor + "'");
            Outcome outcome = py::isinstance<Step>(step)
                                  ? s.session.record(step.cast<const Step&>(), *who)
                                  : s.session.record(to_step(step, Location{}), *who);
            return std::string(to_string(outcome));
          },
          py::arg("step"), py::arg("actor") = "robot",
          R"doc(Reports a step done: a Step, "E(1)" or ("E", 1); actor "robot" or "helper".

A step's arguments are what it was done with (``Step("Put", 1, {"toy": "duck"})``
or ``"Put(toy=duck)"``): a helper's other allowed value is taken, one outside what
was learned is a warning in ``state().warnings``. Returns the outcome:
"in_progress", "done", "diverged" or "stuck".)doc")
      .def(
          "observe",
          [](PySession& s, const py::object& world, const py::object& state) {
            const Task& header = s.model->header();
            if (!s.model->has_parameters())
              throw InputError("observe: the task has no parameters or objects, so no world "
                               "(docs/parameters.md)");
            if (world.is_none() == state.is_none())
              throw py::type_error(
                  "observe: give world= (the objects present) or state= (what changed), "
                  "one of them");
            if (!world.is_none()) {
              s.session.observe(initial_state(header.objects, {to_scene(world, header)}));
              return;
            }
            WorldState now = s.session.world();
            apply_state(now, header.objects, to_scene(state, header));
            s.session.observe(std::move(now));
          },
          py::arg("world") = py::none(), py::arg("state") = py::none(),
          R"doc(Tells the session the state of the world now, before its next step.

``world``: the objects present, each with the attributes sensed (over its declared
ones): ``{"duck": {}, "box": {"open": "true"}}`` or the state notation
``"[duck box box.open=true]"``; it replaces the world. ``state``: what changed, in
the same forms, applied over the world (each object named gets the attributes
given; the others stay). One of the two. The next steps' arguments, how many
times a quantified behavior is done and a behavior chosen by the world follow it
(docs/parameters.md). InputError for an object the task does not declare, or a
task without parameters or objects.)doc")
      .def_property_readonly(
          "world", [](const PySession& s) { return world_dict(s.session.world()); },
          R"doc(The world the session is in: {object: {attribute: value}}, the task's objects
until observe() says otherwise; {} for a task without objects.)doc")
      .def(
          "state",
          [](const PySession& s) {
            return Execution{s.session.state(), s.session.seed(), s.mode};
          },
          "Where the execution stands, as an Execution (outcome, steps, warnings).")
      .def_property_readonly(
          "outcome",
          [](const PySession& s) { return std::string(to_string(s.session.outcome())); },
          "The outcome so far.")
      .def_property_readonly(
          "remaining",
          [](const PySession& s) -> py::object {
            const auto& st = s.session.state();
            if (!st.in_progress) return py::none();
            return to_fraction(st.remaining());
          },
          "What remains of the member being done (a Fraction), or None between units.")
      .def(
          "copy", [](const PySession& s) { return PySession(s); },
          "An independent session in the same state (to try a step, or roll back).")
      .def("__copy__", [](const PySession& s) { return PySession(s); });
}

}  // namespace precon::python
