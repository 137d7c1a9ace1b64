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

std::string csv_header(const LogColumns& columns) {
  std::string out = "case:concept:name,concept:name,";
  if (columns.behavior) out += std::string(kBehaviorKey) + ",";
  if (columns.actor) out += "org:resource,";
  out += "amount";
  if (columns.exact_amount) out += std::string(",") + kExactAmountKey;
  if (columns.arguments) out += std::string(",") + kArgumentsKey;
  if (columns.state) out += std::string(",") + kStateKey;
  for (const std::string& name : columns.argument_columns) out += "," + name;
  return out + "\n";
}

std::string csv_row(const LogEvent& e, const LogColumns& columns) {
  std::string out = "," + csv_field(e.activity) + ",";
  if (columns.behavior) out += e.behavior + ",";
  if (!e.actor.empty()) out += e.actor + ",";
  const bool exact = e.amount.is_decimal();
  out += exact ? e.amount.to_string() : float_text(e.amount);
  if (columns.exact_amount) out += exact ? std::string(",") : "," + e.amount.to_string();
  if (columns.arguments) out += "," + csv_field(e.arguments);
  if (columns.state) out += "," + csv_field(e.state);
  for (const std::string& name : columns.argument_columns) {
    out += ",";
    for (const Argument& a : e.argument_values)
      if (a.name == name) out += csv_field(argument_attribute_text(a));
  }
  return out + "\n";
}

std::string csv_log(const std::vector<LogTrace>& traces, const LogColumns& columns) {
  std::string out = csv_header(columns);
  for (std::size_t t = 0; t < traces.size(); ++t) {
    std::string case_id = std::to_string(t + 1);
    for (const LogEvent& e : traces[t]) out += case_id + csv_row(e, columns);
  }
  return out;
}

}  // namespace precon::detail
