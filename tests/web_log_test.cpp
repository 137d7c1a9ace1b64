// The session log of `precon web` (docs/robustness.md, "The web server's
// session log"; issue 35): a change is acknowledged only once it is logged,
// a failed write (the fault-injection shim, tests/fault_injection/) leaves
// the log as it was, --resume recovers every whole entry of a torn log, a
// file that is not a new log is never written to, and sessions can be ended.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "precon/util/error.hpp"
#include "serve/protocol.hpp"
#include "tests/sanitizers.hpp"
#include "tests/test_support.hpp"
#include "tests/web_process.hpp"

namespace precon::test {
namespace {

using nlohmann::json;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// What a server shows of its sessions: the list and each one's state.
json everything(const WebProcess& web) {
  json list = web.get("/api/sessions");
  json states = json::object();
  for (const auto& s : list["sessions"]) {
    std::string id = s["id"];
    states[id] = web.state(id);
  }
  return {{"sessions", list}, {"states", states}};
}

// A whole log: every line an entry, the last one ended.
void expect_whole_log(const std::string& path) {
  std::string text = read_text(path);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << text;
  for (const auto& line : lines_of(text))
    EXPECT_TRUE(line.starts_with(R"({"op":")") && json::accept(line)) << line;
}

// A request of the script below, and the session it changes (if any).
struct Request {
  std::string path;
  json body;
  std::string session;
};

const std::vector<Request>& script() {
  static const std::vector<Request> requests = {
      // Generalize mode: a step out of the demonstrations' order is a
      // warning, not a divergence that refuses what comes after, so the
      // script goes on whichever request a fault refuses.
      {"/api/sessions", {{"name", "one"}, {"mode", "generalize"}}, ""},
      {"/api/sessions/s1/record", {{"step", "BSo(1)"}, {"actor", "helper"}}, "s1"},
      {"/api/sessions/s1/record", {{"step", "F(2)"}, {"actor", "robot"}}, "s1"},
      {"/api/sessions/s1/undo", json::object(), "s1"},
      {"/api/sessions", {{"mode", "imitate"}}, ""},
      {"/api/sessions/s1/reset", {{"seed", 9}}, "s1"},
      {"/api/sessions/s1/record", {{"step", "CC(2)"}, {"actor", "robot"}}, "s1"},
      {"/api/sessions/s2/record", {{"step", "Su(0.5)"}, {"actor", "robot"}}, "s2"},
      {"/api/sessions/s2/end", json::object(), "s2"},
      {"/api/sessions/s1/record", {{"step", "BSo(1)"}, {"actor", "helper"}}, "s1"},
  };
  return requests;
}

std::map<std::string, long> read_counts(const std::string& file) {
  std::map<std::string, long> counts;
  std::istringstream in(read_text(file));
  std::string name;
  long n = 0;
  while (in >> name >> n) counts[name] = n;
  return counts;
}

class WebLogFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    // A preloaded library cannot come before the sanitizer's runtime.
    if (kSanitized)
      GTEST_SKIP() << "the fault shim cannot be preloaded under a sanitizer";
    std::remove(log_.c_str());
  }
  void TearDown() override {
    std::remove(log_.c_str());
    std::remove(counts_.c_str());
  }
  // Each write of the log is cut to 40 bytes, so that a failed one leaves
  // part of an entry behind.
  [[nodiscard]] std::vector<std::string> shim(std::vector<std::string> more) const {
    for (std::string v : {std::string("LD_PRELOAD=") + PRECON_FAULT_SHIM,
                          "FAULT_PATH=" + log_, std::string("FAULT_SHORT=40")})
      more.push_back(v);
    return more;
  }
  std::string task_ = example_path("sim-3");
  std::string log_ = web_temp_path("faults.jsonl");
  std::string counts_ = web_temp_path("faults.counts");
};

// Issue 35, item 1: on a full disk a `record` was answered 200 with half a
// line in the log, the next entry glued to it, and --resume refused the
// whole log. Every write and every flush of the log fails once, in turn.
TEST_F(WebLogFaults, AFailedWriteIsAnErrorLeavesTheLogWholeAndTheRestResumes) {
  std::map<std::string, long> counts;
  {
    WebProcess web({task_, "--log", log_}, "/dev/null",
                   shim({"FAULT_COUNT_FILE=" + counts_}));
    ASSERT_TRUE(web.started());
    for (const auto& r : script())
      EXPECT_EQ(web.request(r.path, r.body).first, 200) << r.path;
    EXPECT_EQ(web.stop(), 0);
    counts = read_counts(counts_);
  }
  ASSERT_GT(counts["write"], static_cast<long>(script().size())) << "no short writes";
  ASSERT_EQ(counts["fdatasync"], static_cast<long>(script().size()));
  int runs = 0;
  for (const char* call : {"write", "fdatasync"}) {
    for (long n = 1; n <= counts[call]; ++n) {
      std::remove(log_.c_str());
      std::string what = std::string(call) + " #" + std::to_string(n) + " failed";
      json before_resume;
      {
        WebProcess web(
            {task_, "--log", log_}, "/dev/null",
            shim({std::string("FAULT_CALL=") + call, "FAULT_N=" + std::to_string(n)}));
        ASSERT_TRUE(web.started()) << what;
        int refused = 0;
        for (const auto& r : script()) {
          json before = r.session.empty() ? json() : web.state(r.session);
          auto [status, reply] = web.request(r.path, r.body);
          if (status == 404) continue;  // its session's creation was refused
          if (status == 200) continue;
          ++refused;
          EXPECT_EQ(status, 503) << what << ": " << r.path << ": " << reply;
          EXPECT_NE(reply.value("error", "").find("No space left on device"),
                    std::string::npos)
              << what << ": " << reply;
          // Not acknowledged, so not kept.
          if (!r.session.empty()) {
            EXPECT_EQ(web.state(r.session), before) << what;
          }
        }
        EXPECT_EQ(refused, 1) << what;
        before_resume = everything(web);
        EXPECT_EQ(web.stop(), 0) << what;
      }
      expect_whole_log(log_);
      std::string err = web_temp_path("faults.err");
      WebProcess resumed({task_, "--resume", log_}, err);
      ASSERT_TRUE(resumed.started()) << what << ": " << read_text(err);
      EXPECT_EQ(everything(resumed), before_resume) << what;
      EXPECT_EQ(read_text(err), "") << what << ": a whole log has nothing to warn about";
      EXPECT_EQ(resumed.stop(), 0);
      std::remove(err.c_str());
      ++runs;
    }
  }
  EXPECT_GE(runs, 20);
}

// The same on a file system that is really full: a tmpfs of 64 KiB, where
// the machine lets the test mount one (as root), else skipped.
TEST(WebLogFullDisk, AFullFileSystemRefusesTheChangeAndTheLogStaysWhole) {
  std::string dir = web_temp_path("tmpfs");
  ::mkdir(dir.c_str(), 0700);
  if (::mount("precon-test", dir.c_str(), "tmpfs", 0, "size=64k") != 0) {
    int error = errno;
    ::rmdir(dir.c_str());
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(error);
  }
  struct Unmount {
    std::string dir;
    ~Unmount() {
      ::umount2(dir.c_str(), MNT_DETACH);
      ::rmdir(dir.c_str());
    }
  } unmount{dir};
  std::string log = dir + "/sessions.jsonl";
  std::string fill = dir + "/fill";
  // A step of the catalogue that a generalize session takes again and again
  // (neither refused as unknown nor after a divergence).
  json record = {{"step", "N(1)"}, {"actor", "helper"}};
  int accepted = 0;
  {
    WebProcess web({example_path("sim-3"), "--log", log});
    ASSERT_TRUE(web.started());
    ASSERT_EQ(web.request("/api/sessions", {{"mode", "generalize"}}).first, 200);
    // Everything but what the log has already taken.
    {
      std::ofstream out(fill, std::ios::binary);
      std::string block(4096, '\0');
      while (out.write(block.data(), static_cast<std::streamsize>(block.size())) &&
             out.flush()) {
      }
    }
    int status = 200;
    json reply;
    json before;
    while (accepted < 1000) {
      before = web.state("s1");
      std::tie(status, reply) = web.request("/api/sessions/s1/record", record);
      if (status != 200) break;
      ++accepted;
    }
    ASSERT_NE(status, 200) << "the file system never filled";
    expect_whole_log(log);
    EXPECT_EQ(status, 503) << reply;
    EXPECT_NE(reply.value("error", "").find("No space left on device"), std::string::npos)
        << reply;
    EXPECT_EQ(web.state("s1"), before);
    EXPECT_EQ(lines_of(read_text(log)).size(), static_cast<std::size_t>(accepted) + 1);
    // With room again, the next change is logged on a line of its own.
    std::remove(fill.c_str());
    EXPECT_EQ(web.request("/api/sessions/s1/record", record).first, 200);
    ++accepted;
    EXPECT_EQ(web.stop(), 0);
  }
  expect_whole_log(log);
  WebProcess resumed({example_path("sim-3"), "--resume", log});
  ASSERT_TRUE(resumed.started());
  EXPECT_EQ(resumed.state("s1")["steps"].size(), static_cast<std::size_t>(accepted));
  EXPECT_EQ(resumed.stop(), 0);
}

// --resume keeps every whole entry of a log that a write left torn, and says
// so (PATH:LINE:1), where it refused the whole file.
class WebLogResume : public ::testing::Test {
 protected:
  void SetUp() override {
    std::remove(log_.c_str());
    WebProcess web({task_, "--log", log_});
    ASSERT_TRUE(web.started());
    for (const auto& r : script())
      ASSERT_EQ(web.request(r.path, r.body).first, 200) << r.path;
    expected_ = everything(web);
    ASSERT_EQ(web.stop(), 0);
    whole_ = read_text(log_);
  }
  void TearDown() override {
    std::remove(log_.c_str());
    std::remove(err_.c_str());
  }
  // Resumes the log as it is now: what the server shows, and its stderr.
  std::pair<json, std::string> resume() {
    WebProcess web({task_, "--resume", log_}, err_);
    EXPECT_TRUE(web.started()) << read_text(err_);
    json shown = everything(web);
    EXPECT_EQ(
        web.request("/api/sessions/s1/record", {{"step", "F(2)"}, {"actor", "robot"}}).first,
        200);
    after_ = everything(web);
    EXPECT_EQ(web.stop(), 0);
    return {shown, read_text(err_)};
  }
  std::string task_ = example_path("sim-3");
  std::string log_ = web_temp_path("torn.jsonl");
  std::string err_ = web_temp_path("torn.err");
  json expected_;
  json after_;
  std::string whole_;
};

TEST_F(WebLogResume, AnIncompleteLastEntryIsLeftOutWithAWarningAndCutOff) {
  int lines = static_cast<int>(lines_of(whole_).size());
  write_text(log_, whole_ + R"({"op":"record","request":{"actor":"ro)");
  auto [shown, err] = resume();
  EXPECT_EQ(shown, expected_);
  EXPECT_NE(err.find("precon web: warning: " + log_ + ":" + std::to_string(lines + 1) +
                     ":1: an incomplete last entry"),
            std::string::npos)
      << err;
  // Cut off before the next entry: the log is whole again, and resumes
  // without a warning.
  expect_whole_log(log_);
  json after = after_;
  auto [again, quiet] = resume();
  EXPECT_EQ(again, after);
  EXPECT_EQ(quiet, "");
}

TEST_F(WebLogResume, ATornEntryGluedBeforeAWholeOneIsLeftOutWithAWarning) {
  // What a failed write of an older precon left: half an entry, the next
  // one written after it on the same line.
  std::vector<std::string> lines = lines_of(whole_);
  ASSERT_GE(lines.size(), 4u);
  std::string glued;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i == 2) glued += R"({"op":"record","request":{"actor":"helper","st)";
    glued += lines[i] + "\n";
  }
  write_text(log_, glued);
  auto [shown, err] = resume();
  EXPECT_EQ(shown, expected_);
  EXPECT_NE(err.find(log_ + ":3:1: the start of an entry before the one on this line"),
            std::string::npos)
      << err;
  // The line stays as it is; it resumes so again, with what was appended.
  json after = after_;
  auto [again, warned] = resume();
  EXPECT_EQ(again, after);
  EXPECT_EQ(warned, err);
}

TEST_F(WebLogResume, AWholeLastEntryWithoutItsNewlineIsKeptAndEnded) {
  write_text(log_, whole_.substr(0, whole_.size() - 1));
  auto [shown, err] = resume();
  EXPECT_EQ(shown, expected_);
  EXPECT_EQ(err, "");
  expect_whole_log(log_);
  EXPECT_EQ(lines_of(read_text(log_)).size(), lines_of(whole_).size() + 1);
}

// Issue 35, items 6 and 12: `--log` on a file that is not empty (a log of
// an earlier run, or notes) is refused, the file left as it was; --resume
// refuses a file that is not a session log, the file left as it was.
TEST(WebLog, AFileThatIsNotANewLogIsNeverWrittenTo) {
  std::string task = example_path("sim-3");
  std::string file = web_temp_path("notes.txt");
  std::string err = web_temp_path("notes.err");
  for (const std::string& text :
       {std::string("hello\nworld"), std::string("hello"), std::string("a\n\nb\n"),
        std::string(R"({"a": 1})"), std::string("{\n  \"op\": \"create\"\n}\n")}) {
    for (const char* flag : {"--log", "--resume"}) {
      write_text(file, text);
      WebProcess web({task, flag, file}, err);
      EXPECT_FALSE(web.started()) << flag << " " << text;
      EXPECT_EQ(web.stop(), 2) << flag << " " << text;
      EXPECT_EQ(read_text(file), text) << flag << ": the file was changed";
      std::string message = read_text(err);
      if (std::string(flag) == "--log") {
        EXPECT_NE(message.find(file + " is not empty"), std::string::npos) << message;
        EXPECT_NE(message.find("--resume " + file), std::string::npos) << message;
      } else {
        EXPECT_NE(message.find(file + ":"), std::string::npos) << message;
        EXPECT_NE(message.find("not a session log entry"), std::string::npos) << message;
      }
    }
  }
  std::remove(file.c_str());
  std::remove(err.c_str());
}

TEST(WebLog, ASecondRunOnTheSameLogIsRefusedAndTheLogStillResumes) {
  std::string task = example_path("sim-3");
  std::string log = web_temp_path("twice.jsonl");
  std::string err = web_temp_path("twice.err");
  write_text(log, "");  // an empty file is a new log
  json first;
  {
    WebProcess web({task, "--log", log});
    ASSERT_TRUE(web.started());
    ASSERT_EQ(web.request("/api/sessions").first, 200);
    ASSERT_EQ(
        web.request("/api/sessions/s1/record", {{"step", "BSo(1)"}, {"actor", "helper"}})
            .first,
        200);
    first = everything(web);
    // Not two servers on one log at once.
    WebProcess second({task, "--resume", log}, err);
    EXPECT_FALSE(second.started());
    EXPECT_EQ(second.stop(), 2);
    EXPECT_NE(read_text(err).find("another precon web is appending to this log"),
              std::string::npos)
        << read_text(err);
    EXPECT_EQ(web.stop(), 0);
  }
  std::string text = read_text(log);
  WebProcess again({task, "--log", log}, err);
  EXPECT_FALSE(again.started());
  EXPECT_EQ(again.stop(), 2);
  EXPECT_NE(read_text(err).find("--resume " + log), std::string::npos) << read_text(err);
  EXPECT_EQ(read_text(log), text);
  WebProcess resumed({task, "--resume", log});
  ASSERT_TRUE(resumed.started());
  EXPECT_EQ(everything(resumed), first);
  EXPECT_EQ(resumed.stop(), 0);
  std::remove(log.c_str());
  std::remove(err.c_str());
}

// Issue 35, item 13: a session can be ended; the log keeps that, so under
// --resume the 1,000-session cap is not permanent.
TEST(WebLog, EndingASessionIsLoggedEndsItsStreamAndMakesRoom) {
  std::string task = example_path("sim-3");
  std::string log = web_temp_path("end.jsonl");
  std::remove(log.c_str());
  std::string create_line;
  {
    WebProcess web({task, "--log", log});
    ASSERT_TRUE(web.started());
    ASSERT_EQ(web.request("/api/sessions").first, 200);
    ASSERT_EQ(web.request("/api/sessions").first, 200);
    // A page listening to s1 hears that it ended, and its stream ends.
    std::mutex mutex;
    std::condition_variable heard;
    std::string events;
    bool streamed = false;
    std::thread page([&] {
      httplib::Client c = web.client();
      c.Get("/api/sessions/s1/events", web.headers(),
            [&](const char* data, std::size_t n) {
              std::lock_guard lock(mutex);
              events.append(data, n);
              heard.notify_all();
              return true;
            });
      std::lock_guard lock(mutex);
      streamed = true;
      heard.notify_all();
    });
    {
      std::unique_lock lock(mutex);
      heard.wait(lock, [&] {
        return streamed || events.find("event: state") != std::string::npos;
      });
    }
    auto [status, ended] = web.request("/api/sessions/s1/end");
    EXPECT_EQ(status, 200) << ended;
    EXPECT_EQ(ended, (json{{"ok", true}, {"id", "s1"}, {"ended", true}}));
    page.join();
    EXPECT_NE(events.find("event: ended\ndata: {\"id\":\"s1\"}"), std::string::npos)
        << events;
    // Gone: not listed, no op, no second end; its id is not given again.
    EXPECT_EQ(web.get("/api/sessions")["sessions"].size(), 1u);
    EXPECT_EQ(
        web.request("/api/sessions/s1/record", {{"step", "F(2)"}, {"actor", "robot"}}).first,
        404);
    EXPECT_EQ(web.call("GET", "/api/sessions/s1/view").first, 404);
    EXPECT_EQ(web.request("/api/sessions/s1/end").first, 404);
    EXPECT_EQ(web.call("GET", "/api/sessions/s2/end").first, 405);
    EXPECT_EQ(web.request("/api/sessions").second["id"], "s3");
    EXPECT_EQ(web.stop(), 0);
    create_line = lines_of(read_text(log))[0];
  }
  EXPECT_EQ(lines_of(read_text(log))[2], R"({"op":"end","request":{},"session":"s1"})");

  // A log of 1,000 sessions: the cap, then room again after an end, which
  // --resume honors.
  std::string full;
  for (int i = 1; i <= 1000; ++i) {
    json entry = json::parse(create_line);
    entry["session"] = "s" + std::to_string(i);
    full += entry.dump() + "\n";
  }
  write_text(log, full);
  {
    WebProcess web({task, "--resume", log});
    ASSERT_TRUE(web.started());
    auto [status, refused] = web.request("/api/sessions");
    EXPECT_EQ(status, 400);
    EXPECT_NE(refused.value("error", "").find("too many sessions"), std::string::npos)
        << refused;
    EXPECT_EQ(web.request("/api/sessions/s5/end").first, 200);
    EXPECT_EQ(web.request("/api/sessions").second["id"], "s1001");
    EXPECT_EQ(web.stop(), 0);
  }
  WebProcess resumed({task, "--resume", log});
  ASSERT_TRUE(resumed.started());
  json list = resumed.get("/api/sessions")["sessions"];
  EXPECT_EQ(list.size(), 1000u);
  for (const auto& s : list) EXPECT_NE(s["id"], "s5");
  EXPECT_EQ(resumed.request("/api/sessions").first, 400);
  EXPECT_EQ(resumed.stop(), 0);
  std::remove(log.c_str());
}

// In-process: a change whose keeping fails (the log's write) is rolled back
// as a rejected request is, for every op that changes the session, and the
// failure reaches the caller.
TEST(WebLog, AChangeThatCannotBeKeptIsRolledBack) {
  ServeSession serve(load_example("sim-3"), Mode::imitate, 3);
  auto failing = [] { throw SystemError("log", "cannot write", ENOSPC); };
  auto keep = [&serve, &failing](const json& request) {
    json before = serve.handle({{"op", "state"}});
    EXPECT_THROW((void)serve.handle(request, failing), SystemError) << request;
    EXPECT_EQ(serve.handle({{"op", "state"}}), before) << request;
    bool kept = false;
    json reply = serve.handle(request, [&] { kept = true; });
    EXPECT_EQ(reply["ok"], true) << reply;
    EXPECT_TRUE(kept);
  };
  keep({{"op", "record"}, {"step", "BSo(1)"}, {"actor", "helper"}});
  keep({{"op", "record"}, {"step", "F(2)"}, {"actor", "robot"}});
  keep({{"op", "undo"}});
  keep({{"op", "reset"}, {"seed", 7}});
  // A rejected request is not kept at all.
  bool called = false;
  json refused = serve.handle({{"op", "record"}, {"step", "Q("}}, [&] { called = true; });
  EXPECT_EQ(refused["ok"], false);
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace precon::test
