#include "formats/intervals/intervals.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <optional>

#include "formats/csv/csv_scanner.hpp"
#include "formats/event_log/log_builder.hpp"
#include "formats/task_file/yaml_checks.hpp"
#include "formats/task_file/yaml_support.hpp"
#include "util/strings.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

struct Interval {
  std::uint32_t recording;
  std::string step;
  Amount start;
  Amount end;
  Location where;
};

struct Recordings {
  std::vector<std::string> names;
  std::vector<std::vector<Interval>> segments;
  detail::StepTextTable index;

  std::uint32_t of(std::string_view name) {
    if (const std::uint32_t* known = index.find(name)) return *known;
    auto r = static_cast<std::uint32_t>(names.size());
    names.emplace_back(name);
    segments.emplace_back();
    index.insert(name, r);
    return r;
  }
};

// A time in seconds ("12", "12.25"); nullopt when empty (a skipped step).
std::optional<Amount> time_of(std::string_view text, const std::string& what,
                              const Location& where) {
  if (text.empty()) return std::nullopt;
  auto amount = Amount::parse(text);
  if (!amount) {
    throw InputError(
        what + ": expected a time in seconds (12 or 12.5), got '" + printable(text) + "'",
        where);
  }
  return amount;
}

// Adds a segment unless it was skipped (no start or no end).
void add_segment(Recordings& recordings, std::string_view recording,
                 std::string_view step, const std::optional<Amount>& start,
                 const std::optional<Amount>& end, const Location& where) {
  if (recording.empty()) throw InputError("empty recording: expected its name", where);
  if (step.empty()) throw InputError("empty step: expected the step's name", where);
  std::uint32_t r = recordings.of(recording);
  if (!start || !end) return;
  if (*end < *start) {
    throw InputError("the segment ends (" + end->to_string() + ") before it starts (" +
                         start->to_string() + ")",
                     where);
  }
  recordings.segments[r].push_back(Interval{r, std::string(step), *start, *end, where});
}

void read_csv(std::string_view text, const std::string& file, Recordings& recordings) {
  detail::check_text(text, file);
  text = detail::without_bom(text);
  detail::CsvScanner scanner(text, file);
  constexpr std::array<std::string_view, 4> kColumns = {"recording", "step", "start",
                                                        "end"};
  std::array<std::size_t, 4> index{};
  std::vector<std::string> names;
  std::string scratch;
  detail::Field field;
  if (scanner.at_end())
    throw InputError("empty file: expected the header recording,step,start,end",
                     Location{file, 1, 1});
  for (bool last = false; !last;) {
    last = scanner.next(field, scratch);
    names.emplace_back(field.text);
  }
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    auto it = std::find(names.begin(), names.end(), kColumns[c]);
    if (it == names.end()) {
      throw InputError("no column '" + std::string(kColumns[c]) +
                           "' in the header: expected recording,step,start,end",
                       Location{file, 1, 1});
    }
    index[c] = static_cast<std::size_t>(it - names.begin());
  }
  std::vector<std::string> values(names.size());
  std::vector<detail::Field> fields(names.size());
  while (!scanner.at_end()) {
    if (scanner.skip_blank_line()) continue;
    int line = scanner.line();
    std::size_t column = 0;
    for (bool last = false; !last; ++column) {
      std::size_t c = std::min(column, names.size() - 1);
      last = scanner.next(fields[c], values[c]);
      if (column >= names.size()) continue;
      // The scratch may be reused: keep the text.
      values[c].assign(fields[c].text);
    }
    if (column != names.size()) {
      throw InputError("this row has " + std::to_string(column) + " fields, the header " +
                           std::to_string(names.size()),
                       Location{file, line, 1});
    }
    auto at = [&](std::size_t c) {
      const detail::Field& f = fields[index[c]];
      return Location{file, f.line, f.column};
    };
    add_segment(recordings, values[index[0]], values[index[1]],
                time_of(values[index[2]], "start", at(2)),
                time_of(values[index[3]], "end", at(3)), Location{file, line, 1});
  }
}

// A JSON (or YAML) value's text: null or missing is empty.
std::string json_text(const YAML::Node& segment, const char* key,
                      const std::string& file) {
  YAML::Node value = segment[key];
  if (!value || value.IsNull()) return {};
  return detail::scalar_of(value, file, std::string("'") + key + "'");
}

void read_json(std::string_view text, const std::string& file, Recordings& recordings) {
  detail::check_text(text, file, detail::kUnlimitedLine);
  detail::check_nesting(text, file);
  // Read by the YAML parser (JSON is YAML): its aliases stay within a budget.
  detail::check_yaml_structure(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(detail::without_bom(text)));
  } catch (const YAML::Exception& e) {
    throw InputError("malformed JSON: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
  if (!root.IsSequence()) {
    detail::fail_at(root, file,
                    "expected a JSON array of segments {\"recording\", \"step\", "
                    "\"start\", \"end\"}");
  }
  for (const auto& segment : root) {
    if (!segment.IsMap())
      detail::fail_at(segment, file,
                      "expected a segment {\"recording\", \"step\", \"start\", \"end\"}");
    Location where = detail::location_of(segment, file);
    std::string recording = json_text(segment, "recording", file);
    std::string step = json_text(segment, "step", file);
    add_segment(recordings, recording, step,
                time_of(json_text(segment, "start", file), "start", where),
                time_of(json_text(segment, "end", file), "end", where), where);
  }
}

}  // namespace

LoggedTask parse_intervals(std::string_view text, const std::string& file,
                           const LogReadOptions& /*options*/,
                           std::vector<LogWarning>* warnings) {
  Recordings recordings;
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && (text[first] == '[' || text[first] == '{'))
    read_json(text, file, recordings);
  else
    read_csv(text, file, recordings);

  LoggedTask out;
  out.header.source = file;
  detail::LogBuilder builder(out);
  for (std::size_t r = 0; r < recordings.names.size(); ++r) {
    auto& segments = recordings.segments[r];
    std::stable_sort(
        segments.begin(), segments.end(),
        [](const Interval& a, const Interval& b) { return a.start < b.start; });
    const Interval* latest = nullptr;  // the segment that ends last so far
    for (const Interval& s : segments) {
      if (latest != nullptr && s.start < latest->end && warnings != nullptr) {
        warnings->push_back(LogWarning{
            s.where, "recording '" + printable(recordings.names[r]) + "': step '" +
                         printable(s.step) + "' (" + s.start.to_string() + "-" +
                         s.end.to_string() + ") overlaps step '" +
                         printable(latest->step) + "' (" + latest->start.to_string() +
                         "-" + latest->end.to_string() + ", line " +
                         std::to_string(latest->where.line) + ")"});
      }
      if (latest == nullptr || latest->end < s.end) latest = &s;
      out.log.push(builder.symbol(s.step, s.where));
    }
    if (!segments.empty()) out.log.end_demonstration(segments.front().where.line);
  }
  if (out.log.demonstration_count() == 0) {
    throw InputError("no demonstrations: expected segments with a start and an end",
                     Location{file, 0, 0});
  }
  return out;
}

}  // namespace precon
