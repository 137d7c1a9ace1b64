// with_told_facts (precon ask): told facts written into a YAML task file's
// text keep every other line byte for byte, and the result reads back as the
// same task with the new told facts.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <string>
#include <vector>

#include "precon/formats/task_file.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"

namespace precon::told_writer_test {
namespace {

const std::vector<std::string> kIds = {"a", "b", "c", "d", "e"};

ToldName name(const std::string& id) { return ToldName{id, {}}; }

// Random told facts that validate: a behavior's needs come before it in kIds
// (no cycle), nobody is both required and optional.
ToldFacts random_told() {
  ToldFacts told;
  for (std::size_t i = 0; i < kIds.size(); ++i) {
    int what = *rc::gen::inRange(0, 6);
    if (what == 0) {
      ToldPreconditions p{name(kIds[i]), {}};
      for (std::size_t j = 0; j < i; ++j)
        if (*rc::gen::arbitrary<bool>()) p.needs.push_back(name(kIds[j]));
      told.preconditions.push_back(std::move(p));
    }
    if (what == 1) told.required.push_back(name(kIds[i]));
    if (what == 2) told.optional.push_back(name(kIds[i]));
  }
  return told;
}

std::string list_text(const std::vector<ToldName>& names, bool flow,
                      const std::string& comment) {
  std::string out;
  if (flow || names.empty()) {
    out = " [";
    for (std::size_t i = 0; i < names.size(); ++i)
      out += (i > 0 ? ", " : "") + names[i].id;
    return out + "]" + comment + "\n";
  }
  out = comment + "\n";
  for (const auto& n : names) out += "  - " + n.id + "\n";
  return out;
}

// One top-level entry's text; `told` marks the told keys.
struct Chunk {
  std::string text;
  bool told = false;
};

std::string random_comment() {
  return *rc::gen::arbitrary<bool>()
             ? "   # a comment " + std::to_string(*rc::gen::inRange(0, 99))
             : "";
}

std::vector<Chunk> told_chunks(const ToldFacts& told) {
  std::vector<Chunk> chunks;
  if (!told.preconditions.empty() || *rc::gen::arbitrary<bool>()) {
    std::string text = "preconditions:";
    if (*rc::gen::arbitrary<bool>()) {  // flow: {a: [], b: [a]}
      text += " {";
      for (std::size_t i = 0; i < told.preconditions.size(); ++i) {
        text += (i > 0 ? ", " : "") + told.preconditions[i].behavior.id + ": [";
        for (std::size_t j = 0; j < told.preconditions[i].needs.size(); ++j)
          text += (j > 0 ? ", " : "") + told.preconditions[i].needs[j].id;
        text += "]";
      }
      text += "}" + random_comment() + "\n";
    } else if (told.preconditions.empty()) {
      text += random_comment() + "\n";  // null: nothing told
    } else {
      text += random_comment() + "\n";
      for (const auto& p : told.preconditions) {
        if (*rc::gen::arbitrary<bool>()) text += "  # about " + p.behavior.id + "\n";
        text += "  " + p.behavior.id + ":" +
                list_text(p.needs, *rc::gen::arbitrary<bool>(), "");
        // block lists under a mapping key are indented further
      }
    }
    chunks.push_back({text, true});
  }
  if (!told.required.empty() || *rc::gen::arbitrary<bool>())
    chunks.push_back({"required:" + list_text(told.required, *rc::gen::arbitrary<bool>(),
                                              random_comment()),
                      true});
  if (!told.optional.empty() || *rc::gen::arbitrary<bool>())
    chunks.push_back({"optional:" + list_text(told.optional, *rc::gen::arbitrary<bool>(),
                                              random_comment()),
                      true});
  return chunks;
}

// A random task file: its entries in random order, with comments and blank
// lines between them and inside them.
std::vector<Chunk> random_task(const ToldFacts& told) {
  std::vector<Chunk> entries = told_chunks(told);
  entries.push_back({"name: \"A task\"" + random_comment() + "\n", false});
  std::string behaviors = "behaviors:\n";
  for (const auto& id : kIds) {
    behaviors += "  " + id + ":";
    behaviors += *rc::gen::arbitrary<bool>() ? " {name: Do " + id + "}\n" : "\n";
    if (*rc::gen::arbitrary<bool>()) behaviors += "    # indented comment\n";
  }
  entries.push_back({behaviors, false});
  std::string demos = "demonstrations:";
  if (*rc::gen::arbitrary<bool>()) {
    demos += " [\"a b c d e\", \"b a c e d\"]\n";
  } else {
    demos += "\n  - a b c d e\n\n  # between demonstrations\n  - [b, a, c, e, d]\n";
  }
  entries.push_back({demos, false});
  std::vector<Chunk> shuffled;
  while (!entries.empty()) {
    auto at = *rc::gen::inRange<std::size_t>(0, entries.size());
    shuffled.push_back(entries[at]);
    entries.erase(entries.begin() + static_cast<std::ptrdiff_t>(at));
  }
  entries = std::move(shuffled);
  std::vector<Chunk> chunks;
  if (*rc::gen::arbitrary<bool>()) chunks.push_back({"# A task file\n\n", false});
  for (const auto& entry : entries) {
    chunks.push_back(entry);
    int between = *rc::gen::inRange(0, 4);
    if (between == 1) chunks.push_back({"\n", false});
    if (between == 2) chunks.push_back({"# before the next key\n", false});
    if (between == 3) chunks.push_back({"\n# a comment\n\n", false});
  }
  return chunks;
}

std::string joined(const std::vector<Chunk>& chunks, bool with_told) {
  std::string out;
  for (const auto& c : chunks)
    if (with_told || !c.told) out += c.text;
  return out;
}

RC_GTEST_PROP(ToldWriter, WritesTheToldFactsAndKeepsEveryOtherLine, ()) {
  const ToldFacts old_told = random_told();
  const ToldFacts new_told = random_told();
  const std::vector<Chunk> chunks = random_task(old_told);
  const std::string text = joined(chunks, true);
  RC_LOG() << text;
  const Task before = parse_task_yaml(text, "t.yaml");
  RC_ASSERT(before.told == old_told);

  const std::string written = with_told_facts(text, new_told, "t.yaml");
  RC_LOG() << "written:\n" << written;
  const Task after = parse_task_yaml(written, "t.yaml");
  RC_ASSERT(after.told == new_told);
  RC_ASSERT(after.name == before.name);
  RC_ASSERT(after.demonstrations.size() == before.demonstrations.size());
  for (std::size_t i = 0; i < before.demonstrations.size(); ++i)
    RC_ASSERT(after.demonstrations[i].steps == before.demonstrations[i].steps);
  RC_ASSERT(after.catalogue.behaviors().size() == before.catalogue.behaviors().size());

  // Nothing told: exactly the lines that are not told facts, byte for byte.
  RC_ASSERT(with_told_facts(text, ToldFacts{}, "t.yaml") == joined(chunks, false));
  // Writing again replaces what was written; the rest stays.
  RC_ASSERT(with_told_facts(written, ToldFacts{}, "t.yaml") == joined(chunks, false));
  RC_ASSERT(with_told_facts(written, new_told, "t.yaml") == written);
}

TEST(ToldWriter, ReplacesInPlaceAndAppendsTheRest) {
  const std::string text =
      "# my task\n"
      "name: t   # its name\n"
      "preconditions: {b: [a]}  # told before\n"
      "\n"
      "# the demonstrations\n"
      "demonstrations:\n"
      "  - a b\n"
      "  - b a\n"
      "\n"
      "# the end\n";
  ToldFacts told;
  told.preconditions.push_back({name("b"), {name("a")}});
  told.preconditions.push_back({name("a"), {}});
  told.required.push_back(name("b"));
  EXPECT_EQ(with_told_facts(text, told, "t.yaml"),
            "# my task\n"
            "name: t   # its name\n"
            "preconditions:\n"
            "  b: [a]\n"
            "  a: []\n"
            "\n"
            "# the demonstrations\n"
            "demonstrations:\n"
            "  - a b\n"
            "  - b a\n"
            "required: [b]\n"
            "\n"
            "# the end\n");
}

// Told alternatives and not_alternatives: a told group replaced where it is
// (its comment line kept), the other appended; both read back.
TEST(ToldWriter, WritesAlternativesInPlaceAndAppendsNotAlternatives) {
  const std::string text =
      "demonstrations:\n"
      "  - a x c\n"
      "  - a y c\n"
      "# the filling\n"
      "alternatives: [[x, z]]   # told before\n"
      "name: t\n";
  ToldFacts told;
  told.alternatives.push_back(ToldGroup{{name("x"), name("y")}, {}});
  told.not_alternatives.push_back(ToldGroup{{name("a"), name("c")}, {}});
  told.not_alternatives.push_back(ToldGroup{{name("c"), name("y"), name("x")}, {}});
  const std::string written = with_told_facts(text, told, "t.yaml");
  EXPECT_EQ(written,
            "demonstrations:\n"
            "  - a x c\n"
            "  - a y c\n"
            "# the filling\n"
            "alternatives: [[x, y]]\n"
            "name: t\n"
            "not_alternatives: [[a, c], [c, y, x]]\n");
  EXPECT_EQ(parse_told_yaml(with_told_facts("", told, "told.yaml"), "told.yaml"), told);
}

TEST(ToldWriter, ANewToldFileHoldsOnlyTheThreeKeys) {
  ToldFacts told;
  told.optional.push_back(name("x"));
  told.preconditions.push_back({name("y"), {name("x"), name("z")}});
  EXPECT_EQ(with_told_facts("", told, "told.yaml"),
            "preconditions:\n  y: [x, z]\noptional: [x]\n");
  EXPECT_EQ(
      parse_told_yaml(with_told_facts("# answers\n", told, "told.yaml"), "told.yaml"),
      told);
  // No line end at the end of the file: one is added before what is appended.
  EXPECT_EQ(with_told_facts("required: [a]", told, "told.yaml"),
            "preconditions:\n  y: [x, z]\noptional: [x]\n");
  EXPECT_EQ(with_told_facts("name: t", told, "t.yaml"),
            "name: t\npreconditions:\n  y: [x, z]\noptional: [x]\n");
}

TEST(ToldWriter, KeepsWindowsLineEndsAndAnIndentedTopLevel) {
  ToldFacts told;
  told.required.push_back(name("a"));
  EXPECT_EQ(with_told_facts("name: t\r\noptional: [b]\r\n# end\r\n", told, "t.yaml"),
            "name: t\r\nrequired: [a]\r\n# end\r\n");
  std::string indented = "  name: t\n  demonstrations: [a]\n";
  std::string written = with_told_facts(indented, told, "t.yaml");
  EXPECT_EQ(written, "  name: t\n  demonstrations: [a]\n  required: [a]\n");
  EXPECT_EQ(parse_task_yaml(written, "t.yaml").told, told);
}

TEST(ToldWriter, QuotesNamesYamlWouldReadAsSomethingElse) {
  ToldFacts told;
  told.required.push_back(name("null"));
  told.optional.push_back(name("yes"));
  std::string out = with_told_facts("", told, "told.yaml");
  EXPECT_EQ(out, "required: [\"null\"]\noptional: [\"yes\"]\n");
  EXPECT_EQ(parse_told_yaml(out, "told.yaml"), told);
}

TEST(ToldWriter, RefusesWhatIsNotABlockMapping) {
  EXPECT_THROW((void)with_told_facts("- a\n- b\n", ToldFacts{}, "t.yaml"), InputError);
  EXPECT_THROW(
      (void)with_told_facts("{name: t, demonstrations: [a]}\n", ToldFacts{}, "t.yaml"),
      InputError);
  EXPECT_THROW((void)with_told_facts("name: [\n", ToldFacts{}, "t.yaml"), InputError);
}

}  // namespace
}  // namespace precon::told_writer_test
