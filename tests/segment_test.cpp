// Segmentation of hand-tracking logs: the scene, the CSV reader, the contact
// rules and each hand-written hazard log (tests/data/tracks/README.md).
#include "task/segment.hpp"

#include <gtest/gtest.h>

#include "formats/task_file/scene_file.hpp"
#include "precon/formats/task_file.hpp"
#include "task/scene.hpp"
#include "tests/test_support.hpp"
#include "tools/track_gen.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

std::string tracks_dir() { return test::source_dir() + "/tests/data/tracks/"; }

Scene hazard_scene() {
  std::string path = tracks_dir() + "hazards.yaml";
  return load_scene(path, load_task(path).catalogue);
}

Scene kitchen_scene() {
  std::string path = test::source_dir() + "/examples/nao-kitchen.yaml";
  return load_scene(path, load_task(path).catalogue);
}

std::string steps_of(const std::vector<SensedStep>& steps) {
  std::vector<Step> plain;
  for (const auto& s : steps) plain.push_back(s.step);
  return format_steps(plain);
}

std::string segment_log(const std::string& name) {
  std::string path = tracks_dir() + name;
  return steps_of(segment(hazard_scene(), read_track(read_file(path), path)));
}

// The error a call throws, as "FILE:LINE:COL: message".
template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

Scene scene_of(const std::string& yaml) {
  Task task = parse_task_yaml(yaml, "t.yaml");
  return parse_scene(yaml, "t.yaml", task.catalogue);
}

const char* kTask =
    "behaviors:\n"
    "  F: {amounts: [1, 2]}\n"
    "  St: {}\n"
    "demonstrations: [F(1) St(1)]\n";

TEST(Scene, ReadsObjectsKnobsAndDefaults) {
  Scene scene =
      scene_of(std::string(kTask) +
               "scene:\n"
               "  objects:\n"
               "    bowl: {at: [0.1, 0.2], radius: 0.05, behavior: F, amount: 2}\n"
               "    pot: {at: [0.3, 0.2, 0.1], radius: 0.1, behavior: St}\n");
  EXPECT_EQ(scene.min_contact, kDefaultMinContact);
  EXPECT_EQ(scene.hysteresis, kDefaultHysteresis);
  EXPECT_EQ(scene.max_gap, kDefaultMaxGap);
  ASSERT_EQ(scene.objects.size(), 2u);
  EXPECT_EQ(scene.objects[0].name, "bowl");
  EXPECT_EQ(scene.objects[0].amount, Amount(2));
  EXPECT_FALSE(scene.objects[0].has_z);
  EXPECT_TRUE(scene.objects[1].has_z);
  EXPECT_EQ(scene.objects[1].amount, Amount(1));
  EXPECT_EQ(scene.object_for(Step{"F", Amount(2), {}}), &scene.objects[0]);
  EXPECT_EQ(scene.object_for(Step{"F", Amount(1), {}}), nullptr);
  // The default home is outside every object.
  for (const auto& o : scene.objects)
    EXPECT_GT(distance_to(o, scene.home, true), scene.exit_radius(o));
}

TEST(Scene, ErrorsPointAtTheValue) {
  std::string base = std::string(kTask) + "scene:\n  objects:\n";
  EXPECT_EQ(error_of([&] {
              (void)scene_of(base + "    b: {at: [0, 0], radius: 0.1, behavior: X}\n");
            }),
            "t.yaml:7:44: unknown behavior 'X' (the catalogue has: F, St)");
  EXPECT_EQ(error_of([&] {
              (void)scene_of(
                  base + "    b: {at: [0, 0], radius: 0.1, behavior: F, amount: 3}\n");
            }),
            "t.yaml:7:55: amount 3 is not allowed for F (allowed: 1, 2)");
  EXPECT_EQ(error_of([&] {
              (void)scene_of(base + "    b: {at: [0], radius: 0.1, behavior: F}\n");
            }),
            "t.yaml:7:13: expected a position [x, y] or [x, y, z] in metres");
  EXPECT_EQ(error_of([&] {
              (void)scene_of(base + "    b: {at: [0, 0], radius: -1, behavior: F}\n");
            }),
            "t.yaml:7:29: radius must be greater than 0");
  EXPECT_EQ(error_of([&] {
              (void)scene_of(std::string(kTask) + "scene:\n  min_contact: soon\n");
            }),
            "t.yaml:6:16: expected min_contact (a number), got 'soon'");
  EXPECT_EQ(error_of([&] { (void)scene_of(kTask); }),
            "t.yaml:1:1: the task file has no 'scene' block (docs/sensing.md)");
  EXPECT_EQ(error_of([&] {
              (void)scene_of(base + "    b: {at: [0, 0], radius: 0.1, behavior: F}\n" +
                             "  home: [0.05, 0]\n");
            }),
            "t.yaml:8:9: home lies within object 'b': it must be outside every object");
}

TEST(TrackReader, ReadsColumnsByNameAndIgnoresExtras) {
  auto frames =
      read_track("# comment\nconf, y ,t,x\n0.9,2,0.5,1\n\n0.8,4,1.5,3\n", "l.csv");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].t, 1.5);
  EXPECT_EQ(frames[1].at[0], 3);
  EXPECT_EQ(frames[1].at[1], 4);
  EXPECT_FALSE(frames[1].has_z);
  EXPECT_EQ(frames[1].where.line, 5);
  auto with_z = read_track("t,x,y,z\r\n0,1,2,3\r\n", "l.csv");
  ASSERT_EQ(with_z.size(), 1u);
  EXPECT_TRUE(with_z[0].has_z);
  EXPECT_EQ(with_z[0].at[2], 3);
}

TEST(TrackReader, BadLogsGiveLineAndColumn) {
  EXPECT_EQ(error_of([] { (void)read_track("t,x,y\n0,0,0\n0.1,0, nan\n", "l.csv"); }),
            "l.csv:3:8: expected a number for 'y', got 'nan'");
  EXPECT_EQ(error_of([] { (void)read_track("t,x,y\n0,0,0\n0.1,0\n", "l.csv"); }),
            "l.csv:3:6: expected a value for column 'y' (the header has 3 columns), "
            "the line has 2");
  EXPECT_EQ(error_of([] { (void)read_track("t,x,x,y\n", "l.csv"); }),
            "l.csv:1:5: column 'x' appears twice");
  EXPECT_EQ(error_of([] { (void)read_track("", "l.csv"); }),
            "l.csv:1:1: empty tracking log: expected a header line t,x,y[,z] and frames");
  EXPECT_EQ(error_of([] { (void)read_track("t,x,y\n1,0,0\n0.5,0,0\n", "l.csv"); }),
            "l.csv:3:1: time 0.5 goes back from the previous frame's 1 (line 2): frames "
            "must be in strictly increasing time");
}

TEST(Segmenter, RejectsTimeThatDoesNotIncrease) {
  Segmenter segmenter(hazard_scene());
  (void)segmenter.push(Frame{1.0, {0, 0, 0}, false, {}});
  EXPECT_THROW((void)segmenter.push(Frame{1.0, {0, 0, 0}, false, {}}), Error);
  EXPECT_THROW((void)segmenter.push(Frame{0.5, {0, 0, 0}, false, {}}), Error);
}

TEST(Segmenter, ContactOfMinContactIsAStepShorterIsNot) {
  Scene scene = hazard_scene();
  auto dwell = [&](double seconds) {
    std::vector<Frame> frames;
    for (int i = 0; i * 0.1 <= seconds + 1e-9; ++i)
      frames.push_back(Frame{i * 0.1, {0, 0, 0}, false, {}});
    return steps_of(segment(scene, frames));
  };
  EXPECT_EQ(dwell(1.2), "A(1)");
  EXPECT_EQ(dwell(0.8), "");
}

TEST(Segmenter, ThreeDimensionalObjectsUseTheHandsHeight) {
  Scene scene = scene_of(std::string(kTask) +
                         "scene:\n  objects:\n"
                         "    shelf: {at: [0, 0, 0.5], radius: 0.1, behavior: St}\n");
  std::vector<Frame> low, high;
  for (int i = 0; i < 20; ++i) {
    low.push_back(Frame{i * 0.1, {0, 0, 0}, true, {}});
    high.push_back(Frame{i * 0.1, {0, 0, 0.5}, true, {}});
  }
  EXPECT_EQ(steps_of(segment(scene, low)), "");
  EXPECT_EQ(steps_of(segment(scene, high)), "St(1)");
}

TEST(Hazards, EdgeJitterIsOneContact) {
  EXPECT_EQ(segment_log("edge-jitter.csv"), "A(1)");
}
TEST(Hazards, PassOverMakesNoStep) { EXPECT_EQ(segment_log("pass-over.csv"), "B(1)"); }
TEST(Hazards, ShortGapsKeepTheContact) { EXPECT_EQ(segment_log("gap.csv"), "A(1) A(1)"); }
TEST(Hazards, OverlapGoesToTheNearestWithHysteresis) {
  EXPECT_EQ(segment_log("overlap.csv"), "B(1) C(1)");
}
TEST(Hazards, BadTimestampsAreErrorsAtTheirLine) {
  EXPECT_NE(
      error_of([] { (void)segment_log("backwards.csv"); }).find("backwards.csv:7:1: "),
      std::string::npos);
  EXPECT_NE(
      error_of([] { (void)segment_log("repeated.csv"); }).find("repeated.csv:6:1: "),
      std::string::npos);
}

TEST(Hazards, HysteresisIsWhatHoldsTheEdgeJitter) {
  // With a gap limit below the rim's 0.2 s absences, only the hysteresis keeps
  // the contact; without it the rim flickers into short contacts, no step.
  Scene scene = hazard_scene();
  scene.max_gap = 0.15;
  std::string path = tracks_dir() + "edge-jitter.csv";
  auto frames = read_track(read_file(path), path);
  EXPECT_EQ(steps_of(segment(scene, frames)), "A(1)");
  scene.hysteresis = 0;
  EXPECT_EQ(steps_of(segment(scene, frames)), "");
}

// Live: the steps a Segmenter gives frame by frame are, at every frame, the
// offline steps recognized up to that frame's time.
TEST(Live, AgreesWithOfflineFrameByFrame) {
  Scene scene = kitchen_scene();
  auto steps = parse_steps("F(1) Su(1) St(1) St(1) CC(1)");
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto frames = generate_track(scene, steps, TrackOptions{0.01, 0.1, seed});
    auto offline = segment(scene, frames);
    Segmenter live(scene);
    std::vector<SensedStep> so_far;
    for (const Frame& frame : frames) {
      for (auto& s : live.push(frame)) {
        EXPECT_EQ(s.recognized, frame.t);
        so_far.push_back(s);
      }
      std::size_t expected = 0;
      while (expected < offline.size() && offline[expected].recognized <= frame.t)
        ++expected;
      ASSERT_EQ(so_far.size(), expected) << "at t=" << frame.t;
    }
    for (auto& s : live.finish()) so_far.push_back(s);
    EXPECT_EQ(steps_of(so_far), steps_of(offline));
    EXPECT_EQ(steps_of(offline), format_steps(steps));
  }
}

}  // namespace
}  // namespace precon
