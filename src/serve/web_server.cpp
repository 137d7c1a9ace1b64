// `precon web` (docs/protocol.md, "Over HTTP: precon web"): the serve
// protocol over HTTP with cpp-httplib, one ServeSession per session, an
// event stream per open page and the session log. The connections and their
// limits are web_http.cpp's.
#include <httplib.h>
#include <sys/random.h>
#include <sys/socket.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <functional>
#include <optional>
#include <regex>
#include <thread>
#include <utility>

#include "formats/json/json.hpp"
#include "formats/json/json_reader.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/mode.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "serve/serve_ops.hpp"
#include "serve/web.hpp"
#include "serve/web_http.hpp"
#include "serve/web_internal.hpp"

namespace precon {
namespace {

using detail::LogEntry;
using detail::SessionLog;
using detail::TaskViews;
using detail::WebSession;
using nlohmann::json;

// The ops a session takes over HTTP (POST /api/sessions/ID/OP), and those of
// them that change it (logged, and announced to the event streams).
const std::vector<std::string> kOps = {"next",  "record", "state",  "check",
                                       "reset", "undo",   "observe"};
bool changes(const std::string& op) {
  return op == "record" || op == "reset" || op == "undo" || op == "observe";
}

// The longest path routed: the library matches each route's std::regex
// against the path, which recurses once per byte (an 8,000-byte path took
// 7 MB of a thread's stack, kept by the thread). The API's longest is 85.
constexpr std::size_t kMaxPathBytes = 256;

// An event stream says it is alive this often, so proxies and browsers keep
// it (and a page that went away is found out, its slot given back).
constexpr auto kPingInterval = std::chrono::seconds(15);

std::string dump(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string random_token() {
  unsigned char bytes[16];
  std::size_t got = 0;
  while (got < sizeof bytes) {
    ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SystemError("getrandom", "cannot make the access token", errno);
    }
    got += static_cast<std::size_t>(n);
  }
  static const char* kHex = "0123456789abcdef";
  std::string token;
  for (unsigned char b : bytes) {
    token += kHex[b >> 4];
    token += kHex[b & 15];
  }
  return token;
}

// Compares without stopping at the first difference: how long a wrong token
// takes to be refused says nothing about the right one.
bool same_token(const std::string& given, const std::string& token) {
  if (given.size() != token.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < token.size(); ++i)
    diff |= static_cast<unsigned char>(given[i] ^ token[i]);
  return diff == 0;
}

// cpp-httplib compresses an "application/json" reply for every browser (they
// all accept br and gzip), which at 100,000 demonstrations made a 1.5 MB view
// take 3.5 s instead of 0.3 s. The charset parameter is still JSON to every
// client and keeps the library from compressing: on loopback or a lab network
// the bytes cost less than the compressing.
constexpr const char* kJsonType = "application/json; charset=utf-8";

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(dump(body), kJsonType);
}

void error_reply(httplib::Response& res, int status, const std::string& message) {
  reply(res, status, {{"ok", false}, {"error", message}});
}

// What the library's own refusals say. A form-encoded body has the
// library's smaller limit (it parses the body as parameters).
std::string refusal_message(const httplib::Request& req, int status,
                            const WebLimits& limits) {
  if (status == 413) {
    bool form = req.get_header_value("Content-Type")
                    .rfind("application/x-www-form-urlencoded", 0) == 0;
    if (form) {
      return "form-encoded request body larger than " +
             std::to_string(CPPHTTPLIB_FORM_URL_ENCODED_PAYLOAD_MAX_LENGTH / 1024) +
             " KiB (the API takes JSON: Content-Type application/json, up to " +
             std::to_string(kMaxRequestBytes >> 20) + " MiB)";
    }
    return "request body larger than " + std::to_string(kMaxRequestBytes >> 20) + " MiB";
  }
  if (status == 408) return detail::request_timeout_message(limits);
  if (status == 431) {
    return "request line and headers larger than " +
           std::to_string(limits.max_head_bytes / 1024) + " KiB";
  }
  if (status == 404) return "no such path";
  if (status == 400) {
    return "malformed HTTP request (a POST needs a Content-Length header, 0 for an "
           "empty body)";
  }
  return "HTTP status " + std::to_string(status);
}

// nlohmann's messages start with "[json.exception.parse_error.101] ", as
// serve's do without it.
std::string without_exception_tag(const std::string& what) {
  auto end = what.find("] ");
  return what.rfind("[json.exception.", 0) == 0 && end != std::string::npos
             ? what.substr(end + 2)
             : what;
}

// Nesting past JsonReader::kMaxDepth is refused before nlohmann builds
// the value: a value 200,000 levels deep parses, but copying or freeing it
// recurses once per level, and 400 KB of brackets ended the server (SIGSEGV).
// The strict reader checks the whole body, bounded, with its column.
void check_json_text(const std::string& body) {
  try {
    detail::JsonReader reader(body, "request body");
    reader.skip_value();
    (void)reader.next();
  } catch (const InputError& e) {
    throw ProtocolError("not JSON: " + std::string(e.what()));
  }
}

// A request body: a JSON object, {} when empty. ProtocolError otherwise, with
// serve's messages.
json body_object(const std::string& body) {
  if (body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  if (auto nul = body.find('\0'); nul != std::string::npos) {
    throw ProtocolError("request body has a NUL byte at column " +
                        std::to_string(nul + 1) + "; ignored");
  }
  check_json_text(body);
  json request;
  try {
    request = json::parse(body);
  } catch (const json::exception& e) {
    throw ProtocolError("not JSON: " + without_exception_tag(e.what()));
  }
  if (!request.is_object())
    throw ProtocolError(
        "expected a JSON object such as {\"step\": \"E(1)\", \"actor\": \"robot\"}");
  return request;
}

std::size_t size_param(const httplib::Request& req, const std::string& key,
                       std::size_t fallback) {
  if (!req.has_param(key.c_str())) return fallback;
  std::string text = req.get_param_value(key.c_str());
  if (text.empty() || text.size() > 18 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    throw ProtocolError("\"" + key + "\": expected a whole number, got \"" + text + "\"");
  }
  return static_cast<std::size_t>(std::stoull(text));
}

}  // namespace

struct WebServer::Impl {
  WebOptions options;
  std::string token = random_token();
  // The task and its views, replaced together by an answer (under
  // task_mutex); a session keeps the views of the model it runs under.
  std::mutex task_mutex;
  std::shared_ptr<const TaskViews> views;
  std::uint64_t model_version = 0;
  std::unique_ptr<SessionLog> log;
  detail::HttpServer http{options.limits};
  detail::StreamSlots stream_slots{options.limits.max_event_streams,
                                   options.limits.max_event_streams_per_client};
  int port = 0;
  std::atomic<bool> stopping{false};

  std::mutex create_mutex;    // one session created (and logged) at a time
  std::mutex sessions_mutex;  // guards sessions, order and next_id
  std::map<std::string, std::shared_ptr<WebSession>> sessions;
  std::vector<std::string> order;  // ids in creation order
  std::size_t next_id = 1;

  explicit Impl(WebOptions o) : options(std::move(o)) {
    if (!options.task) throw InternalError("precon web: no task");
    views = std::make_shared<const TaskViews>(options.task, options.mode,
                                              options.constraints);
  }

  std::shared_ptr<LearnedTask> current_task() {
    std::lock_guard lock(task_mutex);
    return options.task;
  }
  std::shared_ptr<const TaskViews> current_views() {
    std::lock_guard lock(task_mutex);
    return views;
  }

  // What a log's "create" lines say of the task, so that a log is not
  // replayed into another task's sessions, where its steps would mean
  // something else.
  json task_identity() {
    auto task = current_task();
    const Model& model = task->model();
    return {{"name", model.header().name},
            {"demonstrations", model.demonstration_count()},
            {"units", model.units().size()}};
  }

  // A session that has not ended; nullptr for another id.
  std::shared_ptr<WebSession> find(const std::string& id) {
    std::lock_guard lock(sessions_mutex);
    auto it = sessions.find(id);
    return it == sessions.end() || it->second->ended ? nullptr : it->second;
  }

  // Takes a session off the list (its id is never given again).
  void drop(const std::string& id) {
    std::lock_guard lock(sessions_mutex);
    sessions.erase(id);
    std::erase(order, id);
  }

  // A new session from {"seed"?, "mode"?, "name"?}, with the seed and mode
  // filled in (what the log keeps); ProtocolError for a bad field.
  std::shared_ptr<WebSession> create(json& request, const std::string& forced_id = "") {
    std::uint64_t seed =
        request.contains("seed") ? request_seed(request, "seed") : options.seed;
    Mode mode = options.mode;
    if (request.contains("mode")) mode = request_mode(request, "mode");
    std::string name = request.contains("name") ? request_string(request, "name") : "";
    if (name.size() > 200) throw ProtocolError("\"name\": at most 200 bytes");
    request = {{"seed", seed}, {"mode", std::string(to_string(mode))}, {"name", name}};
    std::lock_guard lock(sessions_mutex);
    if (sessions.size() >= detail::kMaxSessions) {
      throw ProtocolError("too many sessions (at most " +
                          std::to_string(detail::kMaxSessions) + ")");
    }
    std::string id = forced_id.empty() ? "s" + std::to_string(next_id) : forced_id;
    if (sessions.count(id) != 0)
      throw ProtocolError("session \"" + id + "\" exists already");
    // The task, its views and their version, read together.
    std::shared_ptr<LearnedTask> task;
    std::shared_ptr<const TaskViews> task_views;
    std::uint64_t version = 0;
    {
      std::lock_guard task_lock(task_mutex);
      task = options.task;
      task_views = views;
      version = model_version;
    }
    auto session = std::make_shared<WebSession>(
        id, name, ServeSession(task, mode, seed, options.constraints));
    session->views = std::move(task_views);
    session->model_version = version;
    sessions[id] = session;
    order.push_back(id);
    // Ids continue after the highest replayed one.
    if (id.size() > 1 && id[0] == 's' &&
        id.find_first_not_of("0123456789", 1) == std::string::npos && id.size() < 19)
      next_id =
          std::max(next_id, static_cast<std::size_t>(std::stoull(id.substr(1))) + 1);
    return session;
  }

  // One op on a session, under its lock; nullopt when the session has
  // ended. An accepted change is logged before the reply; one that cannot be
  // logged is rolled back by the session's own rollback, whose cost does not
  // grow with the session (a copy of it did: issue 35), and the error thrown.
  std::optional<json> run_op(WebSession& session, const std::string& op, json request,
                             bool logged) {
    json logged_request = request;
    request["op"] = op;
    std::unique_lock lock(session.mutex);
    if (session.ended) return std::nullopt;
    std::function<void()> keep;
    if (logged && log && changes(op))
      keep = [&] { log->append(session.id, op, logged_request); };
    json answer = session.serve.handle(request, keep);
    if (!answer.value("ok", false) || !changes(op)) return answer;
    ++session.version;
    lock.unlock();
    session.changed.notify_all();
    return answer;
  }

  static bool diverged(WebSession& session) {
    std::lock_guard lock(session.mutex);
    return std::as_const(session.serve).session().outcome() == Outcome::diverged;
  }

  // Ends a session (POST /api/sessions/ID/end): logged, then its event
  // streams end and it leaves the list, making room under kMaxSessions.
  // False when there is no such session.
  bool end(const std::string& id, bool logged) {
    // Not while a session is created: its "create" line must come first.
    std::lock_guard create_lock(create_mutex);
    auto session = find(id);
    if (!session) return false;
    {
      std::lock_guard lock(session->mutex);
      if (session->ended) return false;
      if (logged && log) log->append(id, "end", json::object());
      session->ended = true;
      ++session->version;
    }
    session->changed.notify_all();
    drop(id);
    return true;
  }

  void replay(const std::vector<LogEntry>& entries, const std::string& path) {
    for (const auto& entry : entries) {
      Location where{path, entry.line, 1};
      try {
        if (entry.op == "answer") {
          answer(entry.request, false);
          continue;
        }
        if (entry.op == "create") {
          json request = entry.request;
          if (request.contains("task") && request["task"] != task_identity()) {
            throw InputError("it was written for the task " + dump(request["task"]) +
                             ", not " + dump(task_identity()));
          }
          request.erase("task");
          static const std::regex kId("[A-Za-z0-9_-]{1,64}");
          if (!std::regex_match(entry.session, kId))
            throw InputError("\"" + entry.session + "\" is not a session id");
          create(request, entry.session);
          continue;
        }
        auto session = find(entry.session);
        if (!session)
          throw InputError("no session \"" + entry.session + "\" before this line");
        if (entry.op == "end") {
          end(entry.session, false);
          continue;
        }
        if (!changes(entry.op)) throw InputError("not an op that is logged: " + entry.op);
        // A server before issue 34 took steps after a divergence; this one
        // refuses them, so the session is as a live one would be.
        if (entry.op == "record" && diverged(*session)) continue;
        json answer = *run_op(*session, entry.op, entry.request, false);
        if (!answer.value("ok", false))
          throw InputError("the request was refused: " + answer.value("error", ""));
      } catch (const InputError& e) {
        // Another task's log, or an edited one: say where.
        throw InputError(
            "cannot replay the session log (was it written for this task?): " +
                e.message(),
            where);
      }
    }
  }

  json sessions_json() {
    std::vector<std::shared_ptr<WebSession>> all;
    {
      std::lock_guard lock(sessions_mutex);
      for (const auto& id : order) all.push_back(sessions[id]);
    }
    json list = json::array();
    for (const auto& s : all) {
      std::lock_guard lock(s->mutex);
      const Session& session = std::as_const(s->serve).session();
      // Only a session that is done needs its check to say how it ended.
      json check = session.outcome() == Outcome::done
                       ? s->serve.handle({{"op", "check"}}).value("check", json(nullptr))
                       : json(nullptr);
      list.push_back({{"id", s->id},
                      {"name", s->name},
                      {"outcome", std::string(to_string(session.outcome()))},
                      {"status", detail::session_status(session.outcome(), check)},
                      {"steps", session.state().steps.size()}});
    }
    return {{"ok", true}, {"sessions", list}};
  }

  // GET /api/sessions/ID/view's reply; the caller holds session.mutex.
  static json session_view(WebSession& session) {
    json view = session.views->view(session.serve);
    view["model"] = session.model_version;
    return view;
  }

  std::string view_line(WebSession& session) {
    std::lock_guard lock(session.mutex);
    return dump(session_view(session));
  }

  // POST /api/answer: the told fact added to the task for every session
  // (docs/protocol.md, "Asking the teacher"): a new model and LearnedTask;
  // each session continues under it, its steps replayed, and its event
  // stream sends the new view. ProtocolError, nothing changed, for a bad
  // answer. Logged before any session changes.
  json answer(json request, bool logged) {
    request.erase("op");
    ToldFacts fact = detail::answer_fact(request);
    // No session is created meanwhile under the model being replaced.
    std::lock_guard create_lock(create_mutex);
    auto task = detail::answered_task(*current_task(), fact);
    auto new_views =
        std::make_shared<const TaskViews>(task, options.mode, options.constraints);
    json out = detail::questions_reply(*task, options.constraints, 1);
    out["told"] = told_json(task->model().told());
    std::vector<std::shared_ptr<WebSession>> all;
    {
      std::lock_guard lock(sessions_mutex);
      for (const auto& id : order) all.push_back(sessions[id]);
    }
    // Every policy the sessions need, learned before anything changes.
    (void)task->policy(Mode::imitate, options.constraints);
    for (const auto& s : all) {
      std::lock_guard lock(s->mutex);
      (void)task->policy(s->serve.mode(), options.constraints);
    }
    if (logged && log) log->append("", "answer", request);
    std::uint64_t version = 0;
    {
      std::lock_guard lock(task_mutex);
      options.task = task;
      views = new_views;
      version = ++model_version;
    }
    for (const auto& s : all) {
      {
        std::lock_guard lock(s->mutex);
        s->serve.change_task(task);
        s->views = new_views;
        s->model_version = version;
        ++s->version;
      }
      s->changed.notify_all();
    }
    out["model"] = version;
    out["ok"] = true;
    return out;
  }

  void routes();
  void events(std::shared_ptr<WebSession> held, std::shared_ptr<void> slot,
              httplib::Response& res);
};

// The stream holds the session alive (shared_ptr) while a page listens;
// `slot` is its place among StreamSlots, given back when the library drops
// the provider (the stream ended).
void WebServer::Impl::events(std::shared_ptr<WebSession> held, std::shared_ptr<void> slot,
                             httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  auto sent = std::make_shared<std::optional<std::uint64_t>>();
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, held, sent, slot = std::move(slot)](std::size_t, httplib::DataSink& sink) {
        std::unique_lock lock(held->mutex);
        if (*sent) {
          held->changed.wait_for(lock, kPingInterval, [&] {
            return stopping.load() || held->ended || held->version != **sent;
          });
        }
        if (held->ended) {
          // The page learns it, then the stream ends.
          std::string chunk = "event: ended\ndata: " + dump({{"id", held->id}}) + "\n\n";
          lock.unlock();
          if (sink.write(chunk.data(), chunk.size())) sink.done();
          return true;
        }
        if (stopping.load()) {
          sink.done();
          return true;
        }
        std::string chunk;
        if (!*sent || held->version != **sent) {
          *sent = held->version;
          chunk = "event: state\ndata: " + dump(session_view(*held)) + "\n\n";
        } else {
          chunk = ": ping\n\n";
        }
        lock.unlock();
        // A page that went away ends its stream at the next write.
        return sink.write(chunk.data(), chunk.size());
      });
}

void WebServer::Impl::routes() {
  http.set_payload_max_length(kMaxRequestBytes);
  // SO_REUSEADDR only: the library's default also sets SO_REUSEPORT, with
  // which a second server on the same port would start and share it.
  http.set_socket_options([](int sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Timeouts are options.limits, which the connections read (web_http.cpp).
  http.set_pre_routing_handler([this](const httplib::Request& req,
                                      httplib::Response& res) {
    if (req.path.size() > kMaxPathBytes) {
      error_reply(res, 414,
                  "path longer than " + std::to_string(kMaxPathBytes) +
                      " bytes: no path of this API is");
      return httplib::Server::HandlerResponse::Handled;
    }
    std::string given = req.has_param("token") ? req.get_param_value("token")
                                               : req.get_header_value("X-Precon-Token");
    if (same_token(given, token)) return httplib::Server::HandlerResponse::Unhandled;
    error_reply(res, 403,
                "missing or wrong token: give ?token=... or the X-Precon-Token header");
    return httplib::Server::HandlerResponse::Handled;
  });
  // The library's own refusals (404, 413, ...) get a JSON body too.
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        if (res.status == 400 && detail::HttpServer::request_timed_out()) res.status = 408;
        if (res.status == 400 && detail::HttpServer::request_too_large()) res.status = 431;
        error_reply(res, res.status,
                    refusal_message(req, res.status, options.limits));
        return httplib::Server::HandlerResponse::Handled;
      }));
  http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
        int status = 500;
        std::string message = "internal error";
        try {
          std::rethrow_exception(error);
        } catch (const ProtocolError& e) {
          status = 400;
          message = e.what();
        } catch (const InputError& e) {
          status = 400;
          message = e.what();
        } catch (const SystemError& e) {
          // The session log cannot be written (a full disk): the change was
          // not kept; the request may be sent again.
          status = 503;
          message = e.what();
        } catch (const std::exception& e) {
          message = std::string("internal error: ") + e.what();
        }
        error_reply(res, status, message);
      });

  http.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    // Everything the page needs is in it: nothing may be fetched elsewhere.
    res.set_header("Content-Security-Policy",
                   "default-src 'self'; script-src 'unsafe-inline'; style-src "
                   "'unsafe-inline'; img-src 'self' data:; connect-src 'self'");
    res.set_content(web_page_html(), "text/html; charset=utf-8");
  });
  http.Get("/api/task", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(current_views()->task_reply(), kJsonType);
  });
  http.Get("/api/variants", [this](const httplib::Request& req, httplib::Response& res) {
    std::size_t offset = size_param(req, "offset", 0);
    std::size_t limit = size_param(req, "limit", 50);
    std::string filter = req.has_param("filter") ? req.get_param_value("filter") : "";
    reply(res, 200, current_views()->variants_reply(offset, limit, filter));
  });
  http.Get("/api/graph", [this](const httplib::Request& req, httplib::Response& res) {
    if (!req.has_param("unit")) return error_reply(res, 400, "missing \"unit\"");
    try {
      reply(res, 200, current_views()->graph_reply(req.get_param_value("unit")));
    } catch (const InputError& e) {
      error_reply(res, 404, e.what());
    }
  });
  http.Get("/api/questions", [this](const httplib::Request& req, httplib::Response& res) {
    std::size_t max = size_param(req, "max", 0);
    json out = detail::questions_reply(*current_task(), options.constraints, max);
    {
      std::lock_guard lock(task_mutex);
      out["model"] = model_version;
    }
    out["ok"] = true;
    reply(res, 200, out);
  });
  http.Get("/api/told", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, {{"ok", true}, {"told", told_json(current_task()->model().told())}});
  });
  http.Post("/api/answer", [this](const httplib::Request& req, httplib::Response& res) {
    reply(res, 200, answer(body_object(req.body), true));
  });
  http.Get("/api/log", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, {{"ok", true}, {"path", log ? json(log->path()) : json(nullptr)}});
  });
  http.Get("/api/sessions", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, sessions_json());
  });
  http.Post("/api/sessions", [this](const httplib::Request& req, httplib::Response& res) {
    json request = body_object(req.body);
    std::shared_ptr<WebSession> session;
    {
      // Created and logged together: a session the log does not have
      // would not come back on --resume.
      std::lock_guard lock(create_mutex);
      session = create(request);
      if (log) {
        try {
          json logged = request;
          logged["task"] = task_identity();
          log->append(session->id, "create", logged);
        } catch (...) {
          drop(session->id);
          throw;
        }
      }
    }
    std::lock_guard lock(session->mutex);
    json state = session->serve.handle({{"op", "state"}});
    state["id"] = session->id;
    state["name"] = session->name;
    reply(res, 200, state);
  });
  const std::string id_pattern = "/api/sessions/([A-Za-z0-9_-]{1,64})";
  http.Get(id_pattern + "/view", [this](const httplib::Request& req,
                                        httplib::Response& res) {
    auto session = find(req.matches[1]);
    if (!session)
      return error_reply(res, 404, "no session \"" + std::string(req.matches[1]) + "\"");
    res.set_content(view_line(*session), kJsonType);
  });
  http.Get(id_pattern + "/events", [this](const httplib::Request& req,
                                          httplib::Response& res) {
    auto session = find(req.matches[1]);
    if (!session)
      return error_reply(res, 404, "no session \"" + std::string(req.matches[1]) + "\"");
    auto taken = stream_slots.take(req.remote_addr);
    if (!taken.slot) return error_reply(res, taken.status, taken.refusal);
    events(std::move(session), std::move(taken.slot), res);
  });
  std::string ops;
  for (const auto& op : kOps) ops += (ops.empty() ? "" : "|") + op;
  http.Post(id_pattern + "/(" + ops + ")", [this](const httplib::Request& req,
                                                  httplib::Response& res) {
    auto session = find(req.matches[1]);
    if (!session)
      return error_reply(res, 404, "no session \"" + std::string(req.matches[1]) + "\"");
    json request = body_object(req.body);
    request.erase("op");
    std::optional<json> answer =
        run_op(*session, req.matches[2], std::move(request), true);
    if (!answer)
      return error_reply(res, 404, "no session \"" + std::string(req.matches[1]) + "\"");
    reply(res, answer->value("ok", false) ? 200 : 400, *answer);
  });
  http.Post(id_pattern + "/end",
            [this](const httplib::Request& req, httplib::Response& res) {
              std::string id = req.matches[1];
              if (!end(id, true))
                return error_reply(res, 404, "no session \"" + id + "\"");
              reply(res, 200, {{"ok", true}, {"id", id}, {"ended", true}});
            });
  // A known path asked with another method is 405; anything else 404.
  auto refuse = [id_pattern, ops](const httplib::Request& req, httplib::Response& res) {
    static const std::regex get_paths(
        "/|/api/(task|variants|graph|log|questions|told)|/api/sessions/[A-Za-z0-9_-]{1,64}/"
        "(view|events)");
    static const std::regex post_paths("/api/sessions/[A-Za-z0-9_-]{1,64}/(" + ops +
                                       "|end)");
    bool get = std::regex_match(req.path, get_paths);
    bool post = std::regex_match(req.path, post_paths);
    if (req.path == "/api/answer") post = true;
    if (get || post || req.path == "/api/sessions") {
      res.set_header("Allow", req.path == "/api/sessions" ? "GET, POST"
                              : get                       ? "GET"
                                                          : "POST");
      return error_reply(res, 405,
                         "method " + req.method + " not allowed on " + req.path);
    }
    error_reply(res, 404, "no such path: " + req.path);
  };
  http.Get(".*", refuse);
  http.Post(".*", refuse);
  http.Put(".*", refuse);
  http.Patch(".*", refuse);
  http.Delete(".*", refuse);
  http.Options(".*", refuse);
}

WebServer::WebServer(WebOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& s = *impl_;
  std::string path = s.options.resume.empty() ? s.options.log : s.options.resume;
  if (!s.options.resume.empty() && !s.options.log.empty() &&
      s.options.log != s.options.resume) {
    const FieldName resume{kResumeLogField};
    throw InputError(std::vector<MessagePart>{
        resume, " " + s.options.resume + " appends to that log: give ",
        FieldName{kSessionLogField}, " " + s.options.log + " without ", resume, ", or ",
        resume, " alone"});
  }
  if (!path.empty()) {
    s.log = std::make_unique<SessionLog>(path, s.options.resume.empty()
                                                   ? SessionLog::Start::fresh
                                                   : SessionLog::Start::resume);
    s.replay(s.log->contents().entries, path);
    s.log->start_appending();
  }
  s.routes();
}

WebServer::~WebServer() { stop(); }

int WebServer::listen() {
  Impl& s = *impl_;
  errno = 0;
  if (s.options.port == 0) {
    s.port = s.http.bind_to_any_port(s.options.bind);
    if (s.port < 0) s.port = 0;
  } else if (s.http.bind_to_port(s.options.bind, s.options.port)) {
    s.port = s.options.port;
  }
  if (s.port <= 0) {
    int error = errno != 0 ? errno : EADDRNOTAVAIL;
    throw SystemError(s.options.bind + ":" + std::to_string(s.options.port),
                      "cannot listen", error);
  }
  s.http.widen_backlog();
  return s.port;
}

std::string WebServer::url() const {
  const std::string& host = impl_->options.bind;
  // An IPv6 address is written in brackets (RFC 3986): "http://::1:8080"
  // is no URL a browser opens.
  bool ipv6 = host.find(':') != std::string::npos && host.front() != '[';
  return "http://" + (ipv6 ? "[" + host + "]" : host) + ":" +
         std::to_string(impl_->port) + "/?token=" + impl_->token;
}

const std::string& WebServer::token() const { return impl_->token; }

const std::vector<std::string>& WebServer::warnings() const {
  static const std::vector<std::string> kNone;
  return impl_->log ? impl_->log->contents().warnings : kNone;
}

void WebServer::serve() { impl_->http.listen_after_bind(); }

void WebServer::stop() {
  Impl& s = *impl_;
  s.stopping = true;
  // Wake every event stream so that its thread can end.
  {
    std::lock_guard lock(s.sessions_mutex);
    for (auto& [id, session] : s.sessions) {
      std::lock_guard held(session->mutex);
      session->changed.notify_all();
    }
  }
  s.http.shut_down();
}

}  // namespace precon
