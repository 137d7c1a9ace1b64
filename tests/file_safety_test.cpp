// What precon promises about the files it writes and reads
// (docs/robustness.md, "Files"): a checked stdout, special targets written
// through, symbolic links followed, modes kept, locks, temporary files that
// cannot be hijacked and are cleaned up, input limits, a timeout for `dot`.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/types.h>

#include <atomic>

#include "tests/fault_injection/writers.hpp"
#include "util/files.hpp"

namespace precon::test {
namespace {

class FileSafety : public WriterTest {
 protected:
  Finished run(const std::string& args, const std::string& environment = "") const {
    return run_precon(dir_, args, environment);
  }
  // Runs `precon ARGS` through the shell (redirections allowed).
  Finished shell(const std::string& args) const {
    fs::path out = dir_ / "shell.out";
    fs::path err = dir_ / "shell.err";
    std::string command = std::string(PRECON_BINARY) + " " + args + " 2>" + err.string();
    if (args.find('>') == std::string::npos) command += " >" + out.string();
    Finished f;
    f.status = std::system(command.c_str());
    f.out = slurp(out);
    f.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return f;
  }
  std::string model() const { return out() + "/m.json"; }
  std::string learn_args() const { return "learn " + in() + "/small.txt -o " + model(); }
};

// --- standard output -------------------------------------------------------

TEST_F(FileSafety, AFullStdoutFailsEveryCommandWithTheReason) {
  for (const std::string& args : std::vector<std::string>{
           std::string("generate -a 20 -n 3000"), "generate -a 20 -n 3000 --format yaml",
           "run " + in() + "/small.txt", "explain " + in() + "/small.txt",
           "graph " + in() + "/small.txt", "learn " + in() + "/small.txt -o -",
           "learn " + in() + "/small.txt -o " + model(), "help", "--help", "run --help",
           "--version"}) {
    Finished f = shell(args + " >/dev/full");
    ASSERT_TRUE(WIFEXITED(f.status)) << args;
    EXPECT_EQ(WEXITSTATUS(f.status), 2) << args << ": " << f.err;
    EXPECT_EQ(f.err, "precon: write error on standard output: No space left on device\n")
        << args;
  }
}

TEST_F(FileSafety, DashIsStdoutAndTheSummaryGoesToStderr) {
  Finished to_stdout = run("learn " + in() + "/small.txt -o -");
  ASSERT_EQ(to_stdout.code(), 0) << to_stdout.err;
  ASSERT_EQ(run(learn_args()).code(), 0);
  EXPECT_EQ(to_stdout.out, slurp(model()));
  EXPECT_NE(to_stdout.err.find("learned"), std::string::npos) << to_stdout.err;
  EXPECT_FALSE(fs::exists(fs::path("-")));
  Finished generated = run("generate -a 5 -n 10 -o -");
  EXPECT_EQ(generated.out, run("generate -a 5 -n 10").out);
}

// --- special targets -----------------------------------------------------------

// Device nodes of the test's own (as root): a precon that replaced them
// must not take the machine's /dev/null with it. Otherwise /dev/null itself,
// which a user cannot replace.
TEST_F(FileSafety, DevNullAndDevFullAreWrittenThroughNeverReplaced) {
  std::string null = "/dev/null";
  std::string full = "/dev/full";
  if (::geteuid() == 0) {
    null = out() + "/null";
    full = out() + "/full";
    ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
    ASSERT_EQ(::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  }
  Finished to_null = run("learn " + in() + "/small.txt -o " + null);
  EXPECT_EQ(to_null.code(), 0) << to_null.err;
  struct stat info {};
  ASSERT_EQ(::stat(null.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << null << " was replaced";
  EXPECT_FALSE(fs::exists(null + ".lock"));
  Finished to_full = run("learn " + in() + "/small.txt -o " + full);
  EXPECT_EQ(to_full.code(), 2);
  EXPECT_EQ(to_full.err, full + ": cannot write file: No space left on device\n");
  ASSERT_EQ(::stat(full.c_str(), &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << full << " was replaced";
}

TEST_F(FileSafety, AFifoIsWrittenThroughAndStaysAFifo) {
  std::string fifo = out() + "/pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  // Both ends open before precon runs (its output fits the pipe's buffer):
  // a precon that replaced the FIFO fails the test instead of hanging it.
  int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  ASSERT_GE(writer, 0);
  Finished f = run("generate -a 5 -n 10 -o " + fifo);
  ::close(writer);
  std::string received;
  char buffer[4096];
  for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;)
    received.append(buffer, static_cast<std::size_t>(n));
  ::close(reader);
  EXPECT_EQ(f.code(), 0) << f.err;
  EXPECT_EQ(received, run("generate -a 5 -n 10").out);
  struct stat info {};
  ASSERT_EQ(::lstat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode)) << "the FIFO was replaced by a file";
  EXPECT_EQ(snapshot(out()).size(), 0u) << "a temporary file or lock was left";
}

TEST_F(FileSafety, ADirectoryTargetIsBadInput) {
  fs::create_directories(out() + "/d");
  Finished f = run("learn " + in() + "/small.txt -o " + out() + "/d");
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err, out() + "/d: is a directory; expected a file\n");
}

// --- symbolic links ----------------------------------------------------------

TEST_F(FileSafety, ASymbolicLinkIsFollowedAndItsTargetReplacedAtomically) {
  fs::create_directories(out() + "/real");
  spit(out() + "/real/m.json", "old\n");
  fs::create_symlink("real/m.json", model());
  Finished f = run(learn_args());
  ASSERT_EQ(f.code(), 0) << f.err;
  EXPECT_TRUE(fs::is_symlink(model())) << "the link was replaced by a file";
  EXPECT_EQ(slurp(out() + "/real/m.json"), run("learn " + in() + "/small.txt -o -").out);
  FolderState left = snapshot(out());
  EXPECT_EQ(left.size(), 1u) << "a temporary file or lock was left";
  // A dangling link: its target is created.
  fs::create_symlink("real/new.json", out() + "/dangling.json");
  ASSERT_EQ(run("learn " + in() + "/small.txt -o " + out() + "/dangling.json").code(), 0);
  EXPECT_TRUE(fs::is_symlink(out() + "/dangling.json"));
  EXPECT_TRUE(fs::is_regular_file(out() + "/real/new.json"));
}

// A symbolic link planted where a temporary file of a predictable name
// (TARGET.tmp, TARGET.tmp.PID for the next PIDs) would be cannot redirect
// the write to the file it points to.
TEST_F(FileSafety, APlantedSymbolicLinkCannotRedirectTheWrite) {
  std::string victim = in() + "/victim.txt";
  spit(victim, "precious\n");
  long next_pid = std::stol(slurp("/proc/sys/kernel/ns_last_pid"));
  fs::create_symlink(victim, model() + ".tmp");
  for (long pid = next_pid; pid < next_pid + 200; ++pid)
    fs::create_symlink(victim, model() + ".tmp." + std::to_string(pid));
  ASSERT_EQ(run(learn_args()).code(), 0);
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_FALSE(fs::is_symlink(model()));
}

// Issue 35, item 2: in a shared sticky folder, another user's link is not
// followed when the system says so (fs.protected_symlinks), root or not:
// precon has the kernel follow links, so the kernel's rule holds (followed
// by hand, `learn -o shared/m.json` as root overwrote the link's target).
// Only where the machine has the rule on: it is global (a user namespace
// does not keep it apart), and a test must not change it for everyone. The
// fault shim refuses as such a kernel would everywhere
// (FollowRefused.TheKernelsRefusalToFollowIsTheAnswer).
TEST_F(FileSafety, AnotherUsersLinkInASharedStickyFolderIsNotFollowed) {
  if (::geteuid() != 0) GTEST_SKIP() << "planting another user's link needs root";
  if (slurp("/proc/sys/fs/protected_symlinks") != "1\n")
    GTEST_SKIP() << "fs.protected_symlinks is off on this machine";
  std::string victim = in() + "/victim.txt";
  auto [shared, link, planted] = plant_sticky_link(out(), victim);
  ASSERT_TRUE(planted);
  // What the shell's own write meets:
  ASSERT_NE(std::system(("echo overwritten 2>/dev/null > " + link).c_str()), 0);
  Finished f = run("learn " + in() + "/small.txt -o " + link);
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err, refused_link_message(link, true));
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));
  // The link alone (a snapshot follows it):
  EXPECT_EQ(std::distance(fs::directory_iterator(shared), fs::directory_iterator()), 1)
      << "a temporary file or lock was left";
}

// --- descriptors named by path ---------------------------------------------------

// Issue 35, item 5: a descriptor named by path is written as it is, never
// replaced: `-o /dev/stdout >> a.log` appends to a.log (it replaced it,
// exit 0), /dev/stderr, /dev/fd/N and /proc/self/fd/N alike; the summary
// stays out of it; into a pipe it goes into the pipe (it failed on a lock
// file in /proc); a closed descriptor is the system's error.
TEST_F(FileSafety, ADescriptorNamedByPathIsWrittenInPlaceNeverReplaced) {
  const std::string model_text = run("learn " + in() + "/small.txt -o -").out;
  ASSERT_FALSE(model_text.empty());
  const std::string log = out() + "/a.log";
  const std::string err = dir_.string() + "/err.txt";
  struct Case {
    std::string target;
    std::string redirections;
  };
  for (const Case& c : {Case{"/dev/stdout", ">> " + log + " 2> " + err},
                        Case{"/dev/stderr", "2>> " + log + " > " + err},
                        Case{"/dev/fd/3", "3>> " + log + " > " + err + " 2>&1"},
                        Case{"/proc/self/fd/1", ">> " + log + " 2> " + err}}) {
    spit(log, "before\n");
    struct stat before {};
    ASSERT_EQ(::stat(log.c_str(), &before), 0);
    std::string command = std::string(PRECON_BINARY) + " learn " + in() +
                          "/small.txt -o " + c.target + " " + c.redirections;
    int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << c.target;
    EXPECT_EQ(WEXITSTATUS(status), 0) << c.target << ": " << slurp(err);
    EXPECT_EQ(slurp(log), "before\n" + model_text) << c.target;
    struct stat after {};
    ASSERT_EQ(::stat(log.c_str(), &after), 0);
    EXPECT_EQ(after.st_ino, before.st_ino) << c.target << ": a.log was replaced";
    EXPECT_NE(slurp(err).find("learned"), std::string::npos) << c.target;
    EXPECT_EQ(snapshot(out()).size(), 1u) << c.target << ": a temporary file or lock";
  }
  std::string piped = dir_.string() + "/piped.txt";
  std::string status_file = dir_.string() + "/status.txt";
  std::string command = "{ " + std::string(PRECON_BINARY) + " learn " + in() +
                        "/small.txt -o /dev/stdout 2> " + err + "; echo $? > " +
                        status_file + "; } | cat > " + piped;
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(slurp(status_file), "0\n") << slurp(err);
  EXPECT_EQ(slurp(piped), model_text);
  Finished closed = shell("learn " + in() + "/small.txt -o /dev/fd/9 9>&-");
  EXPECT_EQ(WEXITSTATUS(closed.status), 2);
  EXPECT_EQ(closed.err, "/dev/fd/9: cannot write file: Bad file descriptor\n");
}

// --- long names --------------------------------------------------------------------

// Issue 35, item 16: a name as long as the file system takes (255 bytes) is
// written; the temporary file's and the lock's names keep the name's start
// and a hash of all of it (they were 21 and 5 bytes longer: over 234 bytes
// the write failed). Two long names with one start have two locks.
TEST_F(FileSafety, ANameAsLongAsTheFileSystemTakesIsWritten) {
  const std::string model_text = run("learn " + in() + "/small.txt -o -").out;
  for (std::size_t length : {234u, 235u, 250u, 251u, 255u}) {
    std::string target = out() + "/" + std::string(length - 5, 'm') + ".json";
    Finished f = run("learn " + in() + "/small.txt -o " + target);
    ASSERT_EQ(f.code(), 0) << length << ": " << f.err;
    EXPECT_EQ(slurp(target), model_text) << length;
    EXPECT_EQ(snapshot(out()).size(), 1u) << length << ": a temporary file or lock";
    // Its lock, held, is found by the next writer (a fitted name is stable).
    FileLock held(target);
    std::size_t locks = 0;
    for (const auto& entry : fs::directory_iterator(out())) {
      std::string name = entry.path().filename().string();
      if (!name.ends_with(".lock")) continue;
      ++locks;
      EXPECT_LE(name.size(), 255u);
      EXPECT_EQ(name.substr(0, 200), std::string(200, 'm'));
    }
    EXPECT_EQ(locks, 1u) << length;
    Finished second = run("learn " + in() + "/small.txt -o " + target);
    EXPECT_EQ(second.code(), 2) << length;
    EXPECT_NE(second.err.find(".lock: another precon (process "), std::string::npos)
        << second.err;
    // Another long name with the same first 240 bytes: another lock.
    if (length == 255) {
      std::string sibling =
          out() + "/" + std::string(length - 5, 'm').replace(245, 5, "nnnnn") + ".json";
      Finished other = run("learn " + in() + "/small.txt -o " + sibling);
      EXPECT_EQ(other.code(), 0) << other.err;
    }
    fs::remove(target);
  }
}

// Many writers of one file at once: each either writes its whole output or
// fails on the lock; none shares another's temporary file.
TEST_F(FileSafety, WritersAtOnceNeverMixTheirOutput) {
  std::vector<std::string> outputs;
  std::vector<std::unique_ptr<Precon>> writers;
  for (int seed = 0; seed < 8; ++seed) {
    outputs.push_back(run("generate -a 20 -n 2000 --seed " + std::to_string(seed)).out);
  }
  for (int seed = 0; seed < 8; ++seed) {
    writers.push_back(std::make_unique<Precon>(
        dir_, "generate -a 20 -n 2000 --seed " + std::to_string(seed) + " -o " + model(),
        "PRECON_UNUSED=1"));
  }
  int wrote = 0;
  for (auto& w : writers) {
    Finished f = w->wait();
    EXPECT_TRUE(f.code() == 0 || (f.code() == 2 && f.err.find(".lock: another precon") !=
                                                       std::string::npos))
        << f.err;
    wrote += f.code() == 0 ? 1 : 0;
  }
  EXPECT_GE(wrote, 1);
  std::string written = slurp(model());
  EXPECT_NE(std::find(outputs.begin(), outputs.end(), written), outputs.end())
      << "the file is no writer's whole output";
  EXPECT_EQ(snapshot(out()).size(), 1u);
}

// --- modes and owners ----------------------------------------------------------

TEST_F(FileSafety, AReplacedFileKeepsItsModeAndANewOneFollowsTheUmask) {
  spit(model(), "old\n");
  fs::permissions(model(), fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(run(learn_args()).code(), 0);
  EXPECT_EQ(fs::status(model()).permissions(),
            fs::perms::owner_read | fs::perms::owner_write);
  fs::remove(model());
  Finished f = shell("learn " + in() + "/small.txt -o " + model() + " >/dev/null");
  ASSERT_EQ(WEXITSTATUS(f.status), 0);
  mode_t mask = ::umask(0);
  ::umask(mask);
  EXPECT_EQ(static_cast<mode_t>(fs::status(model()).permissions()),
            static_cast<mode_t>(0666 & ~mask));
}

TEST_F(FileSafety, AReplacedFileKeepsItsOwnerWhenRunAsRoot) {
  if (::geteuid() != 0) GTEST_SKIP() << "only root can give a file to someone else";
  spit(model(), "old\n");
  ASSERT_EQ(::chown(model().c_str(), 4321, 4322), 0);
  ASSERT_EQ(run(learn_args()).code(), 0);
  struct stat info {};
  ASSERT_EQ(::stat(model().c_str(), &info), 0);
  EXPECT_EQ(info.st_uid, 4321u);
  EXPECT_EQ(info.st_gid, 4322u);
}

// --- locks and what a killed writer left ----------------------------------------

// Held by a process that is running (this test's: a lock whose process is
// gone is taken over, tests/cli_messages_test.cpp).
TEST_F(FileSafety, AHeldLockIsAClearErrorAndIsNotBroken) {
  spit(model(), "old\n");
  const std::string pid = std::to_string(::getpid());
  spit(model() + ".lock", pid + "\n");
  Finished f = run(learn_args());
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err, model() + ".lock: another precon (process " + pid + ") is writing " +
                       model() +
                       "; if none is running, one was killed while writing: remove " +
                       model() + ".lock and try again\n");
  EXPECT_EQ(slurp(model()), "old\n");
  EXPECT_TRUE(fs::exists(model() + ".lock")) << "someone else's lock was removed";
  fs::remove(model() + ".lock");
  EXPECT_EQ(run(learn_args()).code(), 0);
  EXPECT_FALSE(fs::exists(model() + ".lock")) << "the lock was not released";
}

TEST_F(FileSafety, ATemporaryFileLeftByAKilledWriterIsRemovedAndSaid) {
  std::string stale = model() + ".tmp.0123456789abcdef";
  spit(stale, "half a model");
  spit(out() + "/other.json.tmp.0123456789abcdef", "another file's");
  Finished f = run(learn_args());
  ASSERT_EQ(f.code(), 0) << f.err;
  EXPECT_EQ(f.err, "precon: removed " + stale + ", left by an interrupted write of " +
                       model() + "\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(out() + "/other.json.tmp.0123456789abcdef"));
}

// --- reading ---------------------------------------------------------------------

TEST_F(FileSafety, StdinFromADirectoryIsBadInput) {
  for (const std::string& command : std::vector<std::string>{
           std::string("run -"), "check " + in() + "/small.txt --file -"}) {
    Finished f = shell(command + " < " + in());
    EXPECT_EQ(WEXITSTATUS(f.status), 2) << command;
    EXPECT_EQ(f.err, "<stdin>: is a directory; expected a file\n") << command;
  }
}

TEST_F(FileSafety, AnInputPastTheLimitIsBadInputNamingIt) {
  std::string log = in() + "/log.txt";
  Finished by_environment = run("run " + log, "PRECON_MAX_INPUT_BYTES=1K");
  EXPECT_EQ(by_environment.code(), 2);
  EXPECT_EQ(by_environment.err,
            log +
                ": larger than the input limit of 1 KiB (raise it with --max-input-size "
                "or PRECON_MAX_INPUT_BYTES)\n");
  Finished by_flag = run("--max-input-size 1000 learn " + log + " -o " + model());
  EXPECT_EQ(by_flag.code(), 2);
  EXPECT_NE(by_flag.err.find("input limit of 1000 bytes"), std::string::npos)
      << by_flag.err;
  EXPECT_FALSE(fs::exists(model()));
  EXPECT_EQ(run("--max-input-size 1G run " + log).code(), 0);
  Finished bad = run("run " + log, "PRECON_MAX_INPUT_BYTES=lots");
  EXPECT_EQ(bad.code(), 2);
  EXPECT_NE(bad.err.find("PRECON_MAX_INPUT_BYTES: expected a size"), std::string::npos);
  EXPECT_EQ(run("--max-input-size 0 run " + log).code(), 2);
}

// Endless inputs end with a clear message (exit 2) at the input limit, never
// with an exhausted memory or disk. A small limit keeps each read short; the
// default limit is the same code path with a larger number (its message is
// checked above). A hang is caught by the test's timeout, not timed here.
TEST_F(FileSafety, EndlessInputsEndWithTheLimit) {
  std::string task = in() + "/small.txt";
  for (const std::string& command : std::vector<std::string>{
           std::string("--max-input-size 16M run /dev/zero"),
           "--max-input-size 16M explain /dev/zero",
           "--max-input-size 16M check " + task + " --file /dev/zero",
           "--max-input-size 16M run - < /dev/zero",
           "--max-input-size 16M learn /dev/zero -o " + model()}) {
    Finished f = shell(command);
    ASSERT_TRUE(WIFEXITED(f.status)) << command;
    EXPECT_EQ(WEXITSTATUS(f.status), 2) << command << ": " << f.err;
    EXPECT_NE(f.err.find("larger than the input limit of 16 MiB"), std::string::npos)
        << command << ": " << f.err;
  }
  EXPECT_FALSE(fs::exists(model()));
  for (const std::string& command :
       std::vector<std::string>{"--max-input-size 16M check " + task + " --file -",
                                "--max-input-size 16M run -"}) {
    fs::path err = dir_ / "yes.err";
    int status = std::system(("yes | " + std::string(PRECON_BINARY) + " " + command +
                              " >/dev/null 2>" + err.string())
                                 .c_str());
    EXPECT_EQ(WEXITSTATUS(status), 2) << command;
    EXPECT_NE(slurp(err).find("<stdin>: larger than the input limit of 16 MiB"),
              std::string::npos)
        << command << ": " << slurp(err);
  }
  Finished frames = shell("segment - --task " + source_dir() +
                          "/examples/nao-kitchen.yaml < /dev/zero");
  EXPECT_EQ(WEXITSTATUS(frames.status), 2) << frames.err;
  EXPECT_NE(frames.err.find("<stdin>:1:1: line longer than 1 MiB"), std::string::npos)
      << frames.err;
}

// --- a hung dot ------------------------------------------------------------------

TEST_F(FileSafety, AHungDotIsStoppedAfterTheTimeout) {
  fs::create_directories(dir_ / "bin");
  spit(dir_ / "bin/dot", "#!/bin/sh\nsleep 600\n");
  fs::permissions(dir_ / "bin/dot", fs::perms::owner_all);
  std::string path_env = "PATH=" + (dir_ / "bin").string() + ":" + std::getenv("PATH");
  // Were dot not stopped, the test would outlast its ctest timeout (300 s).
  Finished f = run("graph " + in() + "/small.txt --format svg -o " + out() + "/g.svg",
                   path_env + " PRECON_DOT_TIMEOUT=1");
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err,
            "dot: did not finish drawing the graphs in 1 s and was stopped "
            "(PRECON_DOT_TIMEOUT=SECONDS waits longer)\n");
  EXPECT_EQ(snapshot(out()).size(), 0u);
  // The script's `sleep` was stopped with it (its process group).
  Finished left = shell("bash -c 'pgrep -f \"^sleep 600$\" >/dev/null && echo left' >" +
                        (dir_ / "left.txt").string());
  EXPECT_EQ(slurp(dir_ / "left.txt"), "");
  Finished bad = run("graph " + in() + "/small.txt --format svg",
                     path_env + " PRECON_DOT_TIMEOUT=soon");
  EXPECT_EQ(bad.code(), 2);
  EXPECT_NE(bad.err.find("PRECON_DOT_TIMEOUT: expected a number of seconds"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace precon::test
