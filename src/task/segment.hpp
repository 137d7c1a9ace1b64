// From a hand-tracking log to a demonstration (docs/sensing.md): frames are
// read from CSV (`t,x,y[,z]`), and contacts of the hand with the scene's
// objects become steps. One incremental Segmenter serves the offline command,
// the live stdin mode and the serve `frame` op, so they agree frame by frame.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "precon/task/demonstration.hpp"
#include "precon/util/error.hpp"
#include "task/scene.hpp"

namespace precon {

// One tracked hand position.
struct Frame {
  double t = 0;                // seconds
  std::array<double, 3> at{};  // metres; z is 0 when the log has none
  bool has_z = false;
  Location where;  // its line in the log, for errors
};

// Reads a tracking log line by line, so that a live stream and a file are
// read the same way. The first line that is not blank or a '#' comment is the
// header; it names the columns t, x, y and optionally z, in any order; other
// columns are ignored. Time must strictly increase from frame to frame.
class TrackReader {
 public:
  explicit TrackReader(std::string file) : file_(std::move(file)) {}

  // Reads the next line (without its '\n'). Returns the frame it holds, or
  // nullopt for the header, a blank line or a comment. Throws Error with the
  // line and column of a bad field.
  [[nodiscard]] std::optional<Frame> read_line(std::string_view line);
  // Throws Error if no header was read (an empty log).
  void finish() const;
  [[nodiscard]] int line_number() const { return line_; }

 private:
  void read_header(std::string_view line);

  std::string file_;
  int line_ = 0;
  bool has_header_ = false;
  std::size_t columns_ = 0;
  std::size_t t_column_ = 0, x_column_ = 0, y_column_ = 0;
  std::optional<std::size_t> z_column_;
  std::optional<Frame> previous_;
};

// Every frame of a whole log.
[[nodiscard]] std::vector<Frame> read_track(std::string_view text,
                                            const std::string& file);

// A step recognized from a contact.
struct SensedStep {
  Step step;
  std::string object;     // the object touched
  double start = 0;       // first frame of the contact (seconds)
  double end = 0;         // last frame of the contact
  double recognized = 0;  // time of the frame at which it was recognized
};

// Contact detection, one frame at a time (rules in docs/sensing.md):
// - a contact with an object starts when the hand comes within its radius
//   (the nearest center wins when objects overlap) and lasts while the hand
//   stays within radius * (1 + hysteresis);
// - an absence (hand outside, or frames missing) shorter than max_gap does not
//   end it; another object takes the hand over only when it is nearer by the
//   hysteresis factor;
// - a contact of at least min_contact seconds (first to last frame in
//   contact) is a step with the object's behavior and amount; a shorter one is
//   a pass-over and makes nothing.
// A step is recognized when its contact has ended: at the first frame max_gap
// after the hand left, at a take-over by another object, or at finish().
class Segmenter {
 public:
  explicit Segmenter(Scene scene) : scene_(std::move(scene)) {}

  // Feeds the next frame; returns the steps recognized at it (usually none).
  // Throws Error when its time is not after the previous frame's.
  [[nodiscard]] std::vector<SensedStep> push(const Frame& frame);
  // The log ended: a contact still open ends at its last frame.
  [[nodiscard]] std::vector<SensedStep> finish();

  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] std::size_t frames() const { return frames_; }

 private:
  [[nodiscard]] std::optional<std::size_t> owner_of(const Frame& frame) const;
  [[nodiscard]] std::optional<std::size_t> nearest_entered(const Frame& frame) const;
  void close(std::vector<SensedStep>& out, double now);

  Scene scene_;
  std::size_t frames_ = 0;
  std::optional<double> last_time_;
  std::optional<std::size_t> current_;  // the object in contact
  double start_ = 0;
  double last_inside_ = 0;
};

// Segments a whole log.
[[nodiscard]] std::vector<SensedStep> segment(const Scene& scene,
                                              const std::vector<Frame>& frames);

// The steps as a demonstration; `where` names the log in messages.
[[nodiscard]] Demonstration to_demonstration(const std::vector<SensedStep>& steps,
                                             const Location& where);

// Reads and segments a tracking log file ("-" is stdin) into a demonstration;
// throws Error when it is malformed or makes no step.
[[nodiscard]] Demonstration demonstration_from_track(const Scene& scene,
                                                     const std::string& path);

}  // namespace precon
