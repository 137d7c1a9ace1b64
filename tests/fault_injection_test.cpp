// Fault injection (docs/robustness.md, "Files"): a preloaded shim
// (tests/fault_injection/fault_shim.c) makes the n-th write, fsync, close,
// rename or file creation under out/ fail, for every n up to the last one a
// command makes (for demo, which repeats one writer 21 times, a sample), for
// every command that writes files. No failure may leave
// a damaged file, a temporary file or a lock behind, or exit 0.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "tests/fault_injection/writers.hpp"

namespace precon::test {
namespace {

const char* const kCalls[] = {"open", "write", "fsync", "close", "rename"};

std::map<std::string, long> read_counts(const fs::path& file) {
  std::map<std::string, long> counts;
  std::istringstream in(slurp(file));
  std::string name;
  long n = 0;
  while (in >> name >> n) counts[name] = n;
  return counts;
}

class FaultInjection : public ShimTest, public ::testing::WithParamInterface<Writer> {
 protected:
  [[nodiscard]] std::string shim_environment(const std::string& more) const {
    return base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM + " FAULT_PATH=" + out() +
           " " + more;
  }
};

TEST_P(FaultInjection, EveryFailedCallLeavesOldOrNewFilesAndExitsNonZero) {
  const Writer& w = GetParam();
  FolderState new_files = new_state(w);
  FolderState old_files = old_state(w);
  ASSERT_FALSE(new_files.empty());

  fs::path counts_file = dir_ / "counts.txt";
  Finished counted = run_precon(
      dir_, args_of(w), shim_environment("FAULT_COUNT_FILE=" + counts_file.string()));
  ASSERT_EQ(counted.code(), 0) << counted.err;
  EXPECT_EQ(snapshot(out()), new_files) << "the shim changed what is written";
  std::map<std::string, long> counts = read_counts(counts_file);
  // Durability: each replaced file is flushed, and so is its folder.
  EXPECT_GE(counts["fsync"], 2) << "no fsync of the file and of its folder";
  EXPECT_GE(counts["rename"], 1);

  int runs = 0;
  for (const char* call : kCalls) {
    for (long n = 1; n <= counts[call]; ++n) {
      // demo writes 21 reports through the same writer, each run learning
      // and executing every scenario: its first two, middle and last two
      // calls of each kind.
      long last = counts[call];
      if (w.name == "demo" && n > 2 && n != last / 2 && n < last - 1) continue;
      restore(out(), old_files);
      Finished f = run_precon(dir_, args_of(w),
                              shim_environment(std::string("FAULT_CALL=") + call +
                                               " FAULT_N=" + std::to_string(n)));
      ++runs;
      std::string what = w.name + ": " + call + " #" + std::to_string(n) + " failed";
      ASSERT_TRUE(f.exited()) << what << ": crashed: " << f.err;
      EXPECT_NE(f.code(), 0) << what << " and precon exited 0";
      EXPECT_NE(f.err.find("No space left on device"), std::string::npos)
          << what << ": the message does not say why: " << f.err;
      EXPECT_EQ(check_old_or_new(snapshot(out()), old_files, new_files), "") << what;
      // Before the rename nothing may have changed; only the folder's fsync
      // comes after it (the new file is whole there, the exit code says it
      // may not be on disk). Files replaced together are all written before
      // the first rename: only a later rename's failure leaves one replaced.
      bool later_rename = std::string(call) == "rename" && n > 1;
      if (std::string(call) != "fsync" && !later_rename && w.target != "") {
        EXPECT_EQ(snapshot(out()), old_files) << what << ": the target changed";
      }
    }
  }
  EXPECT_GE(runs, 5);
}

INSTANTIATE_TEST_SUITE_P(Writers, FaultInjection, ::testing::ValuesIn(writers()),
                         [](const auto& info) { return info.param.name; });

// Standard output: every failed write and the failed close of stdout (a
// file here) make the command fail, with the reason.
class FaultInjectionStdout : public ShimTest {};

TEST_F(FaultInjectionStdout, EveryFailedWriteOrCloseOfStdoutFails) {
  for (const std::string& args : std::vector<std::string>{
           std::string("generate -a 20 -n 3000"), "learn " + in() + "/small.txt -o -",
           "run " + in() + "/small.txt", "graph " + in() + "/small.txt --format dot",
           "explain " + in() + "/log.txt", "demo"}) {
    fs::path counts_file = dir_ / "counts.txt";
    std::string shim = base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM +
                       " FAULT_PATH=/nowhere FAULT_STDOUT=1";
    Finished counted =
        run_precon(dir_, args, shim + " FAULT_COUNT_FILE=" + counts_file.string());
    ASSERT_EQ(counted.code(), 0) << args << ": " << counted.err;
    std::map<std::string, long> counts = read_counts(counts_file);
    EXPECT_EQ(counts["close"], 1) << args << ": stdout is not closed (and checked)";
    for (const char* call : {"write", "close"}) {
      for (long n = 1; n <= counts[call]; ++n) {
        Finished f = run_precon(
            dir_, args, shim + " FAULT_CALL=" + call + " FAULT_N=" + std::to_string(n));
        std::string what = args + ": " + call + " #" + std::to_string(n) + " failed";
        ASSERT_TRUE(f.exited()) << what << ": crashed: " << f.err;
        EXPECT_EQ(f.code(), 2) << what;
        // (A summary on stderr may come first: with -o - it goes there.)
        EXPECT_TRUE(f.err.ends_with(
            "precon: write error on standard output: No space left on device\n"))
            << what << ": " << f.err;
        EXPECT_LE(std::count(f.err.begin(), f.err.end(), '\n'),
                  args.ends_with("-o -") ? 2 : 1)
            << what << ": " << f.err;
      }
    }
  }
}

// Links and long names, with the shim: it refuses to follow a link as a
// kernel with fs.protected_symlinks does, and slows a write down to see its
// temporary file.
class LinksAndNames : public ShimTest {};

// Issue 35, item 2: precon has the kernel follow a symbolic link (an O_PATH
// open), never follows one itself, so the kernel's refusal is the answer:
// here the shim's, as a kernel with fs.protected_symlinks refuses root
// another user's link in a shared sticky folder (this machine may have the
// rule off: FileSafety.AnotherUsersLinkInASharedStickyFolderIsNotFollowed).
TEST_F(LinksAndNames, TheKernelsRefusalToFollowALinkIsTheAnswer) {
  std::string victim = in() + "/victim.txt";
  auto [shared, link, planted] = plant_sticky_link(out(), victim);
  Finished f = run_precon(dir_, "learn " + in() + "/small.txt -o " + link,
                          base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM +
                              " FAULT_PATH=" + out() + " FAULT_CALL=follow FAULT_N=1" +
                              " FAULT_ERRNO=" + std::to_string(EACCES));
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err, refused_link_message(link, planted));
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));
  // The link alone (a snapshot follows it):
  EXPECT_EQ(std::distance(fs::directory_iterator(shared), fs::directory_iterator()), 1)
      << "a temporary file or lock was left";
  // Where the kernel follows it, the link's target is what is replaced.
  Finished followed = run_precon(dir_, "learn " + in() + "/small.txt -o " + link, "");
  EXPECT_EQ(followed.code(), 0) << followed.err;
  EXPECT_NE(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));
}

// A dangling link's target is made through the link, by the kernel, when
// the write starts; a write that then fails removes it again: the link
// dangles as it did.
TEST_F(LinksAndNames, AFailedWriteThroughADanglingLinkRemovesTheTargetItMade) {
  fs::create_directories(out() + "/real");
  std::string link = out() + "/m.json";
  fs::create_symlink("real/new.json", link);
  Finished f = run_precon(dir_, "learn " + in() + "/small.txt -o " + link,
                          base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM +
                              " FAULT_PATH=" + out() + " FAULT_CALL=fsync FAULT_N=1");
  EXPECT_EQ(f.code(), 2);
  EXPECT_EQ(f.err, link + ": cannot flush the file to disk: No space left on device\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_FALSE(fs::exists(out() + "/real/new.json")) << "the target made was left";
  EXPECT_TRUE(fs::is_empty(out() + "/real")) << "a temporary file was left";
  EXPECT_FALSE(fs::exists(link + ".lock"));
}

// A temporary file of a long name left by a killed writer is known by its
// fitted name, and removed by the next writer of that name only.
TEST_F(LinksAndNames, ALongNamesLeftTemporaryIsRemovedByItsNextWriter) {
  std::string target = out() + "/" + std::string(250, 'm') + ".json";
  // What a writer killed while writing leaves: its temporary, by the name
  // a writer makes (read from the one this writer makes, slowed down).
  Precon slow(dir_, "learn " + in() + "/small.txt -o " + target,
              base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM +
                  " FAULT_PATH=" + out() + " FAULT_DELAY_US=200000");
  std::string temporary;
  for (int tries = 0; tries < 400 && temporary.empty(); ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (const auto& entry : fs::directory_iterator(out())) {
      std::string entry_name = entry.path().filename().string();
      if (entry_name.find(".tmp.") != std::string::npos) temporary = entry_name;
    }
  }
  ASSERT_FALSE(temporary.empty()) << "no temporary file seen";
  ::kill(slow.pid(), SIGKILL);
  (void)slow.wait();
  EXPECT_LE(temporary.size(), 255u);
  ASSERT_TRUE(fs::exists(out() + "/" + temporary));
  for (const auto& entry : fs::directory_iterator(out()))
    if (entry.path().filename().string().ends_with(".lock")) fs::remove(entry.path());
  Finished next = run_precon(dir_, "learn " + in() + "/small.txt -o " + target, "");
  ASSERT_EQ(next.code(), 0) << next.err;
  EXPECT_EQ(next.err, "precon: removed " + out() + "/" + temporary +
                          ", left by an interrupted write of " + target + "\n");
  EXPECT_EQ(snapshot(out()).size(), 1u);
}

}  // namespace
}  // namespace precon::test
