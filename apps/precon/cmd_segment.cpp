// precon segment TRACK.csv --task TASK: a hand-tracking log becomes a
// demonstration in step notation. With TRACK "-" it reads frames from stdin
// as they arrive and prints each step the moment it is recognized.
#include <cerrno>
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "formats/json/json.hpp"
#include "formats/task_file/scene_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/util/error.hpp"
#include "task/scene.hpp"
#include "task/segment.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

nlohmann::json sensed_step_json(const SensedStep& s) {
  return {{"step", format_step(s.step.behavior, s.step.amount)},
          {"behavior", s.step.behavior},
          {"amount", amount_json(s.step.amount)},
          {"object", s.object},
          {"start", s.start},
          {"end", s.end},
          {"recognized", s.recognized}};
}

std::string steps_text(const std::vector<SensedStep>& steps) {
  std::vector<Step> plain;
  for (const auto& s : steps) plain.push_back(s.step);
  return format_steps(plain);
}

void segment_offline(const Scene& scene, const std::string& path, Format format) {
  std::vector<Frame> frames = read_track(read_file(path), path);
  std::vector<SensedStep> steps = segment(scene, frames);
  if (format == Format::json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : steps) list.push_back(sensed_step_json(s));
    nlohmann::json out = {{"track", path},
                          {"frames", frames.size()},
                          {"demonstration", steps_text(steps)},
                          {"steps", list}};
    emit(out.dump(2) + "\n");
  } else {
    emit(steps_text(steps) + "\n");
  }
}

// One line per step, flushed at once: a text step, or a JSON object per line.
void print_live(const std::vector<SensedStep>& steps, Format format) {
  for (const auto& s : steps) {
    std::cout << (format == Format::json ? sensed_step_json(s).dump()
                                         : format_step(s.step.behavior, s.step.amount))
              << '\n';
  }
  if (!steps.empty()) emit("");  // flushed, and checked
}

// A frame line is short: one longer than 1 MiB (`segment - < /dev/zero`) is
// bad input, found before it fills memory. A live stream has no total limit.
constexpr std::size_t kMaxFrameLine = std::size_t{1} << 20;

bool read_frame_line(std::istream& in, std::string& line, std::size_t number) {
  line.clear();
  for (int c; (c = in.get()) != std::char_traits<char>::eof();) {
    if (c == '\n') return true;
    if (line.size() == kMaxFrameLine) {
      throw InputError("line longer than 1 MiB: expected one frame t,x,y[,z] per line",
                       Location{"<stdin>", static_cast<int>(number), 1});
    }
    line.push_back(static_cast<char>(c));
  }
  if (in.bad()) throw SystemError("<stdin>", "cannot read", EIO);
  return !line.empty();
}

void segment_live(const Scene& scene, Format format) {
  TrackReader reader("<stdin>");
  Segmenter segmenter(scene);
  std::size_t number = 1;
  for (std::string line; read_frame_line(std::cin, line, number); ++number) {
    if (auto frame = reader.read_line(line)) print_live(segmenter.push(*frame), format);
  }
  reader.finish();
  print_live(segmenter.finish(), format);
}

struct SegmentOptions {
  std::string track;
  std::string task;
  Format format = Format::text;
};

void run_segment(const SegmentOptions& opt) {
  Task task = load_sensing_task(opt.task);
  Scene scene = load_scene(opt.task, task.catalogue);
  if (opt.track == "-") {
    segment_live(scene, opt.format);
  } else {
    segment_offline(scene, opt.track, opt.format);
  }
}

}  // namespace

void add_segment_command(CLI::App& app) {
  auto opt = std::make_shared<SegmentOptions>();
  CLI::App* cmd = app.add_subcommand(
      "segment", "Turn a hand-tracking log (CSV t,x,y[,z]) into a demonstration");
  cmd->add_option("TRACK", opt->track,
                  "Tracking log (CSV); '-' reads frames live from stdin")
      ->required();
  cmd->add_option("--task", opt->task, "YAML task file with the catalogue and the scene")
      ->required();
  add_format_option(*cmd, opt->format, {Format::text, Format::json});
  cmd->callback([opt] { run_segment(*opt); });
}

}  // namespace precon::cli
