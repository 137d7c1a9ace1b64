// Generated tasks for the properties of exact learning (incremental, merged,
// sharded): a task, whole or as the sub-task of a range of its
// demonstrations, and random ways to cut it.
#pragma once

#include <rapidcheck.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "precon/formats/task_file.hpp"
#include "tools/generate.hpp"

namespace precon::test {

// A generated task, as text (the catalogue built from the steps) or as YAML
// with the catalogue and a threshold given.
struct Corpus {
  TaskGenerator generator;
  bool yaml = false;
  std::string threshold = "1/2";

  // The sub-task of demonstrations [begin, end).
  [[nodiscard]] Task slice(std::size_t begin, std::size_t end) const {
    std::string body;
    for (std::size_t d = begin; d < end; ++d) {
      body += yaml ? "  - \"" : "";
      generator.append_demonstration(d, body);
      body += yaml ? "\"\n" : "\n";
    }
    if (!yaml) return parse_task_text(body, "slice.txt");
    std::ostringstream header;
    header << "name: corpus\nthreshold: " << threshold << "\nbehaviors:\n";
    for (const auto& b : generator.behaviors()) {
      header << "  " << b.id << ": {amounts: [";
      for (std::size_t i = 0; i < b.amounts.size(); ++i)
        header << (i > 0 ? ", " : "") << b.amounts[i].to_string();
      header << "]}\n";
    }
    header << "demonstrations:\n";
    return parse_task_yaml(header.str() + body, "slice.yaml");
  }
};

// Up to 15 behaviors with chains, optional and repeated steps, and
// `min_demonstrations`..`max_demonstrations` - 1 demonstrations; with
// `vary_threshold`, a YAML corpus's threshold is one of six.
inline Corpus random_corpus(std::size_t min_demonstrations,
                            std::size_t max_demonstrations, bool vary_threshold) {
  GenerateOptions o;
  o.behaviors = *rc::gen::inRange<std::size_t>(1, 15);
  o.demonstrations =
      *rc::gen::inRange<std::size_t>(min_demonstrations, max_demonstrations);
  o.seed = *rc::gen::arbitrary<std::uint64_t>();
  o.chain_percent = *rc::gen::inRange<std::size_t>(0, 60);
  o.optional_percent = *rc::gen::inRange<std::size_t>(0, 80);
  o.repeat_percent = *rc::gen::inRange<std::size_t>(0, 60);
  std::string threshold = vary_threshold ? *rc::gen::element<std::string>(
                                               "1/4", "1/3", "1/2", "2/3", "3/4", "1")
                                         : "1/2";
  return Corpus{TaskGenerator(o), *rc::gen::arbitrary<bool>(), threshold};
}

// Cut points 0 = c0 < c1 < ... < ck = n: k non-empty parts.
inline std::vector<std::size_t> random_split(std::size_t n) {
  std::vector<std::size_t> cuts{0};
  if (n > 1) {
    auto inner = *rc::gen::container<std::vector<std::size_t>>(
        rc::gen::inRange<std::size_t>(1, n));
    std::sort(inner.begin(), inner.end());
    for (std::size_t c : inner) {
      if (c != cuts.back()) cuts.push_back(c);
    }
  }
  cuts.push_back(n);
  return cuts;
}

}  // namespace precon::test
