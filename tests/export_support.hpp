// What the export tests share: schema validation with xmllint, a small
// reader of the BehaviorTree.CPP trees precon writes, and a small reader of
// Declare's .decl text (written for the tests, independent of src/io).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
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

#include "tests/test_support.hpp"

namespace precon::test {

inline std::string shared_schema(const std::string& name) {
  return source_dir() + "/tests/data/schemas/" + name;
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// xmllint --schema: empty when `xml` validates, else xmllint's messages. XES
// documents name the XES namespace, which the IEEE schema does not declare:
// the copy validated has it stripped (the only difference).
inline std::string schema_errors(const std::string& xml, const std::string& schema,
                                 const std::string& scratch) {
  std::string doc = xml;
  const std::string ns = " xmlns=\"http://www.xes-standard.org/\"";
  if (auto at = doc.find(ns); at != std::string::npos) doc.erase(at, ns.size());
  write_text(scratch + ".xml", doc);
  std::string command = "xmllint --noout --schema '" + schema + "' '" + scratch +
                        ".xml' >'" + scratch + ".log' 2>&1";
  int status = std::system(command.c_str());
  if (status == 0) return "";
  return "xmllint failed (status " + std::to_string(status) + "):\n" +
         read_text(scratch + ".log");
}

inline bool have_xmllint() {
  return std::system("xmllint --version >/dev/null 2>&1") == 0;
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
  if (node.kind == "Step" || node.kind == "SubTree") {
    BtLeaf leaf;
    leaf.key =
        node.kind == "Step" ? node.attributes.at("behavior") : node.attributes.at("ID");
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

}  // namespace precon::test
