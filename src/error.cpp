#include "precon/error.hpp"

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

}  // namespace precon
