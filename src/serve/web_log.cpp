// The session log of `precon web` (docs/protocol.md, "The session log"):
// append-only JSON lines, each flushed to the disk before the reply, so a
// crash of the browser or the server loses nothing that was recorded.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include "precon/util/error.hpp"
#include "serve/web_internal.hpp"
#include "util/files.hpp"

namespace precon::detail {
namespace {

using nlohmann::json;

// Where the complete lines of the file end: after its last newline.
off_t complete_length(int fd, const std::string& path) {
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw SystemError(path, "cannot read", errno);
  off_t end = info.st_size;
  char c = 0;
  while (end > 0) {
    ssize_t got = ::pread(fd, &c, 1, end - 1);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw SystemError(path, "cannot read", errno);
    }
    if (got == 0 || c == '\n') break;
    --end;
  }
  return end;
}

[[noreturn]] void bad_entry(const std::string& path, int line, const std::string& what) {
  throw InputError("not a session log entry: " + what +
                       " (expected {\"session\": \"s1\", \"op\": \"record\", "
                       "\"request\": {...}})",
                   Location{path, line, 1});
}

}  // namespace

SessionLog::SessionLog(const std::string& path) : path_(path) {
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw SystemError(path, "cannot open for appending", errno);
  FileDescriptor owner(fd);  // closed on the error paths
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw SystemError(path, "cannot read", errno);
  if (!S_ISREG(info.st_mode))
    throw InputError(path + ": a session log must be a regular file");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int error = errno;
    if (error == EWOULDBLOCK) {
      throw SystemError(path, "another precon web is appending to this log",
                        std::error_code(error, std::generic_category()));
    }
    throw SystemError(path, "cannot lock", error);
  }
  // A line the server was writing when it stopped would join the next one.
  off_t complete = complete_length(fd, path);
  if (complete != info.st_size && ::ftruncate(fd, complete) != 0)
    throw SystemError(path, "cannot cut off its incomplete last line", errno);
  // The duplicate shares the lock, which lasts while it is open.
  fd_ = ::dup(fd);
  if (fd_ < 0) throw SystemError(path, "cannot open for appending", errno);
}

SessionLog::~SessionLog() {
  if (fd_ >= 0) ::close(fd_);
}

void SessionLog::append(const std::string& session, const std::string& op,
                        const json& request) {
  json entry = {{"session", session}, {"op", op}, {"request", request}};
  std::string line = entry.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  std::lock_guard lock(mutex_);
  if (int error = write_all(fd_, line); error != 0)
    throw SystemError(path_, "cannot write", error);
  if (::fdatasync(fd_) != 0) throw SystemError(path_, "cannot flush to disk", errno);
}

std::vector<LogEntry> read_session_log(const std::string& path) {
  std::vector<LogEntry> entries;
  if (::access(path.c_str(), F_OK) != 0 && errno == ENOENT) return entries;
  std::string text = read_file(path);
  std::size_t begin = 0;
  int line = 0;
  while (begin < text.size()) {
    ++line;
    std::size_t end = text.find('\n', begin);
    // The server stopped while writing the last line: it was never replied.
    if (end == std::string::npos) break;
    std::string_view body(text.data() + begin, end - begin);
    begin = end + 1;
    if (body.empty()) continue;
    json entry;
    try {
      entry = json::parse(body);
    } catch (const json::exception&) {
      bad_entry(path, line, "not JSON");
    }
    if (!entry.is_object()) bad_entry(path, line, "not an object");
    auto session = entry.find("session");
    auto op = entry.find("op");
    auto request = entry.find("request");
    if (session == entry.end() || !session->is_string())
      bad_entry(path, line, "no \"session\" string");
    if (op == entry.end() || !op->is_string()) bad_entry(path, line, "no \"op\" string");
    if (request == entry.end() || !request->is_object())
      bad_entry(path, line, "no \"request\" object");
    entries.push_back(
        LogEntry{session->get<std::string>(), op->get<std::string>(), *request, line});
  }
  return entries;
}

}  // namespace precon::detail
