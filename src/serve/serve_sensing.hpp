// The `frame` op of `precon serve`: tracked hand positions in, helper steps
// recorded in the session the moment the segmenter recognizes them — the
// thesis's loop (Section 4.2) with precon doing the sensing side.
#pragma once

#include "serve/protocol.hpp"
#include "task/scene.hpp"

namespace precon {

// Adds to `serve`:
//   {"op": "frame", "t": 1.25, "x": 0.31, "y": 0.09[, "z": 0.02]}
//     -> {"ok": true, "steps": [...recognized now...], "outcome": ...}
//   {"op": "frames_end"} -> the contact still open, if any, ends now.
// Every recognized step is recorded as a helper step. A frame whose time does
// not increase is rejected and changes nothing.
void enable_frames(ServeSession& serve, Scene scene);

}  // namespace precon
