#include "event_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#include <unordered_map>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "convert.hpp"
#include "formats/event_log/activity_names.hpp"
#include "task/case_order.hpp"
#include "precon/task/task.hpp"
#include "task/step_reading.hpp"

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

// An uninitialized array of trivial values for a large temporary: in huge
// pages where the kernel gives them on request (THP "madvise"), as numpy
// does, which saves a page fault every 4 kB and most TLB misses.
template <class T>
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    std::size_t bytes = std::max<std::size_t>(n * sizeof(T), 1);
    if (bytes >= kHuge) {
      bytes = (bytes + kHuge - 1) / kHuge * kHuge;
      data_ = static_cast<T*>(std::aligned_alloc(kHuge, bytes));
#ifdef MADV_HUGEPAGE
      if (data_ != nullptr)
        madvise(data_, bytes, MADV_HUGEPAGE);  // a hint: failure is fine
#endif
    } else {
      data_ = static_cast<T*>(std::malloc(bytes));
    }
    if (data_ == nullptr) throw std::bad_alloc();
  }
  Scratch(Scratch&& other) noexcept : data_(std::exchange(other.data_, nullptr)) {}
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  Scratch& operator=(Scratch&& other) noexcept {
    std::swap(data_, other.data_);
    return *this;
  }
  ~Scratch() { std::free(data_); }
  T* data() { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
};

// One row on its way into a demonstration (24 bytes: what the sort by case
// moves).
struct Event {
  std::int64_t time;
  std::uint32_t row;
  std::uint32_t activity;
  std::uint32_t amount;
  std::uint32_t case_code;
};

// The events of rows 0..n-1 (`event(row)`) ordered by case code (< cases),
// keeping row order within a case: a least-significant-digit radix sort of
// at most 11 bits a pass. One counting sort over 100,000 cases writes to as
// many places at once, a cache and TLB miss a row; 2048 places stay cached.
template <class MakeEvent>
Scratch<Event> sort_by_case(std::size_t n, std::size_t cases, MakeEvent event) {
  constexpr unsigned kMaxDigit = 11;
  unsigned bits = 0;
  while (bits < 64 && ((cases - 1) >> bits) != 0) ++bits;
  const unsigned passes = std::max(1U, (bits + kMaxDigit - 1) / kMaxDigit);
  const unsigned digit = std::max(1U, (bits + passes - 1) / passes);
  const std::size_t buckets = std::size_t{1} << digit;
  Scratch<Event> from(passes > 1 ? n : 0), to(n);
  std::vector<std::size_t> next(buckets);
  for (unsigned pass = 0; pass < passes; ++pass) {
    const unsigned shift = pass * digit;
    auto bucket = [&](const Event& e) {
      return static_cast<std::size_t>(e.case_code >> shift) & (buckets - 1);
    };
    std::fill(next.begin(), next.end(), 0);
    // The first pass reads the columns, each later one the last pass' output.
    for (std::size_t i = 0; i < n; ++i) ++next[bucket(pass == 0 ? event(i) : from[i])];
    std::size_t sum = 0;
    for (std::size_t& b : next) sum += std::exchange(b, sum);
    for (std::size_t i = 0; i < n; ++i) {
      Event e = pass == 0 ? event(i) : from[i];
      to[next[bucket(e)]++] = e;
    }
    if (pass + 1 < passes) std::swap(from, to);
  }
  return to;
}

// Sorts each case's events (events[start[k], start[k + 1])) stably by time.
void sort_cases_by_time(const std::vector<std::uint64_t>& start, Scratch<Event>& events) {
  auto by_time = [](const Event& x, const Event& y) { return x.time < y.time; };
  for (std::size_t k = 0; k + 1 < start.size(); ++k) {
    Event* first = events.data() + start[k];
    Event* last = events.data() + start[k + 1];
    if (std::is_sorted(first, last, by_time)) continue;
    if (last - first > 64) {
      std::stable_sort(first, last, by_time);
      continue;
    }
    // Insertion sort (stable: an event passes only later times) for the
    // usual short case, without stable_sort's buffer.
    for (Event* e = first + 1; e != last; ++e) {
      Event moving = *e;
      Event* to = e;
      for (; to != first && moving.time < (to - 1)->time; --to) *to = *(to - 1);
      *to = moving;
    }
  }
}

const Amount kOne(1);

// The first `cases` case codes in case order (by their IDs).
std::vector<std::uint32_t> case_order(const std::vector<std::string>& case_ids,
                                      std::size_t cases) {
  std::vector<std::uint32_t> order(cases);
  for (std::size_t k = 0; k < cases; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return detail::case_before(case_ids[a], case_ids[b]);
  });
  return order;
}

// The behavior of each activity label (and, with a precon:behavior column,
// the ID it gives), mapped as every log reader maps activity names
// (task/activity_names.hpp): the catalogue grows in order of first use, or
// is checked when the task gives one.
class LabelBehaviors {
 public:
  LabelBehaviors(const std::vector<std::string>& labels,
                 const std::optional<std::vector<std::string>>& ids, Task& header)
      : labels_(labels),
        ids_(ids),
        header_(header),
        table_(header.catalogue),
        behavior_(labels.size(), kNone) {}

  // The catalogue position of label `label`'s behavior, done with `amount`
  // at `where`.
  std::uint32_t allow(std::size_t label, const Amount& amount, const Location& where) {
    try {
      Catalogue& catalogue = header_.catalogue;
      std::uint32_t& b = behavior_[label];
      const std::string& name = labels_[label];
      bool gives_id = ids_ && !(*ids_)[label].empty();
      if (header_.catalogue_given) {
        if (gives_id) check_behavior_attribute((*ids_)[label]);
        Step step{gives_id ? (*ids_)[label] : activity_id(name), amount, where};
        detail::check_against_catalogue(step, catalogue);
        b = static_cast<std::uint32_t>(*catalogue.index_of(step.behavior));
      } else if (b == kNone) {
        b = static_cast<std::uint32_t>(gives_id
                                           ? table_.allow(name, (*ids_)[label], amount)
                                           : table_.allow(name, amount));
      } else {
        catalogue.allow(catalogue.behaviors()[b].id, amount);
      }
      return b;
    } catch (const InputError& e) {
      if (!e.where().file.empty()) throw;
      throw InputError(e.message(), where);
    }
  }

 private:
  const std::vector<std::string>& labels_;
  const std::optional<std::vector<std::string>>& ids_;
  Task& header_;
  ActivityTable table_;
  std::vector<std::uint32_t> behavior_;
};

}  // namespace

LoggedTask task_from_codes(const Codes& cases, const std::vector<std::string>& case_ids,
                           const std::optional<Codes>& times,
                           std::optional<std::int64_t> missing_time,
                           const Codes& activities,
                           const std::vector<std::string>& behaviors,
                           const std::optional<std::vector<std::string>>& ids,
                           const std::optional<Codes>& amount_codes,
                           const std::vector<Amount>& amounts, Task header,
                           const Columns& columns) {
  const std::size_t n = static_cast<std::size_t>(cases.size());
  if (static_cast<std::size_t>(activities.size()) != n ||
      (times && static_cast<std::size_t>(times->size()) != n) ||
      (amount_codes && static_cast<std::size_t>(amount_codes->size()) != n)) {
    throw py::value_error("from_dataframe: the columns differ in length");
  }
  // Rows and codes are 32-bit in the sort below.
  if (n > std::numeric_limits<std::uint32_t>::max() ||
      behaviors.size() > std::numeric_limits<std::uint32_t>::max() ||
      amounts.size() > std::numeric_limits<std::uint32_t>::max())
    throw py::value_error("from_dataframe: more than 2^32 - 1 rows");
  if (n == 0)
    throw InputError("the task has no demonstrations", Location{"<dataframe>", 0, 0});
  if (ids && ids->size() != behaviors.size())
    throw py::value_error("from_dataframe: one behavior ID per activity label");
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
    if (static_cast<std::size_t>(case_count) > case_ids.size())
      throw py::value_error("from_dataframe: a case code without its case ID");
    // Each case code's place in case order: what the rows are sorted by.
    const auto cases_n = static_cast<std::size_t>(case_count);
    const std::vector<std::uint32_t> order = case_order(case_ids, cases_n);
    std::vector<std::uint32_t> rank(cases_n);
    for (std::size_t k = 0; k < cases_n; ++k) rank[order[k]] = static_cast<std::uint32_t>(k);
    // By case, keeping row order (a radix sort: stable), then stably by
    // timestamp within each case. Each row's time and activity travel with
    // it (one scatter), so sorting a case and building its demonstration
    // read memory in order: gathering them by row afterwards would cost a
    // cache miss a row on shuffled frames.
    std::vector<std::uint64_t> start(cases_n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[rank[static_cast<std::size_t>(c[i])] + 1];
    for (std::size_t k = 0; k < cases_n; ++k) start[k + 1] += start[k];
    Scratch<Event> events = sort_by_case(n, cases_n, [&](std::size_t i) {
      return Event{
          t ? t[i] : 0, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(a[i]),
          m ? static_cast<std::uint32_t>(m[i]) : 0, rank[static_cast<std::size_t>(c[i])]};
    });
    if (t) sort_cases_by_time(start, events);

    LabelBehaviors label_behaviors(behaviors, ids, out.header);
    SymbolTable symbols(behaviors.size(), amount_count);
    EventLog& log = out.log;
    log.reserve_steps(n, cases_n);
    for (std::size_t k = 0; k < cases_n; ++k) {
      if (start[k] == start[k + 1]) continue;  // a code no row has
      for (std::uint64_t p = start[k]; p < start[k + 1]; ++p) {
        const Event& event = events[p];
        std::size_t activity = event.activity;
        std::size_t amount = event.amount;
        std::uint32_t& symbol = symbols.at(activity, amount);
        if (symbol == kNone) {
          // The first time this step is seen, in the demonstrations' order:
          // the catalogue grows (or is checked) as validate() would.
          const Amount& value = m ? amounts[amount] : kOne;
          std::uint32_t b = label_behaviors.allow(
              activity, value, row_at(event.row, columns.activity_column));
          symbol = log.intern(b, value);
        }
        log.push(symbol);
      }
      log.end_demonstration(
          static_cast<int>(std::min<std::uint64_t>(std::uint64_t{events[start[k]].row} + 1,
                                                   std::numeric_limits<int>::max())),
          case_ids[order[k]]);
    }
  }
  return out;
}

namespace {

// One row of a string column, as the hash table needs it.
struct StringKey {
  PyObject* object = nullptr;
  const char* text = nullptr;
  std::uint32_t length = 0;
  std::uint64_t head = 0;  // the first 8 bytes, zero-padded
  std::uint64_t hash = 0;
  bool missing = false;  // None or NaN
};

// The uniques' hash table: open addressing, at most half full. A slot keeps
// its string's first 8 bytes, so most comparisons (short IDs) need not read
// the unique's object.
class StringTable {
 public:
  StringTable() : slots_(1024) {}
  // The slot of `key`: its string's, or the empty one where it goes.
  std::size_t find(const StringKey& key) const {
    std::size_t mask = slots_.size() - 1;
    std::size_t at = home(key.hash, mask);
    while (slots_[at].code_plus_one != 0 && !same(slots_[at], key)) at = (at + 1) & mask;
    return at;
  }
  std::size_t size() const { return used_; }
  std::int64_t code(std::size_t at) const {
    return static_cast<std::int64_t>(slots_[at].code_plus_one) - 1;
  }
  // Puts `key` into the empty slot `at` with the next code; returns it.
  std::int64_t add(std::size_t at, const StringKey& key) {
    slots_[at] = Slot{key.hash, key.text, key.head, key.length, ++used_};
    static_assert(sizeof(Slot) == 32);
    if (2 * used_ > slots_.size()) grow();
    return static_cast<std::int64_t>(used_) - 1;
  }

 private:
  struct Slot {
    std::uint64_t hash = 0;
    const char* text = nullptr;  // valid while the unique's object lives
    std::uint64_t head = 0;
    std::uint32_t length = 0;
    std::uint32_t code_plus_one = 0;  // 0: empty
  };
  static std::size_t home(std::uint64_t hash, std::size_t mask) {
    return static_cast<std::size_t>(hash ^ (hash >> 29)) & mask;
  }
  static bool same(const Slot& slot, const StringKey& key) {
    return slot.hash == key.hash && slot.length == key.length && slot.head == key.head &&
           (key.length <= 8 || std::memcmp(slot.text, key.text, key.length) == 0);
  }
  void grow() {
    std::vector<Slot> bigger(slots_.size() * 2);
    std::size_t mask = bigger.size() - 1;
    for (const Slot& s : slots_) {
      if (s.code_plus_one == 0) continue;
      std::size_t j = home(s.hash, mask);
      while (bigger[j].code_plus_one != 0) j = (j + 1) & mask;
      bigger[j] = s;
    }
    slots_.swap(bigger);
  }
  std::vector<Slot> slots_;
  std::uint32_t used_ = 0;
};

// Fills `key` for `object`; false when the column is not one of strings
// (or a string has no UTF-8 form): pandas.factorize decides then.
bool describe(PyObject* object, StringKey& key) {
  key = StringKey{};
  key.object = object;
  if (!PyUnicode_Check(object)) {
    key.missing = object == Py_None ||
                  (PyFloat_Check(object) && std::isnan(PyFloat_AS_DOUBLE(object)));
    return key.missing;
  }
  Py_ssize_t length = 0;
  const char* text = PyUnicode_AsUTF8AndSize(object, &length);
  if (text == nullptr || length > std::numeric_limits<std::uint32_t>::max()) {
    PyErr_Clear();
    return false;
  }
  key.text = text;
  key.length = static_cast<std::uint32_t>(length);
  std::memcpy(&key.head, text, std::min<std::size_t>(key.length, 8));
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a
  for (std::uint32_t k = 0; k < key.length; ++k)
    h = (h ^ static_cast<unsigned char>(text[k])) * 1099511628211ULL;
  key.hash = h;
  return true;
}

// The column's objects in address order (by 4 kB page; row order within a
// page), with their rows: a least-significant-digit radix sort of the page
// numbers in two passes of 11 bits. Pages more than 16 GB apart may share a
// place: only the speed depends on the order.
void sort_by_address(PyObject* const* objects, std::size_t n, Scratch<PyObject*>& sorted,
                     Scratch<std::uint32_t>& rows) {
  constexpr unsigned kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigit;
  std::uintptr_t low = std::numeric_limits<std::uintptr_t>::max();
  for (std::size_t i = 0; i < n; ++i)
    low = std::min(low, reinterpret_cast<std::uintptr_t>(objects[i]));
  auto page = [low](PyObject* object) {
    return (reinterpret_cast<std::uintptr_t>(object) - low) >> 12;
  };
  Scratch<PyObject*> low_sorted(n);
  Scratch<std::uint32_t> low_rows(n);
  std::vector<std::size_t> next(kBuckets);
  // Pass 1: by the page number's low digit, from the column.
  for (std::size_t i = 0; i < n; ++i) ++next[page(objects[i]) & (kBuckets - 1)];
  std::size_t sum = 0;
  for (std::size_t& b : next) sum += std::exchange(b, sum);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t at = next[page(objects[i]) & (kBuckets - 1)]++;
    low_sorted[at] = objects[i];
    low_rows[at] = static_cast<std::uint32_t>(i);
  }
  // Pass 2: by its high digit, keeping pass 1's order.
  auto high = [&](PyObject* object) { return (page(object) >> kDigit) & (kBuckets - 1); };
  std::fill(next.begin(), next.end(), 0);
  for (std::size_t j = 0; j < n; ++j) ++next[high(low_sorted[j])];
  sum = 0;
  for (std::size_t& b : next) sum += std::exchange(b, sum);
  for (std::size_t j = 0; j < n; ++j) {
    std::size_t at = next[high(low_sorted[j])]++;
    sorted[at] = low_sorted[j];
    rows[at] = low_rows[j];
  }
}

// Whether the objects' addresses mostly grow with the row (at most one row
// in 8 goes back).
bool mostly_ascending(PyObject* const* objects, std::size_t n) {
  std::size_t back = 0;
  for (std::size_t i = 1; i < n; ++i)
    back += reinterpret_cast<std::uintptr_t>(objects[i]) <
            reinterpret_cast<std::uintptr_t>(objects[i - 1]);
  return back <= n / 8;
}

}  // namespace

py::object factorize_strings(const py::array& values) {
  if (values.dtype().kind() != 'O' || values.ndim() != 1) return py::none();
  py::array column = py::array::ensure(values, py::array::c_style);
  const auto n = static_cast<std::size_t>(column.size());
  if (n >= std::numeric_limits<std::uint32_t>::max()) return py::none();  // 32-bit codes
  auto* const* objects = static_cast<PyObject* const*>(column.data());
  py::array_t<std::int64_t> codes(static_cast<py::ssize_t>(n));
  std::int64_t* out = codes.mutable_data();
  // Objects are read in address order, not row order: on a frame whose
  // rows were shuffled, row order jumps through memory (a cache and TLB miss
  // a row, hundreds of ns on a virtual machine, which prefetching did not
  // hide); address order reads memory forwards. Rows in file order mostly
  // are in address order already: they are read as they are.
  const bool as_they_are = mostly_ascending(objects, n);
  Scratch<PyObject*> by_address(as_they_are ? 0 : n);
  Scratch<std::uint32_t> rows(as_they_are ? 0 : n);
  if (!as_they_are) sort_by_address(objects, n, by_address, rows);
  PyObject* const* visit = as_they_are ? objects : by_address.data();
  constexpr std::uint32_t kMissing = std::numeric_limits<std::uint32_t>::max();
  Scratch<std::uint32_t> seen(n);  // per row: its string's index in address order
  StringTable table;
  StringKey key;
  PyObject* last = nullptr;
  std::uint32_t last_index = 0;
  for (std::size_t j = 0; j < n; ++j) {
    PyObject* object = visit[j];
    std::uint32_t& index = seen[as_they_are ? j : rows[j]];
    // Rows of one case or activity often share their object: no lookup.
    if (object == last) {
      index = last_index;
      continue;
    }
    if (!describe(object, key)) return py::none();
    if (key.missing) {
      index = kMissing;
      continue;
    }
    std::size_t at = table.find(key);
    std::int64_t code = table.code(at);
    if (code < 0) code = table.add(at, key);  // the text lives as long as `values`
    last = object;
    last_index = index = static_cast<std::uint32_t>(code);
  }
  // Codes in order of first appearance in the rows, as pandas numbers them;
  // each unique is the object of its first row.
  std::vector<std::int64_t> code_of(table.size(), -1);
  std::int64_t next = 0;
  py::list uniques;
  for (std::size_t i = 0; i < n; ++i) {
    if (seen[i] == kMissing) {
      out[i] = -1;
      continue;
    }
    std::int64_t& code = code_of[seen[i]];
    if (code < 0) {
      code = next++;
      uniques.append(py::reinterpret_borrow<py::object>(objects[i]));
    }
    out[i] = code;
  }
  return py::make_tuple(codes, uniques);
}

py::object case_ids_of(const EventLog& log) {
  if (!log.has_case_ids()) return py::none();
  py::list ids;
  for (std::size_t d = 0; d < log.demonstration_count(); ++d)
    ids.append(py::str(std::string(log.case_id(d))));
  return ids;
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
  // The activity each behavior is exported as, and whether the ID must be
  // given beside it, as precon's log exports do (io/log_export.hpp).
  py::list ids, activities;
  bool needs_id = false;
  for (const auto& b : catalogue.behaviors()) {
    ids.append(b.id);
    activities.append(activity_of(b));
    needs_id = needs_id || activity_needs_id(b);
  }
  py::dict out;
  out["case_ids"] = case_ids_of(log);
  out["activities"] = activities;
  out["needs_id"] = needs_id;
  out["case"] = case_index;
  out["symbol"] = symbol;
  out["symbol_behavior"] = symbol_behavior;
  out["symbol_amount"] = symbol_amount;
  out["behaviors"] = ids;
  return out;
}

}  // namespace precon::python
