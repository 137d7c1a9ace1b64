// Any input a command takes as TASK: a model file, a task file (YAML or
// text) or an event log, read by its name or as the options say.
#include "precon/formats/source.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <string_view>

#include "formats/binary/binary.hpp"
#include "learn/merge.hpp"
#include "precon/formats/event_log.hpp"
#include "precon/formats/model_file.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

// A model file: named .json, or JSON's first brace, or the binary form's
// first bytes (whatever its name).
bool looks_like_model_file(std::string_view text, const std::string& path) {
  if (path.ends_with(".json") || detail::is_binary_model_file(text)) return true;
  std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] == '{';
}

// A regular file mapped into memory, read-only, all its pages at once: a
// binary model file is read where it lies instead of copied first.
class MappedFile {
 public:
  explicit MappedFile(const InputFile& file)
      : size_(static_cast<std::size_t>(file.size())) {
    if (size_ == 0) return;
    void* at =
        ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, file.fd(), 0);
    if (at != MAP_FAILED) data_ = at;
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(data_, size_);
  }
  // Empty when it could not be mapped (then the file is read as any other).
  [[nodiscard]] std::string_view bytes() const {
    return data_ == nullptr ? std::string_view()
                            : std::string_view(static_cast<const char*>(data_), size_);
  }

 private:
  void* data_ = nullptr;
  std::size_t size_;
};

// The model of a binary model file at `path`, loaded from its mapping;
// nullptr for any other file (or one that cannot be mapped: a pipe).
std::shared_ptr<const Model> load_mapped_binary_model(const std::string& path) {
  if (path == "-") return nullptr;
  InputFile file(path);
  if (!file.regular()) return nullptr;
  // Its first bytes first: a log or a JSON file is read as before, unmapped.
  std::string magic(detail::kBinaryModelMagic.size(), '\0');
  if (::pread(file.fd(), magic.data(), magic.size(), 0) !=
          static_cast<::ssize_t>(magic.size()) ||
      !detail::is_binary_model_file(magic))
    return nullptr;
  MappedFile mapped(file);
  if (!detail::is_binary_model_file(mapped.bytes())) return nullptr;
  return std::make_shared<const Model>(load_model(mapped.bytes(), path));
}

// The model of a JSON model file named `path` (*.json), loaded from its
// mapping: copying 18 MB into fresh pages was a tenth of loading one. The
// model keeps no view of the text. nullptr when it cannot be mapped (a
// pipe, an empty file): then it is read as any other.
std::shared_ptr<const Model> load_mapped_json_model(const std::string& path) {
  if (path == "-" || !path.ends_with(".json")) return nullptr;
  InputFile file(path);
  if (!file.regular()) return nullptr;
  MappedFile mapped(file);
  if (mapped.bytes().empty()) return nullptr;
  return load_source_text(mapped.bytes(), path);
}

}  // namespace

std::shared_ptr<const Model> load_source(const std::string& path) {
  if (auto model = load_mapped_binary_model(path)) return model;
  if (auto model = load_mapped_json_model(path)) return model;
  return load_source_text(read_file(path), path);
}

std::shared_ptr<const Model> load_source(const std::string& path,
                                         const LogReadOptions& options,
                                         std::vector<LogWarning>* warnings) {
  InputFormat format = resolve_input_format(path, options);
  if (is_event_log_format(format)) {
    return std::make_shared<const Model>(
        Model::learn(read_event_log(path, options, warnings)));
  }
  if (options.format == InputFormat::automatic) return load_source(path);
  // Named explicitly: the file is read as that, whatever its name.
  std::string text = read_file(path);
  std::string name = path == "-" ? "<stdin>" : path;
  if (format == InputFormat::yaml)
    return std::make_shared<const Model>(Model::learn(parse_logged_yaml(text, name)));
  return std::make_shared<const Model>(Model::learn(parse_logged_text(text, name)));
}

std::shared_ptr<const Model> load_source_text(std::string_view text,
                                              const std::string& path) {
  bool is_model = looks_like_model_file(text, path);
  if (is_model) return std::make_shared<const Model>(load_model(text, path));
  try {
    if (has_yaml_extension(path))
      return std::make_shared<const Model>(Model::learn(parse_logged_yaml(text, path)));
    return std::make_shared<const Model>(Model::learn(parse_logged_text(text, path)));
  } catch (const InputError& e) {
    // Learning knows a demonstration's line, not the file's name.
    if (!e.where().file.empty() || e.where().line == 0) throw;
    throw InputError(e.message(), Location{path, e.where().line, e.where().column});
  }
}

Task with_file(const Task& task, const std::string& path) {
  std::string text = read_file(path);
  bool is_model = looks_like_model_file(text, path);
  if (is_model) return combine_tasks(task, load_model(text, path).build_task());
  if (has_yaml_extension(path)) return combine_tasks(task, parse_task_yaml(text, path));
  return with_demonstrations(task, parse_task_text(text, path).demonstrations);
}

Task with_file(const Task& task, const std::string& path, const LogReadOptions& options) {
  InputFormat format = resolve_input_format(path, options);
  if (!is_event_log_format(format)) {
    if (options.format == InputFormat::automatic) return with_file(task, path);
    std::string text = read_file(path);
    std::string name = path == "-" ? "<stdin>" : path;
    if (format == InputFormat::yaml)
      return combine_tasks(task, parse_task_yaml(text, name));
    return with_demonstrations(task, parse_task_text(text, name).demonstrations);
  }
  // An event log carries no catalogue: its demonstrations are added as plain
  // text's are (with their arguments and states), and its activity names kept.
  LoggedTask logged = read_event_log(path, options);
  Task more = task_of(logged);
  Task out = with_demonstrations(task, std::move(more.demonstrations));
  if (!out.catalogue_given)
    out.catalogue = detail::keep_names(out.catalogue, task.catalogue, more.catalogue);
  return out;
}

}  // namespace precon
