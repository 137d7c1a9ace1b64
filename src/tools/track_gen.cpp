#include "tools/track_gen.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "precon/util/hash.hpp"

namespace precon {
namespace {

// Time at home before the first and after the last step (seconds).
constexpr double kRestAtHome = 0.5;

using Point = std::array<double, 3>;

// One piece of the path: from `from` to `to` over `duration` seconds (a
// hold when they are the same point).
struct Leg {
  Point from{};
  Point to{};
  double duration = 0;
};

double distance(const Point& a, const Point& b) {
  double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

class PathBuilder {
 public:
  PathBuilder(Point start, double speed) : here_(start), speed_(speed) {}
  void move_to(const Point& target) {
    double d = distance(here_, target);
    if (d > 0) legs_.push_back(Leg{here_, target, d / speed_});
    here_ = target;
  }
  void hold(double seconds) { legs_.push_back(Leg{here_, here_, seconds}); }
  [[nodiscard]] const std::vector<Leg>& legs() const { return legs_; }

 private:
  Point here_;
  double speed_;
  std::vector<Leg> legs_;
};

void check_options(const TrackOptions& o) {
  if (!(o.noise >= 0) || !std::isfinite(o.noise))
    throw InputError("", FieldName{kNoiseField},
                     " must be a standard deviation >= 0 (metres)");
  if (!(o.dropout >= 0 && o.dropout < 1))
    throw InputError("", FieldName{kDropoutField}, " must be a probability in [0, 1)");
  // The log keeps time to 0.1 ms: faster rates would repeat timestamps.
  if (!(o.rate > 0 && o.rate <= 1000))
    throw InputError("", FieldName{kRateField},
                     " must be in (0, 1000] frames per second");
  if (!(o.speed > 0) || !std::isfinite(o.speed))
    throw InputError("the hand speed must be greater than 0");
  if (!(o.dwell >= 0) || !std::isfinite(o.dwell))
    throw InputError("the dwell time must be >= 0");
  if (o.max_frames == 0)
    throw InputError("", FieldName{kMaxFramesField}, " must be at least 1 frame");
}

std::vector<Leg> plan(const Scene& scene, const std::vector<Step>& steps,
                      const TrackOptions& options) {
  double dwell = options.dwell > 0 ? options.dwell : 2 * scene.min_contact;
  // Away long enough that a repeated step on one object is a new contact.
  double away = 2 * scene.max_gap + 0.2;
  PathBuilder path(scene.home, options.speed);
  path.hold(kRestAtHome);
  const SceneObject* previous = nullptr;
  for (const Step& step : steps) {
    const SceneObject* object = scene.object_for(step);
    if (object == nullptr) {
      throw InputError(
          "no object in the scene makes " + format_step(step.behavior, step.amount),
          step.where);
    }
    if (object == previous) {
      path.move_to(scene.home);
      path.hold(away);
    }
    path.move_to(object->at);
    path.hold(dwell);
    previous = object;
  }
  path.move_to(scene.home);
  path.hold(kRestAtHome);
  return path.legs();
}

Point position_at(const std::vector<Leg>& legs, double t) {
  for (const Leg& leg : legs) {
    if (t <= leg.duration) {
      double f = leg.duration > 0 ? t / leg.duration : 1.0;
      return {leg.from[0] + f * (leg.to[0] - leg.from[0]),
              leg.from[1] + f * (leg.to[1] - leg.from[1]),
              leg.from[2] + f * (leg.to[2] - leg.from[2])};
    }
    t -= leg.duration;
  }
  return legs.empty() ? Point{} : legs.back().to;
}

// A count or a duration in whole units, however large (a double's %.0f
// has at most 309 digits).
std::string whole_text(double value) {
  char text[320];
  std::snprintf(text, sizeof text, "%.0f", value);
  return text;
}

std::string rate_text(double rate) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", rate);
  return text;
}

// The frames of a track `total` seconds long: refused past the limit while
// it is still a number (a long track ran out of memory frame by frame).
std::uint64_t frame_count(double total, const TrackOptions& options) {
  double frames = std::floor(total * options.rate) + 1;
  if (!(frames <= static_cast<double>(options.max_frames))) {
    throw InputError(std::vector<MessagePart>{
        "the track would have " + whole_text(frames) + " frames (" +
            whole_text(total) + " s at " + rate_text(options.rate) +
            " frames per second), more than the limit of " +
            std::to_string(options.max_frames) + ": lower the ",
        FieldName{kRateField}, ", the dwell time or the steps, or raise the ",
        FieldName{kMaxFramesField}});
  }
  return static_cast<std::uint64_t>(frames);
}

}  // namespace

double uniform01(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t bits = mix64(mix64(seed) ^ mix64(k));
  // 53 random bits, offset by half a step: never 0, never 1.
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53;
}

double box_muller(double u1, double u2) {
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::vector<Frame> generate_track(const Scene& scene, const std::vector<Step>& steps,
                                  const TrackOptions& options) {
  check_options(options);
  std::vector<Leg> legs = plan(scene, steps, options);
  double total = 0;
  for (const Leg& leg : legs) total += leg.duration;
  bool has_z = false;
  for (const auto& o : scene.objects) has_z = has_z || o.has_z;
  // Each frame k draws from its own slots of the stream: 0 for the dropout,
  // 1-6 for the jitter of the three axes (two uniforms each).
  constexpr std::uint64_t kSlots = 8;
  const std::uint64_t count = frame_count(total, options);
  std::vector<Frame> frames;
  frames.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t k = 0; k < count; ++k) {
    const std::uint64_t base = k * kSlots;
    if (options.dropout > 0 && uniform01(options.seed, base) < options.dropout) continue;
    Frame frame;
    frame.t = static_cast<double>(k) / options.rate;
    frame.at = position_at(legs, frame.t);
    frame.has_z = has_z;
    for (std::uint64_t axis = 0; axis < (has_z ? 3U : 2U); ++axis) {
      double z = box_muller(uniform01(options.seed, base + 1 + 2 * axis),
                            uniform01(options.seed, base + 2 + 2 * axis));
      frame.at[axis] += options.noise * z;
    }
    if (!has_z) frame.at[2] = 0;
    frames.push_back(frame);
  }
  return frames;
}

std::string format_track(const std::vector<Frame>& frames) {
  bool has_z = !frames.empty() && frames.front().has_z;
  std::string out = has_z ? "t,x,y,z\n" : "t,x,y\n";
  char line[128];
  for (const Frame& f : frames) {
    if (has_z) {
      std::snprintf(line, sizeof line, "%.4f,%.5f,%.5f,%.5f\n", f.t, f.at[0], f.at[1],
                    f.at[2]);
    } else {
      std::snprintf(line, sizeof line, "%.4f,%.5f,%.5f\n", f.t, f.at[0], f.at[1]);
    }
    out += line;
  }
  return out;
}

}  // namespace precon
