#include "formats/binary/binary.hpp"

#include <algorithm>
#include <bit>
#include <memory>
#include <optional>
#include <utility>

#include "learn/normalize.hpp"
#include "learn/prefix_index.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"
#include "util/utf8.hpp"
#include "util/xxh64.hpp"

namespace precon::detail {

std::size_t BinaryReader::size(std::size_t each) {
  auto n = pod<std::uint64_t>();
  if (n > (in_.size() - pos_) / each) corrupt("a count past its end");
  return static_cast<std::size_t>(n);
}

std::string BinaryReader::text() {
  std::size_t n = size(1);
  std::string out(in_.substr(pos_, n));
  pos_ += n;
  // A pickle's texts become Python str objects: RFC 3629 UTF-8, as valid_utf8 checks it.
  if (!valid_utf8(out)) corrupt("a text that is not UTF-8");
  return out;
}

Amount BinaryReader::amount() {
  auto num = pod<std::int64_t>();
  auto den = pod<std::int64_t>();
  if (den <= 0 || num < 0) corrupt("a bad amount");
  Amount out(num, den);
  if (out.num() != num || out.den() != den) corrupt("an amount not in lowest terms");
  return out;
}

const char* BinaryReader::take(std::size_t n) {
  if (in_.size() - pos_ < n) corrupt("it ends early");
  const char* at = in_.data() + pos_;
  pos_ += n;
  return at;
}

void BinaryReader::finish() const {
  if (pos_ != in_.size()) corrupt("bytes after its end");
}

void BinaryReader::corrupt(const std::string& why) {
  throw InputError("<pickle>: not a precon pickle (" + why + ")");
}

namespace {

// Version 1: no told facts. Version 2 (issue 31): the header's told facts
// follow the catalogue. A header without told facts is still written as
// version 1, byte for byte, so that pickles of earlier builds and of this
// one are the same bytes and load in either; version 2 always has some.
// Version 3: version 2's told facts and then the told alternatives and
// not_alternatives (groups); written only when some are told, so that
// every other pickle stays version 1 or 2.
constexpr std::uint32_t kBinaryVersion = 1;
constexpr std::uint32_t kBinaryToldVersion = 2;
constexpr std::uint32_t kBinaryGroupsVersion = 3;
// Versions 4, 5 and 6 (issue 33) are 1, 2 and 3 whose event log ends with
// its demonstrations' case IDs; a log without case IDs is written as before.
constexpr std::uint32_t kBinaryCaseIdsStep = 3;
// Version 7 (issue 36): the told facts as version 3 lays them out (its
// groups possibly none) and then the told objects of parameters (fits,
// does_not_fit), as the binary model file's parameters section ends with
// them; written only when some are told. Version 8 is 7 with case IDs.
constexpr std::uint32_t kBinaryObjectsVersion = 7;
constexpr std::uint32_t kBinaryLastVersion = kBinaryObjectsVersion + 1;

// A log's step symbols, all demonstrations back to back (they are stored so).
template <typename Log>
std::span<const std::uint32_t> binary_all_steps(const Log& log) {
  if (log.demonstration_count() == 0) return {};
  return {log.demonstration(0).data(), log.step_count()};
}

template <typename Log>
void binary_write_lengths(BinaryWriter& w, const Log& log) {
  std::vector<std::uint64_t> lengths(log.demonstration_count());
  for (std::size_t d = 0; d < lengths.size(); ++d)
    lengths[d] = log.demonstration(d).size();
  w.array<std::uint64_t>(lengths);
}

// Reads the lengths and steps into `log` (an EventLog or a UnitLog),
// checking them against `symbols`; calls end(d) per demonstration. The
// lengths are checked first, then the steps copied a demonstration at a
// time into room reserved up front and checked there while in the cache
// (one pass over the file's bytes, where a scan then a copy read them
// twice): a model's steps are most of its bytes.
template <typename Log, typename End>
void binary_read_steps(BinaryReader& r, std::size_t symbols, std::size_t demonstrations,
                       Log& log, End end) {
  const auto [lengths, lengths_end] = r.stored_array<std::uint64_t>();
  const auto [first, last] = r.stored_array<std::uint32_t>();
  if (static_cast<std::size_t>(lengths_end - lengths) != demonstrations)
    BinaryReader::corrupt("a demonstration count");
  const auto count = static_cast<std::size_t>(last - first);
  std::size_t at = 0;
  for (auto length = lengths; length != lengths_end; ++length) {
    if (*length > count - at) BinaryReader::corrupt("a demonstration's length");
    at += *length;
  }
  if (at != count) BinaryReader::corrupt("steps after the last demonstration");
  log.reserve_steps(count, demonstrations);
  std::uint32_t top = 0;
  auto from = first;
  for (std::size_t d = 0; d < demonstrations; ++d) {
    const auto to =
        from + static_cast<std::ptrdiff_t>(lengths[static_cast<std::ptrdiff_t>(d)]);
    log.push_all(from, to);
    end(d);
    for (std::uint32_t s : log.demonstration(d)) top = std::max(top, s);
    from = to;
  }
  if (count > 0 && top >= symbols) BinaryReader::corrupt("a step's symbol");
}

// Counts as the rounds write them: 64-bit whatever size_t is.
std::vector<std::uint64_t> binary_counts_of(const std::vector<std::size_t>& counts) {
  return {counts.begin(), counts.end()};
}

std::vector<std::size_t> binary_counts_from(const std::vector<std::uint64_t>& counts) {
  return {counts.begin(), counts.end()};
}

// A told behavior ID and where it was told (for messages after a load).
void binary_write_told_name(BinaryWriter& w, const ToldName& name) {
  w.text(name.id);
  w.text(name.where.file);
  w.pod<std::int32_t>(name.where.line);
  w.pod<std::int32_t>(name.where.column);
}

ToldName binary_read_told_name(BinaryReader& r) {
  ToldName name;
  name.id = r.text();
  name.where.file = r.text();
  name.where.line = r.pod<std::int32_t>();
  name.where.column = r.pod<std::int32_t>();
  return name;
}

void binary_write_told_names(BinaryWriter& w, const std::vector<ToldName>& names) {
  w.size(names.size());
  for (const auto& n : names) binary_write_told_name(w, n);
}

std::vector<ToldName> binary_read_told_names(BinaryReader& r) {
  std::vector<ToldName> names(r.size(24));  // two lengths, line, column
  for (auto& n : names) n = binary_read_told_name(r);
  return names;
}

void binary_write_told_groups(BinaryWriter& w, const std::vector<ToldGroup>& groups) {
  w.size(groups.size());
  for (const auto& g : groups) {
    binary_write_told_name(w, ToldName{"", g.where});
    binary_write_told_names(w, g.behaviors);
  }
}

std::vector<ToldGroup> binary_read_told_groups(BinaryReader& r) {
  std::vector<ToldGroup> groups(r.size(32));  // a place and a count
  for (auto& g : groups) {
    g.where = binary_read_told_name(r).where;
    g.behaviors = binary_read_told_names(r);
  }
  return groups;
}

bool binary_has_groups(const ToldFacts& told) {
  return !told.alternatives.empty() || !told.not_alternatives.empty();
}

// `groups`: the groups written even when there are none (version 7).
void binary_write_told(BinaryWriter& w, const ToldFacts& told, bool groups = false) {
  w.size(told.preconditions.size());
  for (const auto& p : told.preconditions) {
    binary_write_told_name(w, p.behavior);
    binary_write_told_names(w, p.needs);
  }
  binary_write_told_names(w, told.required);
  binary_write_told_names(w, told.optional);
  if (groups || binary_has_groups(told)) {
    binary_write_told_groups(w, told.alternatives);
    binary_write_told_groups(w, told.not_alternatives);
  }
}

// The told objects of parameters: fits, then does_not_fit, each a list of
// a parameter ("Clean.toy") and its objects, with where each was told. The
// binary model file's parameters section ends with them, and a version 7
// pickle's told facts.
void binary_write_told_objects(BinaryWriter& w, const ToldFacts& told) {
  for (const auto* list : {&told.fits, &told.does_not_fit}) {
    w.size(list->size());
    for (const ToldObjects& entry : *list) {
      binary_write_told_name(w, entry.parameter);
      binary_write_told_names(w, entry.objects);
    }
  }
}

// Read into `told`, unchecked; none told at all is corrupt (such facts are
// written without the section).
void binary_read_told_objects(BinaryReader& r, ToldFacts& told, const char* version) {
  for (auto* list : {&told.fits, &told.does_not_fit}) {
    std::vector<ToldObjects> entries(r.size(16));
    for (ToldObjects& entry : entries) {
      entry.parameter = binary_read_told_name(r);
      entry.objects = binary_read_told_names(r);
    }
    *list = std::move(entries);
  }
  if (!told.has_objects())
    BinaryReader::corrupt(std::string(version) + " without told objects");
}

// Read, then checked as a task file's are (validate_told); what it refuses
// is a corrupt buffer.
// `objects`: version 7, whose groups may be none and whose told objects
// follow. The catalogue of a header has no parameters (they travel apart:
// the Python Task pickle's parameters text), so told objects are checked
// here only where `objects_checked_later` is false, and then refused: they
// name no parameter of it.
ToldFacts binary_read_told(BinaryReader& r, const Catalogue& catalogue, bool groups,
                           bool objects, bool objects_checked_later) {
  ToldFacts told;
  std::vector<ToldPreconditions> preconditions(r.size(32));  // a name and a count
  for (auto& p : preconditions) {
    p.behavior = binary_read_told_name(r);
    p.needs = binary_read_told_names(r);
  }
  told.preconditions = std::move(preconditions);
  told.required = binary_read_told_names(r);
  told.optional = binary_read_told_names(r);
  if (groups) {
    told.alternatives = binary_read_told_groups(r);
    told.not_alternatives = binary_read_told_groups(r);
    if (!objects && !binary_has_groups(told))
      BinaryReader::corrupt("version 3 without told groups");
  }
  if (objects) binary_read_told_objects(r, told, "version 7");
  if (told.empty()) BinaryReader::corrupt("version 2 without told facts");
  try {
    if (objects && objects_checked_later) {
      ToldFacts behaviors = told;
      behaviors.fits.clear();
      behaviors.does_not_fit.clear();
      validate_told(behaviors, catalogue);
    } else {
      validate_told(told, catalogue);
    }
  } catch (const InputError& e) {
    BinaryReader::corrupt(std::string("told facts the task refuses: ") + e.what());
  }
  return told;
}

// `case_ids`: the event log that follows ends with case IDs.
// `objects_follow`: the told objects of parameters are written after the
// parameters section (the binary model file, version 3), not here;
// elsewhere (a pickle) the header keeps them (version 7).
void binary_write_header(BinaryWriter& w, const Task& header, bool case_ids = false,
                         bool objects_follow = false) {
  if (header.told.has_objects() && objects_follow) {
    Task without = header;
    without.told.fits.clear();
    without.told.does_not_fit.clear();
    binary_write_header(w, without, case_ids);
    return;
  }
  const bool objects = header.told.has_objects();
  if (objects) {
    w.pod(kBinaryObjectsVersion + (case_ids ? 1 : 0));
  } else {
    const std::uint32_t version = header.told.empty()              ? kBinaryVersion
                                  : binary_has_groups(header.told) ? kBinaryGroupsVersion
                                                                   : kBinaryToldVersion;
    w.pod(version + (case_ids ? kBinaryCaseIdsStep : 0));
  }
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
  if (objects) {
    binary_write_told(w, header.told, true);
    binary_write_told_objects(w, header.told);
  } else if (!header.told.empty()) {
    binary_write_told(w, header.told);
  }
}

// `case_ids` (null where no event log follows) says whether the event log
// that follows ends with case IDs. `objects_checked_later`: told objects
// are checked by the caller once the parameters are known (a Python Task
// pickle's parameters text); elsewhere they are refused.
Task binary_read_header(BinaryReader& r, bool* case_ids = nullptr,
                        bool objects_checked_later = false) {
  auto version = r.pod<std::uint32_t>();
  if (version < kBinaryVersion || version > kBinaryLastVersion)
    BinaryReader::corrupt("another version");
  const bool objects = version >= kBinaryObjectsVersion;
  const bool with_case_ids =
      objects ? version > kBinaryObjectsVersion : version > kBinaryGroupsVersion;
  if (with_case_ids) {
    if (case_ids == nullptr) BinaryReader::corrupt("case IDs without an event log");
    version -= objects ? 1 : kBinaryCaseIdsStep;
  }
  if (case_ids != nullptr) *case_ids = with_case_ids;
  Task header;
  header.name = r.text();
  header.source = r.text();
  header.threshold = r.amount();
  auto given = r.pod<std::uint8_t>();
  if (given > 1) BinaryReader::corrupt("a bad flag");  // one byte, one meaning
  header.catalogue_given = given == 1;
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
        BinaryReader::corrupt("amounts out of order");
    }
    header.catalogue.add(std::move(spec));  // checks the ID
  }
  if (version != kBinaryVersion)
    header.told = binary_read_told(r, header.catalogue, version >= kBinaryGroupsVersion,
                                   objects, objects_checked_later);
  return header;
}

// The case IDs back to back, then where each ends.
void binary_write_case_ids(BinaryWriter& w, const EventLog& log) {
  std::string bytes;
  std::vector<std::uint64_t> ends(log.demonstration_count());
  for (std::size_t d = 0; d < ends.size(); ++d) {
    bytes += log.case_id(d);
    ends[d] = bytes.size();
  }
  w.text(bytes);
  w.array<std::uint64_t>(ends);
}

void binary_read_case_ids(BinaryReader& r, EventLog& log) {
  std::string bytes = r.text();
  auto ends = r.array<std::uint64_t>();
  if (ends.size() != log.demonstration_count())
    BinaryReader::corrupt("not one case ID per demonstration");
  std::vector<std::string> ids;
  ids.reserve(ends.size());
  std::uint64_t begin = 0;
  for (std::uint64_t end : ends) {
    if (end < begin || end > bytes.size())
      BinaryReader::corrupt("a case ID out of range");
    ids.push_back(bytes.substr(begin, end - begin));
    // Each becomes a Python str: whole characters, not a cut through one.
    if (!valid_utf8(ids.back())) BinaryReader::corrupt("a case ID that is not UTF-8");
    begin = end;
  }
  if (begin != bytes.size()) BinaryReader::corrupt("case ID bytes after the last");
  log.set_case_ids(ids);
}

void binary_write_symbols(BinaryWriter& w, const EventLog& log) {
  w.size(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    w.pod(log.symbol(s).behavior);
    w.amount(log.symbol(s).amount);
  }
}

void binary_write_event_log(BinaryWriter& w, const EventLog& log) {
  binary_write_symbols(w, log);
  std::vector<std::int32_t> lines(log.demonstration_count());
  for (std::size_t d = 0; d < lines.size(); ++d) lines[d] = log.line(d);
  w.array<std::int32_t>(lines);
  binary_write_lengths(w, log);
  w.array(binary_all_steps(log));
  if (log.has_case_ids()) binary_write_case_ids(w, log);
}

// Returns how many were read.
std::size_t binary_read_symbols(BinaryReader& r, const Catalogue& catalogue,
                                EventLog& log) {
  const auto& behaviors = catalogue.behaviors();
  std::size_t symbols = r.size(20);
  for (std::size_t s = 0; s < symbols; ++s) {
    auto behavior = r.pod<std::uint32_t>();
    Amount amount = r.amount();
    if (behavior >= behaviors.size() ||
        !catalogue.allows(behaviors[behavior].id, amount) ||
        log.intern(behavior, amount) != s)
      BinaryReader::corrupt("a step the catalogue does not allow, or twice");
  }
  return symbols;
}

EventLog binary_read_event_log(BinaryReader& r, const Catalogue& catalogue,
                               bool case_ids) {
  EventLog log;
  const std::size_t symbols = binary_read_symbols(r, catalogue, log);
  auto lines = r.array<std::int32_t>();
  binary_read_steps(r, symbols, lines.size(), log,
                    [&](std::size_t d) { log.end_demonstration(lines[d]); });
  if (case_ids) binary_read_case_ids(r, log);
  return log;
}

void binary_write_unit_log(BinaryWriter& w, const UnitLog& log) {
  w.size(log.symbol_count());
  for (std::uint32_t s = 0; s < log.symbol_count(); ++s) {
    const UnitStep& step = log.symbol(s);
    w.pod(step.unit);
    w.size(step.amounts.size());
    for (const auto& a : step.amounts) w.amount(a);
  }
  w.size(log.demonstration_count());
  binary_write_lengths(w, log);
  w.array(binary_all_steps(log));
}

UnitLog binary_read_unit_log(BinaryReader& r, const std::vector<Unit>& units) {
  UnitLog log;
  std::size_t symbols = r.size(12);
  for (std::size_t s = 0; s < symbols; ++s) {
    UnitStep step;
    step.unit = r.pod<std::uint32_t>();
    std::size_t amounts = r.size(16);
    for (std::size_t a = 0; a < amounts; ++a) step.amounts.push_back(r.amount());
    if (step.unit >= units.size() || amounts != units[step.unit].members.size() ||
        log.intern(step) != s)
      BinaryReader::corrupt("a unit step");
  }
  std::size_t demonstrations = r.size(8);
  binary_read_steps(r, symbols, demonstrations, log,
                    [&](std::size_t) { log.end_demonstration(); });
  return log;
}

void binary_write_units(BinaryWriter& w, const std::vector<Unit>& units) {
  w.size(units.size());
  for (const auto& u : units) {
    w.text(u.id);
    w.size(u.members.size());
    for (const auto& m : u.members) w.text(m);
    w.size(u.demonstrations);
  }
}

std::vector<Unit> binary_read_units(BinaryReader& r) {
  std::vector<Unit> units(r.size(24));
  for (auto& u : units) {
    u.id = r.text();
    u.members.resize(r.size(8));
    for (auto& m : u.members) m = r.text();
    u.demonstrations = r.pod<std::uint64_t>();
  }
  return units;
}

void binary_write_removed(BinaryWriter& w, const std::vector<Removal>& removed) {
  w.size(removed.size());
  for (const auto& x : removed) {
    w.text(x.behavior);
    w.size(x.demonstrations);
    w.size(x.of);
  }
}

std::vector<Removal> binary_read_removed(BinaryReader& r) {
  std::vector<Removal> removed(r.size(24));
  for (auto& x : removed) {
    x.behavior = r.text();
    x.demonstrations = r.pod<std::uint64_t>();
    x.of = r.pod<std::uint64_t>();
  }
  return removed;
}

}  // namespace

void write_task_binary(BinaryWriter& w, const LoggedTask& task) {
  binary_write_header(w, task.header, task.log.has_case_ids());
  binary_write_event_log(w, task.log);
}

std::string save_task_binary(const LoggedTask& task) {
  return binary_of([&](BinaryWriter& w) { write_task_binary(w, task); });
}

LoggedTask load_task_binary(std::string_view bytes, bool objects_checked_later) {
  BinaryReader r(bytes);
  LoggedTask task;
  bool case_ids = false;
  task.header = binary_read_header(r, &case_ids, objects_checked_later);
  task.log = binary_read_event_log(r, task.header.catalogue, case_ids);
  r.finish();
  return task;
}

void write_model_binary(BinaryWriter& w, const Model& model) {
  binary_write_header(w, model.header(), model.event_log().has_case_ids());
  binary_write_event_log(w, model.event_log());
  binary_write_units(w, model.units());
  binary_write_removed(w, model.removed());
  binary_write_unit_log(w, model.unit_log());
}

std::string save_model_binary(const Model& model) {
  return binary_of([&](BinaryWriter& w) { write_model_binary(w, model); });
}

Model load_model_binary(std::string_view bytes) {
  BinaryReader r(bytes);
  LoggedTask task;
  bool case_ids = false;
  task.header = binary_read_header(r, &case_ids);
  task.log = binary_read_event_log(r, task.header.catalogue, case_ids);
  CompactNormalized learned;
  learned.units = binary_read_units(r);
  learned.removed = binary_read_removed(r);
  learned.demonstrations =
      std::make_shared<UnitLog>(binary_read_unit_log(r, learned.units));
  r.finish();
  return Model::assemble(std::move(task), std::move(learned));
}

void write_shard_relevance(BinaryWriter& w, const ShardRelevance& relevance) {
  binary_write_header(w, relevance.header);
  w.size(relevance.demonstrations);
  w.array<std::uint64_t>(binary_counts_of(relevance.containing));
  w.array<std::uint32_t>(relevance.choices.repeated);
  w.array<std::uint32_t>(relevance.choices.places);
  w.array<std::uint32_t>(relevance.choices.together);
}

ShardRelevance load_shard_relevance(std::string_view bytes) {
  BinaryReader r(bytes);
  ShardRelevance s;
  s.header = binary_read_header(r);
  s.demonstrations = r.pod<std::uint64_t>();
  s.containing = binary_counts_from(r.array<std::uint64_t>());
  s.choices.repeated = r.array<std::uint32_t>();
  s.choices.places = r.array<std::uint32_t>();
  s.choices.together = r.array<std::uint32_t>();
  r.finish();
  return s;
}

void write_shard_plan(BinaryWriter& w, const ShardPlan& plan) {
  binary_write_header(w, plan.header);
  binary_write_removed(w, plan.removed);
  w.size(plan.demonstrations);
}

ShardPlan load_shard_plan(std::string_view bytes) {
  BinaryReader r(bytes);
  ShardPlan plan;
  plan.header = binary_read_header(r);
  plan.removed = binary_read_removed(r);
  plan.demonstrations = r.pod<std::uint64_t>();
  r.finish();
  return plan;
}

void write_shard_neighbours(BinaryWriter& w, const ShardNeighbours& table) {
  w.array<int>(table.next);
  w.array<int>(table.prev);
  w.array<char>(table.seen);
}

ShardNeighbours load_shard_neighbours(std::string_view bytes) {
  BinaryReader r(bytes);
  ShardNeighbours out;
  out.next = r.array<int>();
  out.prev = r.array<int>();
  out.seen = r.array<char>();
  r.finish();
  return out;
}

void write_units_binary(BinaryWriter& w, const std::vector<Unit>& units) {
  binary_write_units(w, units);
}

std::vector<Unit> load_units_binary(std::string_view bytes) {
  BinaryReader r(bytes);
  std::vector<Unit> units = binary_read_units(r);
  r.finish();
  return units;
}

void write_shard_unit_log(BinaryWriter& w, const ShardUnitLog& log) {
  w.array<std::uint64_t>(binary_counts_of(log.containing));
  binary_write_unit_log(w, log.log);
}

ShardUnitLog load_shard_unit_log(std::string_view bytes, const std::vector<Unit>& units) {
  BinaryReader r(bytes);
  ShardUnitLog log;
  log.containing = binary_counts_from(r.array<std::uint64_t>());
  log.log = binary_read_unit_log(r, units);
  r.finish();
  return log;
}

// --- the binary model file (docs/formats.md, "Binary model file") ----------

std::uint64_t xxh64(std::string_view bytes) {
  Xxh64 hash;
  hash += bytes;
  return hash.value();
}

bool is_binary_model_file(std::string_view bytes) {
  return bytes.starts_with(kBinaryModelMagic);
}

namespace {

constexpr std::uint32_t kByteOrderMark = 0x01020304u;
// The header: magic, version, byte-order mark, payload size, checksum.
constexpr std::size_t kBinaryModelHeader = 32;
constexpr std::size_t kPayloadSizeAt = 16;
constexpr std::size_t kChecksumAt = 24;

// The event log as a model file keeps it: no line numbers (a model file's
// demonstrations are read at line 0, as from the JSON).
void model_file_write_event_log(BinaryWriter& w, const EventLog& log) {
  binary_write_symbols(w, log);
  w.size(log.demonstration_count());
  binary_write_lengths(w, log);
  w.array(binary_all_steps(log));
  if (log.has_case_ids()) binary_write_case_ids(w, log);
}

EventLog model_file_read_event_log(BinaryReader& r, const Catalogue& catalogue,
                                   bool case_ids) {
  EventLog log;
  const std::size_t symbols = binary_read_symbols(r, catalogue, log);
  // A demonstration takes at least its length's 8 bytes.
  const std::size_t demonstrations = r.size(8);
  binary_read_steps(r, symbols, demonstrations, log,
                    [&](std::size_t) { log.end_demonstration(0); });
  if (case_ids) binary_read_case_ids(r, log);
  return log;
}

// The parameters section (version 2, docs/formats.md "Binary model file"):
// each behavior's declared parameters, the objects, then the arguments
// and states of the demonstrations that have some, in the log's order.
void write_attributes(BinaryWriter& w, const Attributes& attributes) {
  w.size(attributes.size());
  for (const auto& [key, value] : attributes) {
    w.text(key);
    w.text(value);
  }
}

Attributes read_attributes(BinaryReader& r) {
  Attributes out;
  const std::size_t n = r.size(16);  // two texts
  for (std::size_t i = 0; i < n; ++i) {
    std::string key = r.text();
    std::string value = r.text();
    if (!out.emplace(std::move(key), std::move(value)).second)
      BinaryReader::corrupt("an attribute given twice");
  }
  return out;
}

void write_parameter_specs(BinaryWriter& w, const Catalogue& catalogue) {
  for (const BehaviorSpec& spec : catalogue.behaviors()) {
    w.size(spec.parameters.size());
    for (const ParameterSpec& p : spec.parameters) {
      w.text(p.name);
      w.pod<std::uint8_t>(p.kind == ParameterKind::object ? 0 : 1);
      write_attributes(w, p.category);
      w.text(p.unit);
    }
  }
}

void read_parameter_specs(BinaryReader& r, Catalogue& catalogue) {
  Catalogue out;
  for (BehaviorSpec spec : catalogue.behaviors()) {
    spec.parameters.resize(r.size(25));  // two texts, a flag, a count
    for (ParameterSpec& p : spec.parameters) {
      p.name = r.text();
      const auto kind = r.pod<std::uint8_t>();
      if (kind > 1) BinaryReader::corrupt("a bad flag");
      p.kind = kind == 0 ? ParameterKind::object : ParameterKind::number;
      p.category = read_attributes(r);
      p.unit = r.text();
    }
    out.add(std::move(spec));
  }
  catalogue = std::move(out);
}

void write_objects(BinaryWriter& w, const std::vector<WorldObject>& objects) {
  w.size(objects.size());
  for (const WorldObject& o : objects) {
    w.text(o.name);
    write_attributes(w, o.attributes);
  }
}

std::vector<WorldObject> read_objects(BinaryReader& r) {
  std::vector<WorldObject> out(r.size(16));
  for (WorldObject& o : out) {
    o.name = r.text();
    o.attributes = read_attributes(r);
  }
  return out;
}

void write_log_parameters(BinaryWriter& w, const LogParameters& parameters) {
  w.size(parameters.arguments.size());
  for (const auto& step : parameters.arguments) {
    w.size(step.demonstration);
    w.size(step.step);
    w.size(step.arguments.size());
    for (const Argument& a : step.arguments) {
      w.text(a.name);
      w.text(a.value);
    }
  }
  w.size(parameters.states.size());
  for (const auto& demonstration : parameters.states) {
    w.size(demonstration.demonstration);
    w.size(demonstration.states.size());
    for (const StepState& state : demonstration.states) {
      w.size(state.step);
      w.size(state.objects.size());
      for (const ObjectState& o : state.objects) {
        w.text(o.object);
        write_attributes(w, o.attributes);
      }
    }
  }
}

// Each place within `log` and after the one before (the log's order: what
// apply_parameters walks), so that nothing reads past a demonstration.
LogParameters read_log_parameters(BinaryReader& r, const EventLog& log) {
  LogParameters out;
  out.arguments.resize(r.size(24));
  for (std::size_t i = 0; i < out.arguments.size(); ++i) {
    auto& step = out.arguments[i];
    step.demonstration = r.pod<std::uint64_t>();
    step.step = r.pod<std::uint64_t>();
    if (step.demonstration >= log.demonstration_count() ||
        step.step >= log.demonstration(step.demonstration).size())
      BinaryReader::corrupt("arguments of a step the demonstrations do not have");
    if (i > 0 &&
        std::pair(out.arguments[i - 1].demonstration, out.arguments[i - 1].step) >=
            std::pair(step.demonstration, step.step))
      BinaryReader::corrupt("arguments out of order");
    step.arguments.resize(r.size(16));
    for (Argument& a : step.arguments) {
      a.name = r.text();
      a.value = r.text();
    }
  }
  out.states.resize(r.size(16));
  for (std::size_t i = 0; i < out.states.size(); ++i) {
    auto& demonstration = out.states[i];
    demonstration.demonstration = r.pod<std::uint64_t>();
    if (demonstration.demonstration >= log.demonstration_count() ||
        (i > 0 && out.states[i - 1].demonstration >= demonstration.demonstration))
      BinaryReader::corrupt("states of a demonstration out of order or not there");
    const std::size_t steps = log.demonstration(demonstration.demonstration).size();
    demonstration.states.resize(r.size(16));
    for (std::size_t k = 0; k < demonstration.states.size(); ++k) {
      StepState& state = demonstration.states[k];
      state.step = r.pod<std::uint64_t>();
      if (state.step > steps || (k > 0 && demonstration.states[k - 1].step >= state.step))
        BinaryReader::corrupt("a state before a step the demonstration does not have");
      state.objects.resize(r.size(16));
      for (ObjectState& o : state.objects) {
        o.object = r.text();
        o.attributes = read_attributes(r);
      }
    }
  }
  return out;
}

void model_file_write_parameters(BinaryWriter& w, const Model& model) {
  write_parameter_specs(w, model.catalogue());
  write_objects(w, model.header().objects);
  write_log_parameters(w, model.parameters());
  if (model.told().has_objects()) binary_write_told_objects(w, model.told());
}

// The told objects (version 3), checked as a task file's are.
void model_file_read_told_objects(BinaryReader& r, LoggedTask& task) {
  ToldFacts& told = task.header.told;
  binary_read_told_objects(r, told, "version 3");
  try {
    validate_told(told, task.header.catalogue);
    validate_told_objects(told, task.header.objects);
  } catch (const InputError& e) {
    BinaryReader::corrupt(std::string("told facts the task refuses: ") + e.what());
  }
}

// Read, then checked as a task's (validate_parameters: every argument
// declared, of its kind, an object of its category; every state's objects
// declared), which also gives each number argument its number.
void model_file_read_parameters(BinaryReader& r, LoggedTask& task) {
  read_parameter_specs(r, task.header.catalogue);
  task.header.objects = read_objects(r);
  task.parameters = read_log_parameters(r, task.log);
  try {
    validate_parameters(task);
  } catch (const InputError& e) {
    BinaryReader::corrupt(std::string("parameters the task refuses: ") + e.what());
  }
}

void model_file_write_index(BinaryWriter& w, const PrefixIndex& index) {
  PrefixIndex::Stored stored = index.stored();
  for (const auto* part : {&stored.first_edge, &stored.edges, &stored.first_end,
                           &stored.ending, &stored.depth, &stored.first})
    w.array<std::uint32_t>(*part);
}

PrefixIndex::Stored model_file_read_index(BinaryReader& r) {
  PrefixIndex::Stored stored;
  for (auto* part : {&stored.first_edge, &stored.edges, &stored.first_end, &stored.ending,
                     &stored.depth, &stored.first})
    *part = r.array<std::uint32_t>();
  return stored;
}

void model_file_write_statistics(BinaryWriter& w, const ConstraintStatistics& st) {
  w.size(st.demonstrations);
  w.size(st.count_votes.size());
  for (const auto& votes : st.count_votes)
    w.array<std::uint64_t>(binary_counts_of(votes));
  w.size(st.instances.size());
  for (const auto& i : st.instances) {
    w.size(i.support);
    w.pod<std::uint8_t>(i.position ? 1 : 0);
    w.size(i.position.value_or(0));
    w.size(i.same_position);
    w.size(i.amounts.size());
    for (const auto& vote : i.amounts) {
      w.size(vote.amounts.size());
      for (const Amount& a : vote.amounts) w.amount(a);
      w.size(vote.count);
      w.size(vote.first);
    }
  }
  w.array<std::uint32_t>(st.holds);
  w.array<std::uint32_t>(st.adjacent);
}

// The largest total an instance's amounts can reach in `model`'s
// demonstrations: every step at the largest amount (nullopt when that is
// too large to add up exactly, as the JSON's reader has it).
std::optional<Amount> reachable_total(const Model& model) {
  try {
    Amount largest{0};
    for (const BehaviorSpec& spec : model.catalogue().behaviors())
      if (!spec.amounts.empty()) largest = std::max(largest, spec.amounts.back());
    return largest * static_cast<std::int64_t>(model.event_log().step_count());
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// Read and checked as the JSON's "constraint_statistics" are: counts
// within the demonstrations, then their shape (Constraints::check_fits).
ConstraintStatistics model_file_read_statistics(BinaryReader& r, const Model& model) {
  ConstraintStatistics st;
  st.demonstrations = r.pod<std::uint64_t>();
  st.count_votes.resize(r.size(8));
  for (auto& votes : st.count_votes) votes = binary_counts_from(r.array<std::uint64_t>());
  const std::optional<Amount> reachable = reachable_total(model);
  st.instances.resize(r.size(33));  // four counts and a flag
  for (auto& i : st.instances) {
    i.support = r.pod<std::uint64_t>();
    auto has_position = r.pod<std::uint8_t>();
    if (has_position > 1) BinaryReader::corrupt("a bad flag");
    auto position = r.pod<std::uint64_t>();
    if (has_position == 1) i.position = position;
    i.same_position = r.pod<std::uint64_t>();
    if (i.support == 0 || i.support > st.demonstrations || i.same_position > i.support)
      BinaryReader::corrupt("an instance counted in more demonstrations than there are");
    i.amounts.resize(r.size(24));
    for (auto& vote : i.amounts) {
      vote.amounts.resize(r.size(16));
      for (Amount& a : vote.amounts) {
        a = r.amount();
        if (reachable && a > *reachable)
          BinaryReader::corrupt("an amount more than the demonstrations can add up to");
      }
      vote.count = r.pod<std::uint64_t>();
      vote.first = r.pod<std::uint64_t>();
    }
  }
  st.holds = r.array<std::uint32_t>();
  st.adjacent = r.array<std::uint32_t>();
  const std::size_t n = st.instances.size();
  if (st.holds.size() != n * n || st.adjacent.size() != n * n)
    BinaryReader::corrupt("one pair count per pair of instances expected");
  for (std::size_t at = 0; at < st.holds.size(); ++at) {
    if (st.holds[at] > st.demonstrations || st.adjacent[at] > st.holds[at] ||
        (at % (n + 1) == 0 && st.holds[at] != 0))
      BinaryReader::corrupt("a pair counted in more demonstrations than there are");
  }
  Constraints::check_fits(model, st);
  return st;
}

void model_file_write_payload(BinaryWriter& w, const Model& model) {
  // The source is the file's own name once loaded, as from the JSON.
  Task header = model.header();
  header.source.clear();
  binary_write_header(w, header, model.event_log().has_case_ids(), true);
  model_file_write_event_log(w, model.event_log());
  if (model.has_parameters()) model_file_write_parameters(w, model);
  binary_write_units(w, model.units());
  binary_write_removed(w, model.removed());
  binary_write_unit_log(w, model.unit_log());
  model_file_write_index(w, model.prefix_index());
  model_file_write_statistics(w, Constraints::count(model));
}

// `parameters`: the file's version has the parameters section.
Model model_file_read_payload(std::string_view payload, const std::string& file,
                              bool parameters, bool told_objects) {
  BinaryReader r(payload);
  LoggedTask task;
  bool case_ids = false;
  task.header = binary_read_header(r, &case_ids);
  task.header.source = file;
  task.log = model_file_read_event_log(r, task.header.catalogue, case_ids);
  if (parameters) model_file_read_parameters(r, task);
  if (told_objects) model_file_read_told_objects(r, task);
  CompactNormalized learned;
  learned.units = binary_read_units(r);
  learned.removed = binary_read_removed(r);
  auto unit_log = std::make_shared<UnitLog>(binary_read_unit_log(r, learned.units));
  learned.demonstrations = unit_log;
  PrefixIndex index = PrefixIndex::from_stored(unit_log, model_file_read_index(r));
  Model model = Model::assemble(std::move(task), std::move(learned), std::move(index));
  ConstraintStatistics statistics = model_file_read_statistics(r, model);
  r.finish();
  return model.with_constraint_statistics(std::move(statistics));
}

template <typename T>
T header_field(std::string_view bytes, std::size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  return value;
}

[[noreturn]] void refuse_model_file(const std::string& file, const std::string& why) {
  throw InputError(why, Location{file, 0, 0});
}

// A pickle's reason ("<pickle>: not a precon pickle (why)") without its
// words for pickles; any other message as it is.
std::string reason_of(const InputError& e) {
  const std::string prefix = "<pickle>: not a precon pickle (";
  std::string message = e.message();
  if (message.starts_with(prefix) && message.ends_with(")"))
    return message.substr(prefix.size(), message.size() - prefix.size() - 1);
  return message;
}

}  // namespace

std::string save_model_file_binary(const Model& model) {
  std::string out = binary_of([&](BinaryWriter& w) {
    w.put_bytes(kBinaryModelMagic);
    // The version that has what the model has: one without parameters is
    // the file of before, readable by a precon that knows version 1 only.
    w.pod<std::uint32_t>(model.told().has_objects() ? kBinaryModelToldObjectsVersion
                         : model.has_parameters()   ? kBinaryModelVersion
                                                    : kBinaryModelPlainVersion);
    w.pod<std::uint32_t>(kByteOrderMark);
    w.pod<std::uint64_t>(0);  // the payload's size and checksum, filled in below
    w.pod<std::uint64_t>(0);
    model_file_write_payload(w, model);
  });
  std::string_view payload = std::string_view(out).substr(kBinaryModelHeader);
  const std::uint64_t size = payload.size();
  const std::uint64_t checksum = xxh64(payload);
  std::memcpy(out.data() + kPayloadSizeAt, &size, sizeof size);
  std::memcpy(out.data() + kChecksumAt, &checksum, sizeof checksum);
  return out;
}

Model load_model_file_binary(std::string_view bytes, const std::string& file) {
  if (!is_binary_model_file(bytes))
    refuse_model_file(file,
                      "not a precon binary model file (its first bytes are not "
                      "the format's)");
  if (bytes.size() < kBinaryModelHeader)
    refuse_model_file(file,
                      "the binary model file ends within its header: it was cut "
                      "short; save it again with 'precon learn'");
  const auto version = header_field<std::uint32_t>(bytes, kBinaryModelMagic.size());
  if (version == 0 || version > kBinaryModelToldObjectsVersion)
    refuse_model_file(file, "binary model format version " + std::to_string(version) +
                                " is newer than this precon reads (" +
                                std::to_string(kBinaryModelToldObjectsVersion) +
                                "); upgrade precon");
  if (header_field<std::uint32_t>(bytes, 12) != kByteOrderMark)
    refuse_model_file(file,
                      "the binary model file was written on a machine of another "
                      "byte order; save it as JSON there (precon learn -o m.json)");
  const auto size = header_field<std::uint64_t>(bytes, kPayloadSizeAt);
  std::string_view payload = bytes.substr(kBinaryModelHeader);
  if (size != payload.size())
    refuse_model_file(
        file, "the binary model file has " + std::to_string(payload.size()) +
                  " bytes after its header, and its header says " + std::to_string(size) +
                  ": it was cut short or added to; save it again with "
                  "'precon learn'");
  if (xxh64(payload) != header_field<std::uint64_t>(bytes, kChecksumAt))
    refuse_model_file(file,
                      "model file checksum does not match its content: the file "
                      "was modified or corrupted; relearn it with 'precon learn'");
  try {
    return model_file_read_payload(payload, file, version >= kBinaryModelVersion,
                                   version >= kBinaryModelToldObjectsVersion);
  } catch (const InputError& e) {
    // Only a file written so on purpose gets here: its checksum matched.
    refuse_model_file(file, "binary model file is inconsistent (" + reason_of(e) +
                                "); relearn it with 'precon learn'");
  }
}

}  // namespace precon::detail
