// What the parts of `precon web` share (web_server.cpp, web_views.cpp,
// web_log.cpp). Private to the tools layer; no HTTP library here.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "precon/exec/learned_task.hpp"
#include "precon/exec/mode.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/fwd.hpp"
#include "serve/protocol.hpp"

namespace precon::detail {

// One distinct demonstrated sequence and how often it was shown.
struct Variant {
  std::string steps;      // "F(2) Sa(1) ..."
  std::size_t count = 0;  // demonstrations
  std::size_t first = 0;  // the first of them, 1-based
  // Its normalized unit sequence: the first's unit steps, viewed in the
  // model's unit log (UnitLog::unit_of gives each unit).
  std::span<const std::uint32_t> unit_steps;
  std::vector<std::uint32_t> behaviors;  // the catalogue behaviors it uses
};

// What the page shows of the task, computed once: it never changes while
// the server runs.
// What the page says of a session: its outcome, except that a session done
// whose steps the online check finds wrong (a step out of order, an amount
// over, one more than demonstrated) is "done_with_mistakes", not "done".
// `check` is the check op's "check" for its steps (null when there is none).
[[nodiscard]] std::string session_status(Outcome outcome, const nlohmann::json& check);

// The precondition graphs the page shows, one unit at a time: a unit's is
// built (build_graph, from the unit log) on its first request and shared,
// unchanged, after. Building every graph at start-up cost seconds and a
// gigabyte at 100,000 demonstrations (issue 32), and a view shows one.
// Thread-safe.
class UnitGraphs {
 public:
  explicit UnitGraphs(std::shared_ptr<const Model> model);
  [[nodiscard]] const PreconditionGraph& graph(UnitId unit);

 private:
  std::shared_ptr<const Model> model_;
  std::vector<std::once_flag> built_;  // per unit
  std::vector<std::unique_ptr<const PreconditionGraph>> graphs_;
};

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
  // The variants, most frequent first, ties by first shown; grouped on a
  // thread of their own while the server starts listening (a log of 100,000
  // variants takes 0.2 s), waited for by the first request that needs them.
  [[nodiscard]] const std::vector<Variant>& variants() const { return variants_.get(); }

  std::shared_ptr<const Model> model_;
  std::shared_future<std::vector<Variant>> variants_;
  nlohmann::json precedence_;  // graph --precedence --format json
  // Each precedence node's unit and occurrence (START and END have none).
  std::map<std::string, std::pair<UnitId, std::size_t>> instances_;
  std::string task_reply_;
  // Shared by every session's views of this model; built as they ask.
  std::shared_ptr<UnitGraphs> graphs_;
  // The warm-up view (below), made after the variants on its own thread.
  // Last, so that it is destroyed first: its future waits for the thread,
  // which reads the members above.
  std::future<void> warm_;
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
  // Ended (POST .../end): no op is taken any more, its event streams end.
  // Set under mutex; read without it by the lookups, which then miss it.
  std::atomic<bool> ended{false};
};

// One line of a session log, read back.
struct LogEntry {
  std::string session;
  std::string op;
  nlohmann::json request;
  int line = 0;
};

// What a session log holds: its entries, and what reading it found to warn
// about ("PATH:LINE:1: ..."): entries torn by a write that never finished.
struct SessionLogContents {
  std::vector<LogEntry> entries;
  std::vector<std::string> warnings;
  // The bytes of `text` that are whole entries; past it, a torn last entry
  // (cut off before appending).
  std::size_t whole_length = 0;
  // The last line is a whole entry without its newline (added before appending).
  bool needs_newline = false;
};
// The entries of a session log's text, read from `path`: InputError
// (PATH:LINE:1) for a line that is not an entry. A torn entry (the start of
// one, where a write stopped) is left out with a warning: as the last line,
// and glued before a whole entry on one line (a failed write of an older
// precon). Anything else is refused, so that a file that is not a session
// log is never taken for one.
[[nodiscard]] SessionLogContents parse_session_log(std::string_view text,
                                                   const std::string& path);

// The append-only session log: one JSON line per accepted change, written
// and flushed to the disk before the reply. A write that fails is taken back
// (the file cut to its last whole entry), so that the log always reads back.
class SessionLog {
 public:
  // `fresh`: a log to start (--log); `resume`: a log to continue (--resume).
  enum class Start { fresh, resume };
  // Opens (creates) `path`, with an flock() that a second server on the same
  // log is refused (and that a crash releases). Fresh, it refuses a file that
  // is not empty (InputError): two runs' sessions in one log cannot be
  // replayed, and a file of anything else must not be written to. Resumed, it
  // reads the entries (parse_session_log). Nothing is written yet.
  SessionLog(const std::string& path, Start start);
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;
  ~SessionLog();
  // What a resumed log holds (empty for a fresh one).
  [[nodiscard]] const SessionLogContents& contents() const { return contents_; }
  // Once the entries are replayed: cuts off a torn last entry (or ends a
  // last whole one with its newline), and appends from there.
  void start_appending();
  // {"session", "op", "request"}, written whole and flushed to the disk, or
  // SystemError with the log as it was before (the change must not be kept).
  void append(const std::string& session, const std::string& op,
              const nlohmann::json& request);
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  // The checks and the reading of the constructor, on the open fd_.
  void open_checked(Start start);
  // Cuts the file back to end_; false when it cannot (it is tried again).
  bool cut_to_end() noexcept;
  std::string path_;
  int fd_ = -1;
  SessionLogContents contents_;
  std::mutex mutex_;
  off_t end_ = 0;      // where the whole entries end
  bool torn_ = false;  // past end_ is a failed write's part, not yet cut off
};

}  // namespace precon::detail
