// Killed while writing (docs/robustness.md, "Files"): every writing command,
// its writes slowed down by the shim (short writes, a pause each) so that a
// signal lands in the middle of one, is sent SIGKILL, SIGINT, SIGTERM or
// SIGHUP at random moments. Its target is always the old or the new file,
// whole; after a catchable signal no temporary file and no lock is left and
// the exit status is the signal's; after SIGKILL the next write says that
// the lock was left, and once it is removed cleans up and succeeds.
#include <gtest/gtest.h>

#include <random>

#include "tests/fault_injection/writers.hpp"

namespace precon::test {
namespace {

bool has_temporary(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

class KillDuringWrite : public ShimTest, public ::testing::WithParamInterface<Writer> {
 protected:
  [[nodiscard]] std::string slow() const {
    return base_environment() + " LD_PRELOAD=" + PRECON_FAULT_SHIM + " FAULT_PATH=" + out() +
           " FAULT_SHORT=8192 FAULT_DELAY_US=1500";
  }
};

TEST_P(KillDuringWrite, TheTargetIsOldOrNewAndCatchableSignalsCleanUp) {
  const Writer& w = GetParam();
  FolderState new_files = new_state(w);
  FolderState old_files = old_state(w);
  std::mt19937 random(20261218);
  int in_the_middle = 0;
  for (int sig : {SIGKILL, SIGINT, SIGTERM, SIGHUP}) {
    for (int round = 0; round < (w.name == "demo" ? 2 : 6); ++round) {
      restore(out(), old_files);
      Precon p(dir_, args_of(w), slow());
      // Half the rounds wait for a temporary file, then a moment more; the
      // others strike at any time in the first half second.
      bool wait_for_write = round % 2 == 0;
      auto start = std::chrono::steady_clock::now();
      while (wait_for_write && !p.ended() && !has_temporary(out()) &&
             std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int>(
              0, wait_for_write ? 20000 : 500000)(random)));
      bool writing = has_temporary(out());
      if (writing) ++in_the_middle;
      ::kill(p.pid(), sig);
      Finished f = p.wait();
      std::string what = w.name + ", signal " + std::to_string(sig) + ", round " +
                         std::to_string(round) + (writing ? " (while writing)" : "");
      ASSERT_TRUE(f.signal() == sig || f.code() == 0)
          << what << ": status " << f.status << ": " << f.err;
      FolderState now = snapshot(out());
      EXPECT_EQ(check_old_or_new(now, old_files, new_files, sig == SIGKILL), "") << what;
      if (sig != SIGKILL) continue;
      // The next run: a lock left by the killed writer (whose flock went
      // with it) is taken over and said; the run cleans up and writes the
      // new files.
      bool locked = false;
      for (const auto& [name, file] : now) locked = locked || name.ends_with(".lock");
      // From the old files (learn --add reads its target), with what the
      // killed writer left beside them.
      for (const auto& [name, file] : old_files) spit(out() + "/" + name, file.content);
      Finished next = run_precon(dir_, args_of(w), base_environment());
      EXPECT_EQ(next.code(), 0) << what << ": " << next.err;
      EXPECT_EQ(snapshot(out()), new_files) << what << ": not cleaned up";
      if (locked) {
        EXPECT_NE(next.err.find("this write takes the lock over"), std::string::npos)
            << what << ": " << next.err;
      }
      bool temporaries = false;
      for (const auto& [name, file] : now)
        temporaries = temporaries || name.find(".tmp.") != std::string::npos;
      if (temporaries) {
        EXPECT_NE(next.err.find("left by an interrupted write"), std::string::npos)
            << what << ": " << next.err;
      }
    }
  }
  // Otherwise the test would prove nothing about writes cut short.
  EXPECT_GE(in_the_middle, w.name == "demo" ? 1 : 3) << w.name;
}

INSTANTIATE_TEST_SUITE_P(Writers, KillDuringWrite, ::testing::ValuesIn(writers()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace precon::test
