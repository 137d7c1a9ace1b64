// The track generator, and the round trip of the thesis's robot scenarios:
// generated tracks of each demonstration segment back to it, and learning
// from them gives the model learned from the typed demonstrations.
#include "tools/track_gen.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <limits>

#include "formats/task_file/scene_file.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "task/scene.hpp"
#include "task/segment.hpp"
#include "tests/test_support.hpp"

namespace precon {
namespace {

std::string kitchen_path() { return test::source_dir() + "/examples/nao-kitchen.yaml"; }

Scene kitchen_scene(const Catalogue& catalogue) {
  return load_scene(kitchen_path(), catalogue);
}

std::vector<std::string> robot_ids() {
  std::vector<std::string> ids;
  for (const auto& id : test::example_ids())
    if (id.rfind("robot-", 0) == 0) ids.push_back(id);
  return ids;
}

std::vector<Step> round_trip(const Scene& scene, const std::vector<Step>& steps,
                             const TrackOptions& options) {
  // Through the CSV text, as the command line does it.
  std::string csv = format_track(generate_track(scene, steps, options));
  std::vector<Step> out;
  for (const auto& s : segment(scene, read_track(csv, "gen.csv"))) out.push_back(s.step);
  return out;
}

TEST(BoxMuller, HasMeanZeroAndUnitVariance) {
  const int n = 20000;
  double sum = 0, squares = 0;
  for (int k = 0; k < n; ++k) {
    double z = box_muller(uniform01(7, 2 * k), uniform01(7, 2 * k + 1));
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    squares += z * z;
  }
  double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.05);
  EXPECT_NEAR(squares / n - mean * mean, 1.0, 0.05);
}

TEST(Uniform01, IsStrictlyInsideTheUnitInterval) {
  for (std::uint64_t k = 0; k < 10000; ++k) {
    double u = uniform01(3, k);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(GenerateTrack, IsDeterministicAndSeedDependent) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  auto steps = parse_steps("F(1) Su(1) St(1)");
  TrackOptions a{0.01, 0.1, 5};
  EXPECT_EQ(format_track(generate_track(scene, steps, a)),
            format_track(generate_track(scene, steps, a)));
  TrackOptions b = a;
  b.seed = 6;
  EXPECT_NE(format_track(generate_track(scene, steps, a)),
            format_track(generate_track(scene, steps, b)));
}

TEST(GenerateTrack, DropsAboutTheGivenShareOfFramesAndKeepsTimeIncreasing) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  auto steps = parse_steps("F(1) Su(1) CC(1) St(1)");
  auto all = generate_track(scene, steps, TrackOptions{0, 0, 1});
  auto kept = generate_track(scene, steps, TrackOptions{0, 0.1, 1});
  double share = 1.0 - static_cast<double>(kept.size()) / static_cast<double>(all.size());
  EXPECT_NEAR(share, 0.1, 0.03);
  for (std::size_t i = 1; i < kept.size(); ++i) ASSERT_LT(kept[i - 1].t, kept[i].t);
}

TEST(GenerateTrack, MovesAtTheGivenSpeed) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  TrackOptions o;
  auto frames = generate_track(scene, parse_steps("Su(1) St(1)"), o);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    double dx = frames[i].at[0] - frames[i - 1].at[0];
    double dy = frames[i].at[1] - frames[i - 1].at[1];
    double v = std::sqrt(dx * dx + dy * dy) * o.rate;
    ASSERT_LE(v, o.speed + 1e-9);
  }
}

TEST(GenerateTrack, RejectsStepsWithoutAnObjectAndBadOptions) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  EXPECT_THROW((void)generate_track(scene, parse_steps("St(2)"), {}), Error);
  EXPECT_THROW((void)generate_track(scene, parse_steps("F(1)"), TrackOptions{-1, 0, 0}),
               Error);
  EXPECT_THROW((void)generate_track(scene, parse_steps("F(1)"), TrackOptions{0, 1, 0}),
               Error);
}

// A bad option's error names it as a field, in words: the CLI spells it as
// its flag (issue 30, item 5).
TEST(GenerateTrack, ABadOptionIsAnInputErrorAboutItsField) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  auto field_of = [&](const TrackOptions& o) -> std::string {
    try {
      (void)generate_track(scene, parse_steps("F(1)"), o);
    } catch (const InputError& e) {
      EXPECT_EQ(e.message().rfind(e.field() + " must be", 0), 0u) << e.message();
      return e.field();
    }
    return "";
  };
  TrackOptions o;
  o.noise = -1;
  EXPECT_EQ(field_of(o), kNoiseField);
  o = TrackOptions{};
  o.dropout = 1;
  EXPECT_EQ(field_of(o), kDropoutField);
  o = TrackOptions{};
  o.rate = 5000;
  EXPECT_EQ(field_of(o), kRateField);
}

// Issue 35, item 10: 5,000 steps of 600 s at 1000 frames per second (three
// billion frames) ran out of memory; the count is refused before any frame
// is made, naming the limit and what lowers the count.
TEST(GenerateTrack, ATrackPastTheFrameLimitIsRefusedBeforeAnyFrameIsMade) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  std::string demonstration;
  for (int i = 0; i < 5000; ++i) demonstration += i % 2 ? " Su(1)" : " F(1)";
  TrackOptions o;
  o.rate = 1000;
  o.dwell = 600;
  try {
    (void)generate_track(scene, parse_steps(demonstration), o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.fields(), (std::vector<std::string>{kRateField, kMaxFramesField}));
    EXPECT_EQ(e.message().rfind("the track would have ", 0), 0u) << e.message();
    EXPECT_NE(e.message().find("frames per second), more than the limit of 2000000: "
                               "lower the frame rate, the dwell time or the steps, or "
                               "raise the frame limit"),
              std::string::npos)
        << e.message();
  }
}

// The limit is the frames made, dropped ones included (they are drawn): a
// track of exactly the limit is made, one frame more is refused.
TEST(GenerateTrack, TheFrameLimitCountsEveryFrameOfTheTrack) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  auto steps = parse_steps("F(1) Su(1)");
  TrackOptions o;
  o.dropout = 0.5;
  o.max_frames = std::numeric_limits<std::uint64_t>::max();
  std::size_t kept = generate_track(scene, steps, o).size();
  o.dropout = 0;
  const std::uint64_t frames = generate_track(scene, steps, o).size();
  EXPECT_LT(kept, frames);
  o.dropout = 0.5;
  o.max_frames = frames;
  EXPECT_EQ(generate_track(scene, steps, o).size(), kept);
  o.max_frames = frames - 1;
  EXPECT_THROW((void)generate_track(scene, steps, o), InputError);
  o.max_frames = 0;
  EXPECT_THROW((void)generate_track(scene, steps, o), InputError);
}

// Sugar to the mixing bowl crosses the flour and chocolate bowls: those
// pass-overs are no steps.
TEST(GenerateTrack, PassingOverOtherBowlsMakesNoStep) {
  Task task = load_task(kitchen_path());
  Scene scene = kitchen_scene(task.catalogue);
  auto steps = parse_steps("Su(1) St(1) Su(1)");
  EXPECT_EQ(round_trip(scene, steps, {}), steps);
}

TEST(RoundTrip, EveryRobotDemonstrationAtOneCentimetreAndTenPercentDropout) {
  auto ids = robot_ids();
  ASSERT_EQ(ids.size(), 7u);
  for (const auto& id : ids) {
    Task task = load_task(test::example_path(id));
    Scene scene = kitchen_scene(task.catalogue);
    for (const auto& demo : task.demonstrations) {
      for (double noise : {0.0, 0.005, 0.01}) {
        for (double dropout : {0.0, 0.1}) {
          for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            ASSERT_EQ(round_trip(scene, demo.steps, TrackOptions{noise, dropout, seed}),
                      demo.steps)
                << id << ": " << format_steps(demo.steps) << " noise " << noise
                << " dropout " << dropout << " seed " << seed;
          }
        }
      }
    }
  }
}

TEST(RoundTrip, LearningFromTracksGivesTheTypedModel) {
  for (const auto& id : robot_ids()) {
    Task typed = load_task(test::example_path(id));
    Scene scene = kitchen_scene(typed.catalogue);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      Task sensed = typed;
      sensed.demonstrations.clear();
      std::size_t index = 0;
      for (const auto& demo : typed.demonstrations) {
        auto frames = generate_track(scene, demo.steps,
                                     TrackOptions{0.01, 0.1, seed * 100 + index++});
        sensed.demonstrations.push_back(
            to_demonstration(segment(scene, frames), Location{"track.csv", 1, 1}));
      }
      validate(sensed);
      EXPECT_EQ(save_model(Model::learn(sensed)), save_model(Model::learn(typed)))
          << id << " seed " << seed;
    }
  }
}

RC_GTEST_PROP(RoundTrip, AnyKitchenDemonstrationSurvivesNoiseAndDropout, ()) {
  static const Task task = load_task(kitchen_path());
  static const Scene scene = kitchen_scene(task.catalogue);
  static const std::vector<std::string> kSteps = {"F(1)", "Su(1)", "CC(1)", "St(1)"};
  auto picks =
      *rc::gen::resize(8, rc::gen::nonEmpty(rc::gen::container<std::vector<std::size_t>>(
                              rc::gen::inRange<std::size_t>(0, kSteps.size()))));
  std::vector<Step> steps;
  for (std::size_t p : picks) steps.push_back(parse_step(kSteps[p]));
  const double noise = *rc::gen::inRange(0, 11) / 1000.0;
  const double dropout = *rc::gen::inRange(0, 11) / 100.0;
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  RC_ASSERT(round_trip(scene, steps, TrackOptions{noise, dropout, seed}) == steps);
}

}  // namespace
}  // namespace precon
