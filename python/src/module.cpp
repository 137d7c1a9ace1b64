// precon._precon: the C++ library as a Python extension (docs/python.md). The
// package precon/__init__.py re-exports it and adds the pandas and networkx
// views. Everything here calls the library: the JSON a method returns is the
// one the `precon` program prints, from the same io/ functions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "convert.hpp"
#include "event_log.hpp"
#include "formats/event_log/activity_names.hpp"
#include "formats/json/json.hpp"
#include "formats/task_graph/task_graph.hpp"
#include "learn/merge.hpp"
#include "learn/shard.hpp"
#include "precon/precon.hpp"
#include "present/describe.hpp"
#include "present/graph_formats.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::python {
namespace {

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

Mode mode_of(const std::string& mode) {
  auto parsed = parse_mode(mode);
  if (!parsed) {
    throw InputError("mode: expected one of " + join(mode_names(), ", ") + ", got '" +
                     mode + "'");
  }
  return *parsed;
}

std::uint64_t seed_of(const py::int_& seed) {
  if (PyBool_Check(seed.ptr())) throw py::type_error("seed: expected an int, got a bool");
  int overflow = 0;
  unsigned long long v = PyLong_AsUnsignedLongLong(seed.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    overflow = 1;
  }
  if (overflow != 0) {
    throw InputError("seed: expected a whole number from 0 to " +
                     std::to_string(std::numeric_limits<std::uint64_t>::max()) +
                     ", got " + "'" + py::str(py::handle(seed)).cast<std::string>() +
                     "'");
  }
  return v;
}

// --order-support and --confidence as the program reads them: the same
// checks and messages (a Python amount is written out first).
std::string option_text(const py::object& value, const char* what) {
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  return to_amount(value, what).to_string();
}

ConstraintOptions constraint_options(const py::object& order_support,
                                     const py::object& confidence) {
  ConstraintOptions options;
  options.order_support =
      parse_order_support(option_text(order_support, "order_support"));
  if (!confidence.is_none())
    options.confidence = parse_confidence(option_text(confidence, "confidence"));
  return options;
}

std::shared_ptr<const Policy> policy_of(PyModel& m, const std::string& mode,
                                        const py::object& order_support,
                                        const py::object& confidence) {
  Mode parsed = mode_of(mode);
  ConstraintOptions options = constraint_options(order_support, confidence);
  // Without the GIL: a thread waiting for the task's lock must not hold the
  // GIL that the thread learning the policy needs back.
  py::gil_scoped_release release;
  return m.task->policy(parsed, options);
}

// The model's constraint model under `options`, learned once (without the
// GIL, as policy_of).
std::shared_ptr<const Constraints> constraints_of(PyModel& m,
                                                  const ConstraintOptions& options) {
  py::gil_scoped_release release;
  return m.task->constraints(options);
}

py::object json_to_python(const nlohmann::json& value) {
  static py::handle loads =
      py::object(py::module_::import("json").attr("loads")).release();
  return loads(value.dump());
}

py::dict catalogue_dict(const Catalogue& catalogue) {
  py::dict out;
  for (const auto& b : catalogue.behaviors()) {
    py::list amounts;
    for (const auto& a : b.amounts) amounts.append(to_fraction(a));
    py::dict spec;
    spec["name"] = b.name;
    spec["amounts"] = amounts;
    spec["unit"] = b.unit;
    out[py::str(b.id)] = spec;
  }
  return out;
}

Catalogue catalogue_of(const py::dict& specs) {
  Catalogue catalogue;
  for (auto [key, value] : specs) {
    if (!PyUnicode_Check(key.ptr()))
      throw py::type_error("catalogue: behavior IDs are strings, got " +
                           py::repr(key).cast<std::string>());
    BehaviorSpec spec;
    spec.id = key.cast<std::string>();
    std::string what = "catalogue '" + spec.id + "'";
    py::object amounts;
    if (py::isinstance<py::dict>(value)) {
      auto d = py::reinterpret_borrow<py::dict>(value);
      for (auto [k, v] : d) {
        auto name = py::str(k).cast<std::string>();
        if (name == "name") {
          spec.name = v.cast<std::string>();
        } else if (name == "unit") {
          spec.unit = v.cast<std::string>();
        } else if (name == "amounts") {
          amounts = py::reinterpret_borrow<py::object>(v);
        } else {
          throw InputError(what + ": unknown key '" + name +
                           "' (expected name, amounts, unit)");
        }
      }
    } else {
      amounts = py::reinterpret_borrow<py::object>(value);  // just the amounts
    }
    if (!amounts || amounts.is_none()) {
      spec.amounts = {Amount(1)};
    } else {
      for (py::handle a : py::iter(amounts)) spec.amounts.push_back(to_amount(a, what));
      std::sort(spec.amounts.begin(), spec.amounts.end());
      spec.amounts.erase(std::unique(spec.amounts.begin(), spec.amounts.end()),
                         spec.amounts.end());
      if (spec.amounts.empty()) throw InputError(what + ": no amounts");
    }
    catalogue.add(std::move(spec));
  }
  return catalogue;
}

Amount threshold_of(const py::object& value) {
  std::optional<Amount> t;
  if (PyUnicode_Check(value.ptr())) {
    t = Amount::parse(value.cast<std::string>());
  } else if (!PyBool_Check(value.ptr()) && value.equal(py::int_(0))) {
    t = Amount(0);
  } else {
    t = to_amount(value, "threshold");
  }
  if (!t || Amount(1) < *t) {
    throw InputError("threshold must be a number from 0 to 1, got '" +
                     py::str(value).cast<std::string>() + "'");
  }
  return *t;
}

PyTask make_task(const py::object& demonstrations, const py::object& catalogue,
                 const py::object& threshold, const std::string& name) {
  Task task;
  task.name = name;
  task.threshold = threshold_of(threshold);
  if (!catalogue.is_none()) {
    if (!py::isinstance<py::dict>(catalogue))
      throw py::type_error(
          "catalogue: expected a dict {behavior: {name, amounts, unit}}");
    task.catalogue = catalogue_of(py::reinterpret_borrow<py::dict>(catalogue));
    task.catalogue_given = true;
  }
  if (PyUnicode_Check(demonstrations.ptr()))
    throw py::type_error(
        "demonstrations: expected a list of demonstrations, got a string");
  py::list demos(demonstrations);
  bool all_text = demos.size() > 0;
  std::string buffer;
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  for (py::handle demo : demos) {
    if (!PyUnicode_Check(demo.ptr())) {
      all_text = false;
      break;
    }
    auto text = demo.cast<std::string_view>();
    if (text.find('\n') != std::string_view::npos) {
      all_text = false;
      break;
    }
    spans.emplace_back(buffer.size(), text.size());
    buffer.append(text);
    buffer += '\n';
  }
  if (all_text) {
    // Step strings only: read straight into the event log, each distinct
    // step text parsed once (as a text file is), with validate()'s checks.
    buffer.append(16, '\0');  // the step reader may look a word past a step
    PyTask out;
    out.task.header = std::move(task);
    LogReader reader(out.task);
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < spans.size(); ++i) {
      Location where{"<demonstrations>", static_cast<int>(i + 1), 1};
      if (!reader.read(std::string_view(buffer).substr(spans[i].first, spans[i].second),
                       where))
        throw InputError("empty demonstration", where);
    }
    return out;
  }
  int index = 0;
  for (py::handle demo : demos) {
    ++index;
    Location where{"<demonstrations>", index, 1};
    task.demonstrations.push_back(Demonstration{to_steps(demo, where), where});
  }
  validate(task);
  PyTask out;
  out.task.header = header_of(task);
  out.task.log = event_log_of(task);
  return out;
}

// The event log options of load() and load_task(), as keyword arguments
// (docs/python.md; the CLI's --input-format, --amount-key, ...).
struct LogArgs {
  std::string input_format = "automatic";
  std::string amount_key;
  bool sort_by_time = false;
  std::string lifecycle = "complete";
  std::string case_column = "case:concept:name";
  std::string activity_column = "concept:name";
  std::string timestamp_column = "time:timestamp";
  std::string amount_column;
  std::string actor_column;

  [[nodiscard]] LogReadOptions options() const {
    LogReadOptions o;
    auto format = parse_input_format(input_format);
    if (!format) {
      throw InputError("input_format: expected one of " +
                       join(input_format_names(), ", ") + ", got '" + input_format + "'");
    }
    auto life = parse_lifecycle(lifecycle);
    if (!life)
      throw InputError("lifecycle: expected start, complete or all, got '" + lifecycle +
                       "'");
    o.format = *format;
    o.amount_key = amount_key;
    o.sort_by_time = sort_by_time;
    o.lifecycle = *life;
    o.case_column = case_column;
    o.activity_column = activity_column;
    o.timestamp_column = timestamp_column;
    o.amount_column = amount_column;
    o.actor_column = actor_column;
    return o;
  }
};

// A reader's warnings (overlapping segments) as Python UserWarnings.
void warn_all(const std::vector<LogWarning>& warnings) {
  for (const auto& w : warnings) {
    std::string where = w.where.to_string();
    std::string text = where.empty() ? w.message : where + ": " + w.message;
    if (PyErr_WarnEx(PyExc_UserWarning, text.c_str(), 1) != 0)
      throw py::error_already_set();
  }
}

PyTask task_from_file(const std::string& path, const LogArgs& args = {}) {
  LogReadOptions options = args.options();
  if (is_event_log_format(resolve_input_format(path, options))) {
    std::vector<LogWarning> warnings;
    PyTask out{read_event_log(path, options, &warnings)};
    warn_all(warnings);
    return out;
  }
  if (options.format == InputFormat::yaml ||
      (options.format == InputFormat::automatic && has_yaml_extension(path))) {
    Task task = load_task(path);
    PyTask out;
    out.task.header = header_of(task);
    out.task.log = event_log_of(task);
    return out;
  }
  std::string text = read_file(path);
  return PyTask{parse_logged_text(text, path)};
}

std::shared_ptr<const Model> learn_task(const LoggedTask& task) {
  LoggedTask copy = task;
  py::gil_scoped_release release;
  return std::make_shared<const Model>(Model::learn(std::move(copy)));
}

py::list steps_list(const std::vector<Step>& steps) {
  py::list out;
  for (const auto& s : steps) out.append(py::cast(Step{s.behavior, s.amount, {}}));
  return out;
}

py::list demonstrations_list(const Task& header, const EventLog& log) {
  py::list out;
  const auto& behaviors = header.catalogue.behaviors();
  for (std::size_t d = 0; d < log.demonstration_count(); ++d) {
    py::list demo;
    for (std::uint32_t s : log.demonstration(d)) {
      const Symbol& symbol = log.symbol(s);
      demo.append(py::cast(Step{behaviors[symbol.behavior].id, symbol.amount, {}}));
    }
    out.append(demo);
  }
  return out;
}

std::string execution_json_text(const Execution& e) {
  nlohmann::json out = execution_json(e.state);
  out["seed"] = e.seed;
  out["mode"] = e.mode;
  return out.dump(2) + "\n";
}

py::object model_graph(PyModel& m, const std::string& format, const py::object& behavior,
                       bool precedence, const py::object& order_support,
                       const py::object& confidence) {
  // The same formats and output as `precon graph` (present/graph_formats.hpp).
  std::optional<GraphFormat> chosen = parse_graph_format(format);
  if (!chosen) {
    throw InputError("format: expected one of " + join(graph_format_names(), ", ") +
                     ", got '" + format + "'");
  }
  const Model& model = *m.model;
  GraphRequest request;
  request.precedence = precedence;
  request.legend = false;  // as graph() has always drawn them
  if (precedence || *chosen == GraphFormat::btcpp)
    request.constraints = constraint_options(order_support, confidence);
  if (!behavior.is_none()) {
    if (precedence) throw InputError("precedence=True cannot be used with behavior");
    request.only = find_unit(model, behavior.cast<std::string>(), "behavior");
  }
  std::string out = graph_output(*m.task, *chosen, request);
  if (is_binary_graph_format(*chosen)) return py::bytes(out);
  return py::str(out);
}

// Compact pickles (Task, Model, and the statistics of precon.dask's rounds):
// headers and arrays as bytes, read back without parsing text or relearning.
// A pickle is trusted input by Python's own rules, but a corrupt one raises
// InputError and never crashes: every size, index and amount is checked.
class PickleWriter {
 public:
  // Without a buffer it only counts: pickled() writes twice, first to learn
  // the size, then into the bytes object itself (a 100 MB log is one copy,
  // and each fresh page costs a fault on this kind of machine).
  explicit PickleWriter(char* out = nullptr) : out_(out) {}

  template <typename T>
  void pod(T value) {
    put(&value, sizeof value);
  }
  void size(std::size_t n) { pod<std::uint64_t>(n); }
  void text(const std::string& s) {
    size(s.size());
    put(s.data(), s.size());
  }
  void amount(const Amount& a) {
    pod<std::int64_t>(a.num());
    pod<std::int64_t>(a.den());
  }
  template <typename T>
  void array(std::span<const T> values) {
    size(values.size());
    put(values.data(), values.size_bytes());
  }
  [[nodiscard]] std::size_t written() const { return at_; }

 private:
  void put(const void* data, std::size_t n) {
    if (out_ != nullptr && n > 0) std::memcpy(out_ + at_, data, n);
    at_ += n;
  }

  char* out_;
  std::size_t at_ = 0;
};

// The bytes `write(PickleWriter&)` writes.
template <typename Write>
py::bytes pickled(Write write) {
  PickleWriter counter;
  write(counter);
  py::bytes out(nullptr, counter.written());
  PickleWriter writer(PyBytes_AS_STRING(out.ptr()));
  {
    py::gil_scoped_release release;
    write(writer);
  }
  return out;
}

class PickleReader {
 public:
  explicit PickleReader(std::string_view in) : in_(in) {}

  template <typename T>
  T pod() {
    if (in_.size() - pos_ < sizeof(T)) corrupt("it ends early");
    T value;
    std::memcpy(&value, in_.data() + pos_, sizeof value);
    pos_ += sizeof value;
    return value;
  }
  // A count of things that take at least `each` bytes each: no larger than
  // what is left can hold.
  std::size_t size(std::size_t each) {
    auto n = pod<std::uint64_t>();
    if (n > (in_.size() - pos_) / each) corrupt("a count past its end");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    std::size_t n = size(1);
    std::string out(in_.substr(pos_, n));
    pos_ += n;
    if (!is_utf8(out)) corrupt("a text that is not UTF-8");
    return out;
  }
  Amount amount() {
    auto num = pod<std::int64_t>();
    auto den = pod<std::int64_t>();
    if (den <= 0 || num < 0) corrupt("a bad amount");
    Amount out(num, den);
    if (out.num() != num || out.den() != den) corrupt("an amount not in lowest terms");
    return out;
  }
  template <typename T>
  std::vector<T> array() {
    std::size_t n = size(sizeof(T));
    std::vector<T> out(n);
    if (n > 0) std::memcpy(out.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return out;
  }
  void finish() const {
    if (pos_ != in_.size()) corrupt("bytes after its end");
  }
  // Well-formed UTF-8, as Python's decoder demands it (no overlong forms,
  // no surrogates, nothing past U+10FFFF).
  static bool is_utf8(std::string_view text) {
    auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    for (std::size_t i = 0; i < text.size();) {
      unsigned char lead = byte(i);
      std::size_t length = lead < 0x80                   ? 1
                           : lead >= 0xC2 && lead < 0xE0 ? 2
                           : lead >= 0xE0 && lead < 0xF0 ? 3
                           : lead >= 0xF0 && lead < 0xF5 ? 4
                                                         : 0;
      if (length == 0 || length > text.size() - i) return false;
      for (std::size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xC0) != 0x80) return false;
      }
      if (length > 1) {
        unsigned char second = byte(i + 1);
        if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second >= 0xA0) ||
            (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second >= 0x90))
          return false;
      }
      i += length;
    }
    return true;
  }
  [[noreturn]] static void corrupt(const std::string& why) {
    throw InputError("<pickle>: not a precon pickle (" + why + ")");
  }

 private:
  std::string_view in_;
  std::size_t pos_ = 0;
};

constexpr std::uint32_t kPickleVersion = 1;

void write_header(PickleWriter& w, const Task& header) {
  w.pod(kPickleVersion);
  w.text(header.name);
  w.text(header.source);
  w.amount(header.threshold);
  w.pod<std::uint8_t>(header.catalogue_given ? 1 : 0);
  const auto& behaviors = header.catalogue.behaviors();
  w.size(behaviors.size());
  for (const auto& b : behaviors) {
    w.text(b.id);
    w.text(b.name);
    w.text(b.unit);
    w.size(b.amounts.size());
    for (const auto& a : b.amounts) w.amount(a);
  }
}

Task read_header(PickleReader& r) {
  if (r.pod<std::uint32_t>() != kPickleVersion) PickleReader::corrupt("another version");
  Task header;
  header.name = r.text();
  header.source = r.text();
  header.threshold = r.amount();
  header.catalogue_given = r.pod<std::uint8_t>() != 0;
  std::size_t behaviors = r.size(32);
  for (std::size_t i = 0; i < behaviors; ++i) {
    BehaviorSpec spec;
    spec.id = r.text();
    spec.name = r.text();
    spec.unit = r.text();
    std::size_t amounts = r.size(16);
    for (std::size_t a = 0; a < amounts; ++a) {
      spec.amounts.push_back(r.amount());
      if (a > 0 && !(spec.amounts[a - 1] < spec.amounts[a]))
        PickleReader::corrupt("amounts out of order");
    }
    header.catalogue.add(std::move(spec));  // checks the ID
  }
  return header;
}

// A log's step symbols, all demonstrations back to back (they are stored so).
template <typename Log>
std::span<const std::uint32_t> all_steps(const Log& log) {
  if (log.demonstration_count() == 0) return {};
  return {log.demonstration(0).data(), log.step_count()};
}

template <typename Log>
void write_lengths(PickleWriter& w, const Log& log) {
  std::vector<std::uint64_t> lengths(log.demonstration_count());
  for (std::size_t d = 0; d < lengths.size(); ++d)
    lengths[d] = log.demonstration(d).size();
  w.array<std::uint64_t>(lengths);
}

// Reads the lengths and steps, checking them against `symbols`; calls
// push(step) per step and end(d) per demonstration.
template <typename Push, typename End>
void read_steps(PickleReader& r, std::size_t symbols, std::size_t demonstrations,
                Push push, End end) {
  auto lengths = r.array<std::uint64_t>();
  auto steps = r.array<std::uint32_t>();
  if (lengths.size() != demonstrations) PickleReader::corrupt("a demonstration count");
  std::size_t at = 0;
  for (std::size_t d = 0; d < lengths.size(); ++d) {
    if (lengths[d] > steps.size() - at) PickleReader::corrupt("a demonstration's length");
    for (std::size_t i = 0; i < lengths[d]; ++i, ++at) {
      if (steps[at] >= symbols) PickleReader::corrupt("a step's symbol");
      push(steps[at]);
    }
    end(d);
  }
  if (at != steps.size()) PickleReader::corrupt("steps after the last demonstration");
}

void write_event_log(PickleWriter& w, const EventLog& log) {
  w.size(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    w.pod(log.symbol(s).behavior);
    w.amount(log.symbol(s).amount);
  }
  std::vector<std::int32_t> lines(log.demonstration_count());
  for (std::size_t d = 0; d < lines.size(); ++d) lines[d] = log.line(d);
  w.array<std::int32_t>(lines);
  write_lengths(w, log);
  w.array(all_steps(log));
}

EventLog read_event_log(PickleReader& r, const Catalogue& catalogue) {
  EventLog log;
  const auto& behaviors = catalogue.behaviors();
  std::size_t symbols = r.size(20);
  for (std::size_t s = 0; s < symbols; ++s) {
    auto behavior = r.pod<std::uint32_t>();
    Amount amount = r.amount();
    if (behavior >= behaviors.size() ||
        !catalogue.allows(behaviors[behavior].id, amount) ||
        log.intern(behavior, amount) != s)
      PickleReader::corrupt("a step the catalogue does not allow, or twice");
  }
  auto lines = r.array<std::int32_t>();
  read_steps(
      r, symbols, lines.size(), [&](std::uint32_t s) { log.push(s); },
      [&](std::size_t d) { log.end_demonstration(lines[d]); });
  return log;
}

void write_unit_log(PickleWriter& w, const UnitLog& log) {
  w.size(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    const UnitStep& step = log.symbol(s);
    w.pod(step.unit);
    w.size(step.amounts.size());
    for (const auto& a : step.amounts) w.amount(a);
  }
  w.size(log.demonstration_count());
  write_lengths(w, log);
  w.array(all_steps(log));
}

// Unit numbers are checked against `units` (and amounts against members).
UnitLog read_unit_log(PickleReader& r, const std::vector<Unit>& units) {
  UnitLog log;
  std::size_t symbols = r.size(12);
  for (std::size_t s = 0; s < symbols; ++s) {
    UnitStep step;
    step.unit = r.pod<std::uint32_t>();
    std::size_t amounts = r.size(16);
    for (std::size_t a = 0; a < amounts; ++a) step.amounts.push_back(r.amount());
    if (step.unit >= units.size() || amounts != units[step.unit].members.size() ||
        log.intern(step) != s)
      PickleReader::corrupt("a unit step");
  }
  std::size_t demonstrations = r.size(8);
  read_steps(
      r, symbols, demonstrations, [&](std::uint32_t s) { log.push(s); },
      [&](std::size_t) { log.end_demonstration(); });
  return log;
}

void write_units(PickleWriter& w, const std::vector<Unit>& units) {
  w.size(units.size());
  for (const auto& u : units) {
    w.text(u.id);
    w.size(u.members.size());
    for (const auto& m : u.members) w.text(m);
    w.size(u.demonstrations);
  }
}

std::vector<Unit> read_units(PickleReader& r) {
  std::vector<Unit> units(r.size(24));
  for (auto& u : units) {
    u.id = r.text();
    u.members.resize(r.size(8));
    for (auto& m : u.members) m = r.text();
    u.demonstrations = r.pod<std::uint64_t>();
  }
  return units;
}

void write_removed(PickleWriter& w, const std::vector<Removal>& removed) {
  w.size(removed.size());
  for (const auto& x : removed) {
    w.text(x.behavior);
    w.size(x.demonstrations);
    w.size(x.of);
  }
}

std::vector<Removal> read_removed(PickleReader& r) {
  std::vector<Removal> removed(r.size(24));
  for (auto& x : removed) {
    x.behavior = r.text();
    x.demonstrations = r.pod<std::uint64_t>();
    x.of = r.pod<std::uint64_t>();
  }
  return removed;
}

std::string_view bytes_view(const py::bytes& b) {
  char* data = nullptr;
  Py_ssize_t size = 0;
  if (PyBytes_AsStringAndSize(b.ptr(), &data, &size) != 0) throw py::error_already_set();
  return {data, static_cast<std::size_t>(size)};
}

py::bytes task_pickle(const LoggedTask& task) {
  return pickled([&](PickleWriter& w) {
    write_header(w, task.header);
    write_event_log(w, task.log);
  });
}

LoggedTask task_unpickle(const py::bytes& bytes) {
  PickleReader r(bytes_view(bytes));
  py::gil_scoped_release release;
  LoggedTask task;
  task.header = read_header(r);
  task.log = read_event_log(r, task.header.catalogue);
  r.finish();
  return task;
}

py::bytes model_pickle(const Model& model) {
  return pickled([&](PickleWriter& w) {
    write_header(w, model.header());
    write_event_log(w, model.event_log());
    write_units(w, model.units());
    write_removed(w, model.removed());
    write_unit_log(w, model.unit_log());
  });
}

std::shared_ptr<const Model> model_unpickle(const py::bytes& bytes) {
  PickleReader r(bytes_view(bytes));
  py::gil_scoped_release release;
  LoggedTask task;
  task.header = read_header(r);
  task.log = read_event_log(r, task.header.catalogue);
  CompactNormalized learned;
  learned.units = read_units(r);
  learned.removed = read_removed(r);
  learned.demonstrations = std::make_shared<UnitLog>(read_unit_log(r, learned.units));
  r.finish();
  return std::make_shared<const Model>(
      Model::assemble(std::move(task), std::move(learned)));
}

// The rounds of precon.dask.learn (src/learn/shard.hpp), each
// statistic as bytes.
ShardPlan plan_unpickle(const py::bytes& bytes) {
  PickleReader r(bytes_view(bytes));
  ShardPlan plan;
  plan.header = read_header(r);
  plan.removed = read_removed(r);
  plan.demonstrations = r.pod<std::uint64_t>();
  r.finish();
  return plan;
}

ShardNeighbours neighbours_unpickle(const py::bytes& bytes) {
  PickleReader r(bytes_view(bytes));
  ShardNeighbours out;
  out.next = r.array<int>();
  out.prev = r.array<int>();
  out.seen = r.array<char>();
  r.finish();
  return out;
}

py::bytes neighbours_pickle(const ShardNeighbours& table) {
  return pickled([&](PickleWriter& w) {
    w.array<int>(table.next);
    w.array<int>(table.prev);
    w.array<char>(table.seen);
  });
}

std::vector<Unit> units_unpickle(const py::bytes& bytes) {
  PickleReader r(bytes_view(bytes));
  std::vector<Unit> units = read_units(r);
  r.finish();
  return units;
}

void bind_shard_rounds(py::module_& mod) {
  mod.def(
      "_shard_relevance",
      [](const PyTask& t) {
        ShardRelevance relevance = relevance_of(t.task);
        std::vector<std::uint64_t> containing(relevance.containing.begin(),
                                              relevance.containing.end());
        return pickled([&](PickleWriter& w) {
          write_header(w, relevance.header);
          w.size(relevance.demonstrations);
          w.array<std::uint64_t>(containing);
        });
      },
      "Internal (precon.dask): round 1 on a shard, relevance counts.");
  mod.def(
      "_shard_plan",
      [](const std::vector<py::bytes>& parts) {
        std::vector<ShardRelevance> shards;
        for (const auto& part : parts) {
          PickleReader r(bytes_view(part));
          ShardRelevance s;
          s.header = read_header(r);
          s.demonstrations = r.pod<std::uint64_t>();
          auto containing = r.array<std::uint64_t>();
          s.containing.assign(containing.begin(), containing.end());
          r.finish();
          shards.push_back(std::move(s));
        }
        ShardPlan plan = plan_shards(shards);
        return pickled([&](PickleWriter& w) {
          write_header(w, plan.header);
          write_removed(w, plan.removed);
          w.size(plan.demonstrations);
        });
      },
      "Internal (precon.dask): the reduction of round 1, the plan.");
  mod.def(
      "_shard_neighbours",
      [](const PyTask& t, const py::bytes& plan) {
        return neighbours_pickle(neighbours_of(t.task, plan_unpickle(plan)));
      },
      "Internal (precon.dask): round 2 on a shard, its neighbour table.");
  mod.def(
      "_shard_merge_neighbours",
      [](const std::vector<py::bytes>& parts) {
        if (parts.empty()) throw InputError("no neighbour tables to merge");
        ShardNeighbours merged = neighbours_unpickle(parts.front());
        for (std::size_t i = 1; i < parts.size(); ++i)
          merge_neighbours(merged, neighbours_unpickle(parts[i]));
        return neighbours_pickle(merged);
      },
      "Internal (precon.dask): neighbour tables merged.");
  mod.def(
      "_shard_units",
      [](const py::bytes& plan, const py::bytes& neighbours) {
        std::vector<Unit> units =
            units_of(neighbours_unpickle(neighbours), plan_unpickle(plan));
        return pickled([&](PickleWriter& w) { write_units(w, units); });
      },
      "Internal (precon.dask): the units of the merged neighbour table.");
  mod.def(
      "_shard_unit_log",
      [](const PyTask& t, const py::bytes& plan, const py::bytes& units) {
        ShardPlan p = plan_unpickle(plan);
        std::vector<Unit> u = units_unpickle(units);
        ShardUnitLog out;
        {
          py::gil_scoped_release release;
          out = unit_log_of(t.task, p, u);
        }
        std::vector<std::uint64_t> containing(out.containing.begin(),
                                              out.containing.end());
        return pickled([&](PickleWriter& w) {
          w.array<std::uint64_t>(containing);
          write_unit_log(w, out.log);
        });
      },
      "Internal (precon.dask): round 3 on a shard, its unit log.");
  mod.def(
      "_shard_assemble",
      [](const py::bytes& plan, const py::bytes& units, const std::vector<PyTask*>& tasks,
         const std::vector<py::bytes>& unit_logs) {
        ShardPlan p = plan_unpickle(plan);
        std::vector<Unit> u = units_unpickle(units);
        std::vector<ShardUnitLog> logs;
        std::vector<std::string_view> views;
        for (const auto& b : unit_logs) views.push_back(bytes_view(b));
        std::vector<const LoggedTask*> shards;
        for (const PyTask* t : tasks) shards.push_back(&t->task);
        py::gil_scoped_release release;
        for (auto view : views) {
          PickleReader r(view);
          ShardUnitLog log;
          auto containing = r.array<std::uint64_t>();
          log.containing.assign(containing.begin(), containing.end());
          log.log = read_unit_log(r, u);
          r.finish();
          logs.push_back(std::move(log));
        }
        std::vector<const ShardUnitLog*> log_ptrs;
        for (const auto& log : logs) log_ptrs.push_back(&log);
        return PyModel(std::make_shared<const Model>(
            assemble_shards(p, std::move(u), shards, log_ptrs)));
      },
      "Internal (precon.dask): the model of the shards, in order.");
}

const char* kModuleDoc = R"doc(The C++ core of the precon package (use ``import precon``).

Learn a task from demonstrations, execute it with a helper, explain and check
it: the C++ library of the ``precon`` program, called in-process.)doc";

}  // namespace
}  // namespace precon::python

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

  py::class_<Step>(mod, "Step",
                   R"doc(One primitive step: a behavior done once with an amount.

``Step("E", 2)``, ``Step("F", "1/2")``, ``Step("F", Fraction(1, 2))``. Unpacks as
``behavior, amount = step``; ``str(step)`` is the step notation ``E(2)``; equal to
another Step, or to a ``(behavior, amount)`` tuple, with the same behavior and amount.)doc")
      .def(py::init([](const std::string& behavior, const py::object& amount) {
             Step step = to_step(py::make_tuple(behavior, amount), Location{});
             return step;
           }),
           py::arg("behavior"), py::arg("amount") = 1)
      .def_readonly("behavior", &Step::behavior, "The behavior's ID (\"E\").")
      .def_property_readonly(
          "amount", [](const Step& s) { return to_fraction(s.amount); },
          "The amount, exact (fractions.Fraction).")
      .def("__str__", [](const Step& s) { return format_step(s.behavior, s.amount); })
      .def("__repr__",
           [](const Step& s) {
             return "Step('" + s.behavior + "', " +
                    (s.amount.is_integer() ? s.amount.to_string()
                                           : "'" + s.amount.to_string() + "'") +
                    ")";
           })
      .def("__eq__",
           [](const Step& s, const py::object& other) {
             if (py::isinstance<Step>(other)) return s == other.cast<const Step&>();
             if (PyTuple_Check(other.ptr())) {
               try {
                 return s == to_step(other, Location{});
               } catch (const std::exception&) {
                 return false;
               }
             }
             return false;
           })
      .def("__hash__",
           [](const Step& s) {
             return py::hash(py::make_tuple(s.behavior, to_fraction(s.amount)));
           })
      .def("__len__", [](const Step&) { return 2; })
      .def("__getitem__",
           [](const Step& s, int i) -> py::object {
             if (i == 0 || i == -2) return py::str(s.behavior);
             if (i == 1 || i == -1) return to_fraction(s.amount);
             throw py::index_error("a Step is (behavior, amount)");
           })
      .def(py::pickle(
          [](const Step& s) { return py::make_tuple(s.behavior, s.amount.to_string()); },
          [](const py::tuple& t) {
            return to_step(py::make_tuple(t[0], t[1]), Location{});
          }));

  py::class_<ExecutedStep>(mod, "ExecutedStep",
                           R"doc(A step of an execution: what was done, by whom.

Unpacks as ``behavior, amount, actor = step``.)doc")
      .def_readonly("behavior", &ExecutedStep::behavior, "The behavior's ID.")
      .def_property_readonly(
          "amount", [](const ExecutedStep& s) { return to_fraction(s.amount); },
          "The amount done, exact (fractions.Fraction).")
      .def_property_readonly(
          "actor", [](const ExecutedStep& s) { return std::string(to_string(s.actor)); },
          "\"robot\" or \"helper\".")
      .def_readonly("ignored", &ExecutedStep::ignored,
                    "True for a removed or unknown behavior the model did not place.")
      .def("__len__", [](const ExecutedStep&) { return 3; })
      .def("__getitem__",
           [](const ExecutedStep& s, int i) -> py::object {
             if (i < 0) i += 3;
             if (i == 0) return py::str(s.behavior);
             if (i == 1) return to_fraction(s.amount);
             if (i == 2) return py::str(std::string(to_string(s.actor)));
             throw py::index_error("an ExecutedStep is (behavior, amount, actor)");
           })
      .def("__str__",
           [](const ExecutedStep& s) {
             std::string text = format_step(s.behavior, s.amount);
             return s.actor == Actor::helper ? "[" + text + "]" : text;
           })
      .def("__repr__", [](const ExecutedStep& s) {
        return "ExecutedStep('" + s.behavior + "', '" + s.amount.to_string() + "', '" +
               std::string(to_string(s.actor)) + "')";
      });

  py::class_<Execution>(
      mod, "Execution",
      R"doc(What an execution did: ``model.run()`` or ``session.state()``.

``outcome`` is "done", "diverged", "stuck" or "in_progress"; ``steps`` the steps
done (robot and helper); ``to_json()`` is exactly what ``precon run --format json``
prints.)doc")
      .def_property_readonly(
          "outcome",
          [](const Execution& e) { return std::string(to_string(e.state.outcome)); },
          "\"done\", \"diverged\", \"stuck\" or \"in_progress\".")
      .def_property_readonly(
          "steps", [](const Execution& e) { return e.state.steps; },
          "The steps done, in order: ExecutedStep(behavior, amount, actor).")
      .def_property_readonly(
          "warnings", [](const Execution& e) { return e.state.warnings; },
          "What the user should know (helper events never reached, relaxed constraints).")
      .def_property_readonly(
          "divergence",
          [](const Execution& e) -> py::object {
            if (!e.state.divergence) return py::none();
            py::dict d;
            d["step"] = e.state.divergence->step;
            d["message"] = e.state.divergence->message;
            return d;
          },
          "None, or {\"step\": index into steps, \"message\": what was expected}.")
      .def_property_readonly(
          "history", [](const Execution& e) { return e.state.history; },
          "The units completed, as positions in Model.units.")
      .def_readonly("seed", &Execution::seed, "The seed of the tie-breaks.")
      .def_readonly("mode", &Execution::mode, "\"imitate\" or \"generalize\".")
      .def("to_json", &execution_json_text,
           "The execution as JSON text, byte for byte ``precon run --format json``.")
      .def(
          "to_dict",
          [](const Execution& e) {
            nlohmann::json out = execution_json(e.state);
            out["seed"] = e.seed;
            out["mode"] = e.mode;
            return json_to_python(out);
          },
          "The JSON of to_json() as a dict (amounts as the JSON has them).")
      .def_property_readonly(
          "text", [](const Execution& e) { return execution_text(e.state); },
          "What ``precon run`` prints: the sequence ([X] = helper), outcome, warnings.")
      .def("__str__",
           [](const Execution& e) { return format_execution(e.state.steps, true); })
      .def("__repr__", [](const Execution& e) {
        return "<precon.Execution " + std::string(to_string(e.state.outcome)) + ": " +
               format_execution(e.state.steps, true) + ">";
      });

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
          "The step to do now (a Step), or None when the execution is over.")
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

Returns the outcome: "in_progress", "done", "diverged" or "stuck".)doc")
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

  py::class_<Check>(mod, "CheckResult", R"doc(What ``model.check(steps)`` found.

``ok`` (consistent and complete), ``consistent`` (nothing broken: a prefix may
be fine), ``complete``, ``first_error`` (1-based step, or None); ``to_json()`` is
exactly ``precon check --format json``, ``to_dict()`` the same parsed, ``text``
what ``precon check`` prints.)doc")
      .def_property_readonly(
          "ok", [](const Check& c) { return c.report.consistent && c.report.complete; },
          "Consistent and complete.")
      .def_property_readonly(
          "consistent", [](const Check& c) { return c.report.consistent; },
          "Nothing broken (a prefix in progress may be consistent).")
      .def_property_readonly(
          "complete", [](const Check& c) { return c.report.complete; },
          "A whole execution, nothing missing.")
      .def_property_readonly(
          "first_error", [](const Check& c) { return c.report.first_error; },
          "The first step (1-based) that broke something, or None.")
      .def_property_readonly(
          "mode", [](const Check& c) { return std::string(to_string(c.report.mode)); },
          "What it was checked against: \"imitate\" or \"generalize\".")
      .def(
          "to_json", [](const Check& c) { return check_json(c.report).dump(2) + "\n"; },
          "As JSON text, byte for byte ``precon check --format json``.")
      .def(
          "to_dict", [](const Check& c) { return json_to_python(check_json(c.report)); },
          "The JSON as a dict: broken constraints, missing, extra, amounts, notes...")
      .def_property_readonly(
          "text", [](const Check& c) { return check_text(c.report); },
          "What ``precon check`` prints.")
      .def("__bool__",
           [](const Check& c) { return c.report.consistent && c.report.complete; })
      .def("__repr__", [](const Check& c) {
        return std::string("<precon.CheckResult ") +
               (c.report.consistent && c.report.complete ? "ok" : "not ok") + ": " +
               check_text(c.report).substr(0, check_text(c.report).find('\n')) + ">";
      });

  py::class_<PyTask>(mod, "Task",
                     R"doc(A task as the teacher gave it: demonstrations and a catalogue.

``Task(demonstrations=["F(2) St(1)", [("St", 3), ("F", "1/2")]],
catalogue={"F": {"name": "Add Flour", "amounts": [Fraction(1, 2), 1, 2], "unit": "cup"},
"St": [1, 2, 3]}, threshold=Fraction(1, 2), name="dough")``

A demonstration is a string in step notation or a list of steps (Step,
"E(1)", or (behavior, amount)). The catalogue is optional: without it every
behavior seen is declared with the amounts seen. Amounts are exact: int,
Fraction, or strings such as "1/4"; a float only when it is exactly the decimal it
prints as (0.5 yes, 0.1 no: TypeError). Bad input raises InputError with the
place (file "<demonstrations>", line = the demonstration's position, 1-based).)doc")
      .def(py::init(&make_task), py::arg("demonstrations"),
           py::arg("catalogue") = py::none(),
           py::arg("threshold") = py::module_::import("fractions").attr("Fraction")(1, 2),
           py::arg("name") = "")
      .def(
          "learn", [](const PyTask& t) { return PyModel(learn_task(t.task)); },
          "Learns the task (Chapter 3): a Model.")
      .def_property_readonly(
          "name", [](const PyTask& t) { return t.task.header.name; }, "The task's name.")
      .def_property_readonly(
          "threshold",
          [](const PyTask& t) { return to_fraction(t.task.header.threshold); },
          "The relevance threshold (a Fraction; default 1/2).")
      .def_property_readonly(
          "catalogue",
          [](const PyTask& t) { return catalogue_dict(t.task.header.catalogue); },
          "{behavior: {\"name\", \"amounts\" (Fractions), \"unit\"}}, given or built.")
      .def_property_readonly(
          "catalogue_given",
          [](const PyTask& t) { return t.task.header.catalogue_given; },
          "Whether the catalogue was given (else built from the demonstrations).")
      .def_property_readonly(
          "demonstrations",
          [](const PyTask& t) { return demonstrations_list(t.task.header, t.task.log); },
          "The demonstrations as lists of Steps.")
      .def_property_readonly(
          "event_count", [](const PyTask& t) { return t.task.log.step_count(); },
          "The number of steps (events) in all demonstrations.")
      .def("__len__", [](const PyTask& t) { return t.task.log.demonstration_count(); })
      .def(
          py::pickle([](const PyTask& t) { return task_pickle(t.task); },
                     [](const py::bytes& bytes) { return PyTask{task_unpickle(bytes)}; }))
      .def(
          "_log_columns",
          [](const PyTask& t) {
            return log_columns(t.task.log, t.task.header.catalogue);
          },
          "Internal: the event log as columns (to_dataframe).")
      .def("__repr__", [](const PyTask& t) {
        return "<precon.Task '" + t.task.header.name +
               "': " + std::to_string(t.task.log.demonstration_count()) +
               " demonstrations, " + std::to_string(t.task.log.step_count()) + " steps>";
      });

  py::class_<PyModel>(mod, "Model", R"doc(What precon learned from a task (immutable).

``precon.load(path)``, ``task.learn()`` or ``precon.load_model(path)`` make one.
``run()`` executes it with scripted helper events, ``session()`` step by step;
``explain()``, ``check()``, ``graph()`` and ``precedence()`` say what it learned.
``save(path)`` writes the model file every ``precon`` command accepts. Models
pickle compactly (their event log and what was learned as arrays, read back
without relearning), so Dask and multiprocessing can ship them.)doc")
      .def(
          "run",
          [](PyModel& m, const py::int_& seed, const py::object& helpers,
             const std::string& mode, const py::object& order_support,
             const py::object& confidence) {
            std::uint64_t s = seed_of(seed);
            auto events = to_helpers(helpers);
            auto policy = policy_of(m, mode, order_support, confidence);
            Execution e;
            e.seed = s;
            e.mode = mode;
            {
              py::gil_scoped_release release;
              e.state = execute(m.model, policy, s, std::move(events));
            }
            return e;
          },
          py::arg("seed") = 0, py::arg("helpers") = py::none(),
          py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(Executes the task to its end (``precon run``): an Execution.

seed: breaks ties between equally likely steps (same seed, same execution).
helpers: scripted helper events, [(7, "E(1)")] or ["7: E(1)"]: once 7 steps are
done in total the helper does E(1). mode: "imitate" (follow a demonstrated
history) or "generalize" (any order the learned constraints allow).
order_support, confidence: as ``--order-support`` and ``--confidence``.)doc")
      .def(
          "session",
          [](PyModel& m, const py::int_& seed, const std::string& mode,
             const py::object& order_support, const py::object& confidence) {
            auto policy = policy_of(m, mode, order_support, confidence);
            return PySession{m.model, policy, Session(m.model, policy, seed_of(seed)),
                             mode};
          },
          py::arg("seed") = 0, py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          "A Session: next() and record() until it is over (a robot's control loop).")
      .def(
          "explain",
          [](PyModel& m, const std::string& format, const py::object& order_support,
             const py::object& confidence) -> py::object {
            if (format != "text" && format != "json" && format != "dict")
              throw InputError("format: expected one of text, json, dict, got '" +
                               format + "'");
            auto learned =
                constraints_of(m, constraint_options(order_support, confidence));
            const Constraints& c = *learned;
            if (format == "text") return py::str(explain_text(*m.model, c));
            nlohmann::json j = explain_json(*m.model, c);
            if (format == "dict") return json_to_python(j);
            return py::str(j.dump(2) + "\n");
          },
          py::arg("format") = "text", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(What the demonstrations require, in words (``precon explain``).

format "text" (plain words), "json" (the JSON text of ``explain --format json``,
byte for byte) or "dict" (that JSON parsed).)doc")
      .def(
          "check",
          [](PyModel& m, const py::object& steps, const std::string& mode,
             const py::object& order_support, const py::object& confidence) {
            Mode parsed = mode_of(mode);
            auto list = to_steps(steps, Location{"STEPS", 1, 1});
            ConstraintOptions options = constraint_options(order_support, confidence);
            Checker checker = [&] {
              py::gil_scoped_release release;
              return m.task->checker(parsed, options);
            }();
            return Check{checker.check(list)};
          },
          py::arg("steps"), py::arg("mode") = "imitate", py::arg("order_support") = 1,
          py::arg("confidence") = py::none(),
          R"doc(Is a sequence (complete, or a prefix in progress) consistent with the model?

steps: "CC(2) E(2)" or a list of steps. mode "imitate" (against the demonstrated
histories) or "generalize" (against the learned constraints). A CheckResult.)doc")
      .def("graph", &model_graph, py::arg("format") = "text",
           py::arg("behavior") = py::none(), py::arg("precedence") = false,
           py::arg("order_support") = 1, py::arg("confidence") = py::none(),
           R"doc(The precondition graphs (``precon graph``) as text.

format "text", "json" (``graph --format json``, byte for byte), "dot", "svg"
(drawn by Graphviz's ``dot`` program), "png" (bytes) or "btcpp" (the learned
order as a BehaviorTree.CPP v4 tree, ``graph --format btcpp``). behavior: one unit's
graph only. precedence=True: the learned precedence relation as a task graph
(``graph --precedence``).)doc")
      .def(
          "_precedence_json",
          [](PyModel& m, const py::object& order_support, const py::object& confidence) {
            auto learned =
                constraints_of(m, constraint_options(order_support, confidence));
            return json_to_python(precedence_graph_json(*m.model, *learned));
          },
          py::arg("order_support") = 1, py::arg("confidence") = py::none(),
          "Internal: the task graph's JSON as a dict (precedence()).")
      .def(
          "save",
          [](const PyModel& m, const std::string& path) {
            write_file_atomically(path, save_model(*m.model), &std::cout);
          },
          py::arg("path"),
          "Writes the model file (atomically: the old file stays whole on failure).")
      .def(
          "model_file", [](const PyModel& m) { return save_model(*m.model); },
          "The model file's text (what save() writes, ``precon learn -o`` too).")
      .def(
          "merge",
          [](const PyModel& m, const PyModel& other) {
            std::shared_ptr<const Model> merged;
            {
              py::gil_scoped_release release;
              merged =
                  std::make_shared<const Model>(merge_models(*m.model, *other.model));
            }
            return PyModel(merged);
          },
          py::arg("other"),
          R"doc(This model's demonstrations then other's, learned: exactly the model learned
from all of them at once (``precon merge``). InputError if they are not the same
task (thresholds or catalogues differ).)doc")
      .def_property_readonly(
          "name", [](const PyModel& m) { return m.model->header().name; },
          "The task's name.")
      .def_property_readonly(
          "threshold", [](const PyModel& m) { return to_fraction(m.model->threshold()); },
          "The relevance threshold (a Fraction).")
      .def_property_readonly(
          "catalogue",
          [](const PyModel& m) { return catalogue_dict(m.model->catalogue()); },
          "{behavior: {\"name\", \"amounts\" (Fractions), \"unit\"}}.")
      .def_property_readonly(
          "units",
          [](const PyModel& m) {
            py::list out;
            for (const auto& u : m.model->units())
              out.append(py::make_tuple(u.id, u.members, u.demonstrations));
            return out;
          },
          "The learned units, in order: (id, members, demonstrations containing it). A "
          "generalized behavior's id joins its members: \"B+E+V\".")
      .def_property_readonly(
          "removed",
          [](const PyModel& m) {
            py::list out;
            for (const auto& r : m.model->removed())
              out.append(py::make_tuple(r.behavior, r.demonstrations, r.of));
            return out;
          },
          "Behaviors removed as irrelevant: (behavior, demonstrations with it, of).")
      .def_property_readonly(
          "demonstration_count",
          [](const PyModel& m) { return m.model->demonstration_count(); },
          "How many demonstrations it was learned from.")
      .def_property_readonly(
          "event_count",
          [](const PyModel& m) { return m.model->event_log().step_count(); },
          "How many steps (events) those demonstrations have.")
      .def_property_readonly(
          "task",
          [](const PyModel& m) {
            return PyTask{LoggedTask{m.model->header(), m.model->event_log()}};
          },
          "The task it was learned from (a Task).")
      .def(
          "describe", [](const PyModel& m) { return learned_text(*m.model); },
          "What normalization found: removed behaviors, generalized behaviors, repeats.")
      .def(
          "_log_columns",
          [](const PyModel& m) {
            return log_columns(m.model->event_log(), m.model->catalogue());
          },
          "Internal: the event log as columns (to_dataframe).")
      .def(py::pickle(
          [](const PyModel& m) { return model_pickle(*m.model); },
          [](const py::bytes& bytes) { return PyModel(model_unpickle(bytes)); }))
      .def("__repr__", [](const PyModel& m) {
        return "<precon.Model '" + m.model->header().name +
               "': " + std::to_string(m.model->units().size()) + " units from " +
               std::to_string(m.model->demonstration_count()) + " demonstrations>";
      });

  mod.def(
      "load",
      [](const std::string& path, const std::string& input_format,
         const std::string& amount_key, bool sort_by_time, const std::string& lifecycle,
         const std::string& case_column, const std::string& activity_column,
         const std::string& timestamp_column, const std::string& amount_column,
         const std::string& actor_column) {
        LogArgs args{input_format,     amount_key,    sort_by_time,
                     lifecycle,        case_column,   activity_column,
                     timestamp_column, amount_column, actor_column};
        LogReadOptions options = args.options();
        std::shared_ptr<const Model> model;
        std::vector<LogWarning> warnings;
        {
          py::gil_scoped_release release;
          model = load_source(path, options, &warnings);
        }
        warn_all(warnings);
        return PyModel(model);
      },
      py::arg("path"), py::kw_only(), py::arg("input_format") = "automatic",
      py::arg("amount_key") = "", py::arg("sort_by_time") = false,
      py::arg("lifecycle") = "complete", py::arg("case") = "case:concept:name",
      py::arg("activity") = "concept:name", py::arg("timestamp") = "time:timestamp",
      py::arg("amount") = "", py::arg("actor") = "",
      R"doc(Loads a task file (YAML, or text with one demonstration a line) and learns it,
or loads a model file (.json): the Model every ``precon`` command would use.
Event logs too (XES, CSV, interval annotations; docs/formats.md), chosen by the
name or ``input_format``; the keyword arguments are the CLI's --input-format,
--amount-key, --sort-by-time, --lifecycle, --case, --activity, --timestamp,
--amount and --actor. A reader's warnings are UserWarnings.)doc");
  mod.def(
      "load_model",
      [](const std::string& path) {
        std::string text = read_file(path);
        py::gil_scoped_release release;
        return PyModel(std::make_shared<const Model>(load_model(text, path)));
      },
      py::arg("path"), "Loads a model file (``model.save()``, ``precon learn -o``).");
  mod.def(
      "loads_model",
      [](const std::string& text) {
        return PyModel(std::make_shared<const Model>(load_model(text, "<string>")));
      },
      py::arg("text"), "A Model from a model file's text (``model.model_file()``).");
  mod.def(
      "load_task",
      [](const std::string& path, const std::string& input_format,
         const std::string& amount_key, bool sort_by_time, const std::string& lifecycle,
         const std::string& case_column, const std::string& activity_column,
         const std::string& timestamp_column, const std::string& amount_column,
         const std::string& actor_column) {
        return task_from_file(
            path,
            LogArgs{input_format, amount_key, sort_by_time, lifecycle, case_column,
                    activity_column, timestamp_column, amount_column, actor_column});
      },
      py::arg("path"), py::kw_only(), py::arg("input_format") = "automatic",
      py::arg("amount_key") = "", py::arg("sort_by_time") = false,
      py::arg("lifecycle") = "complete", py::arg("case") = "case:concept:name",
      py::arg("activity") = "concept:name", py::arg("timestamp") = "time:timestamp",
      py::arg("amount") = "", py::arg("actor") = "",
      "Loads a task file (YAML, or text with one demonstration a line) or an event "
      "log (XES, CSV, interval annotations; docs/formats.md) without learning it.");
  mod.def(
      "parse_steps",
      [](const std::string& text) {
        return steps_list(parse_steps(text, Location{"STEPS", 1, 1}));
      },
      py::arg("text"),
      "Steps in step notation (\"F(2) St St(1/4)\") as a list of Steps.");
  bind_shard_rounds(mod);
  mod.def("_factorize_strings", &factorize_strings, py::arg("values"),
          "Internal: pandas.factorize(values, sort=False) for str objects, or None.");
  mod.def(
      "_task_from_codes",
      [](const Codes& cases, const std::optional<Codes>& times,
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
        return PyTask{task_from_codes(cases, times, missing_time, activities, behaviors,
                                      ids, amount_codes, values, std::move(header),
                                      columns)};
      },
      "Internal: from_dataframe's one call into C++.");
  mod.def(
      "_activity_id", [](const std::string& label) { return activity_id(label); },
      "Internal: the behavior ID of an activity name (behavior_id).");
}
