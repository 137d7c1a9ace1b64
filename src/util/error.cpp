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
    : InputError(before + field.name + after, std::move(where), field.name, before.size(),
                 field.name.size()) {}

InputError::InputError(std::string message, Location where, std::string field,
                       std::size_t at, std::size_t size)
    : Error(std::move(message), std::move(where)),
      field_(std::move(field)),
      field_at_(at),
      field_size_(size) {}

InputError InputError::respelled(std::string_view spelling) const {
  if (field_.empty()) return *this;
  std::string text = message();
  text.replace(field_at_, field_size_, spelling);
  return InputError(std::move(text), where(), field_, field_at_, spelling.size());
}

SystemError::SystemError(std::string path, const std::string& doing, int error_number)
    : Error(doing + ": " + std::strerror(error_number), Location{std::move(path), 0, 0}),
      code_(error_number, std::system_category()) {}

SystemError::SystemError(std::string path, std::string message, std::error_code code)
    : Error(std::move(message), Location{std::move(path), 0, 0}), code_(code) {}

InternalError::InternalError(std::string message)
    : Error("internal error: " + std::move(message), Location{}) {}

}  // namespace precon
