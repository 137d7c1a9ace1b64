// from_dataframe's and to_dataframe's calls into C++ (event_log.hpp).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "event_log.hpp"
#include "formats/event_log/activity_names.hpp"

namespace precon::python {

void bind_dataframe(py::module_& mod) {
  mod.def("_factorize_strings", &factorize_strings, py::arg("values"),
          "Internal: pandas.factorize(values, sort=False) for str objects, or None.");
  mod.def(
      "_task_from_codes",
      [](const Codes& cases, const std::vector<std::string>& case_ids,
         const std::optional<Codes>& times,
         std::optional<std::int64_t> missing_time, const Codes& activities,
         const std::vector<std::string>& behaviors,
         const std::optional<std::vector<std::string>>& ids,
         const std::optional<Codes>& amount_codes, const py::list& amounts,
         const py::object& catalogue, const py::object& threshold,
         const std::string& name, const std::vector<std::string>& names,
         const std::vector<int>& positions) {
        Task header;
        header.name = name;
        header.threshold = threshold_of(threshold);
        if (!catalogue.is_none()) {
          header.catalogue = catalogue_of(py::reinterpret_borrow<py::dict>(catalogue));
          header.catalogue_given = true;
        }
        Columns columns{names.at(0),     names.at(1),     names.at(2),
                        names.at(3),     positions.at(0), positions.at(1),
                        positions.at(2), positions.at(3)};
        std::vector<Amount> values;
        for (std::size_t i = 0; i < amounts.size(); ++i)
          values.push_back(to_amount(amounts[i], "column '" + columns.amount_name + "'",
                                     Location{"<dataframe>", 0, columns.amount_column}));
        return PyTask{task_from_codes(cases, case_ids, times, missing_time, activities,
                                      behaviors,
                                      ids, amount_codes, values, std::move(header),
                                      columns)};
      },
      "Internal: from_dataframe's one call into C++.");
  mod.def(
      "_activity_id", [](const std::string& label) { return activity_id(label); },
      "Internal: the behavior ID of an activity name (behavior_id).");
}

}  // namespace precon::python
