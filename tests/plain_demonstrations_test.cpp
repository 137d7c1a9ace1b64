// A YAML task file's plain `demonstrations:` list, read without yaml-cpp
// (issue 35, item 9): the same task, or the same error at the same place,
// as yaml-cpp's node tree gives for any task file; and the plain form is
// taken whenever the list is one. The reference is yaml-cpp itself, a YAML
// 1.2 parser, not the code under test.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "formats/task_file/plain_demonstrations.hpp"
#include "formats/task_file/yaml_checks.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/task/event_log.hpp"
#include "precon/util/error.hpp"

namespace precon {
namespace {

// A task as text, every field that reading fills: equal strings, equal tasks.
// `columns`: where each demonstration, step, argument and state starts (an
// event log keeps only a demonstration's line).
std::string describe(const Task& task, bool columns = true) {
  auto at = [&](const Location& where) {
    return columns ? "@" + std::to_string(where.line) + ":" + std::to_string(where.column)
                   : std::string();
  };
  std::string out = "name=" + task.name + " threshold=" + task.threshold.to_string() + "\n";
  for (const auto& b : task.catalogue.behaviors()) {
    out += "behavior " + b.id;
    for (const auto& p : b.parameters) out += " " + p.name;
    out += "\n";
  }
  for (const auto& d : task.demonstrations) {
    out += std::to_string(d.where.line) +
           (columns ? ":" + std::to_string(d.where.column) : std::string()) + " ";
    for (const auto& s : d.steps) {
      out += s.behavior + "(" + s.amount.to_string();
      for (const auto& a : s.arguments)
        out += " " + a.name + "=" + a.value +
               (a.number ? "#" + a.number->to_string() : "") + at(a.where);
      out += ")" + at(s.where) + " ";
    }
    for (const auto& state : d.states) {
      out += "[" + std::to_string(state.step) + at(state.where);
      for (const auto& o : state.objects) {
        out += " " + o.object + at(o.where);
        for (const auto& [name, value] : o.attributes) out += "." + name + "=" + value;
      }
      out += "] ";
    }
    out += "\n";
  }
  out += "told " + std::to_string(task.told.preconditions.size()) + " " +
         std::to_string(task.told.required.size()) + "\n";
  return out;
}

template <class Read>
std::string outcome(Read read, bool columns = true) {
  try {
    return "ok " + describe(read(), columns);
  } catch (const InputError& e) {
    return std::string("error ") + e.what();
  }
}

const std::vector<std::string> kIds = {"A", "Bo", "St_2", "x1", "W", "Z9"};
const std::vector<std::string> kAmounts = {"", "(1)", "(2)", "(0.5)", "(1/2)", "(3/4)"};

std::string spaces(int lo, int hi) { return std::string(*rc::gen::inRange(lo, hi + 1), ' '); }

// One item's text in the plain form: steps with amounts, one or two spaces
// between them.
std::string plain_steps() {
  const int n = *rc::gen::inRange(1, 5);
  std::string out;
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += spaces(1, 2);
    out += *rc::gen::elementOf(kIds) + *rc::gen::elementOf(kAmounts);
  }
  return out;
}

// Steps the notation refuses (each error at its place in the file), and a
// state with no step after it (an empty demonstration).
const std::vector<std::string> kBadSteps = {
    "A(",          "A()",        "A(0)", "(1)",    "B(x=)", "[t1 box",
    "[t1] [t2] A", "Bo(toy=t1,", "=x",   "A(1/0)", "[t1]",  "A(x=1, x=2)"};
const std::vector<std::string> kScenes = {"[t1 box] ", "[t1.color=red box.open=true] ",
                                          "[box] ", "[t1]  "};
const std::vector<std::string> kArgumentSteps = {"Put(toy=t1)", "Put(toy=t1, place=box)",
                                                 "Bo(2, toy=t1)", "W(place=box)"};

// An item in quotes, `"TEXT"` or `'TEXT'`, that the plain reading takes: the
// steps, perhaps after a scene, with arguments, spaces inside the quotes, a
// wrong step (an error at its place), and spaces after.
std::string quoted_item(const std::string& steps) {
  std::string text = spaces(0, 1);
  if (*rc::gen::arbitrary<bool>()) text += *rc::gen::elementOf(kScenes);
  text += steps;
  if (*rc::gen::arbitrary<bool>()) text += " " + *rc::gen::elementOf(kArgumentSteps);
  if (*rc::gen::inRange(0, 8) == 0) text += " " + *rc::gen::elementOf(kBadSteps);
  text += spaces(0, 1);
  const std::string quote = *rc::gen::arbitrary<bool>() ? "\"" : "'";
  return quote + text + quote + spaces(0, 2);
}

// What breaks the plain form (or is an error): yaml-cpp reads these. Quoted
// ones: an escape, a quote inside, a tab, non-ASCII, a comment or more text
// after the closing quote, no closing quote on the line, an empty or blank
// text (its error is at the quote), characters outside the notation.
std::string breaker_item(const std::string& steps) {
  switch (*rc::gen::inRange(0, 26)) {
    case 0:
      return "\"" + steps + "\\x41\"";
    case 1:
      return "'" + steps + " it''s'";
    case 2:
      return "[A, Bo(2)]";
    case 3:
      return steps + " # a comment";
    case 4:
      return steps + "#x";
    case 5:
      return "~";
    case 6:
      return "null";
    case 7:
      return "";
    case 8:
      return "A: B";
    case 9:
      return "\xC3\x84(1) A";  // Ä
    case 10:
      return "A(";
    case 11:
      return "- A B";
    case 12:
      return "{a: b}";
    case 13:
      return "A\tB";
    case 14:
      return "\"" + steps + " \\\"A\\\"\"";  // "... \"A\""
    case 15:
      return "\"" + steps + "\tA\"";
    case 16:
      return "'\xC3\x84 " + steps + "'";
    case 17:
      return "\"" + steps + "\" # a comment";
    case 18:
      return "\"" + steps + "\" A";
    case 19:
      return "\"\"";
    case 20:
      return "'  '";
    case 21:
      return "\"" + steps + " A#B: C\"";
    case 22:
      return "\"" + steps;  // not closed on its line
    case 23:
      return "'" + steps + " \"A\"'";
    case 24:
      return "\"" + steps + "\\\n\"";
    default:
      return "&x A";
  }
}

struct Document {
  std::string text;
  bool plain = true;  // the list has the plain form (and nothing contrived)
};

Document random_document() {
  Document doc;
  std::vector<std::string> header;
  if (*rc::gen::arbitrary<bool>()) header.push_back("name: made up\n");
  if (*rc::gen::arbitrary<bool>()) header.push_back("threshold: 0.5\n");
  if (*rc::gen::arbitrary<bool>())
    header.push_back(
        "behaviors:\n"
        "  A: {name: Add, amounts: [1, 2, 0.5, 1/2, 3/4]}\n"
        "  Bo: {name: Boil}\n  St_2: {name: Stir}\n  x1: {name: X}\n"
        "  W: {name: Wait}\n  Z9: {name: Zest, amounts: [1, 2, 1/2, 3/4]}\n");
  if (*rc::gen::arbitrary<bool>()) header.push_back("# a comment line\n");
  if (*rc::gen::arbitrary<bool>()) header.push_back("optional: [W]\n");
  const std::size_t before = *rc::gen::inRange<std::size_t>(0, header.size() + 1);
  for (std::size_t i = 0; i < before; ++i) doc.text += header[i];
  doc.text += "demonstrations:" + spaces(0, 1) + "\n";
  const int indent = *rc::gen::elementOf(std::vector<int>{0, 2, 4});
  const int items = *rc::gen::inRange(1, 7);
  for (int i = 0; i < items; ++i) {
    switch (*rc::gen::inRange(0, 8)) {
      case 0: doc.text += "\n"; break;
      case 1: doc.text += spaces(0, 6) + "# between\n"; break;
      default: break;
    }
    std::string line = std::string(static_cast<std::size_t>(indent), ' ') + "-" +
                       spaces(1, 2);
    std::string steps = plain_steps();
    switch (*rc::gen::inRange(0, 16)) {
      case 0:
        line += breaker_item(steps);
        doc.plain = false;
        break;
      case 3:
      case 4:
      case 5:
        line += quoted_item(steps);
        break;
      case 6:  // a wrong step, unquoted
        line += steps + " " + *rc::gen::elementOf(kBadSteps);
        doc.plain = false;  // `[t1]` alone is not plain
        break;
      case 1:  // another indentation
        line = std::string(static_cast<std::size_t>(indent + 1), ' ') + "- " + steps;
        doc.plain = false;
        break;
      case 2:  // the text continued on the next line
        line += steps + "\n" + std::string(static_cast<std::size_t>(indent + 2), ' ') + "Bo";
        doc.plain = false;
        break;
      default:
        line += steps + spaces(0, 2);
        break;
    }
    if (*rc::gen::inRange(0, 20) == 0) {
      line += "\r";
      doc.plain = false;
    }
    doc.text += line + "\n";
  }
  for (std::size_t i = before; i < header.size(); ++i) doc.text += header[i];
  if (*rc::gen::inRange(0, 20) == 0) {  // the key twice
    doc.text += "demonstrations:\n  - A\n";
    doc.plain = false;
  }
  if (*rc::gen::inRange(0, 10) == 0) doc.text.pop_back();  // no final line end
  return doc;
}

RC_GTEST_PROP(PlainDemonstrations, ReadAsYamlCppReadsTheWholeFile, ()) {
  const Document doc = random_document();
  const std::string fast = outcome([&] { return parse_task_yaml(doc.text, "t.yaml"); });
  const std::string tree =
      outcome([&] { return detail::parse_task_yaml_tree(doc.text, "t.yaml"); });
  RC_ASSERT(fast == tree);
  if (doc.plain) RC_ASSERT(detail::split_plain_demonstrations(doc.text).has_value());
  RC_TAG(doc.plain ? "plain" : "not plain", fast.starts_with("ok") ? "ok" : "error");
}

// Read into an event log (what learning reads), the same task as the tree,
// with the same arguments and states, or the same error.
RC_GTEST_PROP(PlainDemonstrations, AsAnEventLogTheSameTaskAsYamlCppReads, ()) {
  const Document doc = random_document();
  const std::string logged =
      outcome([&] { return task_of(parse_logged_yaml(doc.text, "t.yaml")); }, false);
  const std::string tree =
      outcome([&] { return detail::parse_task_yaml_tree(doc.text, "t.yaml"); }, false);
  RC_ASSERT(logged == tree);
}

// Where the items are: when reading them fails (a wrong step, unquoted or
// in quotes, is the first error of a file whose header is right), yaml-cpp's
// reading of the whole file fails with the same error at the same place.
// (parse_task_yaml itself gives yaml-cpp's error for a file of up to 4 MiB.)
RC_GTEST_PROP(PlainDemonstrations, AWrongItemIsWhereYamlCppSaysItIs, ()) {
  const Document doc = random_document();
  // The key twice is yaml-cpp's error, found in the split's rest: read whole.
  const bool once = doc.text.find("demonstrations:") == doc.text.rfind("demonstrations:");
  const auto plain = once ? detail::split_plain_demonstrations(doc.text) : std::nullopt;
  const std::string items = outcome([&] {
    Task task;
    if (plain) detail::add_plain_demonstrations(*plain, "t.yaml", task);
    return task;
  });
  RC_TAG(plain ? "split" : "not split", items.starts_with("ok") ? "ok" : "error");
  if (!items.starts_with("error")) return;
  RC_ASSERT(items ==
            outcome([&] { return detail::parse_task_yaml_tree(doc.text, "t.yaml"); }));
}

// A quoted item is where yaml-cpp puts it: the demonstration at the quote,
// its steps in the text after it.
TEST(PlainDemonstrations, AQuotedItemsTextStartsAfterTheQuote) {
  const std::string text = "demonstrations:\n  - \" [t1] A(toy=t1)  \"  \n  - 'Bo'\n";
  auto plain = detail::split_plain_demonstrations(text);
  ASSERT_TRUE(plain.has_value());
  ASSERT_EQ(plain->items.size(), 2u);
  EXPECT_EQ(plain->items[0].text, " [t1] A(toy=t1)  ");
  EXPECT_EQ(plain->items[0].column, 6);
  EXPECT_TRUE(plain->items[0].quoted);
  EXPECT_EQ(plain->items[1].text, "Bo");
  EXPECT_EQ(plain->items[1].column, 6);
  const Task task = parse_task_yaml(text, "t.yaml");
  ASSERT_EQ(task.demonstrations.size(), 2u);
  EXPECT_EQ(task.demonstrations[0].where.column, 5);
  EXPECT_EQ(task.demonstrations[0].steps.at(0).where.column, 12);
  EXPECT_EQ(task.demonstrations[1].where.column, 5);
  EXPECT_EQ(task.demonstrations[1].steps.at(0).where.column, 6);
}

// An item of nothing after its dash, at the very end of the text, is left
// to yaml-cpp, and nothing past the text is read: the text is copied into a
// buffer of exactly its size, so that AddressSanitizer sees a read past it
// (fuzz_task found one: the quoted reading looked at the character after
// `- `).
TEST(PlainDemonstrations, AnEmptyItemAtTheEndIsLeftToYamlCpp) {
  for (const std::string text : {"demonstrations:\n  - ", "demonstrations:\n  - A\n  - "}) {
    const std::unique_ptr<char[]> exact(new char[text.size()]);
    std::copy(text.begin(), text.end(), exact.get());
    EXPECT_FALSE(detail::split_plain_demonstrations({exact.get(), text.size()}).has_value())
        << text;
  }
}

// Where the plain items are: each line emptied, the key's line `[]`, every
// other line and column kept.
TEST(PlainDemonstrations, TheRestKeepsEveryOtherLineWhereItWas) {
  const std::string text =
      "name: t\ndemonstrations:\n  - A B(2)\n\n  # c\n  - Bo   \nthreshold: 0.5\n";
  auto plain = detail::split_plain_demonstrations(text);
  ASSERT_TRUE(plain.has_value());
  EXPECT_EQ(plain->rest, "name: t\ndemonstrations: []\n\n\n  # c\n\nthreshold: 0.5\n");
  EXPECT_EQ(plain->key_line, 2);
  ASSERT_EQ(plain->items.size(), 2u);
  EXPECT_EQ(plain->items[0].text, "A B(2)");
  EXPECT_EQ(plain->items[0].line, 3);
  EXPECT_EQ(plain->items[0].column, 5);
  EXPECT_EQ(plain->items[1].text, "Bo");
  EXPECT_EQ(plain->items[1].line, 6);
}

// A large task file whose list is not plain is refused, pointing at the
// forms that are read fast; a plain one of the same size is read, unquoted
// or quoted, and a wrong step in it is an error at its place (as yaml-cpp's
// reading says it in a small file with the same line).
TEST(PlainDemonstrations, ALargeListThatIsNotPlainIsRefusedWithWhatToDo) {
  const std::string wrong = "  - \"A B(0) Bo\"\n";
  std::string plain = "demonstrations:\n";
  std::string quoted = "demonstrations:\n";
  std::string escaped = "demonstrations:\n";
  std::string quoted_wrong = "demonstrations:\n" + wrong;
  std::size_t items = 0;
  while (plain.size() <= detail::kMaxYamlTreeBytes) {
    plain += "  - A B(2) Bo\n";
    quoted += "  - \"[t1] A B(2) Bo\"\n";
    escaped += "  - \"A B(2)\\x20Bo\"\n";
    quoted_wrong += "  - 'A B(2) Bo'\n";
    ++items;
  }
  EXPECT_EQ(parse_task_yaml(plain, "big.yaml").demonstrations.size(), items);
  EXPECT_EQ(parse_task_yaml(quoted, "big.yaml").demonstrations.size(), items);
  EXPECT_EQ(
      outcome([&] { return parse_task_yaml(quoted_wrong, "big.yaml"); }), outcome([&] {
        return detail::parse_task_yaml_tree("demonstrations:\n" + wrong, "big.yaml");
      }));
  try {
    (void)parse_task_yaml(escaped, "big.yaml");
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "big.yaml:1:1: a YAML task file of more than 4 MiB whose demonstrations are "
        "not a plain list (one `- STEPS` or `- \"STEPS\"` a line): write them so, or "
        "use the text form or an event log (docs/formats.md)");
  }
}

}  // namespace
}  // namespace precon
