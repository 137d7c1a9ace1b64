// precon ask in a terminal (docs/cli.md, "precon ask"): one question at a
// time, best first; each answer is checked (a cycle, an unknown behavior are
// refused and the question asked again), written into the task file (or the
// --told file) atomically, and the questions are chosen again.
#include "apps/precon/ask_terminal.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "apps/precon/line_editor.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/formats/task_file.hpp"
#include "precon/learn/model.hpp"
#include "precon/learn/questions.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/told.hpp"
#include "precon/util/error.hpp"
#include "util/files.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// A longer answer is refused, not read (as in precon interactive).
constexpr std::size_t kMaxAnswerLine = 64 * 1024;

constexpr const char* kAnswers =
    "  answer with the behaviors that must come first (IDs or names, separated by\n"
    "  spaces or commas), `none`; `yes`/`no` for \"needed every time?\",\n"
    "  \"alternatives?\" and \"would X do?\"; `skip`, `?` (the evidence), `quit`\n"
    "  (or Ctrl-D)\n";

std::string trim_answer(std::string_view text) {
  auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string_view::npos) return "";
  auto end = text.find_last_not_of(" \t\r\n");
  return std::string(text.substr(begin, end - begin + 1));
}

std::string lower_answer(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

// Where the teacher's lines come from.
class Answers {
 public:
  virtual ~Answers() = default;
  // One line without its end; false at the end of input.
  virtual bool read(const std::string& prompt, std::string& line) = 0;
};

class PlainAnswers : public Answers {
 public:
  bool read(const std::string& prompt, std::string& line) override {
    std::cout << prompt << std::flush;
    if (!std::getline(std::cin, line)) {
      std::cout << "\n";
      return false;
    }
    std::cout << line << "\n";  // echoed: what was answered shows in a transcript
    return true;
  }
};

// A terminal: line editing, history, and Tab completing behavior IDs and
// names (and the answer words); libedit handles Ctrl-C (the terminal is put
// back before the program ends).
class EditAnswers : public Answers {
 public:
  explicit EditAnswers(std::vector<std::string> words)
      : editor_(LineEditorOptions{.history_size = 200,
                                  .unique_history = false,
                                  .editor_handles_signals = true,
                                  .completions = std::move(words),
                                  .interrupted = nullptr}) {}

  bool read(const std::string& prompt, std::string& line) override {
    EditedLine read = editor_.read(prompt);
    if (read.status != EditedLine::Status::line) {
      std::cout << "\n";
      return false;
    }
    line = std::move(read.text);
    if (!trim_answer(line).empty()) editor_.remember(line);
    return true;
  }

 private:
  LineEditor editor_;
};

// Where the answers go: the YAML task file itself, or the --told file.
struct AnswerFile {
  std::string path;
  std::string text;  // its content now ("" for a --told file not there yet)
  ToldFacts told;    // the told facts it holds
};

// A YAML task file: by its name (.yaml, .yml), or by --input-format yaml;
// not a model file (JSON) of either name.
bool is_yaml_task_file(const std::string& path, const LogInput& log) {
  if (path == "-") return false;
  if (log.options.format == InputFormat::automatic) {
    if (!has_yaml_extension(path)) return false;
  } else if (log.options.format != InputFormat::yaml) {
    return false;
  }
  std::string text = read_file(path);
  std::size_t first = text.find_first_not_of(" \t\r\n");
  return first == std::string::npos || text[first] != '{';
}

AnswerFile answer_file_of(const AskOptions& options) {
  AnswerFile d;
  if (!options.log.told.empty()) {
    d.path = options.log.told;
    std::error_code error;
    if (std::filesystem::exists(d.path, error)) {
      d.text = read_file(d.path);
      d.told = parse_told_yaml(d.text, d.path);
    }
    return d;
  }
  if (!is_yaml_task_file(options.source, options.log))
    throw InputError(
        "give --told FILE to record answers for a LOG/MODEL: only a YAML task file "
        "(.yaml, .yml) takes them itself",
        Location{options.source, 0, 0});
  d.path = options.source;
  d.text = read_file(d.path);
  d.told = parse_task_yaml(d.text, d.path).told;
  // A file the answers cannot be written into (a top-level flow mapping) is
  // refused before anything is asked.
  (void)with_told_facts(d.text, d.told, d.path);
  return d;
}

std::string question_key(const Question& q) {
  std::string key = std::string(question_kind_name(q.kind)) + " " + q.behavior;
  for (const auto& o : q.options) key += " " + o;
  if (q.kind == QuestionKind::category) key += "." + q.parameter;
  return key;
}

// The options of an alternatives question as a told group.
ToldGroup options_group(const Question& q) {
  ToldGroup group{{}, Location{"<answer>", 1, 1}};
  for (const auto& o : q.options) group.behaviors.push_back(ToldName{o, group.where});
  return group;
}

// The behavior a word of an answer names: its ID, or its name.
const BehaviorSpec* behavior_named(const Catalogue& catalogue, const std::string& word) {
  if (const BehaviorSpec* spec = catalogue.find(word)) return spec;
  for (const auto& spec : catalogue.behaviors())
    if (!spec.name.empty() && lower_answer(spec.name) == lower_answer(word)) return &spec;
  return nullptr;
}

// "s3 s5", "Bo, T", "Add flour, T": the behaviors named, in order, distinct.
// An unknown word is an InputError naming it.
std::vector<ToldName> parse_needs(const Catalogue& catalogue, const std::string& answer) {
  std::vector<ToldName> needs;
  auto add = [&](const BehaviorSpec& spec) {
    ToldName name{spec.id, Location{"<answer>", 1, 1}};
    if (std::find(needs.begin(), needs.end(), name) == needs.end()) needs.push_back(name);
  };
  std::size_t at = 0;
  while (at <= answer.size()) {
    std::size_t comma = answer.find(',', at);
    if (comma == std::string::npos) comma = answer.size();
    std::string piece = trim_answer(std::string_view(answer).substr(at, comma - at));
    at = comma + 1;
    if (piece.empty()) continue;
    if (const BehaviorSpec* spec = behavior_named(catalogue, piece)) {
      add(*spec);
      continue;
    }
    std::size_t w = 0;
    while (w < piece.size()) {
      std::size_t begin = piece.find_first_not_of(" \t", w);
      if (begin == std::string::npos) break;
      std::size_t end = piece.find_first_of(" \t", begin);
      if (end == std::string::npos) end = piece.size();
      std::string word = piece.substr(begin, end - begin);
      w = end;
      const BehaviorSpec* spec = behavior_named(catalogue, word);
      if (spec == nullptr)
        throw InputError("unknown behavior '" + word +
                         "' (expected behavior IDs or names of the task, or none)");
      add(*spec);
    }
  }
  return needs;
}

// "P needs Bo (told)", "Bo is required", "Ha or Tu (told)".
std::string recorded_text(const Question& q, const ToldFacts& answered) {
  switch (q.kind) {
    case QuestionKind::required:
      return q.behavior + (answered.required.empty() ? " is optional" : " is required");
    case QuestionKind::alternatives:
      return answered.alternatives.empty()
                 ? describe_not_alternatives(answered.not_alternatives.front())
                 : describe_alternatives(answered.alternatives.front());
    case QuestionKind::category:
      return answered.fits.empty() ? describe_objects(answered.does_not_fit.front(), false)
                                   : describe_objects(answered.fits.front(), true);
    case QuestionKind::preconditions:
      break;
  }
  return describe(answered.preconditions.front());
}

void show_question(const Question& q, std::size_t number, const Catalogue& catalogue) {
  std::cout << "\n" << number << ". " << q.text() << "\n";
  if (q.kind == QuestionKind::preconditions && !q.candidates.empty()) {
    std::cout << "   candidates:";
    for (const auto& c : q.candidates) {
      std::cout << " " << c.behavior;
      const BehaviorSpec* spec = catalogue.find(c.behavior);
      if (spec != nullptr && !spec->name.empty()) std::cout << " (" << spec->name << ")";
    }
    std::cout << "\n";
  } else if (q.kind == QuestionKind::required) {
    std::cout << "   in " << q.demonstrations << " of " << q.of
              << " demonstrations (yes: required, no: optional)\n";
  } else if (q.kind == QuestionKind::alternatives) {
    std::cout << "   yes: one of them each time, never two; no: each judged alone\n";
  } else if (q.kind == QuestionKind::category) {
    std::cout << "   seen: " << join(q.seen, ", ") << " (yes: it would do; no: it would not)\n";
  }
}

}  // namespace

void ask_in_terminal(const AskOptions& options, std::shared_ptr<const Model> model) {
  AnswerFile dest = answer_file_of(options);
  const Catalogue& catalogue = model->catalogue();

  std::vector<std::string> words = {"none", "skip", "quit", "yes", "no"};
  for (const auto& spec : catalogue.behaviors()) {
    words.push_back(spec.id);
    if (!spec.name.empty() && spec.name.find_first_of(" \t,") == std::string::npos)
      words.push_back(spec.name);
  }
  std::unique_ptr<Answers> in;
  if (::isatty(STDIN_FILENO) != 0 && ::isatty(STDOUT_FILENO) != 0)
    in = std::make_unique<EditAnswers>(words);
  else
    in = std::make_unique<PlainAnswers>();

  std::cout << "Answers are written into " << dest.path << " after each one.\n"
            << kAnswers;
  std::set<std::string> skipped;
  std::size_t recorded = 0;
  std::size_t asked = 0;
  bool stop = false;
  while (!stop && (options.max == 0 || recorded < options.max)) {
    std::vector<Question> list = LearnedTask(model).questions(options.constraints);
    const Question* q = nullptr;
    for (const auto& candidate : list)
      if (skipped.count(question_key(candidate)) == 0) {
        q = &candidate;
        break;
      }
    if (q == nullptr) {
      std::cout << (list.empty()
                        ? "\nNothing left to ask: the demonstrations and the told "
                          "facts decide every candidate.\n"
                        : "\nNo more questions this time (the rest were skipped).\n");
      break;
    }
    show_question(*q, ++asked, catalogue);
    while (true) {
      std::string line;
      if (!in->read("answer> ", line)) {
        stop = true;
        break;
      }
      if (line.size() > kMaxAnswerLine) {
        std::cout << "refused: a line longer than 64 KiB\n";
        continue;
      }
      std::string answer = trim_answer(line);
      std::string word = lower_answer(answer);
      if (word.empty()) {
        std::cout << kAnswers;
        continue;
      }
      if (word == "quit" || word == "exit" || word == "q") {
        stop = true;
        break;
      }
      if (word == "skip") {
        skipped.insert(question_key(*q));
        break;
      }
      if (word == "?" || word == "help") {
        for (const auto& e : q->evidence()) std::cout << "   " << e << "\n";
        continue;
      }
      ToldFacts answered;
      try {
        ToldName y{q->behavior, Location{"<answer>", 1, 1}};
        if (q->kind == QuestionKind::required) {
          if (word == "yes" || word == "y") {
            answered.required.push_back(y);
          } else if (word == "no" || word == "n") {
            answered.optional.push_back(y);
          } else {
            throw InputError("expected yes (needed every time) or no (may be left out)");
          }
        } else if (q->kind == QuestionKind::alternatives) {
          if (word == "yes" || word == "y") {
            answered.alternatives.push_back(options_group(*q));
          } else if (word == "no" || word == "n") {
            answered.not_alternatives.push_back(options_group(*q));
          } else {
            throw InputError(
                "expected yes (one of them each time, never two) or no (each judged alone)");
          }
        } else if (q->kind == QuestionKind::category) {
          if (word == "yes" || word == "y") {
            answered = category_answer(*q, true, Location{"<answer>", 1, 1});
          } else if (word == "no" || word == "n") {
            answered = category_answer(*q, false, Location{"<answer>", 1, 1});
          } else {
            throw InputError("expected yes (it would do) or no (it would not)");
          }
        } else {
          ToldPreconditions p{y, {}};
          if (word != "none") p.needs = parse_needs(catalogue, answer);
          answered.preconditions.push_back(std::move(p));
        }
        ToldFacts all = merge_told(model->told(), answered);
        auto next = std::make_shared<const Model>(model->with_told(all));
        ToldFacts file_told = merge_told(dest.told, answered);
        std::string text = with_told_facts(dest.text, file_told, dest.path);
        write_file_atomically(dest.path, text);
        dest.text = std::move(text);
        dest.told = std::move(file_told);
        model = std::move(next);
      } catch (const InputError& e) {
        std::cout << "refused: " << e.message() << "\n";
        continue;
      }
      ++recorded;
      std::cout << "recorded: " << recorded_text(*q, answered) << "\n";
      break;
    }
  }
  std::cout << "\n"
            << recorded << (recorded == 1 ? " answer" : " answers") << " recorded in "
            << dest.path << "\n";
}

}  // namespace precon::cli
