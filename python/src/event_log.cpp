#include "event_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "convert.hpp"
#include "precon/task/task.hpp"

namespace precon::python {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

Location row_at(std::size_t row, int column) {
  return Location{"<dataframe>", static_cast<int>(row + 1), column};
}

[[noreturn]] void missing(std::size_t row, int column, const std::string& name) {
  throw InputError("missing value in column '" + name + "'", row_at(row, column));
}

// (activity, amount) code pairs to symbols: a dense table when the product
// is small (it is: activities times distinct amounts), a hash map otherwise.
class SymbolTable {
 public:
  SymbolTable(std::size_t activities, std::size_t amounts) : amounts_(amounts) {
    if (activities * amounts <= (std::size_t{1} << 22))
      dense_.assign(activities * amounts, kNone);
  }
  std::uint32_t& at(std::size_t activity, std::size_t amount) {
    std::size_t key = activity * amounts_ + amount;
    if (!dense_.empty()) return dense_[key];
    return sparse_.try_emplace(key, kNone).first->second;
  }

 private:
  std::size_t amounts_;
  std::vector<std::uint32_t> dense_;
  std::unordered_map<std::size_t, std::uint32_t> sparse_;
};

}  // namespace

LoggedTask task_from_codes(const Codes& cases, const std::optional<Codes>& times,
                           std::optional<std::int64_t> missing_time,
                           const Codes& activities,
                           const std::vector<std::string>& behaviors,
                           const std::optional<Codes>& amount_codes,
                           const std::vector<Amount>& amounts, Task header,
                           const Columns& columns) {
  const std::size_t n = static_cast<std::size_t>(cases.size());
  if (static_cast<std::size_t>(activities.size()) != n ||
      (times && static_cast<std::size_t>(times->size()) != n) ||
      (amount_codes && static_cast<std::size_t>(amount_codes->size()) != n)) {
    throw py::value_error("from_dataframe: the columns differ in length");
  }
  if (n == 0)
    throw InputError("the task has no demonstrations", Location{"<dataframe>", 0, 0});
  for (const auto& id : behaviors) {
    if (!is_valid_behavior_id(id))
      throw InputError("invalid behavior ID '" + id + "'", Location{"<dataframe>", 0, 0});
  }
  const std::int64_t* c = cases.data();
  const std::int64_t* a = activities.data();
  const std::int64_t* t = times ? times->data() : nullptr;
  const std::int64_t* m = amount_codes ? amount_codes->data() : nullptr;
  const std::size_t amount_count = amount_codes ? amounts.size() : 1;
  const auto behavior_count = static_cast<std::int64_t>(behaviors.size());

  LoggedTask out;
  out.header = std::move(header);
  out.header.demonstrations.clear();
  {
    py::gil_scoped_release release;
    // Every value present and in range, checked in row order: the first bad
    // row is the one named.
    std::int64_t case_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (c[i] < 0) missing(i, columns.case_column, columns.case_name);
      if (a[i] < 0 || a[i] >= behavior_count)
        missing(i, columns.activity_column, columns.activity_name);
      if (m && (m[i] < 0 || static_cast<std::size_t>(m[i]) >= amount_count))
        missing(i, columns.amount_column, columns.amount_name);
      if (t && missing_time && t[i] == *missing_time)
        missing(i, columns.timestamp_column, columns.timestamp_name);
      case_count = std::max(case_count, c[i] + 1);
    }
    // By case, keeping row order (a counting sort: stable), then stably by
    // timestamp within each case.
    const auto cases_n = static_cast<std::size_t>(case_count);
    std::vector<std::uint64_t> start(cases_n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(c[i]) + 1];
    for (std::size_t k = 0; k < cases_n; ++k) start[k + 1] += start[k];
    std::vector<std::uint64_t> order(n);
    {
      std::vector<std::uint64_t> next(start.begin(), start.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        order[next[static_cast<std::size_t>(c[i])]++] = i;
    }
    if (t) {
      for (std::size_t k = 0; k < cases_n; ++k) {
        auto first = order.begin() + static_cast<std::ptrdiff_t>(start[k]);
        auto last = order.begin() + static_cast<std::ptrdiff_t>(start[k + 1]);
        auto by_time = [t](std::uint64_t x, std::uint64_t y) { return t[x] < t[y]; };
        if (!std::is_sorted(first, last, by_time)) std::stable_sort(first, last, by_time);
      }
    }

    Catalogue& catalogue = out.header.catalogue;
    SymbolTable symbols(behaviors.size(), amount_count);
    EventLog& log = out.log;
    log.reserve_steps(n, cases_n);
    for (std::size_t k = 0; k < cases_n; ++k) {
      if (start[k] == start[k + 1]) continue;  // a code no row has
      for (std::uint64_t p = start[k]; p < start[k + 1]; ++p) {
        std::size_t row = order[p];
        auto activity = static_cast<std::size_t>(a[row]);
        std::size_t amount = m ? static_cast<std::size_t>(m[row]) : 0;
        std::uint32_t& symbol = symbols.at(activity, amount);
        if (symbol == kNone) {
          // The first time this step is seen, in the demonstrations' order:
          // the catalogue grows (or is checked) as validate() would.
          Step step{behaviors[activity], m ? amounts[amount] : Amount(1),
                    row_at(row, columns.activity_column)};
          if (out.header.catalogue_given) {
            detail::check_against_catalogue(step, catalogue);
          } else {
            catalogue.allow(step.behavior, step.amount);
          }
          auto index = catalogue.index_of(step.behavior);
          symbol = log.intern(static_cast<std::uint32_t>(*index), step.amount);
        }
        log.push(symbol);
      }
      log.end_demonstration(static_cast<int>(
          std::min<std::uint64_t>(order[start[k]] + 1, std::numeric_limits<int>::max())));
    }
  }
  return out;
}

py::object factorize_strings(const py::array& values) {
  if (values.dtype().kind() != 'O' || values.ndim() != 1) return py::none();
  py::array column = py::array::ensure(values, py::array::c_style);
  const auto n = static_cast<std::size_t>(column.size());
  auto* const* objects = static_cast<PyObject* const*>(column.data());
  py::array_t<std::int64_t> codes(static_cast<py::ssize_t>(n));
  std::int64_t* out = codes.mutable_data();
  struct Slot {
    const char* text = nullptr;
    Py_ssize_t length = 0;
    std::uint64_t hash = 0;
    std::int64_t code = -1;
  };
  std::vector<Slot> slots(1024);
  std::size_t used = 0;
  py::list uniques;
  PyObject* last = nullptr;
  std::int64_t last_code = -1;
  for (std::size_t i = 0; i < n; ++i) {
    PyObject* o = objects[i];
    // Rows of one case or activity often share their object: no lookup.
    if (o == last) {
      out[i] = last_code;
      continue;
    }
    if (!PyUnicode_Check(o)) {
      bool missing =
          o == Py_None || (PyFloat_Check(o) && std::isnan(PyFloat_AS_DOUBLE(o)));
      if (!missing) return py::none();  // not strings: pandas.factorize decides
      out[i] = -1;
      continue;
    }
    Py_ssize_t length = 0;
    const char* text = PyUnicode_AsUTF8AndSize(o, &length);
    if (text == nullptr) {
      PyErr_Clear();
      return py::none();
    }
    std::uint64_t h = 14695981039346656037ULL;  // FNV-1a
    for (Py_ssize_t k = 0; k < length; ++k)
      h = (h ^ static_cast<unsigned char>(text[k])) * 1099511628211ULL;
    std::size_t mask = slots.size() - 1;
    std::size_t at = static_cast<std::size_t>(h ^ (h >> 29)) & mask;
    while (slots[at].code >= 0 &&
           !(slots[at].hash == h && slots[at].length == length &&
             std::memcmp(slots[at].text, text, static_cast<std::size_t>(length)) == 0))
      at = (at + 1) & mask;
    if (slots[at].code < 0) {
      // The text stays valid: `uniques` holds its object.
      slots[at] = Slot{text, length, h, static_cast<std::int64_t>(used++)};
      uniques.append(py::reinterpret_borrow<py::object>(o));
      if (2 * used > slots.size()) {
        std::vector<Slot> bigger(slots.size() * 2);
        for (const Slot& s : slots) {
          if (s.code < 0) continue;
          std::size_t j =
              static_cast<std::size_t>(s.hash ^ (s.hash >> 29)) & (bigger.size() - 1);
          while (bigger[j].code >= 0) j = (j + 1) & (bigger.size() - 1);
          bigger[j] = s;
        }
        slots.swap(bigger);
        mask = slots.size() - 1;
        at = static_cast<std::size_t>(h ^ (h >> 29)) & mask;
        while (slots[at].hash != h || slots[at].length != length ||
               std::memcmp(slots[at].text, text, static_cast<std::size_t>(length)) != 0)
          at = (at + 1) & mask;
      }
    }
    last = o;
    last_code = out[i] = slots[at].code;
  }
  return py::make_tuple(codes, uniques);
}

py::dict log_columns(const EventLog& log, const Catalogue& catalogue) {
  const std::size_t steps = log.step_count();
  py::array_t<std::int64_t> case_index(static_cast<py::ssize_t>(steps));
  py::array_t<std::uint32_t> symbol(static_cast<py::ssize_t>(steps));
  {
    auto* cases = case_index.mutable_data();
    auto* symbols = symbol.mutable_data();
    py::gil_scoped_release release;
    std::size_t i = 0;
    for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
      for (std::uint32_t s : log.demonstration(d)) {
        cases[i] = static_cast<std::int64_t>(d);
        symbols[i] = s;
        ++i;
      }
    }
  }
  py::array_t<std::int64_t> symbol_behavior(static_cast<py::ssize_t>(log.symbol_count()));
  py::list symbol_amount;
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    symbol_behavior.mutable_data()[s] = log.symbol(s).behavior;
    symbol_amount.append(to_fraction(log.symbol(s).amount));
  }
  py::list ids;
  for (const auto& b : catalogue.behaviors()) ids.append(b.id);
  py::dict out;
  out["case"] = case_index;
  out["symbol"] = symbol;
  out["symbol_behavior"] = symbol_behavior;
  out["symbol_amount"] = symbol_amount;
  out["behaviors"] = ids;
  return out;
}

}  // namespace precon::python
