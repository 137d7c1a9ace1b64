// What the export tests share: schema validation with xmllint, a small
// reader of the BehaviorTree.CPP trees precon writes and BehaviorTree.CPP's
// port type rule over them, a small reader of Declare's .decl text and of a
// CSV log's traces (written for the tests, independent of src/formats).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/declare_oracle.hpp"
#include "tests/test_support.hpp"

namespace precon::test {

inline std::string shared_schema(const std::string& name) {
  return source_dir() + "/tests/data/schemas/" + name;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// xmllint --schema: empty when `xml`, as written, validates, else xmllint's
// messages.
inline std::string schema_errors(const std::string& xml, const std::string& schema,
                                 const std::string& scratch) {
  write_text(scratch + ".xml", xml);
  std::string command = "xmllint --noout --schema '" + schema + "' '" + scratch +
                        ".xml' >'" + scratch + ".log' 2>&1";
  int status = std::system(command.c_str());
  if (status == 0) return "";
  return "xmllint failed (status " + std::to_string(status) + "):\n" +
         read_text(scratch + ".log");
}

// The XES schema that precon's XES documents validate against as written:
// IEEE 1849's with the XES namespace as its target (tests/data/schemas).
inline std::string xes_schema() {
  return shared_schema("xes-ieee-1849-2016-namespaced.xsd");
}

inline bool have_xmllint() {
  return std::system("xmllint --version >/dev/null 2>&1") == 0;
}

// The schema BehaviorTree.CPP 4.10's writeTreeXSD writes for a factory that
// registers, beside Step, each of `actions` (ID -> its ports, every one a
// std::string input without default): each an element of oneNodeGroup,
// and a complexType with the common attributes and one required
// stringOrBlackboardType attribute per port, as it writes StepType.
inline std::string btcpp_schema_with_actions(
    const std::map<std::string, std::vector<std::string>>& actions,
    const std::string& path) {
  std::string xsd = read_text(shared_schema("behaviortree-cpp-4.10-step.xsd"));
  const std::string step_element = R"(<xs:element name="Step" type="StepType"/>)";
  std::string elements;
  std::string types;
  for (const auto& [id, ports] : actions) {
    elements += "\n            <xs:element name=\"" + id + "\" type=\"" + id + "Type\"/>";
    types += "    <xs:complexType name=\"" + id + "Type\">\n" +
             "        <xs:attributeGroup ref=\"commonAttributeGroup\"/>\n";
    for (const std::string& port : ports)
      types += "        <xs:attribute name=\"" + port +
               "\" type=\"stringOrBlackboardType\" use=\"required\"/>\n";
    types += "    </xs:complexType>\n";
  }
  std::size_t at = xsd.find(step_element);
  EXPECT_NE(at, std::string::npos);
  xsd.insert(at + step_element.size(), elements);
  xsd.insert(xsd.rfind("</xs:schema>"), types);
  write_text(path, xsd);
  return path;
}

// ---- BehaviorTree.CPP trees -------------------------------------------------

struct BtNode {
  std::string kind;  // element name
  std::map<std::string, std::string> attributes;
  std::vector<BtNode> children;
};

// Reads the elements of well-formed XML as precon writes it (no CDATA, no
// text content that matters); comments and declarations are skipped.
inline BtNode read_xml(const std::string& xml) {
  BtNode root{"#document", {}, {}};
  std::vector<BtNode*> open{&root};
  static const std::regex kAttr(R"re(([A-Za-z_:][-A-Za-z0-9_:.]*)="([^"]*)")re");
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at)) {
    if (xml.compare(at, 4, "<!--") == 0) {
      at = xml.find("-->", at) + 3;
      continue;
    }
    std::size_t end = xml.find('>', at);
    std::string tag = xml.substr(at + 1, end - at - 1);
    at = end + 1;
    if (tag.front() == '?') continue;
    if (tag.front() == '/') {
      open.pop_back();
      continue;
    }
    bool closed = tag.back() == '/';
    if (closed) tag.pop_back();
    BtNode node;
    node.kind = tag.substr(0, tag.find_first_of(" \t\n"));
    for (std::sregex_iterator it(tag.begin(), tag.end(), kAttr), stop; it != stop; ++it)
      node.attributes[(*it)[1]] = (*it)[2];
    open.back()->children.push_back(node);
    if (!closed) open.push_back(&open.back()->children.back());
  }
  return root;
}

// One leaf (Step or SubTree) of the main tree and its path from the root:
// (control node kind, child index) per level.
struct BtLeaf {
  std::string key;  // a Step's behavior or a SubTree's ID
  std::string amount;
  std::vector<std::pair<std::string, std::size_t>> path;
};

inline void collect_leaves(const BtNode& node,
                           std::vector<std::pair<std::string, std::size_t>>& path,
                           std::vector<BtLeaf>& out) {
  // A generalized behavior is a Sequence named by its unit ("a+b").
  bool unit = node.kind == "Sequence" && node.attributes.count("name") != 0;
  if (node.kind == "Step" || node.kind == "SubTree" || unit) {
    BtLeaf leaf;
    leaf.key = node.kind == "Step"      ? node.attributes.at("behavior")
               : node.kind == "SubTree" ? node.attributes.at("ID")
                                        : node.attributes.at("name");
    leaf.amount = node.kind == "Step" ? node.attributes.at("amount") : "";
    leaf.path = path;
    out.push_back(leaf);
    return;
  }
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    path.emplace_back(node.kind, i);
    collect_leaves(node.children[i], path, out);
    path.pop_back();
  }
}

inline const BtNode* tree_by_id(const BtNode& document, const std::string& id) {
  for (const BtNode& root : document.children)
    for (const BtNode& tree : root.children)
      if (tree.kind == "BehaviorTree" && tree.attributes.count("ID") != 0 &&
          tree.attributes.at("ID") == id)
        return &tree;
  return nullptr;
}

// Whether the tree runs `a` wholly before `b`: their lowest common ancestor
// is a Sequence with a's branch first.
inline bool runs_before(const BtLeaf& a, const BtLeaf& b) {
  std::size_t i = 0;
  while (i < a.path.size() && i < b.path.size() && a.path[i] == b.path[i]) ++i;
  if (i >= a.path.size() || i >= b.path.size()) return false;
  return a.path[i].first == "Sequence" && a.path[i].second < b.path[i].second;
}

// The Steps of a tree in the order BehaviorTree.CPP ticks them with a
// synchronous Step (left to right), or with every Parallel's children taken
// right to left (another order the tree allows): "behavior(amount)" each.
inline void tree_steps(const BtNode& node, bool reverse_parallel,
                       std::vector<std::string>& out) {
  if (node.kind == "Step") {
    out.push_back(node.attributes.at("behavior") + "(" + node.attributes.at("amount") +
                  ")");
    return;
  }
  std::vector<const BtNode*> children;
  for (const BtNode& child : node.children) children.push_back(&child);
  if (reverse_parallel && node.kind == "Parallel")
    std::reverse(children.begin(), children.end());
  for (const BtNode* child : children) tree_steps(*child, reverse_parallel, out);
}

// One order a tree allows, at random: a Sequence's children in turn, a
// Parallel's children interleaved (an asynchronous Step), a named Sequence
// (a generalized behavior) as one block. Each element one step.
template <class Random>
std::vector<std::string> allowed_order(const BtNode& node, Random& random) {
  if (node.kind == "Step" ||
      (node.kind == "Sequence" && node.attributes.count("name") != 0)) {
    std::vector<std::string> steps;
    tree_steps(node, false, steps);
    std::string block;
    for (const std::string& step : steps) block += (block.empty() ? "" : " ") + step;
    return {block};
  }
  std::vector<std::vector<std::string>> children;
  for (const BtNode& child : node.children) children.push_back(allowed_order(child, random));
  std::vector<std::string> out;
  if (node.kind != "Parallel") {
    for (const auto& child : children) out.insert(out.end(), child.begin(), child.end());
    return out;
  }
  std::vector<std::size_t> next(children.size(), 0);
  for (;;) {
    std::vector<std::size_t> open;
    for (std::size_t k = 0; k < children.size(); ++k)
      if (next[k] < children[k].size()) open.push_back(k);
    if (open.empty()) return out;
    std::size_t k = open[static_cast<std::size_t>(random() % open.size())];
    out.push_back(children[k][next[k]++]);
  }
}

// What BehaviorTree.CPP 4.10's createTreeFromText says of the ports' types,
// by the rules it follows (src/xml_parsing.cpp, blackboard.h; the
// rule on SubTree literals since 4.9.1, its pull request 1121): each
// <SubTree> runs on a blackboard of its own, where a literal attribute
// (not "{key}") is stored typed by what it looks like -- the whole text an
// integer (an optional '-', then digits) as int, else the whole text a
// number as double, else std::string -- and "{key}" remaps the parent's
// key. A node's port "{key}" then creates the key with the port's type, or
// finds it: a key created with another type than the port's fails the
// load ("the port [key] was initially created with type [int] and, later
// type [std::string] was used somewhere else"), unless the key is a
// std::string (which converts) or either is untyped. And a Sequence or a
// Parallel needs a child (its VerifyXML). Empty when it loads.
inline std::vector<std::string> btcpp_load_errors(const std::string& xml) {
  BtNode document = read_xml(xml);
  if (document.children.empty()) return {"no root element"};
  const BtNode& root = document.children.front();
  std::map<std::string, std::map<std::string, std::string>> ports;  // node -> port -> type
  for (const BtNode& section : root.children)
    if (section.kind == "TreeNodesModel")
      for (const BtNode& model : section.children)
        for (const BtNode& port : model.children)
          if (port.kind.find("_port") != std::string::npos)
            ports[model.attributes.at("ID")][port.attributes.at("name")] =
                port.attributes.count("type") != 0 ? port.attributes.at("type") : "";
  auto literal_type = [](const std::string& text) -> std::string {
    static const std::regex kInteger(R"(-?[0-9]+)");
    if (std::regex_match(text, kInteger)) return "int";
    if (!text.empty() && text.front() != ' ' && text.front() != '+') {
      char* end = nullptr;
      (void)std::strtod(text.c_str(), &end);
      if (end == text.c_str() + text.size()) return "double";
    }
    return "std::string";
  };
  auto is_key = [](const std::string& v) {
    return v.size() >= 3 && v.front() == '{' && v.back() == '}';
  };
  auto reserved = [](const std::string& name) {
    return name == "ID" || name == "name" || (!name.empty() && name.front() == '_');
  };
  std::vector<std::string> errors;
  using Blackboard = std::map<std::string, std::string>;  // key -> type ("" untyped)
  std::function<void(const std::string&, Blackboard&, int)> instantiate;
  std::function<void(const BtNode&, Blackboard&, int)> visit;
  visit = [&](const BtNode& node, Blackboard& bb, int depth) {
    if (node.kind == "SubTree") {
      Blackboard inner;
      for (const auto& [name, value] : node.attributes) {
        if (reserved(name)) continue;
        if (is_key(value)) {
          auto it = bb.find(value.substr(1, value.size() - 2));
          if (it != bb.end()) inner[name] = it->second;
        } else {
          inner[name] = literal_type(value);
        }
      }
      instantiate(node.attributes.at("ID"), inner, depth + 1);
      return;
    }
    // Its XML check (VerifyXML): a control node has at least one child.
    if ((node.kind == "Sequence" || node.kind == "Parallel") && node.children.empty())
      errors.push_back("The node '" + node.kind + "' must have 1 or more children");
    auto model = ports.find(node.kind);
    if (model != ports.end()) {
      for (const auto& [name, value] : node.attributes) {
        if (reserved(name) || !is_key(value)) continue;
        auto port = model->second.find(name);
        if (port == model->second.end()) {
          errors.push_back("port [" + name + "] of " + node.kind + " is not in its model");
          continue;
        }
        std::string key = value.substr(1, value.size() - 2);
        auto entry = bb.find(key);
        if (entry == bb.end()) {
          bb[key] = port->second;
        } else if (!entry->second.empty() && !port->second.empty() &&
                   entry->second != port->second && entry->second != "std::string") {
          errors.push_back("The creation of the tree failed because the port [" + key +
                           "] was initially created with type [" + entry->second +
                           "] and, later type [" + port->second +
                           "] was used somewhere else.");
        }
      }
    }
    for (const BtNode& child : node.children) visit(child, bb, depth);
  };
  instantiate = [&](const std::string& id, Blackboard& bb, int depth) {
    if (depth > 64) {
      errors.push_back("subtrees nested too deep (a cycle?) at " + id);
      return;
    }
    for (const BtNode& tree : root.children)
      if (tree.kind == "BehaviorTree" && tree.attributes.count("ID") != 0 &&
          tree.attributes.at("ID") == id) {
        for (const BtNode& child : tree.children) visit(child, bb, depth);
        return;
      }
    errors.push_back("no BehaviorTree with ID " + id);
  };
  Blackboard main;
  instantiate(root.attributes.at("main_tree_to_execute"), main, 0);
  return errors;
}

// ---- Declare ---------------------------------------------------------------

struct DeclModel {
  std::vector<std::string> activities;
  // (template with its number, arguments), e.g. ("Exactly1", {"A"}).
  std::set<std::pair<std::string, std::vector<std::string>>> constraints;
  std::vector<std::string> errors;  // lines that are not .decl
  std::size_t unsupported = 0;      // constraint lines with no comment before them
};

// The .decl text of Declare4Py/RuM as far as precon writes it: `activity X`,
// `Template[A] | |`, `Template[A, B] | | |`, and `#` comments.
inline DeclModel read_decl(const std::string& text) {
  static const std::regex kUnary(R"(^([A-Z][A-Za-z ]*?[a-z])(\d*)\[([^,\]]+)\] \| \|$)");
  static const std::regex kBinary(
      R"(^([A-Z][A-Za-z ]*?[a-z])\[([^,\]]+), ([^,\]]+)\] \| \| \|$)");
  DeclModel out;
  std::istringstream in(text);
  std::string line;
  bool commented = false;
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.empty()) continue;
    if (line.front() == '#') {
      commented = true;
      continue;
    }
    if (line.rfind("activity ", 0) == 0) {
      out.activities.push_back(line.substr(9));
      commented = false;  // a group's comment covers the lines up to the next one
    } else if (std::regex_match(line, m, kUnary)) {
      out.constraints.insert({m[1].str() + m[2].str(), {m[3].str()}});
      out.unsupported += commented ? 0 : 1;
    } else if (std::regex_match(line, m, kBinary)) {
      out.constraints.insert({m[1].str(), {m[2].str(), m[3].str()}});
      out.unsupported += commented ? 0 : 1;
    } else {
      out.errors.push_back(line);
    }
  }
  return out;
}

// A CSV event log as precon exports it (RFC 4180 quoting): each case's
// activities, in order of the cases' first rows.
inline std::vector<ltlf::Trace> csv_traces(const std::string& csv) {
  std::vector<std::vector<std::string>> rows{{}};
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < csv.size(); ++i) {
    char ch = csv[i];
    if (quoted) {
      if (ch == '"' && i + 1 < csv.size() && csv[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',' || ch == '\n') {
      rows.back().push_back(field);
      field.clear();
      if (ch == '\n') rows.emplace_back();
    } else {
      field += ch;
    }
  }
  rows.pop_back();  // after the last line end
  const auto& header = rows.front();
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                    header.begin());
  };
  std::size_t case_column = column("case:concept:name");
  std::size_t activity_column = column("concept:name");
  std::vector<std::string> order;
  std::map<std::string, ltlf::Trace> traces;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string& id = rows[r].at(case_column);
    if (traces.count(id) == 0) order.push_back(id);
    traces[id].push_back(rows[r].at(activity_column));
  }
  std::vector<ltlf::Trace> out;
  for (const std::string& id : order) out.push_back(traces[id]);
  return out;
}

// What is wrong with `decl` as a Declare model of `traces` (empty: nothing):
// every constraint must hold on every trace by the templates' LTLf
// semantics; every activity line must be one Declare4Py reads and name an
// event of the log; no template Declare4Py cannot check.
inline std::vector<std::string> model_of_log_problems(
    const std::string& decl, const std::vector<ltlf::Trace>& traces) {
  std::vector<std::string> problems;
  DeclModel model = read_decl(decl);
  for (const std::string& line : model.errors) problems.push_back("not .decl: " + line);
  if (model.unsupported != 0) problems.push_back("a constraint without its comment");
  std::set<std::string> events;
  for (const auto& trace : traces) events.insert(trace.begin(), trace.end());
  for (const std::string& a : model.activities) {
    if (!ltlf::declare4py_reads_activity(a))
      problems.push_back("Declare4Py drops the activity " + a);
    if (events.count(a) == 0) problems.push_back("the activity " + a + " is no event");
  }
  std::set<std::string> declared(model.activities.begin(), model.activities.end());
  for (const auto& [name, args] : model.constraints) {
    std::string text = name + "[" + args.front() +
                       (args.size() > 1 ? ", " + args.back() : std::string()) + "]";
    if (name == "Chain Succession") problems.push_back("Declare4Py cannot check " + text);
    for (const std::string& a : args)
      if (declared.count(a) == 0) problems.push_back(text + ": " + a + " is undeclared");
    for (std::size_t t = 0; t < traces.size(); ++t)
      if (!ltlf::holds(name, args, traces[t]))
        problems.push_back(text + " is broken by demonstration " + std::to_string(t + 1));
  }
  return problems;
}

}  // namespace precon::test
