// precon._precon: the C++ library as a Python extension (docs/python.md). The
// package precon/__init__.py re-exports it and adds the pandas and networkx
// views. Everything here calls the library: the JSON a method returns is the
// one the `precon` program prints, from the same io/ functions. One file per
// bound class or group (bindings.hpp); this one only calls them, in an order
// where a class is registered before the signatures that name it.
#include <pybind11/pybind11.h>

#include <string>

#include "bindings.hpp"
#include "util/files.hpp"

namespace {

const char* kModuleDoc = R"doc(The C++ core of the precon package (use ``import precon``).

Learn a task from demonstrations, execute it with a helper, explain and check
it: the C++ library of the ``precon`` program, called in-process.)doc";

}  // namespace

PYBIND11_MODULE(_precon, mod) {
  using namespace precon;
  using namespace precon::python;
  namespace py = pybind11;
  mod.doc() = kModuleDoc;
  mod.attr("__version__") = std::string(kVersion);
  mod.attr("MODEL_FORMAT_VERSION") = kModelFormatVersion;
  register_errors();
  // The module's input limit is the library's default (1 GiB): it reads no
  // environment (PRECON_MAX_INPUT_BYTES is the program's) and installs no
  // signal handlers (a KeyboardInterrupt unwinds, which removes an
  // interrupted write's files; util/files.hpp).
  set_default_input_limit(InputLimit{});
  // help() names the classes as they are imported, precon.Model rather than
  // precon._precon.Model: a class takes its __module__ from the module's
  // __name__ when it is made, and a signature names a class by that
  // __module__ when the function is defined. The module's own name is put
  // back before the import machinery sees it.
  py::object own_name = mod.attr("__name__");
  mod.attr("__name__") = "precon";
  bind_steps(mod);
  bind_execution(mod);
  bind_session(mod);
  bind_checker(mod);
  auto model = declare_model(mod);
  bind_task(mod);
  bind_model(model);
  bind_loading(mod);
  bind_dask(mod);
  bind_dataframe(mod);
  mod.attr("__name__") = own_name;
}
