// Line editing at a terminal, for precon interactive and precon ask
// (libedit): a prompt, history, optional Tab completion over a word list,
// one line at a time.
#pragma once

#include <csignal>
#include <cstddef>
#include <cwchar>
#include <memory>
#include <string>
#include <vector>

// libedit's handles, as <histedit.h> declares them: only line_editor.cpp
// includes libedit.
extern "C" {
typedef struct editline EditLine;
typedef struct history History;
}

namespace precon::cli {

struct LineEditorOptions {
  // How many lines arrow up brings back.
  std::size_t history_size = 200;
  // A line equal to the one before it is kept once.
  bool unique_history = false;
  // libedit's own signal handling (EL_SIGNAL): a signal that ends the
  // program puts the terminal back first.
  bool editor_handles_signals = false;
  // Tab completes the word before the cursor to the one of these it starts,
  // to their common prefix, or lists them; none: Tab is not bound.
  std::vector<std::string> completions;
  // When set (by a SIGINT handler of the caller's), a read gives up as soon
  // as it is nonzero: the characters are read here, not by libedit's reader,
  // which retries a read a signal interrupted.
  const volatile std::sig_atomic_t* interrupted = nullptr;
};

struct EditedLine {
  enum class Status { line, end, failed };
  Status status = Status::end;
  std::string text;  // the line without its end (Status::line)
  int error = 0;     // errno of the failed read (Status::failed)
};

// Lifecycle: the constructor puts the terminal in libedit's hands (stdin,
// stdout, stderr) or throws SystemError; each read() shows the prompt and
// returns one line; the destructor gives the terminal back as it was and
// frees libedit's state. Neither copied nor moved: libedit's callbacks find
// the editor by its address.
class LineEditor {
 public:
  explicit LineEditor(LineEditorOptions options);
  LineEditor(const LineEditor&) = delete;
  LineEditor& operator=(const LineEditor&) = delete;
  ~LineEditor();

  // Flushes std::cout (what was written through it shows before the
  // prompt), shows `prompt`, and reads one line.
  EditedLine read(const std::string& prompt);
  // Keeps a line in the history (arrow up); an empty one is not kept.
  void remember(const std::string& line);

 private:
  struct EditorEnd {
    void operator()(EditLine* editor) const noexcept;
  };
  struct HistoryEnd {
    void operator()(History* history) const noexcept;
  };

  static LineEditor& self_of(EditLine* editor);
  static char* prompt_of(EditLine* editor);
  static int read_char(EditLine* editor, wchar_t* out);
  static unsigned char complete(EditLine* editor, int key);

  LineEditorOptions options_;
  std::string prompt_;
  std::mbstate_t shift_{};  // a multibyte character read in part (read_char)
  // Declared before the editor, which uses it: ended after it.
  std::unique_ptr<History, HistoryEnd> history_;
  std::unique_ptr<EditLine, EditorEnd> editor_;
};

}  // namespace precon::cli
