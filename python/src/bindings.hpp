// What the binding files of precon._precon share (docs/python.md): the
// Python objects' C++ state, the argument conversions every method reads its
// options with, and one bind_* function per bound class or group, called in
// this order by module.cpp (a class is registered before the methods whose
// signatures name it).
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "convert.hpp"
#include "formats/binary/binary.hpp"
#include "precon/precon.hpp"

namespace precon::python {

namespace py = pybind11;

// A task held as its event log (4 bytes a step), validated.
struct PyTask {
  LoggedTask task;
};

// A learned model and what is learned of it (one LearnedTask: the constraint
// model and the policies per option set, made once, shared by every copy of
// the Python object and safe to ask from several threads, as Dask does).
struct PyModel {
  std::shared_ptr<const Model> model;
  std::shared_ptr<LearnedTask> task;

  explicit PyModel(std::shared_ptr<const Model> m)
      : model(std::move(m)), task(std::make_shared<LearnedTask>(model)) {}
};

// What an execution (or a session so far) did, with the seed and mode that
// `precon run --format json` prints alongside.
struct Execution {
  SessionState state;
  std::uint64_t seed = 0;
  std::string mode;
};

struct PySession {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const Policy> policy;
  Session session;
  std::string mode;
};

struct Check {
  CheckReport report;
};

// Arguments as the program reads them, with its checks and messages
// (options.cpp).
[[nodiscard]] Mode mode_of(const std::string& mode);
[[nodiscard]] std::uint64_t seed_of(const py::int_& seed);
// --order-support and --confidence (a Python amount is written out first).
// The task graph's (graph(precedence=True), precedence()): confidence
// None is kGraphConfidence, the best estimate (docs/constraints.md).
[[nodiscard]] ConstraintOptions graph_constraint_options(const py::object& order_support,
                                                         const py::object& confidence);
[[nodiscard]] ConstraintOptions constraint_options(const py::object& order_support,
                                                   const py::object& confidence);
// The model's policy of `mode` and its constraint model under `options`,
// learned once, without the GIL: a thread waiting for the task's lock must
// not hold the GIL that the thread learning them needs back.
[[nodiscard]] std::shared_ptr<const Policy> policy_of(PyModel& m, const std::string& mode,
                                                      const py::object& order_support,
                                                      const py::object& confidence);
[[nodiscard]] std::shared_ptr<const Constraints> constraints_of(
    PyModel& m, const ConstraintOptions& options);
[[nodiscard]] py::object json_to_python(const nlohmann::json& value);

// Catalogues and thresholds as Python gives them (task.cpp).
[[nodiscard]] py::dict catalogue_dict(const Catalogue& catalogue);
[[nodiscard]] Catalogue catalogue_of(const py::dict& specs);
[[nodiscard]] Amount threshold_of(const py::object& value);

// Told facts as Python values (told.cpp): tell()'s keyword arguments
// ({behavior: [needs]}, [required], [optional], [[alternatives]],
// [[not_alternatives]], {BEHAVIOR.PARAMETER: [objects]} fits and
// does_not_fit; each ID told at "<told>:N",
// N counting the IDs given, for messages), validated on their own against
// the catalogue, and the told dict; Model.questions (`precon ask --format
// json`'s list, the first `max`).
[[nodiscard]] ToldFacts told_of(const Catalogue& catalogue,
                                const py::object& preconditions,
                                const py::object& required, const py::object& optional,
                                const py::object& alternatives,
                                const py::object& not_alternatives,
                                const py::object& fits, const py::object& does_not_fit);
[[nodiscard]] py::dict told_dict(const ToldFacts& told);
[[nodiscard]] py::object questions_of(PyModel& m, const py::object& max,
                                      const py::object& order_support,
                                      const py::object& confidence);

// The binary format (src/formats/binary/) as Python bytes: the bytes that
// `write(BinaryWriter&)` writes, counted first, then written without the
// GIL into the bytes object itself (a 100 MB log is one copy).
template <typename Write>
py::bytes pickled(Write write) {
  detail::BinaryWriter counter;
  write(counter);
  py::bytes out(nullptr, counter.written());
  detail::BinaryWriter writer(PyBytes_AS_STRING(out.ptr()));
  {
    py::gil_scoped_release release;
    write(writer);
  }
  return out;
}
// The bytes of a bytes object, without a copy.
[[nodiscard]] std::string_view bytes_view(const py::bytes& b);

void bind_steps(py::module_& mod);      // Step, ExecutedStep (steps.cpp)
void bind_execution(py::module_& mod);  // Execution (execution.cpp)
void bind_session(py::module_& mod);    // Session (session.cpp)
void bind_checker(py::module_& mod);    // CheckResult (checker.cpp)
// Model's class is registered before Task's methods, so that the signature
// of Task.learn names it (precon._precon.Model), then given its methods.
[[nodiscard]] py::class_<PyModel> declare_model(py::module_& mod);  // model.cpp
void bind_task(py::module_& mod);                                   // Task (task.cpp)
void bind_model(py::class_<PyModel>& model);  // Model's methods (model.cpp)
void bind_loading(py::module_& mod);          // load, load_task, ... (loading.cpp)
void bind_dask(py::module_& mod);             // precon.dask's rounds (dask.cpp)
void bind_dataframe(py::module_& mod);        // from_dataframe's calls (dataframe.cpp)

}  // namespace precon::python
