// What the parts of `precon web` share (web_server.cpp, web_views.cpp,
// web_log.cpp). Private to the tools layer; no HTTP library here.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "precon/exec/mode.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "serve/protocol.hpp"

namespace precon::detail {

// One distinct demonstrated sequence and how often it was shown.
struct Variant {
  std::string steps;                     // "F(2) Sa(1) ..."
  std::size_t count = 0;                 // demonstrations
  std::size_t first = 0;                 // the first of them, 1-based
  std::vector<UnitId> units;             // its normalized unit sequence
  std::vector<std::uint32_t> behaviors;  // the catalogue behaviors it uses
};

// What the page shows of the task, computed once: it never changes while
// the server runs.
// What the page says of a session: its outcome, except that a session done
// whose steps the online check finds wrong (a step out of order, an amount
// over, one more than demonstrated) is "done_with_mistakes", not "done".
// `check` is the check op's "check" for its steps (null when there is none).
[[nodiscard]] std::string session_status(Outcome outcome, const nlohmann::json& check);

class TaskViews {
 public:
  // Learns nothing of its own: what it shows comes from `task`.
  TaskViews(const std::shared_ptr<LearnedTask>& task, Mode mode,
            const ConstraintOptions& options);

  // GET /api/task's reply, dumped.
  [[nodiscard]] const std::string& task_reply() const { return task_reply_; }
  // GET /api/variants's reply; limit is at most kMaxVariants.
  [[nodiscard]] nlohmann::json variants_reply(std::size_t offset, std::size_t limit,
                                              const std::string& filter) const;
  // GET /api/graph's reply; InputError for a unit the model does not have.
  [[nodiscard]] nlohmann::json graph_reply(const std::string& unit) const;
  // GET /api/sessions/ID/view's reply for a session.
  [[nodiscard]] nlohmann::json view(ServeSession& serve) const;

  [[nodiscard]] const Model& model() const { return *model_; }

 private:
  std::shared_ptr<const Model> model_;
  std::vector<Variant> variants_;  // most frequent first, ties by first shown
  nlohmann::json precedence_;      // graph --precedence --format json
  // Each precedence node's unit and occurrence (START and END have none).
  std::map<std::string, std::pair<UnitId, std::size_t>> instances_;
  std::string task_reply_;
};

inline constexpr std::size_t kMaxVariants = 500;
inline constexpr std::size_t kMaxSessions = 1000;

// One session of the server: its protocol state, and a version that grows
// with every change, which the event streams wait on.
struct WebSession {
  WebSession(std::string id_, std::string name_, ServeSession serve_)
      : id(std::move(id_)), name(std::move(name_)), serve(std::move(serve_)) {}
  const std::string id;
  const std::string name;
  std::mutex mutex;  // guards serve and version
  std::condition_variable changed;
  ServeSession serve;
  std::uint64_t version = 0;
  // What its view is shown with: the views of the model it runs under
  // (changed with it by an answer), and how many answers that model has had
  // in this server ("model" in the view, for the page to fetch the task again).
  std::shared_ptr<const TaskViews> views;
  std::uint64_t model_version = 0;
};

// The append-only session log: one JSON line per accepted change, written
// and flushed to the disk before the reply.
class SessionLog {
 public:
  // Opens (creates) `path` for appending, with an flock() that a second
  // server on the same log is refused (and that a crash releases). A last
  // line without its newline (a server stopped while writing it) is cut off.
  explicit SessionLog(const std::string& path);
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;
  ~SessionLog();
  // {"session", "op", "request"}; throws SystemError when it cannot be
  // written whole and flushed.
  void append(const std::string& session, const std::string& op,
              const nlohmann::json& request);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
};

// One line of a session log, read back.
struct LogEntry {
  std::string session;
  std::string op;
  nlohmann::json request;
  int line = 0;
};
// The entries of the log at `path`; InputError (PATH:LINE) for a line that is
// not an entry, except an incomplete last line, which is left out. A missing
// file has no entries.
[[nodiscard]] std::vector<LogEntry> read_session_log(const std::string& path);

}  // namespace precon::detail
