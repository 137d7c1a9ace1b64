#include "apps/precon/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace precon::cli {
namespace {

using Clock = std::chrono::steady_clock;

// 1234567 -> "1,234,567": large counts read at a glance.
std::string grouped(std::uint64_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::string unit, std::uint64_t total,
                         bool quiet)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(!quiet && ::isatty(STDERR_FILENO) == 1),
      start_(Clock::now()),
      last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::finish() {
  // "\r" then erase to the end of the line: the terminal is as it was.
  if (drawn_) std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
  enabled_ = false;
}

void ProgressBar::draw(const std::string& line) {
  // Progress is a courtesy: a terminal that cannot take it changes nothing.
  std::fputs(("\r\033[K" + line).c_str(), stderr);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::update(std::uint64_t done) {
  if (!enabled_) return;
  Clock::time_point now = Clock::now();
  if (now - start_ < std::chrono::milliseconds(500) ||
      now - last_ < std::chrono::milliseconds(100)) {
    return;
  }
  last_ = now;
  auto seconds = std::chrono::duration_cast<std::chrono::seconds>(now - start_).count();
  std::string line = label_ + ": " + grouped(done);
  if (total_ > 0) {
    line += " of " + grouped(total_) + " " + unit_ + " (" +
            std::to_string(done * 100 / total_) + "%)";
  } else {
    line += " " + unit_;
  }
  draw(line + ", " + std::to_string(seconds) + " s");
}

void ProgressBar::stage(const std::string& text) {
  if (enabled_) draw(label_ + ": " + text + " ...");
}

ProgressCallback ProgressBar::callback() {
  if (!enabled_) return {};
  return [this](std::uint64_t done) { update(done); };
}

void add_quiet_option(CLI::App& command, bool& quiet) {
  command.add_flag("-q,--quiet", quiet,
                   "No progress line on standard error (there is none either when "
                   "standard error is not a terminal)");
}

}  // namespace precon::cli
