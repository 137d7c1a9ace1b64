#include "precon/util/error.hpp"

#include <cstring>

namespace precon {

std::string Location::to_string() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  return out;
}

namespace {
std::string compose(const std::string& message, const Location& where) {
  if (where.file.empty() && where.line == 0) return message;
  return where.to_string() + ": " + message;
}
}  // namespace

Error::Error(std::string message, Location where)
    : std::runtime_error(compose(message, where)),
      where_(std::move(where)),
      message_(std::move(message)) {}

InputError::InputError(std::string message, Location where)
    : Error(std::move(message), std::move(where)) {}

InputError::InputError(const std::string& before, FieldName field,
                       const std::string& after, Location where)
    : InputError(std::vector<MessagePart>{before, std::move(field), after},
                 std::move(where)) {}

namespace {

std::string text_of(const std::vector<MessagePart>& parts) {
  std::string text;
  for (const MessagePart& part : parts) {
    const auto* field = std::get_if<FieldName>(&part);
    text += field ? field->name : std::get<std::string>(part);
  }
  return text;
}

// Where text_of(parts) writes each field (Span: InputError's private FieldSpan).
template <typename Span>
std::vector<Span> spans_of(const std::vector<MessagePart>& parts) {
  std::vector<Span> spans;
  std::size_t at = 0;
  for (const MessagePart& part : parts) {
    if (const auto* field = std::get_if<FieldName>(&part)) {
      spans.push_back(Span{field->name, at, field->name.size()});
      at += field->name.size();
    } else {
      at += std::get<std::string>(part).size();
    }
  }
  return spans;
}

}  // namespace

InputError::InputError(const std::vector<MessagePart>& parts, Location where)
    : InputError(text_of(parts), std::move(where), spans_of<FieldSpan>(parts)) {}

InputError::InputError(std::string message, Location where, std::vector<FieldSpan> fields)
    : Error(std::move(message), std::move(where)), fields_(std::move(fields)) {}

const std::string& InputError::field() const noexcept {
  static const std::string none;
  return fields_.empty() ? none : fields_.front().name;
}

std::vector<std::string> InputError::fields() const {
  std::vector<std::string> names;
  for (const FieldSpan& f : fields_) names.push_back(f.name);
  return names;
}

InputError InputError::respelled(std::string_view spelling) const {
  return respelled_by([spelling](std::string_view) { return std::string(spelling); });
}

InputError InputError::respelled_by(
    const std::function<std::string(std::string_view name)>& spelling) const {
  const std::string& old = message();
  std::string text;
  std::vector<FieldSpan> fields;
  std::size_t done = 0;
  for (const FieldSpan& f : fields_) {
    std::string spelled = spelling(f.name);
    if (spelled.empty()) spelled = old.substr(f.at, f.size);
    text.append(old, done, f.at - done);
    fields.push_back(FieldSpan{f.name, text.size(), spelled.size()});
    text += spelled;
    done = f.at + f.size;
  }
  text.append(old, done);
  return InputError(std::move(text), where(), std::move(fields));
}

SystemError::SystemError(std::string path, const std::string& doing, int error_number)
    : Error(doing + ": " + std::strerror(error_number), Location{std::move(path), 0, 0}),
      code_(error_number, std::system_category()) {}

SystemError::SystemError(std::string path, std::string message, std::error_code code)
    : Error(std::move(message), Location{std::move(path), 0, 0}), code_(code) {}

InternalError::InternalError(std::string message)
    : Error("internal error: " + std::move(message), Location{}) {}

}  // namespace precon
