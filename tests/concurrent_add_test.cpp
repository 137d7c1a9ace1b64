// Two `learn M --add X -o M` at once (issue 20, item 2): either both batches
// land (one ran after the other) or the second fails clearly, exit 2,
// because M.lock is held. Never both exit 0 with one batch lost.
#include <gtest/gtest.h>

#include <regex>

#include "tests/fault_injection/writers.hpp"

namespace precon::test {
namespace {

class ConcurrentAdd : public WriterTest {};

// The number of demonstrations a model file holds.
long demonstrations(const fs::path& scratch, const std::string& model) {
  // Into a scratch file: never -o /dev/null, which a broken precon run as
  // root would replace.
  Finished f =
      run_precon(scratch, "learn " + model + " -o " + (scratch / "count.json").string());
  std::smatch m;
  if (f.code() != 0 ||
      !std::regex_search(f.out, m, std::regex("from (\\d+) demonstrations")))
    return -1;
  return std::stol(m[1]);
}

TEST_F(ConcurrentAdd, BothBatchesLandOrTheSecondFailsOnTheLock) {
  std::string model = out() + "/m.json";
  spit(in() + "/x1.txt", slurp(in() + "/more.txt"));
  spit(in() + "/x2.txt", slurp(in() + "/more.txt") + slurp(in() + "/more.txt"));
  std::string args1 = "learn " + model + " --add " + in() + "/x1.txt -o " + model;
  std::string args2 = "learn " + model + " --add " + in() + "/x2.txt -o " + model;
  // Slowed writes (when the shim can be preloaded) make the two overlap.
  std::string environment = "PRECON_UNUSED=1";
  if (!kSanitized) {
    environment = std::string("LD_PRELOAD=") + PRECON_FAULT_SHIM +
                  " FAULT_PATH=" + out() + " FAULT_SHORT=8192 FAULT_DELAY_US=1000";
  }
  int overlapped = 0;
  for (int round = 0; round < 6; ++round) {
    fs::copy_file(in() + "/a.json", model, fs::copy_options::overwrite_existing);
    long base = demonstrations(dir_, model);
    ASSERT_EQ(base, 3000);
    Precon first(dir_, round % 2 == 0 ? args1 : args2, environment);
    Precon second(dir_, round % 2 == 0 ? args2 : args1, environment);
    Finished a = first.wait();
    Finished b = second.wait();
    long now = demonstrations(dir_, model);
    std::string what = "round " + std::to_string(round) + ": exits " +
                       std::to_string(a.code()) + " and " + std::to_string(b.code()) +
                       ", " + std::to_string(now) + " demonstrations\n" + a.err + b.err;
    ASSERT_TRUE(a.exited() && b.exited()) << what;
    if (a.code() == 0 && b.code() == 0) {
      EXPECT_EQ(now, base + 500 + 1000) << what << "a batch was lost";
      continue;
    }
    ++overlapped;
    ASSERT_TRUE(a.code() == 0 || b.code() == 0) << what;
    const Finished& failed = a.code() == 0 ? b : a;
    const Finished& landed = a.code() == 0 ? a : b;
    EXPECT_EQ(failed.code(), 2) << what;
    EXPECT_NE(failed.err.find(model + ".lock: another precon"), std::string::npos)
        << what;
    bool first_landed = &landed == &a;
    bool x1_landed = first_landed == (round % 2 == 0);
    EXPECT_EQ(now, base + (x1_landed ? 500 : 1000)) << what << "the batch that landed";
    EXPECT_FALSE(fs::exists(model + ".lock")) << what;
  }
  // Started together, they overlap (or the test proves nothing).
  EXPECT_GE(overlapped, 3);
}

}  // namespace
}  // namespace precon::test
