// The demonstrations of a model file read straight from its text, without
// a JSON value each (model_io.cpp): a model's demonstrations are most of its
// size, and a JSON value per demonstration costs more than learning them.
// Private to the formats layer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace precon::detail {

// A model file's demonstrations read straight from its text: the JSON
// strings of the top-level "demonstrations" array, each kept as its bytes in
// the file when those are already how nlohmann::json would write it (no
// escape: the common case), else decoded and written again.
class DemonstrationSpans {
 public:
  // The demonstrations of `text`, and where their array is in it; nullopt
  // for anything but a well-formed top-level object whose keys have no
  // escapes, with one "demonstrations" array of strings (the caller then
  // reads the file as a JSON document, which also says what is wrong).
  static std::optional<DemonstrationSpans> scan(std::string_view text);

  [[nodiscard]] std::size_t size() const { return texts_.size(); }
  // Demonstration d in step notation.
  [[nodiscard]] std::string_view text(std::size_t d) const { return texts_[d]; }
  template <class Out>
  void write(Out& out, std::size_t d) const {
    if (written_of_[d] != kPlain) {
      out += std::string_view(written_[written_of_[d]]);
      return;
    }
    out += '"';
    out += texts_[d];
    out += '"';
  }
  // The file's text with the array replaced by [].
  [[nodiscard]] std::string without_array(std::string_view text) const {
    std::string out(text.substr(0, array_begin_));
    out += "[]";
    out += text.substr(array_end_);
    return out;
  }

 private:
  // Past the JSON value that starts at `i` (nullopt when there is none).
  static std::optional<std::size_t> skip_value(std::string_view text, std::size_t i);
  // Past the string that starts at `i` (a quote), nullopt when unterminated;
  // `escaped` says whether it holds a backslash or a control character.
  static std::optional<std::size_t> skip_string(std::string_view text, std::size_t i,
                                                bool& escaped);
  static std::size_t skip_space(std::string_view text, std::size_t i) {
    while (i < text.size() &&
           (text[i] == ' ' || text[i] == '\n' || text[i] == '\r' || text[i] == '\t'))
      ++i;
    return i;
  }
  bool read_array(std::string_view text, std::size_t& i);

  std::vector<std::string_view> texts_;
  // Per demonstration: where written_ has it, or kPlain (its bytes in the
  // file are how it is written).
  static constexpr std::uint32_t kPlain = 0xFFFFFFFFu;
  std::vector<std::uint32_t> written_of_;
  // For those with escapes: the decoded strings (texts_ points into them),
  // and how nlohmann::json writes them.
  std::deque<std::string> decoded_;
  std::vector<std::string> written_;
  std::size_t array_begin_ = 0;
  std::size_t array_end_ = 0;
};

}  // namespace precon::detail
