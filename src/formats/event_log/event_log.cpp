#include "precon/formats/event_log.hpp"

#include <array>

#include "formats/csv/csv_log.hpp"
#include "formats/event_log/iso8601.hpp"
#include "formats/intervals/intervals.hpp"
#include "formats/xes/xes_reader.hpp"
#include "precon/formats/task_file.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

constexpr std::array<std::string_view, 6> kFormatNames = {
    "automatic", "text", "yaml", "xes", "csv", "intervals"};
constexpr std::array<std::string_view, 3> kLifecycleNames = {"start", "complete", "all"};

bool ends_with_ignoring_case(std::string_view text, std::string_view suffix) {
  if (text.size() < suffix.size()) return false;
  std::string_view tail = text.substr(text.size() - suffix.size());
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    char c = tail[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != suffix[i]) return false;
  }
  return true;
}

}  // namespace

std::string_view input_format_name(InputFormat format) {
  return kFormatNames[static_cast<std::size_t>(format)];
}

std::optional<InputFormat> parse_input_format(std::string_view name) {
  for (std::size_t i = 0; i < kFormatNames.size(); ++i)
    if (kFormatNames[i] == name) return static_cast<InputFormat>(i);
  return std::nullopt;
}

const std::vector<std::string>& input_format_names() {
  static const std::vector<std::string> names(kFormatNames.begin(), kFormatNames.end());
  return names;
}

std::string_view lifecycle_name(Lifecycle lifecycle) {
  return kLifecycleNames[static_cast<std::size_t>(lifecycle)];
}

std::optional<Lifecycle> parse_lifecycle(std::string_view name) {
  for (std::size_t i = 0; i < kLifecycleNames.size(); ++i)
    if (kLifecycleNames[i] == name) return static_cast<Lifecycle>(i);
  return std::nullopt;
}

namespace {
constexpr std::array<const char*, 9> kLogOptionNames = {
    "input format",    "amount key",       "sort by time",  "lifecycle",   "case column",
    "activity column", "timestamp column", "amount column", "actor column"};
}  // namespace

const char* log_option_name(LogOption option) {
  return kLogOptionNames[static_cast<std::size_t>(option)];
}

std::optional<LogOption> parse_log_option(std::string_view name) {
  for (std::size_t i = 0; i < kLogOptionNames.size(); ++i)
    if (kLogOptionNames[i] == name) return static_cast<LogOption>(i);
  return std::nullopt;
}

FieldName field_of(LogOption option) { return FieldName{log_option_name(option)}; }

InputFormat resolve_input_format(const std::string& path, const LogReadOptions& options) {
  if (options.format != InputFormat::automatic) return options.format;
  if (ends_with_ignoring_case(path, ".xes") || ends_with_ignoring_case(path, ".xes.gz"))
    return InputFormat::xes;
  if (ends_with_ignoring_case(path, ".csv")) return InputFormat::csv;
  if (has_yaml_extension(path)) return InputFormat::yaml;
  return InputFormat::text;
}

bool is_event_log_format(InputFormat format) {
  return format == InputFormat::xes || format == InputFormat::csv ||
         format == InputFormat::intervals;
}

LoggedTask parse_event_log(std::string_view text, const std::string& file,
                           InputFormat format, const LogReadOptions& options,
                           std::vector<LogWarning>* warnings) {
  switch (format) {
    case InputFormat::xes:
      return parse_xes(text, file, options);
    case InputFormat::csv:
      return parse_csv_log(text, file, options);
    case InputFormat::intervals:
      return parse_intervals(text, file, options, warnings);
    default:
      throw InputError("", field_of(LogOption::input_format),
                       " " + std::string(input_format_name(format)) +
                           " is not an event log format (xes, csv, intervals)");
  }
}

LoggedTask read_event_log(const std::string& path, const LogReadOptions& options,
                          std::vector<LogWarning>* warnings) {
  InputFormat format = resolve_input_format(path, options);
  std::string name = path == "-" ? "<stdin>" : path;
  // XES and CSV are read in chunks (a log may be larger than memory); the
  // interval annotations are grouped whole.
  if (format == InputFormat::xes) return read_xes_file(path, options);
  if (format == InputFormat::csv) return read_csv_log_file(path, options);
  if (!is_event_log_format(format)) return parse_event_log({}, name, format, options);
  return parse_event_log(read_file(path), name, format, options, warnings);
}

namespace detail {
namespace {

// Reads exactly `n` digits at `pos`.
bool digits(std::string_view text, std::size_t& pos, std::size_t n, int& value) {
  if (pos + n > text.size()) return false;
  value = 0;
  for (std::size_t i = 0; i < n; ++i) {
    char c = text[pos + i];
    if (c < '0' || c > '9') return false;
    value = value * 10 + (c - '0');
  }
  pos += n;
  return true;
}

bool is_leap(int year) { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int days_in_month(int year, int month) {
  static constexpr std::array<int, 12> kDays = {31, 28, 31, 30, 31, 30,
                                                31, 31, 30, 31, 30, 31};
  return month == 2 && is_leap(year) ? 29 : kDays[static_cast<std::size_t>(month - 1)];
}

// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's
// days_from_civil): exact integer arithmetic.
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

}  // namespace

std::optional<Instant> parse_iso8601(std::string_view text) {
  std::size_t pos = 0;
  int year = 0, month = 0, day = 0;
  if (!digits(text, pos, 4, year) || pos >= text.size() || text[pos++] != '-' ||
      !digits(text, pos, 2, month) || pos >= text.size() || text[pos++] != '-' ||
      !digits(text, pos, 2, day)) {
    return std::nullopt;
  }
  if (month < 1 || month > 12 || day < 1 || day > days_in_month(year, month))
    return std::nullopt;
  int hour = 0, minute = 0, second = 0;
  std::int32_t nanos = 0;
  std::int64_t offset = 0;  // seconds east of UTC
  if (pos < text.size() && (text[pos] == 'T' || text[pos] == 't' || text[pos] == ' ')) {
    ++pos;
    if (!digits(text, pos, 2, hour) || pos >= text.size() || text[pos++] != ':' ||
        !digits(text, pos, 2, minute)) {
      return std::nullopt;
    }
    if (pos < text.size() && text[pos] == ':') {
      ++pos;
      if (!digits(text, pos, 2, second)) return std::nullopt;
      if (pos < text.size() && (text[pos] == '.' || text[pos] == ',')) {
        ++pos;
        std::size_t first = pos;
        while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
          if (pos - first == 9) return std::nullopt;  // finer than a nanosecond
          nanos = nanos * 10 + (text[pos] - '0');
          ++pos;
        }
        if (pos == first) return std::nullopt;
        for (std::size_t n = pos - first; n < 9; ++n) nanos *= 10;
      }
    }
    if (hour > 24 || minute > 59 || second > 60) return std::nullopt;
    if (hour == 24 && (minute != 0 || second != 0 || nanos != 0)) return std::nullopt;
    if (pos < text.size()) {
      char sign = text[pos++];
      if (sign == 'Z' || sign == 'z') {
        // UTC
      } else if (sign == '+' || sign == '-') {
        int zone_hours = 0, zone_minutes = 0;
        if (!digits(text, pos, 2, zone_hours)) return std::nullopt;
        if (pos < text.size() && text[pos] == ':') ++pos;
        if (pos < text.size() && !digits(text, pos, 2, zone_minutes)) return std::nullopt;
        if (zone_hours > 23 || zone_minutes > 59) return std::nullopt;
        offset = (zone_hours * 3600 + zone_minutes * 60) * (sign == '-' ? -1 : 1);
      } else {
        return std::nullopt;
      }
    }
  }
  if (pos != text.size()) return std::nullopt;
  std::int64_t seconds = days_from_civil(year, month, day) * 86400 + hour * 3600 +
                         minute * 60 + second - offset;
  return Instant{seconds, nanos};
}

}  // namespace detail

}  // namespace precon
