#include "formats/task_file/scene_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "formats/task_file/yaml_support.hpp"
#include "precon/formats/task_file.hpp"
#include "util/files.hpp"

namespace precon {
namespace {

// How far below the lowest object the default home lies (metres).
constexpr double kHomeMargin = 0.2;

using detail::fail_at;
using detail::location_of;
using detail::scalar_of;

double number_of(const YAML::Node& node, const std::string& file,
                 const std::string& what) {
  std::string text = scalar_of(node, file, what);
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    fail_at(node, file, "expected " + what + " (a number), got '" + text + "'");
  }
  return value;
}

double positive_of(const YAML::Node& node, const std::string& file,
                   const std::string& what) {
  double value = number_of(node, file, what);
  if (value <= 0) fail_at(node, file, what + " must be greater than 0");
  return value;
}

double non_negative_of(const YAML::Node& node, const std::string& file,
                       const std::string& what) {
  double value = number_of(node, file, what);
  if (value < 0) fail_at(node, file, what + " must not be negative");
  return value;
}

// [x, y] or [x, y, z] in metres; returns whether z was given.
bool read_position(const YAML::Node& node, const std::string& file,
                   std::array<double, 3>& out) {
  if (!node.IsSequence() || node.size() < 2 || node.size() > 3) {
    fail_at(node, file, "expected a position [x, y] or [x, y, z] in metres");
  }
  out = {0, 0, 0};
  for (std::size_t i = 0; i < node.size(); ++i)
    out[i] = number_of(node[i], file, "a coordinate");
  return node.size() == 3;
}

SceneObject parse_object(const YAML::Node& key, const YAML::Node& value,
                         const std::string& file, const Catalogue& catalogue) {
  SceneObject object;
  object.name = scalar_of(key, file, "an object name");
  object.where = location_of(key, file);
  if (!value.IsMap()) {
    fail_at(value, file,
            "expected {at: [x, y], radius: R, behavior: B, amount: A} for object '" +
                object.name + "'");
  }
  bool has_at = false, has_radius = false, has_behavior = false;
  Location amount_where;
  for (const auto& field : value) {
    std::string name = scalar_of(field.first, file, "a key");
    if (name == "at") {
      object.has_z = read_position(field.second, file, object.at);
      has_at = true;
    } else if (name == "radius") {
      object.radius = positive_of(field.second, file, "radius");
      has_radius = true;
    } else if (name == "behavior") {
      object.behavior = scalar_of(field.second, file, "a behavior ID");
      if (catalogue.find(object.behavior) == nullptr) {
        std::string known;
        for (const auto& b : catalogue.behaviors())
          known += (known.empty() ? "" : ", ") + b.id;
        fail_at(field.second, file,
                "unknown behavior '" + object.behavior +
                    "' (the catalogue has: " + known + ")");
      }
      has_behavior = true;
    } else if (name == "amount") {
      amount_where = location_of(field.second, file);
      std::string text = scalar_of(field.second, file, "an amount");
      auto amount = Amount::parse(text);
      if (!amount || amount->is_zero()) {
        fail_at(field.second, file,
                "invalid amount '" + text +
                    "': expected a decimal (0.5) or a "
                    "fraction (1/4) greater than 0");
      }
      object.amount = *amount;
    } else {
      fail_at(field.first, file,
              "unknown key '" + name + "' for object '" + object.name +
                  "' (expected at, radius, behavior, amount)");
    }
  }
  if (!has_at) fail_at(key, file, "object '" + object.name + "' has no 'at' position");
  if (!has_radius) fail_at(key, file, "object '" + object.name + "' has no 'radius'");
  if (!has_behavior) fail_at(key, file, "object '" + object.name + "' has no 'behavior'");
  if (!catalogue.allows(object.behavior, object.amount)) {
    std::string allowed;
    for (const auto& a : catalogue.find(object.behavior)->amounts)
      allowed += (allowed.empty() ? "" : ", ") + a.to_string();
    throw InputError("amount " + object.amount.to_string() + " is not allowed for " +
                         object.behavior + " (allowed: " + allowed + ")",
                     amount_where.line > 0 ? amount_where : object.where);
  }
  return object;
}

// Below the lowest object, centred under them: outside every object.
std::array<double, 3> default_home(const Scene& scene) {
  double lowest = 0, x_sum = 0;
  bool first = true;
  for (const auto& o : scene.objects) {
    double bottom = o.at[1] - scene.exit_radius(o);
    lowest = first ? bottom : std::min(lowest, bottom);
    first = false;
    x_sum += o.at[0];
  }
  double n = static_cast<double>(scene.objects.size());
  return {x_sum / n, lowest - kHomeMargin, 0};
}

void check_home(const Scene& scene, const YAML::Node& node, const std::string& file) {
  for (const auto& o : scene.objects) {
    if (distance_to(o, scene.home, true) <= scene.exit_radius(o)) {
      fail_at(
          node, file,
          "home lies within object '" + o.name + "': it must be outside every object");
    }
  }
}

}  // namespace

Scene parse_scene(std::string_view yaml_text, const std::string& file,
                  const Catalogue& catalogue) {
  try {
    YAML::Node root = YAML::Load(std::string(yaml_text));
    if (!root.IsMap() || !root["scene"]) {
      throw InputError("the task file has no 'scene' block (docs/sensing.md)",
                       Location{file, 1, 1});
    }
    const YAML::Node block = root["scene"];
    Scene scene;
    scene.where = location_of(block, file);
    if (!block.IsMap())
      fail_at(block, file, "expected a mapping: {min_contact, objects}");
    YAML::Node home_node;
    bool has_home = false;
    bool has_objects = false;
    for (const auto& entry : block) {
      std::string key = scalar_of(entry.first, file, "a key");
      const YAML::Node& value = entry.second;
      if (key == "min_contact") {
        scene.min_contact = positive_of(value, file, "min_contact");
      } else if (key == "hysteresis") {
        scene.hysteresis = non_negative_of(value, file, "hysteresis");
      } else if (key == "max_gap") {
        scene.max_gap = positive_of(value, file, "max_gap");
      } else if (key == "home") {
        home_node = value;
        has_home = true;
      } else if (key == "objects") {
        if (!value.IsMap() || value.size() == 0)
          fail_at(value, file, "expected a non-empty mapping of objects");
        for (const auto& object : value) {
          SceneObject o = parse_object(object.first, object.second, file, catalogue);
          for (const auto& other : scene.objects) {
            if (other.name == o.name)
              fail_at(object.first, file, "object '" + o.name + "' is declared twice");
          }
          scene.objects.push_back(std::move(o));
        }
        has_objects = true;
      } else {
        fail_at(entry.first, file,
                "unknown key '" + key +
                    "' in scene (expected min_contact, hysteresis, max_gap, home, "
                    "objects)");
      }
    }
    if (!has_objects) fail_at(block, file, "the scene has no 'objects'");
    if (has_home) {
      read_position(home_node, file, scene.home);
      check_home(scene, home_node, file);
    } else {
      scene.home = default_home(scene);
    }
    return scene;
  } catch (const YAML::Exception& e) {
    throw InputError("invalid scene: " + e.msg,
                     Location{file, e.mark.line + 1, e.mark.column + 1});
  }
}

Scene load_scene(const std::string& task_path, const Catalogue& catalogue) {
  if (!has_yaml_extension(task_path)) {
    throw InputError(
        "a scene needs a YAML task file (.yaml or .yml) with a 'scene' block",
        Location{task_path, 0, 0});
  }
  return parse_scene(read_file(task_path), task_path, catalogue);
}

}  // namespace precon
