// Line editing at a terminal (libedit), shared by precon interactive and
// precon ask.
#include "apps/precon/line_editor.hpp"

#include <histedit.h>
#include <unistd.h>

#include <cerrno>
#include <clocale>
#include <cstring>
#include <iostream>
#include <utility>

#include "precon/util/error.hpp"

namespace precon::cli {
namespace {

// The completion's name and help, registered through el_wset: libedit keeps
// these pointers (they must outlive the editor: literals do). Its narrow
// el_set(EL_ADDFN) copies both strings with wcsdup and never frees them,
// which LeakSanitizer reports at exit (2 objects, from el_set; libedit
// 3.1-20221030).
constexpr const wchar_t* kCompleteName = L"precon-complete";
constexpr const wchar_t* kCompleteHelp = L"Complete a word";

// The end of the word before the cursor: a space, a tab or a comma.
constexpr const char* kWordEnds = " \t,";

std::string common_prefix(const std::vector<std::string>& words) {
  std::string common = words.front();
  for (const auto& word : words) {
    std::size_t n = 0;
    while (n < common.size() && n < word.size() && common[n] == word[n]) ++n;
    common.resize(n);
  }
  return common;
}

}  // namespace

void LineEditor::EditorEnd::operator()(EditLine* editor) const noexcept {
  ::el_end(editor);  // puts the terminal back as it was
}

void LineEditor::HistoryEnd::operator()(History* history) const noexcept {
  ::history_end(history);
}

LineEditor::LineEditor(LineEditorOptions options) : options_(std::move(options)) {
  // Multibyte characters (UTF-8) are read in the user's encoding.
  std::setlocale(LC_CTYPE, "");
  history_.reset(::history_init());
  if (history_ != nullptr) editor_.reset(::el_init("precon", stdin, stdout, stderr));
  if (history_ == nullptr || editor_ == nullptr)
    throw SystemError("<terminal>", "cannot start line editing",
                      errno != 0 ? errno : EIO);
  EditLine* editor = editor_.get();
  HistEvent event;
  ::history(history_.get(), &event, H_SETSIZE, static_cast<int>(options_.history_size));
  if (options_.unique_history) ::history(history_.get(), &event, H_SETUNIQUE, 1);
  ::el_set(editor, EL_CLIENTDATA, this);
  ::el_set(editor, EL_EDITOR, "emacs");
  if (options_.editor_handles_signals) ::el_set(editor, EL_SIGNAL, 1);
  ::el_set(editor, EL_HIST, ::history, history_.get());
  ::el_set(editor, EL_PROMPT, &LineEditor::prompt_of);
  if (options_.interrupted != nullptr)
    ::el_set(editor, EL_GETCFN, &LineEditor::read_char);
  if (!options_.completions.empty()) {
    ::el_wset(editor, EL_ADDFN, kCompleteName, kCompleteHelp, &LineEditor::complete);
    ::el_set(editor, EL_BIND, "^I", "precon-complete", nullptr);
  }
}

LineEditor::~LineEditor() = default;

EditedLine LineEditor::read(const std::string& prompt) {
  prompt_ = prompt;
  std::cout.flush();
  int count = 0;
  errno = 0;
  const char* text = ::el_gets(editor_.get(), &count);
  EditedLine read;
  if (text == nullptr || count <= 0) {
    if (count < 0 && errno != 0 && errno != EINTR) {
      read.status = EditedLine::Status::failed;
      read.error = errno;
    }
    return read;
  }
  read.status = EditedLine::Status::line;
  read.text.assign(text, static_cast<std::size_t>(count));
  while (!read.text.empty() && (read.text.back() == '\n' || read.text.back() == '\r'))
    read.text.pop_back();
  return read;
}

void LineEditor::remember(const std::string& line) {
  if (line.empty()) return;
  HistEvent event;
  ::history(history_.get(), &event, H_ENTER, line.c_str());
}

LineEditor& LineEditor::self_of(EditLine* editor) {
  void* self = nullptr;
  ::el_get(editor, EL_CLIENTDATA, &self);
  return *static_cast<LineEditor*>(self);
}

char* LineEditor::prompt_of(EditLine* editor) { return self_of(editor).prompt_.data(); }

// One character for libedit, given up (-1) once the caller's flag is set.
int LineEditor::read_char(EditLine* editor, wchar_t* out) {
  LineEditor& self = self_of(editor);
  while (true) {
    if (*self.options_.interrupted != 0) return -1;
    char byte = 0;
    ssize_t n = ::read(STDIN_FILENO, &byte, 1);
    if (n == 0) return 0;
    if (n < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    wchar_t wide = 0;
    std::size_t used = std::mbrtowc(&wide, &byte, 1, &self.shift_);
    if (used == static_cast<std::size_t>(-2)) continue;  // more bytes to come
    if (used == static_cast<std::size_t>(-1)) {
      self.shift_ = std::mbstate_t{};
      continue;  // not a character: dropped
    }
    *out = wide;
    return 1;
  }
}

// Tab: the word before the cursor completed to the one word it starts, to
// their common prefix, or the candidates listed.
unsigned char LineEditor::complete(EditLine* editor, int /*key*/) {
  const LineEditor& self = self_of(editor);
  const LineInfo* info = ::el_line(editor);
  const char* start = info->cursor;
  while (start > info->buffer && std::strchr(kWordEnds, start[-1]) == nullptr) --start;
  std::string word(start, info->cursor);
  std::vector<std::string> matches;
  for (const auto& candidate : self.options_.completions)
    if (candidate.starts_with(word)) matches.push_back(candidate);
  if (matches.empty()) return CC_ERROR;
  std::string common = common_prefix(matches);
  if (matches.size() == 1) common += " ";
  if (common.size() > word.size()) {
    ::el_insertstr(editor, common.substr(word.size()).c_str());
    return CC_REFRESH;
  }
  std::cout << "\n";
  for (const auto& m : matches) std::cout << m << "  ";
  std::cout << "\n" << std::flush;
  return CC_REDISPLAY;
}

}  // namespace precon::cli
