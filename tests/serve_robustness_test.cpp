// `precon serve` under abuse (issue 7), as a separate process: over-long
// lines rejected without being held, and frames from a tracker recorded as
// helper steps (serve_soak_test.cpp: under load).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "precon/formats/task_file.hpp"
#include "serve/protocol.hpp"
#include "tests/child_process.hpp"
#include "tests/sanitizers.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

using nlohmann::json;

TEST(ServeLimits, ALineOverOneMebibyteIsRejectedAndTheSessionCarriesOn) {
  test::ChildProcess serve({"serve", test::example_path("robot-1")});
  std::thread writer([&] {
    serve.write_line(R"j({"op": "next", "pad": ")j" + std::string(3 << 20, 'x') +
                     R"j("})j");
    serve.write_line(R"j({"op": "next"})j");
    serve.close_input();
  });
  std::string first;
  std::string second;
  ASSERT_TRUE(serve.read_line(first));
  ASSERT_TRUE(serve.read_line(second));
  writer.join();
  EXPECT_EQ(json::parse(first)["ok"], false);
  EXPECT_NE(first.find("longer than 1 MiB"), std::string::npos);
  EXPECT_EQ(json::parse(second)["step"]["behavior"], "F");
  EXPECT_EQ(serve.wait(), 0);
}

TEST(ServeLimits, TheLineReaderNeverHoldsMoreThanTheLimit) {
  std::istringstream in(std::string(5000, 'a') + "\nshort\n" + std::string(10, 'b'));
  std::string line;
  EXPECT_EQ(read_request_line(in, line, 1000), LineRead::too_long);
  EXPECT_LE(line.capacity(), 1000u);
  EXPECT_EQ(read_request_line(in, line, 1000), LineRead::line);
  EXPECT_EQ(line, "short");
  EXPECT_EQ(read_request_line(in, line, 1000), LineRead::line);  // last line, no newline
  EXPECT_EQ(line, std::string(10, 'b'));
  EXPECT_EQ(read_request_line(in, line, 1000), LineRead::end);
}

TEST(ServeFrames, TrackedFramesBecomeHelperStepsInTheSession) {
  std::string task = test::source_dir() + "/examples/nao-kitchen.yaml";
  std::string track = testing::TempDir() + "/serve_frames.csv";
  std::string command = std::string(PRECON_BINARY) + " generate-tracks " + task +
                        " \"F(1) Su(1)\" --seed 3 -o " + track;
  ASSERT_EQ(std::system(command.c_str()), 0);
  test::ChildProcess serve({"serve", task});
  std::ifstream csv(track);
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> sensed;
  std::string reply;
  for (std::string row; std::getline(csv, row);) {
    std::istringstream fields(row);
    std::string t, x, y;
    std::getline(fields, t, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    serve.write_line(R"j({"op": "frame", "t": )j" + t + R"j(, "x": )j" + x +
                     R"j(, "y": )j" + y + "}");
    ASSERT_TRUE(serve.read_line(reply));
    json j = json::parse(reply);
    ASSERT_EQ(j["ok"], true) << reply;
    for (const auto& s : j["steps"]) sensed.push_back(s["behavior"].get<std::string>());
  }
  serve.write_line(R"j({"op": "frames_end"})j");
  ASSERT_TRUE(serve.read_line(reply));
  json end = json::parse(reply);
  for (const auto& s : end["steps"]) sensed.push_back(s["behavior"]);
  EXPECT_EQ(sensed, (std::vector<std::string>{"F", "Su"}));
  serve.write_line(R"j({"op": "state"})j");
  ASSERT_TRUE(serve.read_line(reply));
  json state = json::parse(reply);
  EXPECT_EQ(state["outcome"], "in_progress") << reply;
  // A frame back in time is rejected and changes nothing.
  serve.write_line(R"j({"op": "frame", "t": 0, "x": 0, "y": 0})j");
  ASSERT_TRUE(serve.read_line(reply));
  EXPECT_EQ(json::parse(reply)["ok"], false) << reply;
  serve.write_line(R"j({"op": "state"})j");
  std::string after;
  ASSERT_TRUE(serve.read_line(after));
  EXPECT_EQ(json::parse(after)["history"], state["history"]);
  EXPECT_EQ(serve.wait(), 0);
}

}  // namespace
}  // namespace precon
