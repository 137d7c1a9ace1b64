// precon segment, generate-tracks and learn --tracks, run as processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "precon/formats/task_file.hpp"
#include "tests/child_process.hpp"
#include "tests/cli_support.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

namespace fs = std::filesystem;

using Result = test::CliResult;

class SensingCli : public test::CliTest {
 protected:
  static std::string kitchen() {
    return test::source_dir() + "/examples/nao-kitchen.yaml";
  }
  static std::string hazards() { return tracks() + "hazards.yaml"; }
  static std::string tracks() { return test::source_dir() + "/tests/data/tracks/"; }

  // Generates a track of `steps` into `name`.
  std::string generate(
      const std::string& steps, const std::string& name,
      const std::string& options = "--noise 0.01 --dropout 0.1 --seed 3") {
    Result r = run("generate-tracks " + kitchen() + " \"" + steps + "\" " + options +
                   " -o " + path(name));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return path(name);
  }
};

TEST_F(SensingCli, GeneratedTrackSegmentsBackToItsSteps) {
  std::string track = generate("F(1) Su(1) St(1) St(1) St(1) St(1) CC(1)", "t.csv");
  Result r = run("segment " + track + " --task " + kitchen());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "F(1) Su(1) St(1) St(1) St(1) St(1) CC(1)\n");
}

TEST_F(SensingCli, JsonGivesEachStepWithTimesAndObject) {
  std::string track = generate("Su(1) St(1)", "t.csv");
  Result r = run("segment " + track + " --task " + kitchen() + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["demonstration"], "Su(1) St(1)");
  ASSERT_EQ(out["steps"].size(), 2u);
  EXPECT_EQ(out["steps"][0]["step"], "Su(1)");
  EXPECT_EQ(out["steps"][0]["behavior"], "Su");
  EXPECT_EQ(out["steps"][0]["amount"], 1);
  EXPECT_EQ(out["steps"][0]["object"], "sugar_bowl");
  EXPECT_EQ(out["steps"][1]["object"], "mixing_bowl");
  EXPECT_LT(out["steps"][0]["start"].get<double>(), out["steps"][0]["end"].get<double>());
  EXPECT_LT(out["steps"][0]["end"].get<double>(), out["steps"][1]["start"].get<double>());
  EXPECT_GE(out["steps"][1]["end"].get<double>() - out["steps"][1]["start"].get<double>(),
            1.0);
  EXPECT_GT(out["frames"].get<int>(), 0);
}

TEST_F(SensingCli, HazardLogsGiveTheDocumentedResults) {
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"edge-jitter.csv", "A(1)\n"},
      {"pass-over.csv", "B(1)\n"},
      {"gap.csv", "A(1) A(1)\n"},
      {"overlap.csv", "B(1) C(1)\n"}};
  for (const auto& [log, steps] : expected) {
    Result r = run("segment " + tracks() + log + " --task " + hazards());
    EXPECT_EQ(r.exit_code, 0) << log << ": " << r.err;
    EXPECT_EQ(r.out, steps) << log;
  }
}

TEST_F(SensingCli, BadLogsExitTwoWithFileLineColumn) {
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"backwards.csv", "backwards.csv:7:1: "},
      {"repeated.csv", "repeated.csv:6:1: "},
      {"bad-number.csv", "bad-number.csv:3:5: "},
      {"missing-column.csv", "missing-column.csv:3:9: "},
      {"no-header.csv", "no-header.csv:1:1: "}};
  for (const auto& [log, where] : expected) {
    Result r = run("segment " + tracks() + log + " --task " + hazards());
    EXPECT_EQ(r.exit_code, 2) << log;
    EXPECT_EQ(r.out, "") << log;
    EXPECT_NE(r.err.find(tracks() + where), std::string::npos) << log << ": " << r.err;
  }
}

TEST_F(SensingCli, BadSceneExitsTwoWithItsLocation) {
  std::ofstream(path("task.yaml"))
      << "behaviors:\n  F: {}\ndemonstrations: [F(1)]\nscene:\n  objects:\n"
         "    bowl: {at: [0, 0], radius: 0.1, behavior: G}\n";
  std::ofstream(path("t.csv")) << "t,x,y\n0,0,0\n";
  Result r = run("segment " + path("t.csv") + " --task " + path("task.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path("task.yaml") + ":6:47: unknown behavior 'G'"),
            std::string::npos)
      << r.err;
}

TEST_F(SensingCli, LiveModePrintsTheSameStepsAsOffline) {
  std::string track = generate("CC(1) St(1) F(1) Su(1)", "t.csv");
  Result offline = run("segment " + track + " --task " + kitchen() + " --format json");
  Result live = run("segment - --task " + kitchen() + " --format json", track);
  ASSERT_EQ(offline.exit_code, 0) << offline.err;
  ASSERT_EQ(live.exit_code, 0) << live.err;
  auto steps = nlohmann::json::parse(offline.out)["steps"];
  std::istringstream lines(live.out);
  std::size_t i = 0;
  for (std::string line; std::getline(lines, line); ++i) {
    ASSERT_LT(i, steps.size());
    EXPECT_EQ(nlohmann::json::parse(line), steps[i]);
  }
  EXPECT_EQ(i, steps.size());
}

// Each step arrives while the stream is still open: the moment a frame lets
// it be recognized, not at the end of the input.
TEST_F(SensingCli, LiveModePrintsEachStepAsSoonAsItIsRecognized) {
  std::string track = generate("F(1) St(1)", "t.csv", "--seed 1");
  Result offline = run("segment " + track + " --task " + kitchen() + " --format json");
  ASSERT_EQ(offline.exit_code, 0) << offline.err;
  double first_recognized =
      nlohmann::json::parse(offline.out)["steps"][0]["recognized"].get<double>();
  test::ChildProcess child({"segment", "-", "--task", kitchen()});
  std::istringstream csv(test::read_text(track));
  std::string line;
  std::getline(csv, line);
  child.write_line(line);  // the header
  while (std::getline(csv, line)) {
    child.write_line(line);
    if (std::stod(line.substr(0, line.find(','))) >= first_recognized) break;
  }
  std::string step;
  ASSERT_TRUE(child.read_line(step));
  EXPECT_EQ(step, "F(1)");
  while (std::getline(csv, line)) child.write_line(line);
  child.close_input();
  EXPECT_EQ(child.read_all(), "St(1)\n");
  EXPECT_EQ(child.wait(), 0);
}

TEST_F(SensingCli, LearningFromTracksGivesTheTypedModel) {
  for (const std::string id : {"robot-2a", "robot-7"}) {
    std::string task = test::example_path(id);
    std::string args = "learn " + task + " --tracks";
    int index = 0;
    for (const auto& demo : load_task(task).demonstrations) {
      std::string name = id + "-" + std::to_string(index) + ".csv";
      generate(format_steps(demo.steps), name,
               "--noise 0.01 --dropout 0.1 --seed " + std::to_string(++index));
      args += " " + path(name);
    }
    // The robot scenarios have no scene: use the kitchen's with their demonstrations.
    std::string with_scene = path(id + ".yaml");
    std::ofstream(with_scene) << test::read_text(task) << "scene:\n"
                              << test::read_text(kitchen()).substr(
                                     test::read_text(kitchen()).find("scene:\n") + 7);
    args = "learn " + with_scene + args.substr(args.find(" --tracks"));
    Result sensed = run(args + " -o " + path("sensed.json"));
    ASSERT_EQ(sensed.exit_code, 0) << sensed.err;
    Result typed = run("learn " + task + " -o " + path("typed.json"));
    ASSERT_EQ(typed.exit_code, 0) << typed.err;
    EXPECT_EQ(test::read_text(path("sensed.json")), test::read_text(path("typed.json")))
        << id;
  }
}

TEST_F(SensingCli, LearnRejectsATrackWithoutSteps) {
  Result r = run("learn " + hazards() + " --tracks " + tracks() + "pass-over.csv " +
                 tracks() + "edge-jitter.csv -o " + path("m.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(path("still.csv")) << "t,x,y\n0,1,1\n1,1,1\n";
  r = run("learn " + hazards() + " --tracks " + path("still.csv") + " -o " +
          path("n.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no step recognized"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("n.json")));
}

TEST_F(SensingCli, GenerateTracksRejectsAStepWithoutAnObject) {
  Result r = run("generate-tracks " + kitchen() + " \"F(1) St(3)\" -o " + path("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("STEPS:1:6: no object in the scene makes St(3)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("t.csv")));
}

// Issue 35, item 10: exit 2 with the flags that lower the count (it ended in
// "internal error: out of memory", exit 1); --max-frames raises the limit.
TEST_F(SensingCli, GenerateTracksRefusesATrackPastTheFrameLimit) {
  Result r = run("generate-tracks " + kitchen() +
                 " \"F(1) Su(1) St(1) CC(1)\" --rate 1000 --dwell 600 -o " + path("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("frames per second), more than the limit of 2000000: lower the "
                       "--rate, the dwell time or the steps, or raise the --max-frames"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(path("t.csv")));
  r = run("generate-tracks " + kitchen() + " \"F(1) Su(1)\" --max-frames 10 -o " +
          path("t.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("more than the limit of 10:"), std::string::npos) << r.err;
  r = run("generate-tracks " + kitchen() + " \"F(1) Su(1)\" --max-frames 1000 -o " +
          path("t.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(SensingCli, GenerateTracksIsDeterministic) {
  std::string a = generate("F(1) Su(1)", "a.csv");
  std::string b = generate("F(1) Su(1)", "b.csv");
  EXPECT_EQ(test::read_text(a), test::read_text(b));
  EXPECT_EQ(test::read_text(a).rfind("t,x,y\n", 0), 0u);
}

}  // namespace
}  // namespace precon
