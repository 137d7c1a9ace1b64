// `precon serve` under load (issue 7), as a separate process: 100,000
// requests with flat memory (label `slow`).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/child_process.hpp"
#include "tests/sanitizers.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

// Resident memory of a process, in kB (Linux).
long resident_kb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// One cycle of requests: a whole execution of robot-1, a state query, and
// two malformed requests; every one gets exactly one reply.
const std::vector<std::string> kCycle = {
    R"j({"op": "reset"})j",
    R"j({"op": "next"})j",
    R"j({"op": "record", "step": "F(1)", "actor": "robot"})j",
    R"j({"op": "record", "step": "Su(1)", "actor": "helper"})j",
    R"j({"op": "record", "step": "CC(1)", "actor": "robot"})j",
    R"j({"op": "record", "step": "St(1)", "actor": "robot"})j",
    R"j({"op": "state"})j",
    R"j({"op": "record", "step": "F(1)",)j",
    R"j({"op": "fly"})j",
};

// 100,000 requests (11,111 whole executions): memory that grows with the
// requests shows within them; a million took ten times as long and found
// nothing more. Under a sanitizer, resident memory also holds the
// allocator's quarantine of freed blocks and wanders by more than the bound
// (CI saw +1.1 MB over 900,000 requests under ASan): there only the replies
// are checked, and LeakSanitizer, which makes the exit code non-zero, checks
// what is kept. (The label `slow` keeps it out of CI's sanitizer pass.)
TEST(ServeSoak, ManyRequestsWithFlatMemory) {
  constexpr std::size_t kRequests = 100'000;
  test::ChildProcess serve({"serve", test::example_path("robot-1")});
  std::thread writer([&] {
    for (std::size_t i = 0; i < kRequests; ++i)
      serve.write_line(kCycle[i % kCycle.size()]);
    serve.close_input();
  });
  std::size_t replies = 0;
  std::size_t failures = 0;
  std::size_t done = 0;
  long early = 0;
  std::string line;
  while (serve.read_line(line)) {
    ++replies;
    if (line.find(R"j("ok":false)j") != std::string::npos) ++failures;
    if (line.find(R"j("outcome":"done")j") != std::string::npos) ++done;
    if (replies == kRequests / 10) early = resident_kb(serve.pid());
    if (replies == kRequests - 1000 && !test::kSanitized) {
      long late = resident_kb(serve.pid());
      EXPECT_LT(late - early, 1024)
          << "memory grew from " << early << " kB to " << late << " kB";
    }
  }
  writer.join();
  EXPECT_EQ(serve.wait(), 0);
  EXPECT_EQ(replies, kRequests);
  const std::size_t cycles = kRequests / kCycle.size();
  EXPECT_GE(failures, 2 * cycles);
  EXPECT_GE(done, cycles);  // the St(1) record and the state reply
  EXPECT_GT(early, 0);
}

}  // namespace
}  // namespace precon
