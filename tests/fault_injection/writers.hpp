// What the file-safety tests share: every command that writes a file, each
// set up in a scratch folder (inputs in in/, what it writes in out/), run as
// a process with an environment of its own (the fault shim preloaded), and
// the folder's state compared with the old and the new one.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "tests/sanitizers.hpp"
#include "tests/test_support.hpp"

namespace precon::test {

namespace fs = std::filesystem;

// A file's bytes and mode.
struct FileState {
  std::string content;
  fs::perms mode = fs::perms::none;
  bool operator==(const FileState&) const = default;
};
// Every file of a folder by name (no subfolders but one level: demo/).
using FolderState = std::map<std::string, FileState>;

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

inline void spit(const fs::path& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

inline FolderState snapshot(const fs::path& dir) {
  FolderState state;
  if (!fs::exists(dir)) return state;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    state[fs::relative(entry.path(), dir).string()] = {
        slurp(entry.path()), fs::status(entry.path()).permissions()};
  }
  return state;
}

inline void restore(const fs::path& dir, const FolderState& state) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, file] : state) {
    fs::create_directories((dir / name).parent_path());
    spit(dir / name, file.content);
    fs::permissions(dir / name, file.mode);
  }
}

// What a finished, failed or interrupted write may leave: every file old or
// new and whole, and (unless `leftovers_allowed`) nothing else. Empty when
// it holds, else what is wrong.
inline std::string check_old_or_new(const FolderState& now, const FolderState& old_state,
                                    const FolderState& new_state,
                                    bool leftovers_allowed = false) {
  std::string wrong;
  for (const auto& [name, file] : now) {
    auto o = old_state.find(name);
    auto n = new_state.find(name);
    bool is_old = o != old_state.end() && o->second == file;
    bool is_new = n != new_state.end() && n->second == file;
    bool leftover = name.find(".tmp.") != std::string::npos ||
                    (name.size() > 5 && name.ends_with(".lock"));
    if (is_old || is_new) continue;
    if (leftover && leftovers_allowed) continue;
    wrong += name + (leftover ? " (left behind)" : " (neither old nor new)") + "; ";
  }
  for (const auto& [name, file] : old_state) {
    if (now.count(name) == 0 && new_state.count(name) != 0) wrong += name + " lost; ";
  }
  return wrong;
}

// A command that writes into out/: its arguments with {in} and {out} for
// the folders, and the old state of out/ it replaces.
struct Writer {
  std::string name;
  std::string args;
  std::string target;  // the file in out/ it writes ("" for several)
};

// How GoogleTest (and so ctest's test names) shows a Writer: its command.
inline void PrintTo(const Writer& writer, std::ostream* out) { *out << writer.args; }

inline std::vector<Writer> writers() {
  return {
      {"learn", "learn {in}/log.txt -o {out}/m.json", "m.json"},
      {"learn_add", "learn {out}/m.json --add {in}/more.txt -o {out}/m.json", "m.json"},
      // Two files replaced together (the first named as the target).
      {"learn_export", "learn {in}/log.txt -o {out}/m.json --export-log {out}/m.xes",
       "m.json"},
      {"merge", "merge {in}/a.json {in}/b.json -o {out}/m.json", "m.json"},
      {"generate", "generate -a 20 -n 3000 -o {out}/log.txt", "log.txt"},
      {"graph", "graph {in}/log.txt --format json -o {out}/g.json", "g.json"},
      {"report", "report {in}/small.txt -o {out}/r.html", "r.html"},
      {"generate_tracks",
       "generate-tracks " + source_dir() + "/examples/nao-kitchen.yaml " +
           "'F(1) Su(1) St(1) St(1) St(1) St(1) CC(1)' -o {out}/t.csv",
       "t.csv"},
      {"demo", "demo --reports {out}/reports", ""},
  };
}

inline std::string replace_all(std::string text, const std::string& what,
                               const std::string& with) {
  for (auto at = text.find(what); at != std::string::npos;
       at = text.find(what, at + with.size())) {
    text.replace(at, what.size(), with);
  }
  return text;
}

struct Finished {
  int status = 0;
  std::string out;
  std::string err;
  [[nodiscard]] bool exited() const { return WIFEXITED(status); }
  [[nodiscard]] int code() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
  [[nodiscard]] int signal() const { return WIFSIGNALED(status) ? WTERMSIG(status) : 0; }
};

// `precon ARGS` as a process of its own (its pid is precon's: the shell
// execs it), with "NAME=VALUE ..." in its environment.
class Precon {
 public:
  Precon(const fs::path& scratch, const std::string& args, const std::string& environment)
      : out_(scratch / ("stdout." + std::to_string(++counter()))),
        err_(scratch / ("stderr." + std::to_string(counter()))) {
    std::string command = "exec env " + environment + " " + PRECON_BINARY + " " + args +
                          " >" + out_.string() + " 2>" + err_.string() + " </dev/null";
    pid_ = ::fork();
    if (pid_ == 0) {
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  Precon(const Precon&) = delete;
  Precon& operator=(const Precon&) = delete;
  ~Precon() {
    if (!waited_) {
      ::kill(pid_, SIGKILL);
      (void)wait();
    }
  }
  [[nodiscard]] pid_t pid() const { return pid_; }
  // Whether it has ended (then wait() returns at once).
  bool ended() {
    if (waited_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      waited_ = true;
      status_ = status;
    }
    return waited_;
  }
  Finished wait() {
    if (!waited_) {
      ::waitpid(pid_, &status_, 0);
      waited_ = true;
    }
    Finished f;
    f.status = status_;
    f.out = slurp(out_);
    f.err = slurp(err_);
    fs::remove(out_);
    fs::remove(err_);
    return f;
  }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  fs::path out_;
  fs::path err_;
  pid_t pid_ = -1;
  bool waited_ = false;
  int status_ = 0;
};

inline Finished run_precon(const fs::path& scratch, const std::string& args,
                           const std::string& environment = "") {
  Precon p(scratch, args, environment.empty() ? "PRECON_UNUSED=1" : environment);
  return p.wait();
}

// A shared sticky folder (shared/ below `out`) holding `shared/m.json`, a
// symbolic link to `victim` (written "precious\n" first), and, as root,
// owned by another user (nobody, 65534): what fs.protected_symlinks
// refuses to follow. `planted` says whether the link is another user's.
struct StickyLink {
  std::string shared;
  std::string link;
  bool planted = false;
};

inline StickyLink plant_sticky_link(const std::string& out, const std::string& victim) {
  StickyLink made{out + "/shared", out + "/shared/m.json", false};
  fs::create_directories(made.shared);
  fs::permissions(made.shared, fs::perms::all | fs::perms::sticky_bit);
  spit(victim, "precious\n");
  fs::create_symlink(victim, made.link);
  made.planted = ::geteuid() == 0 && ::lchown(made.link.c_str(), 65534, 65534) == 0;
  return made;
}

// The message precon gives when the kernel refuses to follow `link`.
inline std::string refused_link_message(const std::string& link, bool planted) {
  return link + ": cannot follow the symbolic link" +
         (planted ? " (another user's link in a shared sticky folder, which "
                    "the system refuses to follow: fs.protected_symlinks)"
                  : "") +
         ": Permission denied\n";
}

// A scratch folder with the inputs every writer needs: in/log.txt (a
// generated log, large enough that writing its model takes a while),
// in/more.txt, in/a.json and in/b.json (models), in/small.txt.
class WriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    dir_ = fs::temp_directory_path() /
           ("precon_files_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(in());
    fs::create_directories(out());
    ASSERT_EQ(run_precon(dir_, "generate -a 20 -n 3000 --seed 1 -o " + in() + "/log.txt")
                  .code(),
              0);
    ASSERT_EQ(run_precon(dir_, "generate -a 20 -n 500 --seed 2 -o " + in() + "/more.txt")
                  .code(),
              0);
    ASSERT_EQ(
        run_precon(dir_, "learn " + in() + "/log.txt -o " + in() + "/a.json").code(), 0);
    ASSERT_EQ(
        run_precon(dir_, "learn " + in() + "/more.txt -o " + in() + "/b.json").code(), 0);
    spit(in() + "/small.txt", "a b c d\na c b d\nb a c d\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // "NAME=VALUE ..." every run of a writer has in its environment.
  [[nodiscard]] virtual std::string base_environment() const { return ""; }

  [[nodiscard]] std::string in() const { return (dir_ / "in").string(); }
  [[nodiscard]] std::string out() const { return (dir_ / "out").string(); }
  [[nodiscard]] std::string args_of(const Writer& w) const {
    return replace_all(replace_all(w.args, "{in}", in()), "{out}", out());
  }

  // out/ before the writer runs: an old version of its target (mode 0640),
  // or for `learn --add` the model it extends; for demo, old reports.
  FolderState old_state(const Writer& w) {
    fs::remove_all(out());
    fs::create_directories(out());
    if (w.name == "learn_add") {
      fs::copy_file(in() + "/b.json", out() + "/m.json");
    } else if (w.name == "demo") {
      fs::create_directories(out() + "/reports");
      spit(out() + "/reports/index.html", "old index\n");
      spit(out() + "/reports/robot-1.html", "old report\n");
    } else {
      spit(out() + "/" + w.target, "old content\n");
      if (w.name == "learn_export") spit(out() + "/m.xes", "old log\n");
    }
    for (const auto& entry : fs::recursive_directory_iterator(out())) {
      if (entry.is_regular_file())
        fs::permissions(entry.path(), fs::perms::owner_read | fs::perms::owner_write |
                                          fs::perms::group_read);
    }
    return snapshot(out());
  }

  // out/ after the writer ran without a fault.
  FolderState new_state(const Writer& w) {
    FolderState old = old_state(w);
    Finished f = run_precon(dir_, args_of(w), base_environment());
    EXPECT_EQ(f.code(), 0) << w.name << ": " << f.err;
    FolderState state = snapshot(out());
    restore(out(), old);
    return state;
  }

  fs::path dir_;
};

// A test that runs precon with the LD_PRELOAD fault shim: skipped under the
// sanitizers, whose runtime must be the first library loaded.
// Its runs find a stub `dot` first on the PATH, which prints a fixed SVG:
// hundreds of runs test how files are written, not how Graphviz draws (that
// is dot_test.cpp's), and each real dot run of `demo` costs seconds.
class ShimTest : public WriterTest {
 protected:
  void SetUp() override {
    if (kSanitized)
      GTEST_SKIP() << "a preloaded shim cannot come before the sanitizer's runtime";
    WriterTest::SetUp();
    fs::create_directories(dir_ / "bin");
    spit(dir_ / "bin/dot",
         "#!/bin/sh\ncat >/dev/null\n"
         "printf '<svg xmlns=\"http://www.w3.org/2000/svg\"><g class=\"node\"/></svg>\\n'\n");
    fs::permissions(dir_ / "bin/dot", fs::perms::owner_all);
  }
  [[nodiscard]] std::string base_environment() const override {
    const char* path = std::getenv("PATH");
    return "PATH=" + (dir_ / "bin").string() + ":" + (path ? path : "/usr/bin:/bin");
  }
};

}  // namespace precon::test
