// precon generate-tracks TASK "STEPS" -o TRACK.csv: a synthetic hand-tracking
// log of a teacher doing STEPS in the task's scene.
#include <iostream>
#include <limits>

#include "apps/precon/cli_common.hpp"
#include "formats/task_file/scene_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/util/error.hpp"
#include "task/scene.hpp"
#include "tools/track_gen.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// The most --max-frames may raise the limit to: a billion frames are some
// 40 GB of frames, past any machine precon runs on, but not past a count.
constexpr std::uint64_t kMaxFramesCeiling = 1'000'000'000;

struct GenerateTracksOptions {
  std::string task;
  std::string steps;
  std::string output;
  TrackOptions track;
};

void run_generate_tracks(const GenerateTracksOptions& opt) {
  Task task = load_sensing_task(opt.task);
  Scene scene = load_scene(opt.task, task.catalogue);
  std::vector<Step> steps = parse_steps(opt.steps, Location{"STEPS", 1, 1});
  if (steps.empty()) {
    throw InputError("STEPS is empty: expected steps such as \"F(1) St(1)\"");
  }
  std::vector<Frame> frames = generate_track(scene, steps, opt.track);
  write_file_atomically(opt.output, format_track(frames), &std::cout);
  double seconds = frames.empty() ? 0.0 : frames.back().t;
  report_written(opt.output, "generated " + std::to_string(frames.size()) + " frames (" +
                                 std::to_string(static_cast<long long>(seconds + 0.5)) +
                                 " s) of " + count_noun(steps.size(), "step") + ": " +
                                 opt.output + "\n");
}

}  // namespace

void add_generate_tracks_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateTracksOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate-tracks", "Draw a synthetic hand-tracking log of a demonstration");
  cmd->add_option("TASK", opt->task, "YAML task file with the catalogue and the scene")
      ->required();
  cmd->add_option("STEPS", opt->steps, "The demonstration, e.g. \"F(1) Su(1) St(1)\"")
      ->required();
  cmd->add_option("--noise", opt->track.noise,
                  "Standard deviation of the Gaussian jitter per axis (metres)")
      ->check(real_number(0, 1))
      ->capture_default_str();
  cmd->add_option("--dropout", opt->track.dropout,
                  "Probability that a frame is dropped, in [0, 1)")
      ->capture_default_str();
  cmd->add_option(
         "--seed", opt->track.seed,
         "Seed of the jitter and the dropped frames (default 0; docs/cli.md, \"Seeds\")")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))
      ->capture_default_str();
  cmd->add_option("--rate", opt->track.rate, "Frames per second")->capture_default_str();
  cmd->add_option("--speed", opt->track.speed, "Hand speed between objects (m/s)")
      ->check(real_number(0.01, 100))
      ->capture_default_str();
  cmd->add_option("--dwell", opt->track.dwell,
                  "Seconds at each object (0: twice the scene's min_contact)")
      ->check(real_number(0, 600))
      ->capture_default_str();
  cmd->add_option("--max-frames", opt->track.max_frames,
                  "Refuse a track of more frames than this (counted before any is made)")
      ->check(whole_number(1, kMaxFramesCeiling))
      ->capture_default_str();
  cmd->add_option("-o,--output", opt->output, "Tracking log to write (CSV)")->required();
  cmd->callback([opt] { run_generate_tracks(*opt); });
}

}  // namespace precon::cli
