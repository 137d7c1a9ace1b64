// `precon serve` as a process (issue 20, items 1 and 13): a reader that went
// away ends it; a NUL byte rejects the line; the task file is read once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/child_process.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  fs::path dir =
      fs::temp_directory_path() / ("precon_serve_stream_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// The exit status of `pid` within `seconds`, or -2 if it is still running.
int wait_for(pid_t pid, int seconds) {
  for (int i = 0; i < seconds * 20; ++i) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return -2;
}

TEST(ServeStream, AClosedReaderEndsServeWithSigpipeIgnored) {
  fs::path task = scratch("t.txt");
  std::ofstream(task) << "a b c\n";
  fs::path err = scratch("err.txt");
  // ChildProcess ignores SIGPIPE, and the child inherits that (as under
  // systemd): a write to the closed pipe fails with EPIPE instead.
  int to_child[2];
  int from_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(from_child), 0);
  ::signal(SIGPIPE, SIG_IGN);
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(to_child[0], STDIN_FILENO);
    ::dup2(from_child[1], STDOUT_FILENO);
    int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(e, STDERR_FILENO);
    ::close(to_child[1]);
    ::close(from_child[0]);
    ::execl(PRECON_BINARY, PRECON_BINARY, "serve", task.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(to_child[0]);
  ::close(from_child[1]);
  ::close(from_child[0]);  // the reader goes away
  std::string request = "{\"op\": \"next\"}\n";
  // Requests keep coming (stdin stays open): serve must stop by itself.
  for (int i = 0; i < 20; ++i) {
    if (::write(to_child[1], request.data(), request.size()) < 0) break;
  }
  int code = wait_for(pid, 60);
  if (code == -2) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  ::close(to_child[1]);
  EXPECT_NE(code, -2) << "serve still running 10 s after its reader closed";
  EXPECT_NE(code, 0);
  std::string message = test::read_text(err.string());
  // One line: the system's reason for the failed reply.
  EXPECT_NE(message.find("standard output"), std::string::npos) << message;
  EXPECT_NE(message.find(": Broken pipe\n"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  fs::remove_all(task.parent_path());
}

TEST(ServeStream, ALineWithANulByteIsRejectedAndNotExecuted) {
  fs::path task = scratch("t.txt");
  std::ofstream(task) << "a b c\n";
  std::string request = "{\"op\": \"record\", \"step\": \"a(1)\", \"actor\": \"robot\"}";
  fs::path input = scratch("requests.txt");
  {
    std::ofstream out(input, std::ios::binary);
    out << request << '\0' << "junk\n"
        << "{\"op\": \"state\"}\n";
  }
  fs::path output = scratch("replies.txt");
  std::string command = std::string(PRECON_BINARY) + " serve " + task.string() + " <" +
                        input.string() + " >" + output.string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream replies(output);
  std::string line;
  ASSERT_TRUE(std::getline(replies, line));
  json reply = json::parse(line);
  EXPECT_FALSE(reply["ok"].get<bool>()) << line;
  EXPECT_EQ(reply.value("error", ""), "request line has a NUL byte at column " +
                                          std::to_string(request.size() + 1) +
                                          "; ignored");
  ASSERT_TRUE(std::getline(replies, line));
  EXPECT_TRUE(json::parse(line)["steps"].empty()) << line;  // nothing was recorded
  fs::remove_all(task.parent_path());
}

// A FIFO can be read once: serve reading its task file again (for the
// scene) would wait for a second writer forever.
TEST(ServeStream, TheTaskFileIsReadOnce) {
  fs::path fifo = scratch("task.yaml");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  test::ChildProcess serve({"serve", fifo.string()});
  {
    std::ofstream writer(fifo);
    writer << "demonstrations: [a b c]\n";
  }
  serve.write_line("{\"op\": \"next\"}");
  // The reply within 60 s (a generous bound: without the fix serve waits
  // for a second writer forever).
  std::string line;
  std::atomic<bool> answered = false;
  std::thread reader([&] { answered = serve.read_line(line); });
  for (int i = 0; i < 1200 && !answered; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  bool in_time = answered;
  if (!in_time) {
    // Unblock the child (and the reader) with the second writer it waits for.
    std::ofstream(fifo) << "demonstrations: [a b c]\n";
  }
  reader.join();
  EXPECT_TRUE(in_time) << "serve did not answer: it read the FIFO again";
  EXPECT_NE(line.find("\"behavior\":\"a\""), std::string::npos) << line;
  EXPECT_EQ(serve.wait(), 0);
  fs::remove_all(fifo.parent_path());
}

}  // namespace
}  // namespace precon
