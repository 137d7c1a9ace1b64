// XES events that give their behavior's ID (issue 18, "Round trips"):
// `precon:behavior` is the ID, `concept:name` its name; the ID is checked
// where it is written, and within a log each ID has one name and each name
// one ID (log_import_test.cpp, XesImport.DeclarationsAndBehaviorIdsFoundByFuzzing,
// has more of their errors).
#include <gtest/gtest.h>

#include <string>

#include "formats/xes/xes_reader.hpp"
#include "precon/util/error.hpp"

namespace precon {
namespace xes_behavior_test {  // its own names in a unity build (CMakeLists.txt)
namespace {

std::string event(const std::string& name, const std::string& behavior = "") {
  std::string out = "<event><string key=\"concept:name\" value=\"" + name + "\"/>";
  if (!behavior.empty())
    out += "<string key=\"precon:behavior\" value=\"" + behavior + "\"/>";
  return out + "</event>\n";
}

std::string xes(const std::string& events) {
  return "<log xes.version=\"2.0\" xmlns=\"http://www.xes-standard.org/\">\n"
         "<extension name=\"precon\" prefix=\"precon\" "
         "uri=\"urn:precon:xes:extension:precon\"/>\n<trace>\n" +
         events + "</trace>\n</log>\n";
}

// ID=name per behavior, in order ("F=Add Flour b= "), then the steps.
std::string read(const std::string& text, bool sort_by_time = false) {
  LogReadOptions options;
  options.sort_by_time = sort_by_time;
  LoggedTask logged = parse_xes(text, "b.xes", options);
  std::string out;
  for (const BehaviorSpec& spec : logged.header.catalogue.behaviors())
    out += spec.id + "=" + spec.name + " ";
  out += "|";
  for (std::uint32_t s : logged.log.demonstration(0))
    out += " " + logged.header.catalogue.behaviors()[logged.log.symbol(s).behavior].id;
  return out;
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_xes(text, "b.xes", LogReadOptions{});
  } catch (const InputError& e) {
    return e.where().to_string() + ": " + e.message();
  }
  return "no error";
}

TEST(XesBehavior, TheAttributeGivesTheIdAndConceptNameTheName) {
  EXPECT_EQ(read(xes(event("Add Flour", "F") + event("Stir") + event("Add Flour", "F"))),
            "F=Add Flour Stir= | F Stir F");
  // Without it, the name is mapped, as for any log.
  EXPECT_EQ(read(xes(event("Add Flour"))), "Add_20Flour=Add Flour | Add_20Flour");
  // Named by its own ID: no name; the mapped ID given is the mapping's.
  EXPECT_EQ(read(xes(event("F", "F") + event("F"))), "F= | F F");
  EXPECT_EQ(read(xes(event("Add flour", "Add_20flour") + event("Add flour"))),
            "Add_20flour=Add flour | Add_20flour Add_20flour");
}

TEST(XesBehavior, ANameMayBeAnotherBehaviorsIdOrMappedForm) {
  // a is named "b"; b has no name: two behaviors, told apart by the ID.
  EXPECT_EQ(read(xes(event("b", "a") + event("b") + event("b", "a"))), "a=b b= | a b a");
  // F named "Add Flour", and the behavior Add_20Flour (unnamed).
  EXPECT_EQ(read(xes(event("Add Flour", "F") + event("Add_20Flour"))),
            "F=Add Flour Add_20Flour= | F Add_20Flour");
}

TEST(XesBehavior, ReadInTimeOrderToo) {
  auto timed = [](const std::string& name, const std::string& behavior,
                  const std::string& time) {
    return "<event><string key=\"concept:name\" value=\"" + name +
           "\"/><string key=\"precon:behavior\" value=\"" + behavior +
           "\"/><date key=\"time:timestamp\" value=\"" + time + "\"/></event>\n";
  };
  EXPECT_EQ(read(xes(timed("Stir it", "St", "2024-01-01T10:00:00Z") +
                     timed("Add Flour", "F", "2024-01-01T09:00:00Z")),
                 true),
            "F=Add Flour St=Stir it | F St");
}

TEST(XesBehavior, ABadIdIsAnErrorWhereTheAttributeIs) {
  std::string bad = error_of(xes(event("Add Flour", "Add Flour")));
  EXPECT_EQ(bad.substr(0, bad.find(": ") + 2), "b.xes:4:54: ") << bad;
  EXPECT_NE(bad.find("precon:behavior: expected a behavior ID"), std::string::npos)
      << bad;
  EXPECT_NE(error_of(xes(event("x", "1a"))).find("got '1a'"), std::string::npos);
  EXPECT_NE(error_of(xes(event("x", "B+E"))).find("expected a behavior ID"),
            std::string::npos);
  // No value is no ID.
  EXPECT_NE(error_of(xes("<event><string key=\"concept:name\" value=\"x\"/><string "
                         "key=\"precon:behavior\"/></event>"))
                .find("got ''"),
            std::string::npos);
}

TEST(XesBehavior, OneIdTwoNamesOrOneNameTwoIdsIsAnError) {
  // The second event's attribute, on line 5, column 50 (54 after "Add Flour").
  std::string two_names = error_of(xes(event("Add Flour", "F") + event("Flour", "F")));
  EXPECT_EQ(two_names.substr(0, 10), "b.xes:5:50") << two_names;
  EXPECT_NE(
      two_names.find("behavior 'F' has two names in one log, 'Add Flour' and 'Flour'"),
      std::string::npos)
      << two_names;
  // F named, then F by its ID alone: "F" is F without a name.
  EXPECT_NE(error_of(xes(event("Add Flour", "F") + event("F"))).find("two names"),
            std::string::npos);
  std::string two_ids = error_of(xes(event("Add Flour", "F") + event("Add Flour", "G")));
  EXPECT_EQ(two_ids.substr(0, 10), "b.xes:5:54") << two_ids;
  EXPECT_NE(two_ids.find("activity name 'Add Flour' names two behaviors, 'F' and 'G'"),
            std::string::npos)
      << two_ids;
  // The name alone is the behavior Add_20Flour named "Add Flour": F has it.
  EXPECT_NE(
      error_of(xes(event("Add Flour", "F") + event("Add Flour"))).find("two behaviors"),
      std::string::npos);
  EXPECT_NE(
      error_of(xes(event("Add Flour") + event("Add Flour", "F"))).find("two behaviors"),
      std::string::npos);
  // Two names mapping to one ID keep their error.
  EXPECT_NE(error_of(xes(event("Add flour") + event("Add_20flour"))).find("both map"),
            std::string::npos);
}

}  // namespace
}  // namespace xes_behavior_test
}  // namespace precon
