#include "precon/task/csv_log.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "csv_scanner.hpp"
#include "log_builder.hpp"
#include "precon/util/error.hpp"
#include "precon/util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

using detail::CsvScanner;
using detail::Field;
using detail::Instant;

// What a column is read for.
enum class Role : std::uint8_t { ignored, case_id, activity, timestamp, amount, actor };
constexpr std::size_t kRoles = 6;

struct Row {
  std::uint32_t case_index;
  std::uint32_t step;  // a distinct (activity, amount) of the file: a RawStep
  Instant time;
};

// A distinct step of the file, made a symbol once the rows are sorted: the
// catalogue then lists behaviors in the order the sorted rows first use
// them, so unsorted rows give the model sorted rows give.
struct RawStep {
  std::uint32_t activity;  // into the activity names
  Amount amount;
  Location where;  // its first row
};

struct RawStepKey {
  std::uint32_t activity;
  std::int64_t num;
  std::int64_t den;
  friend bool operator==(const RawStepKey&, const RawStepKey&) = default;
};
struct RawStepHash {
  std::size_t operator()(const RawStepKey& k) const noexcept {
    std::uint64_t h = k.activity;
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.num);
    h = h * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(k.den);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

bool all_digits(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(),
                                      [](char c) { return c >= '0' && c <= '9'; });
}

// Case IDs in order: made of digits by their number, digits first, the
// rest byte by byte (ties, "01" and "1", by bytes).
bool case_before(std::string_view a, std::string_view b) {
  bool da = all_digits(a);
  bool db = all_digits(b);
  if (da != db) return da;
  if (da) {
    std::string_view na = a.substr(std::min(a.find_first_not_of('0'), a.size()));
    std::string_view nb = b.substr(std::min(b.find_first_not_of('0'), b.size()));
    if (na.size() != nb.size()) return na.size() < nb.size();
    if (na != nb) return na < nb;
  }
  return a < b;
}

struct Columns {
  std::vector<Role> roles;  // by column
  std::size_t count = 0;
};

Columns read_header(CsvScanner& scanner, const LogReadOptions& options,
                    const std::string& file) {
  struct Wanted {
    Role role;
    const std::string* name;
    const char* flag;
  };
  const std::vector<Wanted> wanted = {
      {Role::case_id, &options.case_column, "--case"},
      {Role::activity, &options.activity_column, "--activity"},
      {Role::timestamp, &options.timestamp_column, "--timestamp"},
      {Role::amount, &options.amount_column, "--amount"},
      {Role::actor, &options.actor_column, "--actor"},
  };
  Columns columns;
  std::vector<std::string> names;
  std::string scratch;
  Field field;
  if (scanner.at_end())
    throw InputError("empty CSV file: expected a header line naming the columns",
                     Location{file, 1, 1});
  bool last = false;
  while (!last) {
    last = scanner.next(field, scratch);
    names.emplace_back(field.text);
  }
  columns.count = names.size();
  columns.roles.assign(names.size(), Role::ignored);
  for (const auto& w : wanted) {
    if (w.name->empty()) continue;
    auto it = std::find(names.begin(), names.end(), *w.name);
    bool optional =
        w.role == Role::timestamp && *w.name == LogReadOptions{}.timestamp_column;
    if (it == names.end()) {
      if (optional) continue;  // no timestamp column: the rows' order
      std::vector<std::string> shown;
      for (const auto& n : names) shown.push_back("'" + printable(n) + "'");
      throw InputError("no column '" + printable(*w.name) + "' in the header (it has " +
                           join(shown, ", ") + "): name the column with " + w.flag,
                       Location{file, 1, 1});
    }
    columns.roles[static_cast<std::size_t>(it - names.begin())] = w.role;
  }
  return columns;
}

}  // namespace

LoggedTask parse_csv_log(std::string_view text, const std::string& file,
                         const LogReadOptions& options) {
  std::size_t lines = detail::check_text(text, file);
  text = detail::without_bom(text);
  CsvScanner scanner(text, file);
  Columns columns = read_header(scanner, options, file);
  bool has_time = std::find(columns.roles.begin(), columns.roles.end(),
                            Role::timestamp) != columns.roles.end();

  LoggedTask out;
  out.header.source = file;
  detail::LogBuilder builder(out);
  detail::StepTextTable case_table;
  detail::StepTextTable activity_table;  // activity text -> its step of amount 1
  std::vector<std::string> activities;
  std::vector<RawStep> steps;
  std::unordered_map<RawStepKey, std::uint32_t, RawStepHash> step_ids;
  std::vector<std::string> case_ids;
  std::vector<int> case_lines;
  std::vector<Row> rows;
  rows.reserve(lines);

  std::array<std::string, kRoles> scratch;
  std::string ignored_scratch;
  std::array<Field, kRoles> fields;
  Field field;
  while (!scanner.at_end()) {
    if (scanner.skip_blank_line()) continue;  // a blank line is no row
    int line = scanner.line();
    std::size_t column = 0;
    bool last = false;
    while (!last) {
      Role role = column < columns.count ? columns.roles[column] : Role::ignored;
      auto r = static_cast<std::size_t>(role);
      last = scanner.next(role == Role::ignored ? field : fields[r],
                          role == Role::ignored ? ignored_scratch : scratch[r]);
      ++column;
    }
    if (column != columns.count) {
      throw InputError("this row has " + std::to_string(column) + " fields, the header " +
                           std::to_string(columns.count),
                       Location{file, line, 1});
    }
    auto get = [&](Role role) -> const Field& {
      return fields[static_cast<std::size_t>(role)];
    };
    const Field& case_field = get(Role::case_id);
    if (case_field.text.empty()) {
      throw InputError("empty case ID: expected the demonstration this event is in",
                       Location{file, case_field.line, case_field.column});
    }
    std::uint32_t case_index = 0;
    if (const std::uint32_t* known = case_table.find(case_field.text)) {
      case_index = *known;
    } else {
      case_index = static_cast<std::uint32_t>(case_ids.size());
      case_ids.emplace_back(case_field.text);
      case_lines.push_back(line);
      case_table.insert(case_field.text, case_index);
    }
    const Field& activity = get(Role::activity);
    // The step of amount 1 of each activity is found by its text alone.
    const std::uint32_t* unit_step = activity_table.find(activity.text);
    std::uint32_t step = 0;
    if (unit_step == nullptr) {
      Location at{file, activity.line, activity.column};
      if (activity.text.empty())
        throw InputError("empty activity name: expected a name for each event", at);
      auto a = static_cast<std::uint32_t>(activities.size());
      activities.emplace_back(activity.text);
      step = static_cast<std::uint32_t>(steps.size());
      steps.push_back(RawStep{a, Amount(1), at});
      step_ids.emplace(RawStepKey{a, 1, 1}, step);
      activity_table.insert(activity.text, step);
      unit_step = &step;
    }
    step = *unit_step;
    if (!options.amount_column.empty()) {
      const Field& amount_field = get(Role::amount);
      auto amount = Amount::parse(amount_field.text);
      if (!amount) {
        throw InputError("expected an amount (2, 0.5 or 1/4), got '" +
                             printable(amount_field.text) + "'",
                         Location{file, amount_field.line, amount_field.column});
      }
      if (*amount != Amount(1)) {
        std::uint32_t a = steps[step].activity;
        auto [it, added] =
            step_ids.try_emplace(RawStepKey{a, amount->num(), amount->den()},
                                 static_cast<std::uint32_t>(steps.size()));
        if (added) {
          steps.push_back(RawStep{
              a, *amount, Location{file, amount_field.line, amount_field.column}});
        }
        step = it->second;
      }
    }
    Instant time;
    if (has_time) {
      const Field& t = get(Role::timestamp);
      auto parsed = detail::parse_iso8601(t.text);
      if (!parsed) {
        throw InputError(
            "expected an ISO 8601 timestamp (2024-03-01T10:15:30Z, "
            "2024-03-01 10:15:30+01:00), got '" +
                printable(t.text) + "'",
            Location{file, t.line, t.column});
      }
      time = *parsed;
    }
    rows.push_back(Row{case_index, step, time});
  }
  if (rows.empty()) {
    throw InputError("no events: expected rows after the header line",
                     Location{file, 2, 1});
  }

  // Cases in their order, then each case's rows, stably (a counting sort:
  // the rows of a case keep the file's order).
  std::vector<std::uint32_t> order(case_ids.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return case_before(case_ids[a], case_ids[b]);
  });
  std::vector<std::size_t> start(case_ids.size() + 1, 0);
  for (const Row& row : rows) ++start[row.case_index + 1];
  for (std::size_t c = 0; c < case_ids.size(); ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> by_case(rows.size());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < rows.size(); ++i)
      by_case[next[rows[i].case_index]++] = static_cast<std::uint32_t>(i);
  }
  out.log.reserve_steps(rows.size(), case_ids.size());
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::vector<std::uint32_t> symbols(steps.size(), kNone);
  auto symbol_of = [&](std::uint32_t step) {
    std::uint32_t& symbol = symbols[step];
    if (symbol == kNone) {
      const RawStep& raw = steps[step];
      symbol = builder.symbol(activities[raw.activity], raw.amount, raw.where);
    }
    return symbol;
  };
  for (std::uint32_t c : order) {
    auto first = by_case.begin() + static_cast<std::ptrdiff_t>(start[c]);
    auto last = by_case.begin() + static_cast<std::ptrdiff_t>(start[c + 1]);
    auto earlier = [&](std::uint32_t a, std::uint32_t b) {
      return rows[a].time < rows[b].time;
    };
    if (has_time && !std::is_sorted(first, last, earlier))
      std::stable_sort(first, last, earlier);
    for (auto it = first; it != last; ++it) out.log.push(symbol_of(rows[*it].step));
    out.log.end_demonstration(case_lines[c]);
  }
  return out;
}

}  // namespace precon
