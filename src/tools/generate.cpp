#include "tools/generate.hpp"

#include <ostream>
#include <sstream>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "tools/generate_stream.hpp"

namespace precon {
namespace {

using Stream = detail::GenerateStream;

// Keys that separate the streams of the order and of each demonstration.
constexpr std::uint64_t kOrderKey = 0x6f72646572ULL;
constexpr std::uint64_t kDemoKey = 0x64656d6fULL;

// Repeated behaviors do steps of 0.5, 1 or 2 (in halves: 1, 2, 4) and reach a
// total of 1, 2 or 3.
constexpr int kPartHalves[] = {1, 2, 4};
constexpr int kTotalHalves[] = {2, 4, 6};

void append_halves(int halves, std::string& out) {
  switch (halves) {
    case 1:
      out += "(0.5)";
      return;
    case 2:
      out += "(1)";
      return;
    default:
      out += '(';
      out += std::to_string(halves / 2);
      if (halves % 2 != 0) out += ".5";
      out += ')';
  }
}

}  // namespace

TaskGenerator::TaskGenerator(GenerateOptions options) : options_(options) {
  if (options_.behaviors == 0) throw InputError("generate: need at least one behavior");
  if (options_.behaviors > 100000) throw InputError("generate: at most 100000 behaviors");
  if (options_.chain_percent > 100 || options_.optional_percent > 100 ||
      options_.repeat_percent > 100) {
    throw InputError("generate: percentages must be from 0 to 100");
  }
  build_order();
}

void TaskGenerator::build_order() {
  Stream rng(options_.seed ^ kOrderKey);
  const std::size_t a = options_.behaviors;
  behaviors_.resize(a);
  for (std::size_t i = 0; i < a; ++i) {
    GeneratedBehavior& b = behaviors_[i];
    b.id = "b" + std::to_string(i);
    b.chained = i > 0 && rng.percent(options_.chain_percent);
    // Chained members share their block's presence; others may be optional,
    // some rare enough (below 50%) to be removed as irrelevant.
    if (!b.chained && rng.percent(options_.optional_percent)) {
      b.presence = 20 + rng.below(71);  // 20..90
    }
    b.repeated = rng.percent(options_.repeat_percent);
    if (b.repeated) {
      b.amounts = {Amount(1, 2), Amount(1), Amount(2)};
    } else {
      b.amounts = {Amount(1)};
    }
    if (b.chained) {
      behaviors_[i].presence = behaviors_[i - 1].presence;
      blocks_.back().members.push_back(i);
      b.after = {i - 1};
      continue;
    }
    Block block;
    block.members = {i};
    for (std::size_t k = 0; k < options_.max_predecessors && !blocks_.empty(); ++k) {
      if (!rng.percent(50)) continue;
      std::size_t before = rng.below(blocks_.size());
      bool known = false;
      for (std::size_t p : block.after) known = known || p == before;
      if (!known) block.after.push_back(before);
    }
    for (std::size_t p : block.after) b.after.push_back(blocks_[p].members.back());
    blocks_.push_back(std::move(block));
  }
}

void TaskGenerator::append_demonstration(std::size_t index, std::string& out) const {
  Stream rng(mix64(options_.seed ^ kDemoKey) + index);
  const std::size_t count = blocks_.size();
  std::vector<bool> present(count);
  std::vector<std::size_t> waiting(count, 0);  // predecessors not yet placed
  std::vector<std::vector<std::size_t>> successors(count);
  for (std::size_t k = 0; k < count; ++k) {
    present[k] = rng.percent(behaviors_[blocks_[k].members.front()].presence);
    for (std::size_t p : blocks_[k].after) successors[p].push_back(k);
  }
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t p : blocks_[k].after) {
      if (present[p]) ++waiting[k];
    }
  }
  std::vector<std::size_t> ready;
  for (std::size_t k = 0; k < count; ++k) {
    if (present[k] && waiting[k] == 0) ready.push_back(k);
  }
  bool first = true;
  while (!ready.empty()) {
    std::size_t pick = rng.below(ready.size());
    std::size_t block = ready[pick];
    ready[pick] = ready.back();
    ready.pop_back();
    for (std::size_t member : blocks_[block].members) {
      const GeneratedBehavior& b = behaviors_[member];
      if (!b.repeated) {
        if (!first) out += ' ';
        out += b.id;
        first = false;
        continue;
      }
      int remaining = kTotalHalves[rng.below(3)];
      while (remaining > 0) {
        int part = kPartHalves[rng.below(3)];
        if (part > remaining) part = remaining == 4 ? 4 : (remaining >= 2 ? 2 : 1);
        if (!first) out += ' ';
        out += b.id;
        append_halves(part, out);
        first = false;
        remaining -= part;
      }
    }
    for (std::size_t s : successors[block]) {
      if (present[s] && --waiting[s] == 0) ready.push_back(s);
    }
  }
  // Every block absent: still one step, so that no demonstration is empty.
  if (first) out += behaviors_.front().id;
}

std::string TaskGenerator::demonstration_text(std::size_t index) const {
  std::string out;
  append_demonstration(index, out);
  return out;
}

Catalogue TaskGenerator::catalogue() const {
  Catalogue catalogue;
  for (const auto& b : behaviors_) catalogue.add(BehaviorSpec{b.id, "", b.amounts, ""});
  return catalogue;
}

namespace {
std::string options_comment(const GenerateOptions& o) {
  std::ostringstream out;
  out << "# precon generate --behaviors " << o.behaviors << " --demonstrations "
      << o.demonstrations << " --seed " << o.seed << " --chains " << o.chain_percent
      << " --optional " << o.optional_percent << " --repeats " << o.repeat_percent
      << " --predecessors " << o.max_predecessors << "\n";
  return out.str();
}

// Writes the demonstrations in batches: a million of them never sit in memory.
template <typename Line>
void write_lines(const TaskGenerator& generator, std::ostream& out, Line line,
                 const ProgressCallback& progress) {
  std::string buffer;
  for (std::size_t d = 0; d < generator.options().demonstrations; ++d) {
    line(d, buffer);
    if (buffer.size() > (1U << 20)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
      if (progress) progress(d + 1);
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
}
}  // namespace

void write_generated_text(const TaskGenerator& generator, std::ostream& out,
                          const ProgressCallback& progress) {
  out << options_comment(generator.options());
  write_lines(
      generator, out,
      [&](std::size_t d, std::string& buffer) {
        generator.append_demonstration(d, buffer);
        buffer += '\n';
      },
      progress);
}

void write_generated_yaml(const TaskGenerator& generator, std::ostream& out,
                          const ProgressCallback& progress) {
  const GenerateOptions& o = generator.options();
  out << options_comment(o);
  out << "name: generated-a" << o.behaviors << "-n" << o.demonstrations << "-s" << o.seed
      << "\nbehaviors:\n";
  for (const auto& b : generator.behaviors()) {
    out << "  " << b.id << ":";
    if (b.repeated) {
      out << " {amounts: [";
      for (std::size_t i = 0; i < b.amounts.size(); ++i)
        out << (i > 0 ? ", " : "") << b.amounts[i].to_string();
      out << "]}";
    }
    out << "\n";
  }
  out << "demonstrations:\n";
  write_lines(
      generator, out,
      [&](std::size_t d, std::string& buffer) {
        buffer += "  - \"";
        generator.append_demonstration(d, buffer);
        buffer += "\"\n";
      },
      progress);
}

std::string generated_text(const TaskGenerator& generator) {
  std::ostringstream out;
  write_generated_text(generator, out);
  return out.str();
}

}  // namespace precon
