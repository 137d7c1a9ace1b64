// The session log of `precon web` (docs/protocol.md, "The session log"):
// append-only JSON lines, each flushed to the disk before the reply, so a
// crash of the browser or the server loses nothing that was recorded, and a
// write that fails (a full disk) is taken back, so the log always reads back.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>

#include "precon/util/error.hpp"
#include "serve/web.hpp"
#include "serve/web_internal.hpp"
#include "util/files.hpp"

namespace precon::detail {
namespace {

using nlohmann::json;

// How every entry's line starts: the writer's keys come sorted ("op",
// "request", "session").
constexpr std::string_view kEntryStart = R"({"op":")";

// A torn entry is the start of a JSON object, as far as its write got; a
// line of anything else (a file of notes) is not an entry of a log.
bool starts_like_an_entry(std::string_view text) {
  return std::string_view(R"({")").starts_with(text.substr(0, 2));
}

[[noreturn]] void bad_entry(const std::string& path, int line, const std::string& what) {
  throw InputError("not a session log entry: " + what +
                       " (expected {\"session\": \"s1\", \"op\": \"record\", "
                       "\"request\": {...}})",
                   Location{path, line, 1});
}

// The entry of one line; nullopt when it is not JSON at all.
std::optional<LogEntry> entry_of(std::string_view body, const std::string& path,
                                 int line) {
  json entry = json::parse(body, nullptr, false);
  if (entry.is_discarded()) return std::nullopt;
  if (!entry.is_object()) bad_entry(path, line, "not an object");
  auto session = entry.find("session");
  auto op = entry.find("op");
  auto request = entry.find("request");
  if (session == entry.end() || !session->is_string())
    bad_entry(path, line, "no \"session\" string");
  if (op == entry.end() || !op->is_string()) bad_entry(path, line, "no \"op\" string");
  if (request == entry.end() || !request->is_object())
    bad_entry(path, line, "no \"request\" object");
  return LogEntry{session->get<std::string>(), op->get<std::string>(), *request, line};
}

// A new log's first entry is durable only once the folder holding its name
// is on the disk too.
void sync_folder_of(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  int fd =
      ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw SystemError(path, "cannot flush its folder to disk", errno);
  // EINVAL: a file system that cannot sync folders (it has nothing to do).
  int error = ::fsync(fd) != 0 && errno != EINVAL ? errno : 0;
  ::close(fd);
  if (error != 0) throw SystemError(path, "cannot flush its folder to disk", error);
}

std::string torn_warning(const std::string& path, int line, const std::string& what) {
  return Location{path, line, 1}.to_string() + ": " + what +
         " (a write that never finished: a crash or a full disk; it was not "
         "acknowledged) is left out";
}

// One line (without its newline) that is not JSON: a torn entry glued
// before a whole one by a failed write of an older precon, or not an entry.
LogEntry glued_entry(std::string_view body, const std::string& path, int line,
                     SessionLogContents& contents) {
  // Quotes inside an entry's strings are escaped: kEntryStart only ever
  // opens an entry.
  std::size_t last = body.rfind(kEntryStart);
  if (last == 0 || last == std::string_view::npos ||
      !starts_like_an_entry(body.substr(0, last)))
    bad_entry(path, line, "not JSON");
  std::optional<LogEntry> entry = entry_of(body.substr(last), path, line);
  if (!entry) bad_entry(path, line, "not JSON");
  contents.warnings.push_back(
      torn_warning(path, line, "the start of an entry before the one on this line"));
  return std::move(*entry);
}

}  // namespace

SessionLogContents parse_session_log(std::string_view text, const std::string& path) {
  SessionLogContents contents;
  std::size_t begin = 0;
  int line = 0;
  while (begin < text.size()) {
    ++line;
    std::size_t end = text.find('\n', begin);
    bool last = end == std::string_view::npos;
    std::string_view body =
        text.substr(begin, last ? std::string_view::npos : end - begin);
    if (last) {
      // Where a server stopped while writing (never acknowledged), or an
      // entry whose newline an editor took off; anything else is not a log.
      std::optional<LogEntry> entry = entry_of(body, path, line);
      if (entry) {
        contents.entries.push_back(std::move(*entry));
        contents.whole_length = text.size();
        contents.needs_newline = true;
      } else if (starts_like_an_entry(body)) {
        contents.warnings.push_back(torn_warning(path, line, "an incomplete last entry"));
      } else {
        bad_entry(path, line, "not JSON");
      }
      break;
    }
    begin = end + 1;
    contents.whole_length = begin;
    if (body.empty()) continue;
    std::optional<LogEntry> entry = entry_of(body, path, line);
    contents.entries.push_back(entry ? std::move(*entry)
                                     : glued_entry(body, path, line, contents));
  }
  return contents;
}

SessionLog::SessionLog(const std::string& path, Start start) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw SystemError(path, "cannot open for appending", errno);
  // Kept open from here on: the lock lasts while it is; closed here when
  // the log is refused.
  try {
    open_checked(start);
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

void SessionLog::open_checked(Start start) {
  struct stat info {};
  if (::fstat(fd_, &info) != 0) throw SystemError(path_, "cannot read", errno);
  if (!S_ISREG(info.st_mode))
    throw InputError(path_ + ": a session log must be a regular file");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    int error = errno;
    if (error == EWOULDBLOCK) {
      throw SystemError(path_, "another precon web is appending to this log",
                        std::error_code(error, std::generic_category()));
    }
    throw SystemError(path_, "cannot lock", error);
  }
  if (start == Start::fresh && info.st_size > 0) {
    // Its sessions and ours would share ids; and it may be no log at all.
    throw InputError(std::vector<MessagePart>{
        path_ + " is not empty (" + std::to_string(info.st_size) +
            " bytes): continue a session log with ",
        FieldName{kResumeLogField}, " " + path_ + ", or give a new file"});
  }
  if (info.st_size == 0) sync_folder_of(path_);  // perhaps made just now
  if (start == Start::resume) {
    contents_ = parse_session_log(read_file(path_), path_);
    end_ = static_cast<off_t>(contents_.whole_length);
    torn_ = end_ != info.st_size;
  }
}

SessionLog::~SessionLog() {
  if (fd_ >= 0) ::close(fd_);
}

bool SessionLog::cut_to_end() noexcept {
  torn_ = ::ftruncate(fd_, end_) != 0;
  return !torn_;
}

void SessionLog::start_appending() {
  std::lock_guard lock(mutex_);
  if (torn_ && !cut_to_end())
    throw SystemError(path_, "cannot cut off its incomplete last entry", errno);
  if (contents_.needs_newline) {
    if (int error = write_all(fd_, "\n"); error != 0) {
      (void)cut_to_end();
      throw SystemError(path_, "cannot end its last line", error);
    }
    ++end_;
    contents_.needs_newline = false;
  }
}

void SessionLog::append(const std::string& session, const std::string& op,
                        const json& request) {
  json entry = {{"session", session}, {"op", op}, {"request", request}};
  std::string line = entry.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  std::lock_guard lock(mutex_);
  // A failed write's part that could not be cut off would be glued to this
  // entry.
  if (torn_ && !cut_to_end())
    throw SystemError(path_, "cannot cut off a failed write's incomplete entry", errno);
  int error = write_all(fd_, line);
  if (error == 0 && ::fdatasync(fd_) != 0) error = errno;
  if (error != 0) {
    // Not logged, so not kept: the log goes back to its last whole entry.
    (void)cut_to_end();
    throw SystemError(path_, "cannot write (the change is not kept)", error);
  }
  end_ += static_cast<off_t>(line.size());
}

}  // namespace precon::detail
