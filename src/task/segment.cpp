#include "task/segment.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "util/files.hpp"
#include "util/text_checks.hpp"

namespace precon {
namespace {

struct Field {
  std::string_view text;
  int column = 0;  // 1-based, where the trimmed text starts
};

std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> fields;
  std::size_t begin = 0;
  while (true) {
    std::size_t end = line.find(',', begin);
    if (end == std::string_view::npos) end = line.size();
    std::size_t first = begin, last = end;
    while (first < last && (line[first] == ' ' || line[first] == '\t')) ++first;
    while (last > first && (line[last - 1] == ' ' || line[last - 1] == '\t')) --last;
    fields.push_back(
        Field{line.substr(first, last - first), static_cast<int>(first) + 1});
    if (end == line.size()) break;
    begin = end + 1;
  }
  return fields;
}

bool is_blank_or_comment(std::string_view line) {
  std::size_t first = line.find_first_not_of(" \t");
  return first == std::string_view::npos || line[first] == '#';
}

std::string show(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

void TrackReader::read_header(std::string_view line) {
  auto fields = split_fields(line);
  columns_ = fields.size();
  std::optional<std::size_t> t, x, y;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    auto claim = [&](std::optional<std::size_t>& slot) {
      if (slot) {
        throw InputError("column '" + std::string(fields[i].text) + "' appears twice",
                         Location{file_, line_, fields[i].column});
      }
      slot = i;
    };
    const std::string_view name = fields[i].text;
    if (name == "t") claim(t);
    if (name == "x") claim(x);
    if (name == "y") claim(y);
    if (name == "z") claim(z_column_);
  }
  if (!t || !x || !y) {
    throw InputError(
        "expected a header naming the columns t,x,y (and optionally z), got '" +
            std::string(line) + "'",
        Location{file_, line_, 1});
  }
  t_column_ = *t;
  x_column_ = *x;
  y_column_ = *y;
  has_header_ = true;
}

std::optional<Frame> TrackReader::read_line(std::string_view line) {
  ++line_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (is_blank_or_comment(line)) return std::nullopt;
  if (!has_header_) {
    read_header(line);
    return std::nullopt;
  }
  auto fields = split_fields(line);
  auto number = [&](std::size_t column, const char* name) {
    if (column >= fields.size()) {
      throw InputError("expected a value for column '" + std::string(name) +
                           "' (the header has " + std::to_string(columns_) +
                           " columns), the line has " + std::to_string(fields.size()),
                       Location{file_, line_, static_cast<int>(line.size()) + 1});
    }
    const Field& f = fields[column];
    double value = 0;
    const char* end = f.text.data() + f.text.size();
    auto [ptr, ec] = std::from_chars(f.text.data(), end, value);
    if (f.text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
      throw InputError("expected a number for '" + std::string(name) + "', got '" +
                           std::string(f.text) + "'",
                       Location{file_, line_, f.column});
    }
    return value;
  };
  Frame frame;
  frame.where =
      Location{file_, line_, fields.size() > t_column_ ? fields[t_column_].column : 1};
  frame.t = number(t_column_, "t");
  frame.at[0] = number(x_column_, "x");
  frame.at[1] = number(y_column_, "y");
  if (z_column_) {
    frame.at[2] = number(*z_column_, "z");
    frame.has_z = true;
  }
  if (previous_ && frame.t <= previous_->t) {
    throw InputError("time " + show(frame.t) +
                         (frame.t == previous_->t ? " repeats" : " goes back from") +
                         " the previous frame's " + show(previous_->t) + " (line " +
                         std::to_string(previous_->where.line) +
                         "): frames must be in strictly increasing time",
                     frame.where);
  }
  previous_ = frame;
  return frame;
}

void TrackReader::finish() const {
  if (!has_header_) {
    throw InputError("empty tracking log: expected a header line t,x,y[,z] and frames",
                     Location{file_, line_ > 0 ? line_ : 1, 1});
  }
}

std::vector<Frame> read_track(std::string_view text, const std::string& file) {
  TrackReader reader(file);
  std::vector<Frame> frames;
  // The line rules of every text input: a byte-order mark skipped; LF, CR LF
  // or a lone CR end a line.
  detail::for_each_line(text, [&](std::string_view line, int /*number*/) {
    if (auto frame = reader.read_line(line)) frames.push_back(*frame);
  });
  reader.finish();
  return frames;
}

std::optional<std::size_t> Segmenter::nearest_entered(const Frame& frame) const {
  std::optional<std::size_t> best;
  double best_distance = 0;
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const SceneObject& o = scene_.objects[i];
    double d = distance_to(o, frame.at, frame.has_z);
    // Strictly nearer: on a tie the object declared first wins.
    if (d <= o.radius && (!best || d < best_distance)) {
      best = i;
      best_distance = d;
    }
  }
  return best;
}

std::optional<std::size_t> Segmenter::owner_of(const Frame& frame) const {
  auto entered = nearest_entered(frame);
  if (!current_) return entered;
  const SceneObject& held = scene_.objects[*current_];
  double d_held = distance_to(held, frame.at, frame.has_z);
  if (d_held > scene_.exit_radius(held)) return entered;
  // Still within the exit radius: only a clearly nearer object takes over,
  // so that jitter between two overlapping objects does not flicker.
  if (entered && *entered != *current_) {
    double d_other = distance_to(scene_.objects[*entered], frame.at, frame.has_z);
    if (d_other * (1 + scene_.hysteresis) < d_held) return entered;
  }
  return current_;
}

void Segmenter::close(std::vector<SensedStep>& out, double now) {
  const SceneObject& o = scene_.objects[*current_];
  if (last_inside_ - start_ >= scene_.min_contact) {
    out.push_back(SensedStep{Step{o.behavior, o.amount, o.where}, o.name, start_,
                             last_inside_, now});
  }
  current_.reset();
}

std::vector<SensedStep> Segmenter::push(const Frame& frame) {
  if (last_time_ && frame.t <= *last_time_) {
    throw InputError("time " + show(frame.t) + " is not after the previous frame's " +
                         show(*last_time_) +
                         ": frames must be in strictly increasing time",
                     frame.where);
  }
  last_time_ = frame.t;
  ++frames_;
  std::vector<SensedStep> out;
  // Frames missing for max_gap or longer: the contact ended at its last frame.
  if (current_ && frame.t - last_inside_ >= scene_.max_gap) close(out, frame.t);
  auto owner = owner_of(frame);
  if (current_ && owner && *owner != *current_) close(out, frame.t);
  if (owner) {
    if (!current_) {
      current_ = owner;
      start_ = frame.t;
    }
    last_inside_ = frame.t;
  }
  return out;
}

std::vector<SensedStep> Segmenter::finish() {
  std::vector<SensedStep> out;
  if (current_) close(out, last_time_.value_or(last_inside_));
  return out;
}

std::vector<SensedStep> segment(const Scene& scene, const std::vector<Frame>& frames) {
  Segmenter segmenter(scene);
  std::vector<SensedStep> steps;
  for (const Frame& frame : frames) {
    for (auto& s : segmenter.push(frame)) steps.push_back(std::move(s));
  }
  for (auto& s : segmenter.finish()) steps.push_back(std::move(s));
  return steps;
}

Demonstration to_demonstration(const std::vector<SensedStep>& steps,
                               const Location& where) {
  Demonstration demo;
  demo.where = where;
  for (const auto& s : steps) {
    Step step = s.step;
    step.where = where;
    demo.steps.push_back(std::move(step));
  }
  return demo;
}

Demonstration demonstration_from_track(const Scene& scene, const std::string& path) {
  auto steps = segment(scene, read_track(read_file(path), path));
  if (steps.empty()) {
    throw InputError("no step recognized in the tracking log (no contact lasted " +
                         show(scene.min_contact) + " s)",
                     Location{path, 0, 0});
  }
  return to_demonstration(steps, Location{path, 1, 1});
}

}  // namespace precon
