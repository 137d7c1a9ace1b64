#include "formats/csv/csv_writer.hpp"

namespace precon::detail {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

std::string csv_header(bool with_actor, bool with_behavior) {
  std::string out = "case:concept:name,concept:name,";
  if (with_behavior) out += std::string(kBehaviorKey) + ",";
  if (with_actor) out += "org:resource,";
  return out + "amount\n";
}

std::string csv_row(const LogEvent& e, bool with_behavior) {
  std::string out = "," + csv_field(e.activity) + ",";
  if (with_behavior) out += e.behavior + ",";
  if (!e.actor.empty()) out += e.actor + ",";
  return out + e.amount.to_string() + "\n";
}

std::string csv_log(const std::vector<LogTrace>& traces, bool with_actor,
                    bool with_behavior) {
  std::string out = csv_header(with_actor, with_behavior);
  for (std::size_t t = 0; t < traces.size(); ++t) {
    std::string case_id = std::to_string(t + 1);
    for (const LogEvent& e : traces[t]) out += case_id + csv_row(e, with_behavior);
  }
  return out;
}

}  // namespace precon::detail
