// Synthetic hand-tracking logs (docs/sensing.md): a hand path that visits
// the objects of given steps in order, for tests and for users without a
// tracker. Deterministic: the same scene, steps and options give the same
// frames on every platform (randomness via precon::mix64 only).
//
// Tools layer (precon_tools): for the precon program and the tests, not part
// of precon::precon or precon/precon.hpp; no promise of a stable interface.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "precon/task/demonstration.hpp"
#include "task/scene.hpp"
#include "task/segment.hpp"

namespace precon {

// The options' names as errors name them (InputError::field()), each front
// end spelling them its own way (the CLI's --noise, --dropout, --rate).
inline constexpr const char* kNoiseField = "noise";
inline constexpr const char* kDropoutField = "dropout";
inline constexpr const char* kRateField = "frame rate";
inline constexpr const char* kMaxFramesField = "frame limit";

// The most frames a track may have unless the caller raises it: 2,000,000
// is over 18 hours at 30 frames per second, half an hour at 1000, and about
// 80 MB of frames and 60 MB of CSV. A longer track is refused before any
// frame is made (it ran out of memory).
inline constexpr std::uint64_t kDefaultMaxFrames = 2'000'000;

struct TrackOptions {
  double noise = 0;    // standard deviation of the Gaussian jitter per axis (m)
  double dropout = 0;  // probability that a frame is dropped, in [0, 1)
  std::uint64_t seed = 0;
  double rate = 30;    // frames per second (a Kinect's)
  double speed = 0.5;  // hand speed between objects (m/s)
  double dwell = 0;    // seconds at each object; 0: 2 * min_contact
  std::uint64_t max_frames = kDefaultMaxFrames;
};

// The path: from the scene's home, straight to each step's object (passing
// over whatever lies in the way), dwelling at its center; back to home in
// between two steps on the same object, so that they are two contacts; and
// home at the end. Throws InputError when a step has no object in the
// scene, an option is out of range, or the track would have more than
// `max_frames` frames (counted before any is made).
[[nodiscard]] std::vector<Frame> generate_track(const Scene& scene,
                                                const std::vector<Step>& steps,
                                                const TrackOptions& options);

// A standard normal deviate from two uniforms in (0, 1) (Box-Muller), used
// for the jitter; exposed for its tests.
[[nodiscard]] double box_muller(double u1, double u2);
// The k-th uniform in (0, 1) of a seed's stream.
[[nodiscard]] double uniform01(std::uint64_t seed, std::uint64_t k);

// The frames as a CSV log with the header t,x,y[,z].
[[nodiscard]] std::string format_track(const std::vector<Frame>& frames);

}  // namespace precon
