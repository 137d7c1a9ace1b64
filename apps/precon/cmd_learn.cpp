// precon learn TASK -o MODEL.json: save what was learned as a model file.
#include <iostream>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/log_options.hpp"
#include "apps/precon/progress_bar.hpp"
#include "formats/event_log/log_export.hpp"
#include "formats/task_file/scene_file.hpp"
#include "learn/merge.hpp"
#include "learn/unit_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/util/error.hpp"
#include "task/scene.hpp"
#include "task/segment.hpp"
#include "util/files.hpp"

namespace precon::cli {
namespace {

struct LearnOptions {
  LogInput log;
  std::string source;
  std::string output;
  std::vector<std::string> tracks;
  std::vector<std::string> add;
  std::string export_log;  // the demonstrations as XES or CSV (by extension)
  bool quiet = false;
};

// Checked before anything is read, so that a bad name writes nothing.
std::optional<LogFormat> export_format(const std::string& path) {
  if (path.empty()) return std::nullopt;
  auto format = log_format_of_path(path);
  if (!format)
    throw InputError("--export-log " + path +
                     ": expected a file name ending in .xes or .csv");
  return format;
}

void run_learn(const LearnOptions& opt) {
  std::optional<LogFormat> log_format = export_format(opt.export_log);
  if (log_format && opt.export_log == opt.output)
    throw InputError("--export-log " + opt.export_log + ": the same file as -o");
  // Taken before anything is read: with `learn M --add X -o M`, a second
  // writer of M would otherwise read the old M and lose this batch.
  FileLock lock(opt.output);
  // Learning has no natural count to show: its stages.
  ProgressBar progress("learn", "", 0, opt.quiet);
  progress.stage("reading and learning " + opt.source);
  std::shared_ptr<const Model> model;
  if (opt.tracks.empty()) {
    model = load(opt.source, opt.log);
  } else {
    Task task = load_sensing_task(opt.source);
    Scene scene = load_scene(opt.source, task.catalogue);
    task.demonstrations.clear();
    for (const auto& track : opt.tracks)
      task.demonstrations.push_back(demonstration_from_track(scene, track));
    validate(task);
    model = std::make_shared<const Model>(Model::learn(std::move(task)));
  }
  if (!opt.add.empty()) {
    Task task = model->build_task();
    for (const auto& path : opt.add) task = with_log_file(task, path, opt.log);
    model = std::make_shared<const Model>(Model::learn(std::move(task)));
  }
  warn_if_nothing_learned("learn", *model);
  warn_about_told_breaks("learn", *model);
  progress.stage("writing " + opt.output);
  // The model and the log are replaced together: a failure writing either
  // leaves both as they were.
  std::string saved = save_model_as(*model, opt.output);
  std::vector<FileContent> files{{opt.output, [&](std::ostream& out) { out << saved; }}};
  if (log_format) {
    files.push_back({opt.export_log, [&](std::ostream& out) {
                       write_demonstrations_log(*model, *log_format, out, model->parameters());
                     }});
  }
  write_files_atomically(files, &std::cout);
  progress.finish();
  report_written(opt.output, "learned " + std::to_string(model->units().size()) +
                                 " units from " +
                                 std::to_string(model->demonstration_count()) +
                                 " demonstrations: " + opt.output + "\n");
}

}  // namespace

void add_learn_command(CLI::App& app) {
  auto opt = std::make_shared<LearnOptions>();
  CLI::App* cmd = app.add_subcommand("learn", "Learn a task and save the model file");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  cmd->add_option("-o,--output", opt->output, "Model file to write (JSON; binary for a name ending in .bin)")->required();
  cmd->add_option("--tracks", opt->tracks,
                  "Hand-tracking logs (CSV), one per demonstration: they replace the "
                  "task's typed demonstrations, segmented with its scene "
                  "(docs/sensing.md)");
  cmd->add_option("--add", opt->add,
                  "More demonstrations to learn with TASK's (text, YAML task or model "
                  "file; repeatable): the result is exactly learning all at once");
  cmd->add_option("--export-log", opt->export_log,
                  "Also write the demonstrations learned from as an event log: XES or "
                  "CSV by the extension (.xes, .csv; docs/formats.md)");
  add_quiet_option(*cmd, opt->quiet);
  cmd->callback([opt] { run_learn(*opt); });
}

}  // namespace precon::cli
