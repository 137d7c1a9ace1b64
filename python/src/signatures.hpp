// Arguments and results that the bindings take or give as any Python object,
// named in the signatures help() shows by what they hold (docs/python.md,
// "The API"): `order_support: Union[int, Fraction, str] = 1` rather than
// `object = 1`. A Typed<Spelling> is a py::object that accepts every value
// (the binding checks it, with the library's messages) and that pybind11
// names by Spelling::name: the stubs' types written out, in the typing
// module's spelling that pybind11 uses for the rest (Optional[str]).
#pragma once

#include <pybind11/pybind11.h>

namespace precon::python {

template <typename Spelling>
class Typed : public pybind11::object {
 public:
  PYBIND11_OBJECT_DEFAULT(Typed, object, accepts)

 private:
  static bool accepts(PyObject* /*value*/) { return true; }
};

namespace spelling {
namespace pyd = pybind11::detail;
struct Amount {
  static constexpr auto name = pyd::const_name("Union[int, Fraction, str]");
};
struct OptionalAmount {
  static constexpr auto name = pyd::const_name("Optional[Union[int, Fraction, str]]");
};
struct Steps {
  static constexpr auto name =
      pyd::const_name("Union[str, Iterable[Union[Step, str, tuple]]]");
};
struct Helpers {
  static constexpr auto name = pyd::const_name("Optional[Iterable[Union[tuple, str]]]");
};
struct OptionalInt {
  static constexpr auto name = pyd::const_name("Optional[int]");
};
struct Preconditions {
  static constexpr auto name = pyd::const_name("Optional[Dict[str, Iterable[str]]]");
};
struct ToldObjects {
  static constexpr auto name = pyd::const_name("Optional[Dict[str, Iterable[str]]]");
};
struct Behaviors {
  static constexpr auto name = pyd::const_name("Optional[Iterable[str]]");
};
struct Groups {
  static constexpr auto name = pyd::const_name("Optional[Iterable[Iterable[str]]]");
};
struct TextOrDict {
  static constexpr auto name = pyd::const_name("Union[str, dict]");
};
struct TextOrBytes {
  static constexpr auto name = pyd::const_name("Union[str, bytes]");
};
struct Dict {
  static constexpr auto name = pyd::const_name("dict");
};
struct Dicts {
  static constexpr auto name = pyd::const_name("List[dict]");
};
}  // namespace spelling

using AmountArg = Typed<spelling::Amount>;
using OptionalAmountArg = Typed<spelling::OptionalAmount>;
using StepsArg = Typed<spelling::Steps>;
using HelpersArg = Typed<spelling::Helpers>;
using OptionalIntArg = Typed<spelling::OptionalInt>;
using PreconditionsArg = Typed<spelling::Preconditions>;
using ToldObjectsArg = Typed<spelling::ToldObjects>;
using BehaviorsArg = Typed<spelling::Behaviors>;
using GroupsArg = Typed<spelling::Groups>;
using TextOrDict = Typed<spelling::TextOrDict>;
using TextOrBytes = Typed<spelling::TextOrBytes>;
using JsonDict = Typed<spelling::Dict>;
using JsonDicts = Typed<spelling::Dicts>;

}  // namespace precon::python

namespace pybind11::detail {
template <typename Spelling>
struct handle_type_name<precon::python::Typed<Spelling>> {
  static constexpr auto name = Spelling::name;
};
}  // namespace pybind11::detail
