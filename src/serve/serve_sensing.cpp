#include "serve/serve_sensing.hpp"

#include <cmath>
#include <memory>
#include <utility>

#include "formats/json/json.hpp"
#include "serve/serve_ops.hpp"
#include "task/segment.hpp"

namespace precon {
namespace {

using nlohmann::json;

double request_coordinate(const json& request, const std::string& key) {
  const json& value = request_field(request, key);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw ProtocolError("\"" + key + "\" must be a finite number");
  }
  return value.get<double>();
}

// Records what the segmenter recognized and describes it in the reply.
json record_sensed(ServeSession& serve, const std::vector<SensedStep>& sensed) {
  if (!sensed.empty()) detail::refuse_after_divergence(std::as_const(serve).session());
  json steps = json::array();
  for (const auto& s : sensed) {
    serve.session().record(s.step, Actor::helper);
    steps.push_back({{"behavior", s.step.behavior},
                     {"amount", amount_json(s.step.amount)},
                     {"object", s.object},
                     {"start", s.start},
                     {"end", s.end}});
  }
  const SessionState& state = std::as_const(serve).session().state();
  json reply = {{"steps", steps}, {"outcome", std::string(to_string(state.outcome))}};
  if (state.divergence) reply["divergence"] = divergence_json(*state.divergence);
  return reply;
}

}  // namespace

void enable_frames(ServeSession& serve, Scene scene) {
  auto segmenter = std::make_shared<Segmenter>(std::move(scene));
  serve.add_op("frame", [segmenter](ServeSession& s, const json& request) {
    Frame frame;
    frame.t = request_coordinate(request, "t");
    frame.at = {request_coordinate(request, "x"), request_coordinate(request, "y"), 0.0};
    if (request.contains("z")) {
      frame.at[2] = request_coordinate(request, "z");
      frame.has_z = true;
    }
    // push() checks the time before it changes anything, so a rejected frame
    // leaves the segmenter as it was (the dispatcher restores the session).
    Segmenter before = *segmenter;
    try {
      return record_sensed(s, segmenter->push(frame));
    } catch (...) {
      *segmenter = before;
      throw;
    }
  });
  serve.add_op("frames_end", [segmenter](ServeSession& s, const json& /*request*/) {
    return record_sensed(s, segmenter->finish());
  });
}

}  // namespace precon
