#include "tools/generate_parameters.hpp"

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <utility>

#include "formats/json/json.hpp"
#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "tools/generate_stream.hpp"

namespace precon {
namespace {

using Stream = detail::GenerateStream;

// Keys that separate the streams of the world (items and rules) and of each
// demonstration, from each other and from TaskGenerator's.
constexpr std::uint64_t kWorldKey = 0x776f726c64ULL;
constexpr std::uint64_t kSceneKey = 0x7363656e65ULL;

constexpr std::size_t kVocabularySize = 10;
const std::array<std::string, kMaxGeneratedAttributes> kAttributeNames = {
    "kind", "color", "size", "shape", "material", "pattern"};
const std::array<std::array<const char*, kVocabularySize>, kMaxGeneratedAttributes>
    kVocabulary = {{
        {"cup", "toy", "ball", "block", "book", "bowl", "plate", "spoon", "sock", "hat"},
        {"red", "blue", "yellow", "green", "white", "black", "orange", "purple", "pink",
         "brown"},
        {"small", "large", "medium", "tiny", "huge", "short", "long", "wide", "narrow",
         "tall"},
        {"round", "square", "flat", "oval", "star", "heart", "ring", "cube", "cone", "tube"},
        {"wood", "metal", "plastic", "glass", "paper", "cloth", "rubber", "stone", "clay",
         "wool"},
        {"plain", "striped", "dotted", "checked", "floral", "spotted", "zigzag", "wavy",
         "plaid", "starry"},
    }};

constexpr std::size_t kKind = 0;
constexpr std::size_t kColor = 1;

// The two places every scene has, the answers of Sort's rule.
constexpr const char* kBox = "box";
constexpr const char* kShelf = "shelf";
constexpr const char* kPlaceKind = "place";
constexpr const char* kDistanceUnit = "cm";
// Push's distance is the target or 2 cm either side of it.
constexpr std::size_t kDistanceSpread = 2;
// Take's candidates' distances, in cm, distinct within a scene.
constexpr std::size_t kMaxCandidateDistance = 99;

std::string vocabulary_word(std::size_t attribute, std::size_t value) {
  return kVocabulary[attribute][value];
}

void check_range(std::size_t value, std::size_t low, std::size_t high, const char* what) {
  if (value < low || value > high) {
    throw InputError("generate --parameters: " + std::string(what) + " must be from " +
                     std::to_string(low) + " to " + std::to_string(high) + ", not " +
                     std::to_string(value));
  }
}

// Fisher-Yates over the stream: the same order for the same seed everywhere.
template <typename T>
void shuffle(std::vector<T>& items, Stream& rng) {
  for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[rng.below(i)]);
}

Argument object_argument(std::string name, std::string value) {
  return Argument{std::move(name), std::move(value)};
}

Step make_step(std::string behavior, std::vector<Argument> arguments) {
  Step step;
  step.behavior = std::move(behavior);
  step.arguments = std::move(arguments);
  return step;
}

ParameterSpec object_parameter(std::string name) {
  ParameterSpec spec;
  spec.name = std::move(name);
  return spec;
}

BehaviorSpec behavior(std::string id, std::vector<ParameterSpec> parameters) {
  BehaviorSpec spec{std::move(id), "", {Amount(1)}, ""};
  spec.parameters = std::move(parameters);
  return spec;
}

LearnedParameter object_rule(std::string behavior_id, std::string name, Category category) {
  LearnedParameter p;
  p.behavior = std::move(behavior_id);
  p.name = std::move(name);
  p.kind = ParameterKind::object;
  p.category = std::move(category);
  return p;
}

// The indices of the items whose attributes include `category`.
std::vector<std::size_t> members(const std::vector<WorldObject>& items,
                                 const Attributes& category) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (matches(items[i].attributes, category)) out.push_back(i);
  }
  return out;
}

// Makes absent members present until `minimum` of them are (or all are).
void ensure_present(const std::vector<std::size_t>& candidates, std::size_t minimum,
                    std::vector<bool>& present, Stream& rng) {
  std::vector<std::size_t> absent;
  std::size_t count = 0;
  for (std::size_t i : candidates) {
    if (present[i]) {
      ++count;
    } else {
      absent.push_back(i);
    }
  }
  while (count < minimum && !absent.empty()) {
    std::size_t pick = rng.below(absent.size());
    present[absent[pick]] = true;
    absent[pick] = absent.back();
    absent.pop_back();
    ++count;
  }
}

std::vector<std::size_t> present_members(const std::vector<std::size_t>& candidates,
                                         const std::vector<bool>& present) {
  std::vector<std::size_t> out;
  for (std::size_t i : candidates) {
    if (present[i]) out.push_back(i);
  }
  return out;
}

}  // namespace

const std::string& generated_attribute_name(std::size_t attribute) {
  return kAttributeNames.at(attribute);
}

std::vector<std::string> generated_attribute_values(std::size_t attribute,
                                                    std::size_t values) {
  std::vector<std::string> out;
  for (std::size_t v = 0; v < values && v < kVocabularySize; ++v)
    out.push_back(vocabulary_word(attribute, v));
  return out;
}

ParameterTaskGenerator::ParameterTaskGenerator(ParameterGenerateOptions options)
    : options_(options) {
  check_range(options_.objects, kMinGeneratedObjects, kMaxGeneratedObjects, "--objects");
  check_range(options_.attributes, kMinGeneratedAttributes, kMaxGeneratedAttributes,
              "--attributes");
  check_range(options_.values, kMinGeneratedValues, kMaxGeneratedValues, "--values");
  if (options_.demonstrations == 0)
    throw InputError("generate --parameters: need at least one demonstration");
  build_world();
  build_hidden();
}

namespace {

// Each item's value of each attribute, as an index into its vocabulary.
using ValueTable = std::vector<std::vector<std::size_t>>;

// The hidden rules' values, as indices into the vocabularies.
struct RuleValues {
  std::size_t take_kind = 0;
  std::size_t push_kind = 0;
  std::size_t put_kind = 0;
  std::size_t push_color = 0;
  std::size_t push_color_2 = 0;  // differs from push_color
  std::size_t other_color = 0;   // with three values or more: neither of Push's
  std::size_t put_color = 0;
  std::size_t sort_color = 0;
};

ValueTable draw_values(const ParameterGenerateOptions& o, Stream& rng) {
  ValueTable values(o.objects, std::vector<std::size_t>(o.attributes));
  for (auto& item : values) {
    for (auto& value : item) value = rng.below(o.values);
  }
  return values;
}

RuleValues draw_rules(std::size_t v, Stream& rng) {
  RuleValues r;
  // Take's, Push's and Put's kinds differ (Put's is Take's when V = 2), so
  // that each rule is about items of its own.
  std::vector<std::size_t> kinds(v);
  for (std::size_t k = 0; k < v; ++k) kinds[k] = k;
  shuffle(kinds, rng);
  r.take_kind = kinds[0];
  r.push_kind = kinds[1];
  r.put_kind = kinds[2 % v];
  // With three colors or more, Push takes one of two ("red or blue"), and a
  // third exists to tell that apart from any color.
  r.push_color = rng.below(v);
  r.push_color_2 = (r.push_color + 1 + rng.below(v - 1)) % v;
  r.other_color = r.push_color_2;
  if (v >= 3) {
    r.other_color = rng.below(v);
    while (r.other_color == r.push_color || r.other_color == r.push_color_2)
      r.other_color = (r.other_color + 1) % v;
  }
  r.put_color = rng.below(v);
  r.sort_color = rng.below(v);
  return r;
}

// Eight items, at random places, made to show every rule: two Take
// candidates, Push's colors and one outside them that differs from the
// first only in color (with two values: two of its color and one of the
// other), two items Put must do, one of Sort's color (and Push's two colors
// differ, so one is not). The two items of each pair differ in every
// attribute their rule does not name, so that what they share is what the
// rule says.
void show_every_rule(const RuleValues& r, const ParameterGenerateOptions& o, Stream& rng,
                     ValueTable& values) {
  const std::size_t v = o.values;
  std::vector<std::size_t> slots(o.objects);
  for (std::size_t i = 0; i < slots.size(); ++i) slots[i] = i;
  shuffle(slots, rng);
  auto set = [&](std::size_t slot, std::size_t attribute, std::size_t value) {
    values[slots[slot]][attribute] = value;
  };
  auto differ = [&](std::size_t first, std::size_t second, std::size_t from_attribute) {
    for (std::size_t a = from_attribute; a < o.attributes; ++a)
      set(second, a, (values[slots[first]][a] + 1) % v);
  };
  set(0, kKind, r.take_kind);
  set(1, kKind, r.take_kind);
  differ(0, 1, kColor);
  set(2, kKind, r.push_kind);
  set(2, kColor, r.push_color);
  set(3, kKind, r.push_kind);
  set(3, kColor, r.push_color_2);
  differ(2, 3, kColor + 1);
  set(4, kKind, r.push_kind);
  if (v >= 3) {
    // Slot 2's twin but for its color: only the color tells it apart, so
    // that "red or blue" is the one description that leaves it out.
    for (std::size_t a = kColor + 1; a < o.attributes; ++a) set(4, a, values[slots[2]][a]);
    set(4, kColor, r.other_color);
  } else {
    // One color only: a second item of it (slot 3 is of the other color).
    set(4, kColor, r.push_color);
    differ(2, 4, kColor + 1);
  }
  set(5, kKind, r.put_kind);
  set(5, kColor, r.put_color);
  set(6, kKind, r.put_kind);
  set(6, kColor, r.put_color);
  differ(5, 6, kColor + 1);
  set(7, kColor, r.sort_color);
}

std::vector<WorldObject> name_items(const ValueTable& values, std::size_t attributes) {
  std::vector<WorldObject> items(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    items[i].name = "item_" + std::to_string(i + 1);
    for (std::size_t a = 0; a < attributes; ++a)
      items[i].attributes[kAttributeNames[a]] = vocabulary_word(a, values[i][a]);
  }
  return items;
}

// The four behaviors, every parameter any object (or a number in cm): the
// catalogue does not give the rules away.
Catalogue generated_catalogue() {
  Catalogue catalogue;
  catalogue.add(behavior("Take", {object_parameter("item")}));
  ParameterSpec distance;
  distance.name = "distance";
  distance.kind = ParameterKind::number;
  distance.unit = kDistanceUnit;
  catalogue.add(behavior("Push", {object_parameter("item"), distance}));
  catalogue.add(behavior("Put", {object_parameter("item")}));
  catalogue.add(behavior("Sort", {object_parameter("item"), object_parameter("place")}));
  return catalogue;
}

}  // namespace

void ParameterTaskGenerator::build_world() {
  const ParameterGenerateOptions& o = options_;
  Stream rng(o.seed ^ kWorldKey);
  ValueTable values = draw_values(o, rng);
  const RuleValues picked = draw_rules(o.values, rng);
  rules_.distance_target = 8 + rng.below(5);  // 8..12 cm
  show_every_rule(picked, o, rng, values);
  std::vector<WorldObject> items = name_items(values, o.attributes);

  Rules& r = rules_;
  r.take_kind = vocabulary_word(kKind, picked.take_kind);
  r.push_kind = vocabulary_word(kKind, picked.push_kind);
  r.push_colors = {vocabulary_word(kColor, picked.push_color)};
  if (o.values >= 3) {
    r.push_colors = {
        vocabulary_word(kColor, std::min(picked.push_color, picked.push_color_2)),
        vocabulary_word(kColor, std::max(picked.push_color, picked.push_color_2))};
  }
  r.put_kind = vocabulary_word(kKind, picked.put_kind);
  r.put_color = vocabulary_word(kColor, picked.put_color);
  r.sort_color = vocabulary_word(kColor, picked.sort_color);
  r.take_items = members(items, {{"kind", r.take_kind}});
  for (std::size_t i : members(items, {{"kind", r.push_kind}})) {
    const std::string& color = items[i].attributes.at("color");
    if (std::find(r.push_colors.begin(), r.push_colors.end(), color) != r.push_colors.end())
      r.push_items.push_back(i);
  }
  r.put_items = members(items, {{"kind", r.put_kind}, {"color", r.put_color}});

  header_.name = "generated-parameters-o" + std::to_string(o.objects) + "-k" +
                 std::to_string(o.attributes) + "-v" + std::to_string(o.values) + "-n" +
                 std::to_string(o.demonstrations) + "-s" + std::to_string(o.seed);
  header_.catalogue_given = true;
  header_.catalogue = generated_catalogue();
  header_.objects = std::move(items);
  header_.objects.push_back(WorldObject{kBox, {{"kind", kPlaceKind}}});
  header_.objects.push_back(WorldObject{kShelf, {{"kind", kPlaceKind}}});
}

void ParameterTaskGenerator::build_hidden() {
  const Rules& r = rules_;
  ParameterModel& m = hidden_;

  LearnedParameter take = object_rule("Take", "item", Category{{{"kind", r.take_kind}}});
  take.choice = ObjectChoice{{AttributeTest{"", "empty", "true"}}, "distance"};
  m.parameters.push_back(std::move(take));

  Category push_category{{{"kind", r.push_kind}}};
  if (r.push_colors.size() == 1) {
    push_category.shared["color"] = r.push_colors.front();
  } else {
    push_category.varying = "color";
    push_category.values = r.push_colors;
  }
  m.parameters.push_back(object_rule("Push", "item", push_category));
  LearnedParameter distance;
  distance.behavior = "Push";
  distance.name = "distance";
  distance.kind = ParameterKind::number;
  distance.low = Amount(static_cast<std::int64_t>(r.distance_target - kDistanceSpread));
  distance.high = Amount(static_cast<std::int64_t>(r.distance_target + kDistanceSpread));
  distance.target = Amount(static_cast<std::int64_t>(r.distance_target));
  distance.unit = kDistanceUnit;
  m.parameters.push_back(std::move(distance));

  Category put_category{{{"kind", r.put_kind}, {"color", r.put_color}}};
  m.parameters.push_back(object_rule("Put", "item", put_category));

  LearnedParameter place = object_rule("Sort", "place", Category{{{"kind", kPlaceKind}}});
  place.rule = DecisionList{{DecisionCase{{AttributeTest{"item", "color", r.sort_color}}, kBox}},
                            kShelf};
  m.parameters.push_back(std::move(place));

  m.quantifiers.push_back(Quantifier{"Put", "item", put_category});
}

namespace {

// Take's candidates in one scene: the items of its kind present, each with
// a distance (distinct) and whether it is empty (one at least), and the one
// the teacher takes.
struct Candidates {
  std::vector<std::size_t> items;
  std::vector<std::size_t> distances;
  std::vector<bool> empty;
  std::size_t taken = 0;  // index into items
};

Candidates draw_candidates(std::vector<std::size_t> items, Stream& rng) {
  Candidates c;
  c.items = std::move(items);
  for (std::size_t k = 0; k < c.items.size(); ++k) {
    std::size_t d = 1 + rng.below(kMaxCandidateDistance);
    while (std::find(c.distances.begin(), c.distances.end(), d) != c.distances.end())
      d = d % kMaxCandidateDistance + 1;
    c.distances.push_back(d);
    c.empty.push_back(rng.percent(50));
  }
  if (std::find(c.empty.begin(), c.empty.end(), true) == c.empty.end())
    c.empty[rng.below(c.items.size())] = true;
  c.taken = c.items.size();
  for (std::size_t k = 0; k < c.items.size(); ++k) {
    if (c.empty[k] && (c.taken == c.items.size() || c.distances[k] < c.distances[c.taken]))
      c.taken = k;
  }
  return c;
}

// The scene before step 0: the items present (the candidates with their
// distance and emptiness), then the places.
StepState scene_of(const std::vector<WorldObject>& objects, const std::vector<bool>& present,
                   const Candidates& candidates) {
  StepState scene;
  scene.step = 0;
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (!present[i]) continue;
    ObjectState state{objects[i].name};
    auto at = std::find(candidates.items.begin(), candidates.items.end(), i);
    if (at != candidates.items.end()) {
      auto k = static_cast<std::size_t>(at - candidates.items.begin());
      state.attributes["distance"] = std::to_string(candidates.distances[k]);
      state.attributes["empty"] = candidates.empty[k] ? "true" : "false";
    }
    scene.objects.push_back(std::move(state));
  }
  scene.objects.push_back(ObjectState{kBox});
  scene.objects.push_back(ObjectState{kShelf});
  return scene;
}

}  // namespace

std::vector<bool> ParameterTaskGenerator::draw_present(Stream& rng) const {
  const Rules& r = rules_;
  std::vector<bool> present(options_.objects);
  for (std::size_t i = 0; i < present.size(); ++i) present[i] = rng.percent(50);
  // Put's items: from one to all of them, each count as likely, so that
  // "every one" shows in counts that differ between scenes.
  std::vector<std::size_t> put_items = r.put_items;
  shuffle(put_items, rng);
  const std::size_t put_count = 1 + rng.below(put_items.size());
  for (std::size_t k = 0; k < put_items.size(); ++k) present[put_items[k]] = k < put_count;
  ensure_present(r.take_items, 2, present, rng);
  ensure_present(r.push_items, 1, present, rng);
  return present;
}

Demonstration ParameterTaskGenerator::demonstration(std::size_t index) const {
  Stream rng(mix64(options_.seed ^ kSceneKey) + index);
  const Rules& r = rules_;
  const std::vector<WorldObject>& objects = header_.objects;  // the items, then the places
  auto name_of = [&](std::size_t item) -> const std::string& { return objects[item].name; };

  const std::vector<bool> present = draw_present(rng);
  const Candidates candidates = draw_candidates(present_members(r.take_items, present), rng);
  Demonstration demo;
  demo.states.push_back(scene_of(objects, present, candidates));
  demo.steps.push_back(
      make_step("Take", {object_argument("item", name_of(candidates.items[candidates.taken]))}));

  const std::vector<std::size_t> pushable = present_members(r.push_items, present);
  const std::size_t pushed = pushable[rng.below(pushable.size())];
  const std::size_t cm = r.distance_target - kDistanceSpread + kDistanceSpread * rng.below(3);
  Argument distance{"distance", std::to_string(cm)};
  distance.number = Amount(static_cast<std::int64_t>(cm));
  demo.steps.push_back(
      make_step("Push", {object_argument("item", name_of(pushed)), std::move(distance)}));

  std::vector<std::size_t> put = present_members(r.put_items, present);
  shuffle(put, rng);
  for (std::size_t i : put)
    demo.steps.push_back(make_step("Put", {object_argument("item", name_of(i))}));

  std::vector<std::size_t> sortable;
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (present[i]) sortable.push_back(i);
  }
  shuffle(sortable, rng);
  const std::size_t sorts = std::min(sortable.size(), 1 + rng.below(2));
  for (std::size_t k = 0; k < sorts; ++k) {
    const WorldObject& item = objects[sortable[k]];
    const char* place = item.attributes.at("color") == r.sort_color ? kBox : kShelf;
    demo.steps.push_back(make_step(
        "Sort", {object_argument("item", item.name), object_argument("place", place)}));
  }
  return demo;
}

Task ParameterTaskGenerator::task() const {
  Task task = header_;
  task.demonstrations.reserve(options_.demonstrations);
  for (std::size_t d = 0; d < options_.demonstrations; ++d)
    task.demonstrations.push_back(demonstration(d));
  return task;
}

std::string format_generated_step(const Step& step) {
  std::string out = step.behavior;
  if (step.arguments.empty()) return out;
  out += '(';
  for (std::size_t i = 0; i < step.arguments.size(); ++i) {
    if (i > 0) out += ", ";
    out += step.arguments[i].name;
    out += '=';
    out += step.arguments[i].value;
  }
  out += ')';
  return out;
}

std::string format_generated_scene(const StepState& scene) {
  std::string out = "[";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectState& object = scene.objects[i];
    if (object.attributes.empty()) {
      if (i > 0) out += ' ';
      out += object.object;
      continue;
    }
    // An object's attributes name it: "item_3.empty=true" is item_3 present.
    for (const auto& [key, value] : object.attributes) {
      if (out.size() > 1) out += ' ';
      out += object.object;
      out += '.';
      out += key;
      out += '=';
      out += value;
    }
  }
  out += ']';
  return out;
}

namespace {

std::string parameters_comment(const ParameterGenerateOptions& o) {
  std::ostringstream out;
  out << "# precon generate --parameters --objects " << o.objects << " --attributes "
      << o.attributes << " --values " << o.values << " --demonstrations " << o.demonstrations
      << " --seed " << o.seed << "\n";
  return out.str();
}

std::string flow_mapping(const Attributes& attributes) {
  std::string out = "{";
  bool first = true;
  for (const auto& [key, value] : attributes) {
    if (!first) out += ", ";
    out += key + ": " + value;
    first = false;
  }
  return out + "}";
}

std::string parameters_yaml(const BehaviorSpec& spec) {
  std::string out = "{parameters: {";
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const ParameterSpec& p = spec.parameters[i];
    if (i > 0) out += ", ";
    out += p.name + ": ";
    out += p.kind == ParameterKind::number ? "{number: " + p.unit + "}" : "object";
  }
  return out + "}}";
}

void append_demonstration(const Demonstration& demo, std::string& out) {
  out += "  - \"";
  for (const auto& state : demo.states) out += format_generated_scene(state);
  for (const auto& step : demo.steps) {
    out += ' ';
    out += format_generated_step(step);
  }
  out += "\"\n";
}

// The objects in the YAML's order: the items with their attributes in the
// generator's order (kind, color, size, ...), not the map's.
std::string object_yaml(const WorldObject& object, std::size_t attributes) {
  if (object.attributes.count("kind") != 0 && object.attributes.size() == 1)
    return "  " + object.name + ": " + flow_mapping(object.attributes) + "\n";
  std::string out = "  " + object.name + ": {";
  for (std::size_t a = 0; a < attributes; ++a) {
    if (a > 0) out += ", ";
    out += kAttributeNames[a] + ": " + object.attributes.at(kAttributeNames[a]);
  }
  return out + "}\n";
}

nlohmann::ordered_json attributes_json(const Attributes& attributes) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [key, value] : attributes) out[key] = value;
  return out;
}

nlohmann::ordered_json category_json(const Category& category) {
  nlohmann::ordered_json out;
  out["shared"] = attributes_json(category.shared);
  if (!category.varying.empty()) {
    out["varying"] = category.varying;
    out["values"] = category.values;
  }
  return out;
}

nlohmann::ordered_json test_json(const AttributeTest& test) {
  nlohmann::ordered_json out;
  if (!test.subject.empty()) out["subject"] = test.subject;
  out["attribute"] = test.attribute;
  out["value"] = test.value;
  if (test.negated) out["negated"] = true;
  return out;
}

// "a, b or c".
std::string either(const std::vector<std::string>& values, const char* word) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += i + 1 == values.size() ? std::string(" ") + word + " " : ", ";
    out += values[i];
  }
  return out;
}

// In the words explain uses for what is learned (docs/parameters.md):
// "toy that is red or blue", "cup whose color is yellow".
std::string category_words(const Category& category) {
  std::string out = category.shared.count("kind") != 0 ? category.shared.at("kind") : "object";
  std::vector<std::string> whose;
  for (const auto& [key, value] : category.shared) {
    if (key != "kind") whose.push_back(key + " is " + value);
  }
  if (!whose.empty()) out += " whose " + either(whose, "and");
  if (!category.varying.empty()) out += " that is " + either(category.values, "or");
  return out;
}

std::string test_words(const AttributeTest& t) {
  return t.attribute + (t.negated ? " is not " : " is ") + t.value;
}

// "the empty cup with the least distance".
std::string choice_words(const ObjectChoice& choice, const Category& category) {
  std::string before;
  std::vector<std::string> whose;
  for (const auto& t : choice.prefer) {
    if (t.value == "true" && !t.negated) {
      before += t.attribute + " ";
    } else {
      whose.push_back(test_words(t));
    }
  }
  std::string out = "the " + before + category_words(category);
  if (!whose.empty()) out += " whose " + either(whose, "and");
  return out + " with the " + (choice.descending ? "most " : "least ") + choice.order_by;
}

// "box when the item's color is red, else shelf".
std::string list_words(const DecisionList& list) {
  std::string out;
  for (const auto& c : list.cases) {
    std::vector<std::string> tests;
    for (const auto& t : c.when) tests.push_back("the " + t.subject + "'s " + test_words(t));
    out += c.then + " when " + either(tests, "and") + ", ";
  }
  return out + "else " + list.otherwise;
}

std::string rule_sentence(const LearnedParameter& p) {
  std::string head = p.behavior + "'s " + p.name + ": ";
  if (p.kind == ParameterKind::number) {
    return head + format_quantity(*p.target, p.unit) + " (" + p.low->to_string() + "\u2013" +
           p.high->to_string() + " " + p.unit + ")";
  }
  if (p.choice) return head + choice_words(*p.choice, p.category);
  if (p.rule) return head + list_words(*p.rule);
  return head + "a " + category_words(p.category);
}

}  // namespace

void write_parameter_task_yaml(const ParameterTaskGenerator& generator, std::ostream& out,
                               const ProgressCallback& progress) {
  const Task& header = generator.header();
  out << parameters_comment(generator.options());
  out << "name: " << header.name << "\nbehaviors:\n";
  for (const auto& spec : header.catalogue.behaviors())
    out << "  " << spec.id << ": " << parameters_yaml(spec) << "\n";
  out << "objects:\n";
  for (const auto& object : header.objects)
    out << object_yaml(object, generator.options().attributes);
  out << "demonstrations:\n";
  // In batches, as write_generated_yaml: a million never sit in memory.
  std::string buffer;
  const std::size_t n = generator.options().demonstrations;
  for (std::size_t d = 0; d < n; ++d) {
    append_demonstration(generator.demonstration(d), buffer);
    if (buffer.size() > (1U << 20)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
      if (progress) progress(d + 1);
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}

std::string parameter_task_yaml(const ParameterTaskGenerator& generator) {
  std::ostringstream out;
  write_parameter_task_yaml(generator, out);
  return out.str();
}

std::vector<std::string> describe_hidden_rules(const ParameterTaskGenerator& generator) {
  const ParameterModel& hidden = generator.hidden();
  std::vector<std::string> out;
  for (const auto& p : hidden.parameters) out.push_back(rule_sentence(p));
  for (const auto& q : hidden.quantifiers)
    out.push_back(q.behavior + ": every " + category_words(q.category));
  return out;
}

std::string hidden_rules_json(const ParameterTaskGenerator& generator) {
  const ParameterGenerateOptions& o = generator.options();
  const ParameterModel& hidden = generator.hidden();
  const std::vector<std::string> sentences = describe_hidden_rules(generator);
  nlohmann::ordered_json out;
  out["task"] = generator.header().name;
  out["options"] = {{"objects", o.objects},
                    {"attributes", o.attributes},
                    {"values", o.values},
                    {"demonstrations", o.demonstrations},
                    {"seed", o.seed}};
  nlohmann::ordered_json rules = nlohmann::ordered_json::array();
  std::size_t sentence = 0;
  for (const auto& p : hidden.parameters) {
    nlohmann::ordered_json rule;
    rule["behavior"] = p.behavior;
    rule["parameter"] = p.name;
    if (p.kind == ParameterKind::number) {
      rule["rule"] = "number";
      rule["low"] = amount_json(*p.low);
      rule["high"] = amount_json(*p.high);
      rule["target"] = amount_json(*p.target);
      rule["unit"] = p.unit;
    } else {
      rule["rule"] = p.choice ? "choice" : p.rule ? "argument" : "category";
      rule["category"] = category_json(p.category);
    }
    if (p.choice) {
      nlohmann::ordered_json prefer = nlohmann::ordered_json::array();
      for (const auto& t : p.choice->prefer) prefer.push_back(test_json(t));
      rule["prefer"] = prefer;
      rule["order_by"] = p.choice->order_by;
      rule["descending"] = p.choice->descending;
    }
    if (p.rule) {
      nlohmann::ordered_json cases = nlohmann::ordered_json::array();
      for (const auto& c : p.rule->cases) {
        nlohmann::ordered_json when = nlohmann::ordered_json::array();
        for (const auto& t : c.when) when.push_back(test_json(t));
        cases.push_back({{"when", when}, {"then", c.then}});
      }
      rule["cases"] = cases;
      rule["otherwise"] = p.rule->otherwise;
    }
    rule["text"] = sentences[sentence++];
    rules.push_back(std::move(rule));
  }
  for (const auto& q : hidden.quantifiers) {
    nlohmann::ordered_json rule;
    rule["behavior"] = q.behavior;
    rule["parameter"] = q.parameter;
    rule["rule"] = "quantifier";
    rule["category"] = category_json(q.category);
    rule["text"] = sentences[sentence++];
    rules.push_back(std::move(rule));
  }
  out["rules"] = std::move(rules);
  return out.dump(2) + "\n";
}

}  // namespace precon
