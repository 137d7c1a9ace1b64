// The exports through the program (issue 18, part 2; issue 33): XES and CSV
// event logs, Declare, BehaviorTree.CPP trees. Every XES and BT document is
// validated, as written, with xmllint against the schemas in
// tests/data/schemas; every BT tree loads by BehaviorTree.CPP's port type
// rule and runs left to right in the plan's order; Declare is read back by a
// parser of the test's own, compared with explain's JSON and checked on the
// log it was learned from by the templates' LTLf semantics; logs are read
// back to the same model.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_support.hpp"
#include "tests/declare_oracle.hpp"
#include "tests/export_support.hpp"

namespace precon::test {
namespace {

const std::string kBtSchema = shared_schema("behaviortree-cpp-4.10-step.xsd");
const std::string kXesSchema = xes_schema();

class ExportTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (!have_xmllint()) GTEST_SKIP() << "xmllint (libxml2-utils) is not installed";
  }

  // The program's stdout, which must succeed.
  std::string output(const std::string& args) const {
    CliResult r = run(args);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return r.out;
  }

  void expect_valid(const std::string& xml, const std::string& schema,
                    const std::string& what) const {
    EXPECT_EQ(schema_errors(xml, schema, path("doc")), "") << what << "\n" << xml;
  }

  // The first --helper of a scenario's thesis notes, when it has one.
  static std::string helper_of(const std::string& id) {
    std::string text = read_text(example_path(id));
    auto at = text.find("  helper: [\"");
    if (at == std::string::npos) return "";
    at += 12;
    return text.substr(at, text.find('"', at) - at);
  }
};

TEST_F(ExportTest, EveryThesisExecutionAndTaskTreeValidatesAgainstBehaviorTreeCppSchema) {
  for (const std::string& id : example_ids()) {
    std::string task = example(id);
    expect_valid(output("graph " + task + " --format btcpp"), kBtSchema, id + " graph");
    expect_valid(output("run " + task + " --format btcpp"), kBtSchema, id + " run");
    std::string helper = helper_of(id);
    if (!helper.empty()) {
      expect_valid(output("run " + task + " --format btcpp --helper '" + helper + "'"),
                   kBtSchema, id + " run with helper");
    }
  }
}

TEST_F(ExportTest, EveryThesisLogValidatesAgainstTheXesSchema) {
  for (const std::string& id : example_ids()) {
    std::string task = example(id);
    expect_valid(output("run " + task + " --format xes"), kXesSchema, id + " run");
    std::string helper = helper_of(id);
    if (!helper.empty()) {
      std::string xes = output("run " + task + " --format xes --helper '" + helper + "'");
      expect_valid(xes, kXesSchema, id + " run with helper");
      EXPECT_NE(xes.find("<string key=\"org:resource\" value=\"helper\"/>"),
                std::string::npos)
          << id;
    }
    ASSERT_EQ(
        run("learn " + task + " -o " + path("m.json") + " --export-log " + path("d.xes"))
            .exit_code,
        0);
    expect_valid(read_text(path("d.xes")), kXesSchema, id + " demonstrations");
  }
}

// Issue 33: the XES documents name the XES namespace, which IEEE 1849's
// schema has not as its target: they validate as written against the
// namespaced copy, which differs from IEEE's file only in its xs:schema
// element (and a comment saying so), and not against IEEE's own.
TEST_F(ExportTest, XesValidatesAsWrittenAgainstTheNamespacedCopyOfTheSchema) {
  std::string xes = output("run " + example("sim-1") + " --format xes");
  ASSERT_NE(xes.find("<log xes.version=\"2.0\" xmlns=\"http://www.xes-standard.org/\">"),
            std::string::npos);
  expect_valid(xes, kXesSchema, "as written");
  EXPECT_NE(schema_errors(xes, shared_schema("xes-ieee-1849-2016.xsd"), path("ieee")), "");
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  std::vector<std::string> ieee = lines(read_text(shared_schema("xes-ieee-1849-2016.xsd")));
  std::vector<std::string> copy = lines(read_text(kXesSchema));
  ASSERT_EQ(copy.size(), ieee.size() + 1);
  EXPECT_EQ(copy[1].rfind("<!-- precon:", 0), 0u) << copy[1];
  EXPECT_EQ(copy[2],
            "<xs:schema xmlns:xs=\"http://www.w3.org/2001/XMLSchema\" "
            "xmlns=\"http://www.xes-standard.org/\" "
            "targetNamespace=\"http://www.xes-standard.org/\" "
            "elementFormDefault=\"qualified\">");
  copy.erase(copy.begin() + 1, copy.begin() + 3);
  ieee.erase(ieee.begin() + 1);
  EXPECT_EQ(copy, ieee);
}

TEST_F(ExportTest, AnExecutionIsOneTraceWithItsActorsInXesAndCsv) {
  std::string task = example("sim-1");
  nlohmann::json json =
      nlohmann::json::parse(output("run " + task + " --helper '7: E(1)' --format json"));
  std::string csv = output("run " + task + " --helper '7: E(1)' --format csv");
  // One row per executed step, with the robot or the helper as resource;
  // the behaviors are named, so each row has its ID too.
  ASSERT_EQ(
      csv.rfind("case:concept:name,concept:name,precon:behavior,org:resource,amount\n",
                0),
      0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            json["steps"].size() + 1);
  EXPECT_NE(csv.find("1,Add Eggs,E,helper,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("1,Add Flour,F,robot,2\n"), std::string::npos) << csv;
  std::string xes = output("run " + task + " --helper '7: E(1)' --format xes");
  std::size_t traces = 0;
  for (std::string::size_type at = 0; (at = xes.find("<trace>", at)) != std::string::npos;
       ++at)
    ++traces;
  EXPECT_EQ(traces, 1u);
}

TEST_F(ExportTest, DemonstrationsReadBackToTheSameModelFile) {
  // Without a catalogue (the behaviors, their names and amounts are what
  // the demonstrations show), the log is everything the model holds.
  std::string task = write("t.txt",
                           "F(2) Sa(1/3) St St(1/4)\n"
                           "Sa(1/3) F(1) F(1) St(1.25)\n"
                           "St(4) F(2)\n");
  ASSERT_EQ(
      run("learn " + task + " -o " + path("m.json") + " --export-log " + path("d.xes"))
          .exit_code,
      0);
  ASSERT_EQ(
      run("learn " + task + " -o " + path("m.json") + " --export-log " + path("d.csv"))
          .exit_code,
      0);
  ASSERT_EQ(run("learn " + path("d.xes") + " --amount-key amount -o " + path("x.json"))
                .exit_code,
            0);
  ASSERT_EQ(
      run("learn " + path("d.csv") + " --amount amount -o " + path("c.json")).exit_code,
      0);
  // The same model, its demonstrations named as the export numbered them
  // (issue 33: "cases"; the task file's had no case IDs).
  auto without_cases = [](const std::string& text) {
    auto file = nlohmann::json::parse(text);
    EXPECT_EQ(file.value("cases", nlohmann::json()),
              nlohmann::json::array({"1", "2", "3"}));
    file.erase("cases");
    file.erase("checksum");
    return file;
  };
  auto model = nlohmann::json::parse(read_text(path("m.json")));
  model.erase("checksum");
  EXPECT_EQ(without_cases(read_text(path("x.json"))), model);
  EXPECT_EQ(without_cases(read_text(path("c.json"))), model);
  // That model's log is the log it was read from, byte for byte.
  ASSERT_EQ(run("learn " + path("x.json") + " -o " + path("x2.json") + " --export-log " +
                path("d2.xes"))
                .exit_code,
            0);
  EXPECT_EQ(read_text(path("d2.xes")), read_text(path("d.xes")));
}

// Issue 18's example through the program: F named "Add Flour" in a task
// file is exported with its ID and read back as F, named "Add Flour"; the
// log read back is exported again byte for byte, and its model round-trips.
TEST_F(ExportTest, ANamedBehaviorReadsBackWithItsIdAndName) {
  std::string task =
      write("f.yaml",
            "name: flour\nbehaviors:\n  F: {name: Add Flour, amounts: [1, 2], "
            "unit: cup}\n  St: {name: Stir}\n  a: {}\n"
            "demonstrations:\n  - F(2) St a\n  - St F(1) a\n");
  for (const char* ext : {".xes", ".csv"}) {
    std::string log = path(std::string("d") + ext);
    ASSERT_EQ(
        run("learn " + task + " -o " + path("m.json") + " --export-log " + log).exit_code,
        0);
    std::string read_flag =
        std::string(ext) == ".xes" ? " --amount-key amount" : " --amount amount";
    ASSERT_EQ(run("learn " + log + read_flag + " -o " + path("b.json") +
                  " --export-log " + path(std::string("e") + ext))
                  .exit_code,
              0)
        << ext;
    nlohmann::json back = nlohmann::json::parse(read_text(path("b.json")));
    EXPECT_EQ(back["demonstrations"],
              nlohmann::json::parse(R"j(["F(2) St(1) a(1)", "St(1) F(1) a(1)"])j"))
        << ext;
    EXPECT_EQ(back["behaviors"][0]["id"], "F");
    EXPECT_EQ(back["behaviors"][0]["name"], "Add Flour");
    EXPECT_EQ(back["behaviors"][1]["id"], "St");
    EXPECT_EQ(back["behaviors"][1]["name"], "Stir");
    EXPECT_EQ(read_text(path(std::string("e") + ext)), read_text(log)) << ext;
    if (std::string(ext) == ".xes") expect_valid(read_text(log), kXesSchema, "named");
    // What a log cannot carry: the catalogue's units and allowed amounts.
    EXPECT_EQ(back["catalogue_given"], false);
    EXPECT_EQ(back["behaviors"][0]["amounts"], nlohmann::json::parse(R"(["1", "2"])"));
    EXPECT_EQ(
        back["behaviors"][0].count("unit") == 0 || back["behaviors"][0]["unit"] == "",
        true);
  }
}

TEST_F(ExportTest, MappedActivityNamesAreExportedAsTheOriginalNames) {
  std::string log = write("n.csv",
                          "case:concept:name,concept:name,amount\n"
                          "1,Add flour,2\n1,\"Stir, gently\",1\n1,Caf\xC3\xA9,1\n"
                          "2,Caf\xC3\xA9,1\n2,Add flour,1\n2,Add flour,1\n");
  ASSERT_EQ(run("learn " + log + " --amount amount -o " + path("n.json") +
                " --export-log " + path("n.xes"))
                .exit_code,
            0);
  std::string xes = read_text(path("n.xes"));
  EXPECT_NE(xes.find("value=\"Stir, gently\""), std::string::npos);
  EXPECT_NE(xes.find("value=\"Add flour\""), std::string::npos);
  ASSERT_EQ(run("learn " + path("n.xes") + " --amount-key amount -o " + path("n2.json") +
                " --export-log " + path("n2.csv"))
                .exit_code,
            0);
  EXPECT_EQ(read_text(path("n2.json")), read_text(path("n.json")));
  EXPECT_NE(read_text(path("n2.csv")).find("1,\"Stir, gently\",1\n"), std::string::npos);
}

// The default constraints, and for the small tasks written here, more
// orders required (--confidence 0.01): the thesis scenarios once each keeps
// the test quick.
std::vector<std::string> flag_sets(const std::string& task) {
  if (task.find("/examples/") != std::string::npos) return {""};
  return {"", " --confidence 0.01"};
}

// Issue 33: with repeats counted as Declare counts (events), every
// demonstration satisfies the model learned from it -- the 22 example tasks,
// the XES example, and tasks with repeats, generalized behaviors, removed
// behaviors and names Declare4Py cannot read.
TEST_F(ExportTest, EveryDeclareModelHoldsOnTheLogItWasLearnedFrom) {
  std::vector<std::string> tasks;
  for (const std::string& id : example_ids()) tasks.push_back(example(id));
  tasks.push_back(source_dir() + "/examples/chapter3.txt");
  tasks.push_back(source_dir() + "/examples/nao-kitchen.yaml");
  tasks.push_back(source_dir() + "/examples/logs/dough.xes");
  tasks.push_back(write("r.txt", "a b a c\na a b c\nb a c a\n"));
  tasks.push_back(write("g.txt", "x St(1) St(2) y z\nx y z St(3)\nSt(1) St(1) y z x\n"));
  tasks.push_back(write("n.yaml",
                        "behaviors:\n  a: {name: \"it's <a>\"}\n  b: {name: Add-On}\n"
                        "  c: {name: Caf\xC3\xA9 au lait}\n"
                        "demonstrations:\n  - a b c\n  - a c b\n  - a b c\n"));
  for (const std::string& task : tasks) {
    ASSERT_EQ(run("learn " + task + " -o " + path("m.json") + " --export-log " +
                  path("d.csv"))
                  .exit_code,
              0)
        << task;
    std::vector<ltlf::Trace> traces = csv_traces(read_text(path("d.csv")));
    for (const std::string& flags : flag_sets(task)) {
      std::string decl = output("explain " + task + " --format decl" + flags);
      std::vector<std::string> problems = model_of_log_problems(decl, traces);
      EXPECT_TRUE(problems.empty()) << task << flags << ": " << problems.front() << "\n"
                                    << decl;
    }
  }
}

// What a repeat and a generalized behavior become, counted in events.
TEST_F(ExportTest, DeclareCountsEventsAndChainsMembersWhereTheLogDoes) {
  // dough.xes: "Add flour" twice in a row in demonstration 2, then Stir.
  std::string decl = output("explain " + source_dir() + "/examples/logs/dough.xes" +
                            " --format decl");
  EXPECT_NE(decl.find("Existence1[Add flour] | |\nAbsence3[Add flour] | |\n"),
            std::string::npos)
      << decl;
  EXPECT_NE(decl.find("Response[Add flour, Stir] | | |\n"), std::string::npos) << decl;
  EXPECT_NE(decl.find("\nChain Precedence[Add flour, Stir] | | |\n"), std::string::npos)
      << decl;
  EXPECT_EQ(decl.find("\nChain Response[Add flour, Stir] | | |\n"), std::string::npos)
      << decl;
  EXPECT_EQ(decl.find("Chain Succession"), std::string::npos) << decl;
  // A name Declare4Py drops is no activity, and no constraint names its ID.
  std::string named = write("q.yaml",
                            "behaviors:\n  a: {name: \"it's\"}\n  b: {name: Stir}\n"
                            "demonstrations:\n  - a b\n  - a b\n");
  decl = output("explain " + named + " --format decl");
  EXPECT_NE(decl.find("# not an activity Declare4Py reads"), std::string::npos) << decl;
  EXPECT_EQ(decl.find("activity a\n"), std::string::npos) << decl;
  EXPECT_EQ(decl.find("[a]"), std::string::npos) << decl;
  EXPECT_NE(decl.find("Exactly1[Stir] | |"), std::string::npos) << decl;
  // a is always first once z (removed) is left out; the log's first event is
  // z in demonstration 1, so Declare's Init[a] is not written.
  std::string stray = write("z.txt", "z a b c\na b c\na c b\na b c\n");
  decl = output("explain " + stray + " --format decl");
  EXPECT_EQ(decl.find("\nInit[a]"), std::string::npos) << decl;
  EXPECT_NE(decl.find("# Not written, broken by a demonstration counted event by event:\n"
                      "#   Init[a] | | (demonstration 1)\n"),
            std::string::npos)
      << decl;
}

// The orders and first positions explain's JSON gives are in the model as
// Declare's Precedence and Init (the mapping docs/formats.md states;
// independent of src/formats/declare/declare.cpp).
TEST_F(ExportTest, DeclarePrecedenceAndInitAgreeWithExplainJson) {
  std::vector<std::string> tasks;
  for (const std::string& id : example_ids()) tasks.push_back(example(id));
  tasks.push_back(
      write("n.txt", "a b c d\nb d a c\nb a c d\nb a d c\na b d c\nb d a c\na b c d\n"));
  for (const std::string& task : tasks) {
    ASSERT_EQ(run("learn " + task + " -o " + path("m.json")).exit_code, 0);
    nlohmann::json model = nlohmann::json::parse(read_text(path("m.json")));
    std::map<std::string, std::string> names;
    for (const auto& b : model["behaviors"]) {
      std::string id = b["id"].get<std::string>();
      names[id] = b.value("name", id).empty() ? id : b.value("name", id);
    }
    for (const std::string& flags : flag_sets(task)) {
      std::string decl = output("explain " + task + " --format decl" + flags);
      DeclModel got = read_decl(decl);
      nlohmann::json explain =
          nlohmann::json::parse(output("explain " + task + " --format json" + flags));
      std::map<std::string, std::vector<std::string>> members;  // by unit
      for (const auto& u : explain["units"])
        for (const auto& id : u["members"])
          members[u["id"].get<std::string>()].push_back(names.at(id.get<std::string>()));
      std::map<std::string, std::pair<std::string, std::size_t>> instances;
      std::vector<std::string> ids;
      for (const auto& i : explain["instances"]) {
        instances[i["id"].get<std::string>()] = {i["unit"].get<std::string>(),
                                                 i["occurrence"].get<std::size_t>()};
        ids.push_back(i["id"].get<std::string>());
      }
      std::set<std::pair<std::string, std::vector<std::string>>> want;
      for (const auto& f : explain["fixed_positions"])
        if (f["position"].get<std::size_t>() == 1)
          want.insert({"Init", {members.at(instances.at(f["instance"].get<std::string>()).first).front()}});
      std::set<std::pair<std::string, std::string>> closure;
      for (const auto& p : explain["precedence"])
        closure.insert({p[0].get<std::string>(), p[1].get<std::string>()});
      for (const auto& k : ids)
        for (const auto& i : ids)
          for (const auto& j : ids)
            if (closure.count({i, k}) && closure.count({k, j})) closure.insert({i, j});
      std::set<std::pair<std::string, std::string>> pairs;
      for (const auto& [a, b] : closure) {
        const auto& [unit_a, occ_a] = instances.at(a);
        const auto& [unit_b, occ_b] = instances.at(b);
        if (occ_b != 1 || unit_a == unit_b) continue;
        pairs.insert({members.at(unit_a).back(), members.at(unit_b).front()});
      }
      for (const auto& [x, z] : pairs) {
        bool implied = false;
        for (const auto& [y, w] : pairs)
          if (y == x && pairs.count({w, z})) implied = true;
        if (!implied) want.insert({"Precedence", {x, z}});
      }
      // Each is written, or listed as broken event by event.
      for (const auto& [name, args] : want) {
        std::string text = name + "[" + args.front() +
                           (args.size() > 1 ? ", " + args.back() : std::string()) + "]";
        EXPECT_TRUE(got.constraints.count({name, args}) != 0 ||
                    decl.find("#   " + text) != std::string::npos)
            << task << flags << ": " << text << "\n"
            << decl;
      }
      // Generalized behaviors' members: chained, or in order where a member
      // repeats.
      for (const auto& [unit, m] : members)
        for (std::size_t i = 0; i + 1 < m.size(); ++i) {
          EXPECT_TRUE(got.constraints.count({"Chain Response", {m[i], m[i + 1]}}) != 0 ||
                      got.constraints.count({"Response", {m[i], m[i + 1]}}) != 0)
              << task << ": " << unit;
          EXPECT_TRUE(
              got.constraints.count({"Chain Precedence", {m[i], m[i + 1]}}) != 0 ||
              got.constraints.count({"Precedence", {m[i], m[i + 1]}}) != 0)
              << task << ": " << unit;
        }
    }
  }
}

TEST_F(ExportTest, DeclareSaysWhatItCannotExpress) {
  // sim-6: "B always 5th" is a fixed position beyond the first.
  std::string decl = output("explain " + example("sim-6") + " --format decl");
  EXPECT_NE(decl.find("# No Declare equivalent"), std::string::npos);
  EXPECT_NE(decl.find("a fixed position: B always 5th"), std::string::npos) << decl;
  EXPECT_NE(decl.find("the amounts"), std::string::npos) << decl;
}

// The tree runs every learned order: for each edge of the task graph
// between instances that are one leaf each, the first leaf's branch comes
// first in their lowest common Sequence.
void expect_tree_keeps_order(const std::string& tree_xml, const nlohmann::json& graph,
                             const nlohmann::json& explain, const std::string& what) {
  BtNode document = read_xml(tree_xml);
  const BtNode* main = tree_by_id(document, "Task");
  ASSERT_NE(main, nullptr) << what;
  std::vector<BtLeaf> leaves;
  std::vector<std::pair<std::string, std::size_t>> path;
  collect_leaves(*main, path, leaves);
  std::size_t planned = 0;
  std::map<std::string, std::string> unit_of;
  std::map<std::string, std::size_t> per_unit;
  for (const auto& i : explain["instances"]) {
    if (!i["planned"].get<bool>()) continue;
    ++planned;
    unit_of[i["id"]] = i["unit"];
    ++per_unit[i["unit"]];
  }
  EXPECT_EQ(leaves.size(), planned) << what;
  std::map<std::string, const BtLeaf*> leaf_of;  // units with one leaf
  for (const BtLeaf& leaf : leaves)
    if (per_unit[leaf.key] == 1) leaf_of[leaf.key] = &leaf;
  for (const auto& edge : graph["edges"]) {
    std::string a = edge[0], b = edge[1];
    if (!unit_of.count(a) || !unit_of.count(b)) continue;  // START, END, unplanned
    auto la = leaf_of.find(unit_of[a]), lb = leaf_of.find(unit_of[b]);
    if (la == leaf_of.end() || lb == leaf_of.end()) continue;
    EXPECT_TRUE(runs_before(*la->second, *lb->second))
        << what << ": " << a << " -> " << b;
  }
}

TEST_F(ExportTest, TheTaskTreeKeepsEveryLearnedOrder) {
  std::vector<std::string> tasks;
  for (const std::string& id : example_ids()) tasks.push_back(example(id));
  // Not series-parallel (a N: a before c, b before c and d): layers.
  tasks.push_back(
      write("n.txt", "a b c d\nb d a c\nb a c d\nb a d c\na b d c\nb d a c\na b c d\n"));
  for (const std::string& task : tasks) {
    for (const std::string& flags : flag_sets(task)) {
      std::string tree = output("graph " + task + " --format btcpp" + flags);
      expect_valid(tree, kBtSchema, task);
      expect_tree_keeps_order(
          tree,
          nlohmann::json::parse(
              // The tree is the plan, at the check's confidence; the task
              // graph's own default is 1/2 (docs/constraints.md).
              output("graph " + task + " --precedence --format json" + flags +
                     (flags.find("--confidence") == std::string::npos
                          ? " --confidence 19/25"
                          : ""))),
          nlohmann::json::parse(output("explain " + task + " --format json" + flags)),
          task + flags);
    }
  }
  std::string n = output("graph " + path("n.txt") + " --format btcpp --confidence 0.01");
  EXPECT_NE(n.find("layers in the plan's order"), std::string::npos) << n;
}

TEST_F(ExportTest, GeneralizedBehaviorsBecomeNamedSequencesOfTheirMembers) {
  // ch3-generalized-behavior generalizes a+b (docs/learning.md).
  std::string tree =
      output("graph " + example("ch3-generalized-behavior") + " --format btcpp");
  BtNode document = read_xml(tree);
  const BtNode* main = tree_by_id(document, "Task");
  ASSERT_NE(main, nullptr);
  std::vector<BtLeaf> leaves;
  std::vector<std::pair<std::string, std::size_t>> path;
  collect_leaves(*main, path, leaves);
  std::size_t units = 0;
  std::function<void(const BtNode&)> visit = [&](const BtNode& node) {
    if (node.kind == "Sequence" && node.attributes.count("name") != 0) {
      ++units;
      std::string joined;
      for (const BtNode& step : node.children) {
        EXPECT_EQ(step.kind, "Step");
        joined += (joined.empty() ? "" : "+") + step.attributes.at("behavior");
      }
      EXPECT_EQ(joined, node.attributes.at("name"));
    }
    for (const BtNode& child : node.children) visit(child);
  };
  visit(*main);
  EXPECT_GT(units, 0u) << tree;
  // No SubTree: BehaviorTree.CPP types a SubTree's numeric literal ports.
  EXPECT_EQ(tree.find("<SubTree"), std::string::npos) << tree;
  EXPECT_EQ(tree_by_id(document, "a+b"), nullptr);
}

// Issue 33: BehaviorTree.CPP 4.10 refused the trees with a SubTree
// ("... initially created with type [int] and, later type [std::string]
// ..."); the rule as tests/export_support.hpp states it flags that tree,
// and no tree precon writes.
TEST_F(ExportTest, EveryTreeLoadsByBehaviorTreeCppsPortTypeRules) {
  const std::string old_tree = R"(<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Task">
  <BehaviorTree ID="Task">
    <Parallel success_count="2" failure_count="1">
      <SubTree ID="a+b" amount_1="1" amount_2="0.5"/>
      <Step behavior="e" amount="1"/>
    </Parallel>
  </BehaviorTree>
  <BehaviorTree ID="a+b">
    <Sequence>
      <Step behavior="a" amount="{amount_1}"/>
      <Step behavior="b" amount="{amount_2}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Step">
      <input_port name="behavior" type="std::string"/>
      <input_port name="amount" type="std::string"/>
    </Action>
  </TreeNodesModel>
</root>
)";
  std::vector<std::string> errors = btcpp_load_errors(old_tree);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("port [amount_1] was initially created with type [int] and, "
                           "later type [std::string]"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("[amount_2] was initially created with type [double]"),
            std::string::npos)
      << errors[1];
  // Text that is no number stays text, which converts.
  std::string text_literals = old_tree;
  text_literals.replace(text_literals.find("\"0.5\""), 5, "\"1/3\"");
  text_literals.replace(text_literals.find("amount_1=\"1\""), 12, "amount_1=\"x\"");
  EXPECT_TRUE(btcpp_load_errors(text_literals).empty());
  EXPECT_EQ(btcpp_load_errors("<root main_tree_to_execute=\"T\"><BehaviorTree ID=\"T\">"
                              "<Sequence/></BehaviorTree></root>"),
            std::vector<std::string>{"The node 'Sequence' must have 1 or more children"});
  // Nothing to do: every behavior removed, or every step the helper's.
  std::string removed = write("removed.txt", "a\nb\nc\nd\n");
  std::vector<std::string> commands{
      "graph " + removed + " --format btcpp", "run " + removed + " --format btcpp",
      "run " + example("robot-2a") +
          " --format btcpp --helper '0: Su(1)' --helper '1: F(1)' --helper '2: CC(1)' "
          "--helper '3: St(1)'"};
  for (const std::string& id : example_ids()) {
    commands.push_back("graph " + example(id) + " --format btcpp");
    commands.push_back("run " + example(id) + " --format btcpp");
  }
  for (const std::string& args : commands) {
    std::string tree = output(args);
    std::vector<std::string> found = btcpp_load_errors(tree);
    EXPECT_TRUE(found.empty()) << args << ": " << found.front();
    expect_valid(tree, kBtSchema, args);
  }
}

// The steps of a tree, left to right (or with each Parallel's children
// reversed), as step notation.
std::string tree_order(const std::string& xml, bool reverse_parallel) {
  BtNode document = read_xml(xml);
  std::vector<std::string> steps;
  tree_steps(*tree_by_id(document, "Task"), reverse_parallel, steps);
  std::string out;
  for (const std::string& step : steps) out += (out.empty() ? "" : " ") + step;
  return out;
}

// The behaviors of a sequence in step notation, a run of one behavior once.
std::string behaviors_of(const std::string& steps) {
  std::string out, last;
  std::istringstream in(steps);
  for (std::string step; in >> step;) {
    std::string behavior = step.substr(0, step.find('('));
    if (behavior != last) out += (out.empty() ? "" : " ") + behavior;
    last = behavior;
  }
  return out;
}

// Issue 33: run left to right, a tree did a step before one the plan put
// first (a sandwich cut before the ham went in). The tree's order is the
// plan's (`run --mode generalize`), and the other orders it allows (its
// Parallels' children reversed) still keep every required constraint.
TEST_F(ExportTest, TheTaskTreeRunsLeftToRightInThePlansOrder) {
  std::string sandwich =
      write("sandwich.yaml",
            "name: sandwich\nbehaviors:\n  H: {name: Add ham}\n  C: {name: Cut}\n"
            "  B: {name: Bread}\n  S: {name: Add cheese}\n"
            "demonstrations:\n  - B S H C\n  - B H S C\n");
  std::string tree = output("graph " + sandwich + " --format btcpp");
  EXPECT_EQ(tree_order(tree, false), "B(1) S(1) H(1) C(1)") << tree;
  EXPECT_EQ(tree_order(tree, true), "B(1) H(1) S(1) C(1)") << tree;
  std::vector<std::string> tasks{sandwich};
  for (const std::string& id : example_ids()) tasks.push_back(example(id));
  tasks.push_back(
      write("n.txt", "a b c d\nb d a c\nb a c d\nb a d c\na b d c\nb d a c\na b c d\n"));
  for (const std::string& task : tasks) {
    for (const std::string& flags : flag_sets(task)) {
      tree = output("graph " + task + " --format btcpp" + flags);
      nlohmann::json run =
          nlohmann::json::parse(output("run " + task + " --mode generalize --format json" + flags));
      std::string planned;
      for (const auto& step : run["steps"])
        planned += (planned.empty() ? "" : " ") + step["behavior"].get<std::string>();
      EXPECT_EQ(behaviors_of(tree_order(tree, false)), behaviors_of(planned))
          << task << flags << "\n"
          << tree;
      for (bool reverse : {false, true}) {
        std::string order = tree_order(tree, reverse);
        std::string verdict =
            output("check " + task + " '" + order + "' --mode generalize" + flags);
        EXPECT_EQ(verdict.rfind("generalize check of", 0), 0u) << verdict;
        EXPECT_NE(verdict.find("consistent and complete"), std::string::npos)
            << task << flags << ": " << order << "\n"
            << verdict << tree;
      }
    }
  }
}

TEST_F(ExportTest, TheBehaviorTreeDeclaresStepAndItsPorts) {
  std::string tree = output("run " + example("sim-3") + " --format btcpp");
  EXPECT_NE(tree.find("<root BTCPP_format=\"4\""), std::string::npos);
  EXPECT_NE(tree.find("<Action ID=\"Step\">"), std::string::npos);
  EXPECT_NE(tree.find("<input_port name=\"behavior\""), std::string::npos);
  EXPECT_NE(tree.find("<input_port name=\"amount\""), std::string::npos);
  // An execution is one Sequence of its steps, in order.
  BtNode document = read_xml(tree);
  std::vector<BtLeaf> leaves;
  std::vector<std::pair<std::string, std::size_t>> path;
  collect_leaves(*tree_by_id(document, "Task"), path, leaves);
  std::string steps;
  for (const BtLeaf& leaf : leaves)
    steps += (steps.empty() ? "" : " ") + leaf.key + "(" + leaf.amount + ")";
  EXPECT_EQ(steps + "\n", output("run " + example("sim-3")).substr(0, steps.size() + 1));
}

TEST_F(ExportTest, BadExportRequestsExitTwoAndWriteNothing) {
  std::string task = example("sim-3");
  CliResult r =
      run("learn " + task + " -o " + path("m.json") + " --export-log " + path("log.txt"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("expected a file name ending in .xes or .csv"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("m.json")));
  EXPECT_FALSE(std::filesystem::exists(path("log.txt")));

  r = run("learn " + task + " -o " + path("m.json") + " --export-log " +
          path("missing/dir/d.xes"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("missing/dir/d.xes")));

  EXPECT_EQ(run("run " + task + " --format xml").exit_code, 2);
  EXPECT_EQ(run("explain " + task + " --format declare").exit_code, 2);
  r = run("graph " + task + " --format btcpp --behavior F");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("btcpp"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace precon::test
