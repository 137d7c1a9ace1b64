// precon interactive TASK|MODEL: the serve loop for a person at a terminal.
// precon proposes the next step; the person says the robot did it, or types
// what the helper did, asks for the state, takes a step back, or quits.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "apps/precon/cli_common.hpp"
#include "apps/precon/cli_warnings.hpp"
#include "apps/precon/constraints_cli.hpp"
#include "apps/precon/line_editor.hpp"
#include "apps/precon/log_options.hpp"
#include "apps/precon/world_option.hpp"
#include "learn/unit_log.hpp"
#include "precon/exec/learned_task.hpp"
#include "precon/exec/session.hpp"
#include "precon/learn/constraints.hpp"
#include "precon/learn/model.hpp"
#include "precon/task/catalogue.hpp"
#include "precon/task/task.hpp"
#include "precon/util/error.hpp"
#include "present/describe.hpp"
#include "util/strings.hpp"

namespace precon::cli {
namespace {

// The exit code after Ctrl-C (128 + SIGINT, as shells report it), once the
// summary is printed (docs/cli.md).
constexpr int kExitInterrupted = 130;
// A longer line is not read as a command (bounded memory on any input).
constexpr std::size_t kMaxLine = 64 * 1024;
constexpr std::size_t kHistory = 500;

// One line of the command list: the example padded to its column.
std::string help_line(const std::string& example, const std::string& what) {
  constexpr std::size_t kColumn = 16;
  std::string padding(example.size() + 2 > kColumn ? 2 : kColumn - example.size(), ' ');
  return "  " + example + padding + what + "\n";
}

// A step of the task's own catalogue ("Bo(1)"), for the examples of the
// help: the behavior at `index`, else the last one, else a placeholder.
std::string catalogue_step(const Catalogue& catalogue, std::size_t index,
                           const std::string& placeholder) {
  const auto& behaviors = catalogue.behaviors();
  if (behaviors.empty()) return placeholder;
  const BehaviorSpec& spec = behaviors[std::min(index, behaviors.size() - 1)];
  return format_step(spec.id, spec.amounts.empty() ? Amount(1) : spec.amounts.front());
}

// A state line's example: the task's first object present ("[box]"), for
// the help of a task with parameters.
std::string state_example(const Task& header) {
  return "[" + (header.objects.empty() ? std::string("box") : header.objects.front().name) +
         "]";
}

// The commands, with examples made of this task's behaviors; with
// parameters, the line that tells what is seen.
std::string help_text(const Model& model) {
  const Catalogue& catalogue = model.catalogue();
  std::string first = catalogue_step(catalogue, 0, "E(1)");
  std::string second = catalogue_step(catalogue, 1, "F(2)");
  std::string world;
  if (model.has_parameters()) {
    world = help_line(state_example(model.header()),
                      "what is seen now, in the state notation (the objects present, "
                      "OBJ.ATTR=VALUE); before a step: [..] STEP");
  }
  return help_line("Enter or y", "the robot did the proposed step") +
         help_line(first, "what the helper did (several steps: " + first + " " + second +
                              ")") +
         world +
         help_line("robot " + second, "the robot did something else than proposed") +
         help_line("undo", "take back the last recorded step (robot's or helper's)") +
         help_line("generalize", "carry on in generalize mode (the learned constraints)") +
         help_line("state", "what is done, what is in progress, warnings") +
         help_line("help", "this list") +
         help_line("quit", "stop here (so do the end of input and Ctrl-C)");
}

// The commands that take no word after them ("quit now" is not a step),
// each with its short spellings; the first spelling is its name.
const std::vector<std::vector<std::string>>& bare_commands() {
  static const std::vector<std::vector<std::string>> commands = {
      {"yes", "y"},    {"no", "n"},    {"quit", "q", "exit"}, {"state", "s"},
      {"help", "h", "?"}, {"undo"}, {"generalize"}};
  return commands;
}

// The name of the bare command `word` spells ("q" -> "quit"), else "".
std::string bare_command(const std::string& word) {
  for (const auto& spellings : bare_commands()) {
    if (std::find(spellings.begin(), spellings.end(), word) != spellings.end())
      return spellings.front();
  }
  return "";
}

// The words that are commands (for "did you mean ...?").
const std::vector<std::string>& command_words() {
  static const std::vector<std::string> words = {"yes",   "no",    "quit", "exit",
                                                 "state", "help",  "undo", "generalize",
                                                 "robot", "helper"};
  return words;
}

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int /*signal*/) { g_interrupted = 1; }

// SIGINT sets a flag instead of killing the program, and interrupts a read
// in progress (no SA_RESTART), so that Ctrl-C ends the session with its
// summary. The previous handler comes back at the end.
class InterruptHandler {
 public:
  InterruptHandler() {
    g_interrupted = 0;
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    installed_ = ::sigaction(SIGINT, &action, &previous_) == 0;
  }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
  ~InterruptHandler() {
    if (installed_) ::sigaction(SIGINT, &previous_, nullptr);
  }

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

enum class Read { line, too_long, end, interrupted };

// Where the person's lines come from.
class LineSource {
 public:
  virtual ~LineSource() = default;
  // Shows `prompt` and reads one line, without its line end.
  virtual Read read(const std::string& prompt, std::string& line) = 0;
  // A terminal echoes what is typed; a pipe does not.
  [[nodiscard]] virtual bool echoes() const = 0;
  // Keeps a line in the history (arrow up).
  virtual void remember(const std::string& /*line*/) {}
};

// Lines from a pipe or a file: read(2) directly, so that Ctrl-C (EINTR) is
// noticed while waiting for input.
class PlainSource : public LineSource {
 public:
  // `terminal`: stdin is a terminal (that echoes) but stdout is not.
  PlainSource(std::ostream& out, bool terminal) : out_(out), terminal_(terminal) {}

  Read read(const std::string& prompt, std::string& line) override {
    out_ << prompt << std::flush;
    bool too_long = false;
    while (true) {
      std::size_t end = buffer_.find('\n');
      if (end != std::string::npos) {
        line = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        return too_long ? Read::too_long : Read::line;
      }
      if (buffer_.size() > kMaxLine) {
        // Drops what is read of an endless line and keeps reading to its end.
        buffer_.clear();
        too_long = true;
      }
      if (eof_) {
        if (buffer_.empty() && !too_long) return Read::end;
        line = std::move(buffer_);
        buffer_.clear();
        return too_long ? Read::too_long : Read::line;
      }
      if (g_interrupted != 0) return Read::interrupted;
      char chunk[4096];
      ssize_t n = ::read(STDIN_FILENO, chunk, sizeof chunk);
      if (n > 0) {
        buffer_.append(chunk, static_cast<std::size_t>(n));
      } else if (n == 0) {
        eof_ = true;
      } else if (errno == EINTR) {
        if (g_interrupted != 0) return Read::interrupted;
      } else {
        throw SystemError("<stdin>", "cannot read", errno);
      }
    }
  }

  [[nodiscard]] bool echoes() const override { return terminal_; }

 private:
  std::ostream& out_;
  bool terminal_;
  std::string buffer_;
  bool eof_ = false;
};

// Lines typed at a terminal, with line editing and history; Ctrl-C gives
// up the read (the flag InterruptHandler sets).
class EditSource : public LineSource {
 public:
  EditSource()
      : editor_(LineEditorOptions{.history_size = kHistory,
                                  .unique_history = true,
                                  .editor_handles_signals = false,
                                  .completions = {},
                                  .interrupted = &g_interrupted}) {}

  Read read(const std::string& prompt, std::string& line) override {
    if (g_interrupted != 0) return Read::interrupted;
    EditedLine read = editor_.read(prompt);
    if (g_interrupted != 0) return Read::interrupted;
    if (read.status == EditedLine::Status::failed)
      throw SystemError("<stdin>", "cannot read", read.error);
    if (read.status == EditedLine::Status::end) return Read::end;
    line = std::move(read.text);
    return line.size() > kMaxLine ? Read::too_long : Read::line;
  }

  [[nodiscard]] bool echoes() const override { return true; }

  void remember(const std::string& line) override {
    if (line.size() <= kMaxLine) editor_.remember(line);
  }

 private:
  LineEditor editor_;
};

std::string trim(const std::string& text) {
  auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  auto end = text.find_last_not_of(" \t\r\n");
  return text.substr(begin, end - begin + 1);
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// What a person typed, fit to be quoted in one line: short, printable.
std::string shown(const std::string& text) {
  std::string out;
  for (char c : text.substr(0, 40)) {
    out += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
  }
  return text.size() > 40 ? out + "..." : out;
}

// The command or behavior ID a typo most likely meant: one that differs only
// in case, else the nearest within 2 edits (and fewer than the word's
// length), ignoring case. Empty when nothing is close.
std::string nearest(const std::string& typed, const std::vector<std::string>& names) {
  if (typed.size() > 64) return "";
  std::string key = lower(typed);
  for (const auto& name : names) {
    if (lower(name) == key) return name;
  }
  std::string best;
  std::size_t best_distance = std::min<std::size_t>(3, typed.size());
  for (const auto& name : names) {
    std::size_t distance = edit_distance(key, lower(name));
    if (distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  }
  return best;
}

// A step as typed: "F(2)", with its arguments "Put(1, toy=duck, place=box)".
std::string step_text(const Step& step) {
  return step.arguments.empty() ? format_step(step.behavior, step.amount) : format_step(step);
}

std::string executed_text(const ExecutedStep& done) {
  Step step;
  step.behavior = done.behavior;
  step.amount = done.amount;
  step.arguments = done.arguments;
  return step_text(step);
}

// "F(2)  (Add Flour, 2 cups)"
std::string describe_step(const Model& model, const Step& step) {
  std::string out = step_text(step);
  const BehaviorSpec* spec = model.catalogue().find(step.behavior);
  if (spec == nullptr || spec->name.empty()) return out;
  return out + "  (" + spec->name + ", " + format_quantity(step.amount, spec->unit) + ")";
}

// The steps with their arguments, helper steps in [brackets].
std::string with_arguments(const SessionState& state) {
  std::string out;
  for (const auto& done : state.steps) {
    std::string text = executed_text(done);
    out += (out.empty() ? "" : " ") +
           (done.actor == Actor::helper ? "[" + text + "]" : text);
  }
  return out.empty() ? "(none yet)" : out;
}

// The world in the state notation: "[box duck.color=yellow]".
std::string world_text(const WorldState& world) {
  std::vector<ObjectState> objects;
  for (const auto& [name, attributes] : world)
    objects.push_back(ObjectState{name, attributes, {}});
  return "[" + format_state(objects) + "]";
}

std::string state_text(const Model& model, const SessionState& state,
                       const WorldState& world) {
  std::string out = "  done: " + model.describe(state.history) + "\n";
  if (state.in_progress) {
    const UnitProgress& p = *state.in_progress;
    const std::string& member = model.unit(p.unit).members[p.member];
    const BehaviorSpec* spec = model.catalogue().find(member);
    const std::string unit = spec != nullptr ? spec->unit : "";
    // "W 2 of 3 minutes (1 minute remaining)"
    out += "  in progress: " + model.unit(p.unit).id + ", " + member + " " +
           p.done[p.member].to_string() + " of " +
           format_quantity(p.targets[p.member], unit) + " (" +
           format_quantity(state.remaining(), unit) + " remaining)\n";
  } else {
    out += "  in progress: nothing\n";
  }
  std::string steps = format_execution(state.steps, true);
  out += "  steps: " + (steps.empty() ? std::string("(none yet)") : steps) + "\n";
  if (model.has_parameters()) {
    out += "  with arguments: " + with_arguments(state) + "\n";
    out += "  world: " + world_text(world) + "\n";
  }
  out += "  outcome so far: " + std::string(to_string(state.outcome)) + "\n";
  for (const auto& w : state.warnings) out += "  warning: " + w + "\n";
  return out;
}

class Conversation {
 public:
  // `task`: what is learned, one owner for the policies (the first mode's
  // and generalize's) and the parameters (null for a task without); the
  // session starts in `world` when it is given (--world).
  Conversation(std::shared_ptr<LearnedTask> task, Mode mode,
               ConstraintOptions constraints, std::uint64_t seed,
               const std::optional<WorldState>& world, LineSource& in, std::ostream& out)
      : task_(std::move(task)),
        model_(task_->shared_model()),
        mode_(mode),
        constraints_(std::move(constraints)),
        seed_(seed),
        parameters_(model_->has_parameters() ? task_->parameters() : nullptr),
        policy_(task_->policy(mode_, constraints_)),
        session_(model_, policy_, seed_, parameters_),
        in_(in),
        out_(out) {
    if (world) session_.observe(*world);
  }

  // False when Ctrl-C ended it.
  bool run() {
    const Task& task = model_->build_task();
    out_ << "precon interactive: " << (task.name.empty() ? task.source : task.name)
         << "\nlearned " << model_->units().size() << " units from "
         << model_->demonstration_count() << " demonstrations. Commands:\n"
         << help_text(*model_);
    bool interrupted = false;
    while (true) {
      std::optional<Proposal> proposal = session_.next();
      if (proposal) {
        out_ << "\n[" << session_.state().steps.size() + 1
             << "] next: " << describe_step(*model_, proposal->step) << "\n";
        if (!proposal->missing_arguments.empty()) {
          out_ << "  no " << join(proposal->missing_arguments, ", ")
               << " here: none of what it takes is present. Type the step with it, "
                  "or what is seen ([...])\n";
        }
      } else if (session_.outcome() == Outcome::done) {
        break;
      } else {
        out_ << "\n" << offer() << "\n";
      }
      std::string line;
      Read read = in_.read("> ", line);
      if (read == Read::end) {
        out_ << "\n(end of input)\n";
        break;
      }
      if (read == Read::interrupted) {
        interrupted = true;
        out_ << "\n(interrupted)\n";
        break;
      }
      // Piped input is not echoed by a terminal: echo it, so that the
      // transcript reads like the conversation it was.
      if (!in_.echoes()) out_ << shown_line(line, read) << "\n";
      if (read == Read::too_long) {
        out_ << "not understood: a line of more than " << kMaxLine
             << " bytes. Type help for the commands.\n";
        continue;
      }
      in_.remember(trim(line));
      if (!answer(trim(line), proposal)) break;
    }
    out_ << "\n";
    if (parameters_) out_ << "with arguments: " << with_arguments(session_.state()) << "\n";
    out_ << execution_text(session_.state()) << std::flush;
    return !interrupted;
  }

 private:
  static std::string shown_line(const std::string& line, Read read) {
    return read == Read::too_long ? line.substr(0, 80) + "..." : line;
  }

  // What can be done when there is no step to propose.
  std::string offer() const {
    std::string out =
        session_.outcome() == Outcome::diverged
            ? "The session diverged (" + std::string(to_string(mode_)) + " mode). Type"
            : "Nothing can be done next (stuck). Type";
    if (!session_.state().steps.empty()) {
      const ExecutedStep& last = session_.state().steps.back();
      out += " undo to take back " + std::string(to_string(last.actor)) + " step " +
             executed_text(last) + ",";
    }
    if (mode_ != Mode::generalize) {
      out +=
          " generalize to carry on in generalize mode (any order the learned "
          "constraints allow),";
    }
    return out + " state, or quit.";
  }

  std::string example_step(const std::optional<Proposal>& proposal) const {
    if (proposal) return step_text(proposal->step);
    const auto& behaviors = model_->catalogue().behaviors();
    return behaviors.empty() ? "F(1)" : format_step(behaviors.front().id, Amount(1));
  }

  // False when the person quits.
  bool answer(const std::string& line, const std::optional<Proposal>& proposal) {
    std::string command = lower(line);
    std::string first_word = command.substr(0, command.find_first_of(" \t"));
    // "S T" is two steps when the task has a behavior S, not "state".
    bool is_behavior =
        model_->catalogue().find(line.substr(0, first_word.size())) != nullptr;
    const std::string bare = bare_command(first_word);
    if (first_word != command && !bare.empty() && !is_behavior) {
      out_ << "'" << first_word << "' takes no word after it";
      if (bare == "help") {
        out_ << "; the commands:\n" << help_text(*model_);
      } else {
        out_ << "; nothing done. Type " << first_word
             << " alone to do it, or help for the commands.\n";
      }
      return true;
    }
    const std::string named = bare_command(command);
    if (named == "quit") return false;
    if (named == "state") {
      out_ << state_text(*model_, session_.state(), session_.world());
    } else if (named == "help") {
      out_ << help_text(*model_);
    } else if (command == "undo") {
      undo();
    } else if (command == "generalize") {
      generalize();
    } else if (command == "robot" || command == "helper") {
      out_ << command << " did what? Type the steps after it, such as " << command << " "
           << example_step(proposal) << "\n";
    } else if (!proposal && (command.empty() || command == "y" || command == "yes" ||
                             command == "n" || command == "no")) {
      out_ << "there is no proposed step\n";  // the offer follows again
    } else if (command.empty() || command == "y" || command == "yes") {
      record({proposal->step}, Actor::robot);
    } else if (command == "n" || command == "no") {
      out_ << "type what the helper did instead, such as "
           << step_text(proposal->step)
           << ", or undo, or quit\n";
    } else {
      record_text(line);
    }
    return true;
  }

  void record_text(const std::string& line) {
    Actor actor = Actor::helper;
    std::string steps_text = line;
    for (Actor a : {Actor::robot, Actor::helper}) {
      std::string word(to_string(a));
      if (lower(line.substr(0, word.size() + 1)) == word + " ") {
        actor = a;
        steps_text = line.substr(word.size() + 1);
      }
    }
    std::vector<Step> steps;
    std::vector<StepState> states;
    try {
      // Steps with arguments, and what is seen in [brackets] (the state
      // notation, as `check` reads STEPS): only a task with parameters.
      if (parameters_ && steps_text.find('[') != std::string::npos) {
        Demonstration told = parse_demonstration(steps_text, Location{"", 0, 1});
        steps = std::move(told.steps);
        states = std::move(told.states);
      } else {
        steps = parse_steps(steps_text, Location{"", 0, 1});
      }
    } catch (const Error& e) {
      out_ << "not understood: " << e.message() << ". Type help for the commands.\n";
      return;
    }
    if (std::string unknown = undeclared_object(states); !unknown.empty()) {
      out_ << "not recorded: unknown object '" << shown(unknown)
           << "' (the task's objects are declared in its `objects:`); nothing of the "
              "line is recorded\n";
      return;
    }
    if (steps.empty() && !states.empty()) {
      observe_before(states, 0);
      return;
    }
    if (steps.empty()) {
      out_ << "not understood: no step after '" << shown(line)
           << "'. Type help for the commands.\n";
      return;
    }
    // A word that is no behavior of the task is a typo or a question, never
    // a step: nothing of the line is recorded.
    for (const auto& step : steps) {
      if (model_->catalogue().find(step.behavior) != nullptr) continue;
      out_ << unknown_text(step.behavior) << "\n";
      return;
    }
    // Nor is an amount the catalogue says the behavior cannot do.
    std::vector<std::string> notes;
    for (const auto& step : steps) {
      try {
        if (auto said = validate_step(model_->header(), step)) notes.push_back(*said);
      } catch (const InputError& e) {
        out_ << "not recorded: " << e.message() << "; nothing of the line is recorded\n";
        return;
      }
    }
    for (const auto& said : notes) out_ << "note: " << said << "\n";
    record(steps, actor, states);
  }

  // The first object `states` name that the task does not declare (when it
  // declares objects), else "".
  std::string undeclared_object(const std::vector<StepState>& states) const {
    const auto& declared = model_->header().objects;
    if (declared.empty()) return "";
    for (const auto& state : states) {
      for (const auto& told : state.objects) {
        if (std::none_of(declared.begin(), declared.end(),
                         [&](const WorldObject& o) { return o.name == told.object; }))
          return told.object;
      }
    }
    return "";
  }

  // Tells the session what the line's states before its step `step` say:
  // each object's attributes over the world it knows.
  void observe_before(const std::vector<StepState>& states, std::size_t step) {
    std::vector<ObjectState> told;
    WorldState world = session_.world();
    for (const auto& state : states) {
      if (state.step != step) continue;
      apply_state(world, model_->header().objects, state);
      told.insert(told.end(), state.objects.begin(), state.objects.end());
    }
    if (told.empty()) return;
    session_.observe(std::move(world));
    out_ << "seen: [" << format_state(told) << "]\n";
  }

  std::string unknown_text(const std::string& word) const {
    std::vector<std::string> names = command_words();
    for (const auto& spec : model_->catalogue().behaviors()) names.push_back(spec.id);
    std::string guess = nearest(word, names);
    // A suggestion of the very word typed would say nothing.
    if (guess == word) guess.clear();
    std::string out = "unknown command or behavior '" + shown(word) + "'";
    if (!guess.empty()) return out + " — did you mean " + guess + "? Nothing recorded.";
    out += "; nothing recorded. The behaviors:";
    std::size_t listed = 0;
    for (const auto& spec : model_->catalogue().behaviors()) {
      if (listed++ == 20) {
        out += " ...";
        break;
      }
      out += " " + spec.id;
    }
    return out + ". Type help for the commands.";
  }

  // Records every step of the line, or none of them if one is rejected;
  // `states` (by the line's step) are observed before their steps.
  void record(const std::vector<Step>& steps, Actor actor,
              const std::vector<StepState>& states = {}) {
    std::size_t steps_before = session_.state().steps.size();
    std::size_t warnings_before = session_.state().warnings.size();
    try {
      for (std::size_t i = 0; i < steps.size(); ++i) {
        observe_before(states, i);
        session_.record(steps[i], actor);
        out_ << to_string(actor) << " did " << step_text(steps[i]) << "\n";
      }
      observe_before(states, steps.size());
    } catch (const Error& e) {
      session_ = session_.replayed(steps_before);
      out_ << "not recorded: " << e.what() << "\n";
      return;
    }
    const SessionState& state = session_.state();
    for (std::size_t i = warnings_before; i < state.warnings.size(); ++i)
      out_ << "warning: " << state.warnings[i] << "\n";
    if (state.divergence) out_ << "diverged: " << state.divergence->message << "\n";
  }

  void undo() {
    const std::vector<ExecutedStep>& steps = session_.state().steps;
    if (steps.empty()) {
      out_ << "nothing to undo\n";
      return;
    }
    ExecutedStep last = steps.back();
    session_ = session_.replayed(steps.size() - 1);
    out_ << "undone: " << to_string(last.actor) << " step "
         << executed_text(last) << "\n";
  }

  void generalize() {
    if (mode_ == Mode::generalize) {
      out_ << "already in generalize mode\n";
      return;
    }
    mode_ = Mode::generalize;
    policy_ = task_->policy(mode_, constraints_);
    // The same steps, placed by the new policy.
    std::vector<ExecutedStep> steps = session_.state().steps;
    std::vector<Observation> observations = session_.state().observations;
    session_ = replay(model_, policy_, seed_, parameters_, steps, observations);
    out_ << "carrying on in generalize mode: the same steps, placed by the learned "
            "constraints instead of one demonstrated history\n";
    for (const auto& w : session_.state().warnings) out_ << "warning: " << w << "\n";
    if (session_.state().divergence)
      out_ << "diverged in generalize mode too: " << session_.state().divergence->message
           << "\n";
  }

  std::shared_ptr<LearnedTask> task_;
  std::shared_ptr<const Model> model_;
  Mode mode_;
  ConstraintOptions constraints_;
  std::uint64_t seed_;
  std::shared_ptr<const ParameterModel> parameters_;
  std::shared_ptr<const Policy> policy_;
  Session session_;
  LineSource& in_;
  std::ostream& out_;
};

struct InteractiveOptions {
  LogInput log;
  std::string source;
  std::uint64_t seed = 0;
  Mode mode = Mode::imitate;
  ConstraintOptions constraints;
  std::string world;  // --world: the scene (docs/parameters.md)
};

void run_interactive(const InteractiveOptions& opt) {
  ConstraintOptions constraints = opt.constraints;
  auto model = load(opt.source, opt.log);
  check_world_option(opt.world, *model);
  // The scene, before any line is read.
  std::optional<WorldState> world;
  if (model->has_parameters() && !opt.world.empty()) {
    const Task& header = model->header();
    world = initial_state(header.objects, world_states(opt.world, header));
  }
  // What is learned, once (docs/development.md, "What is learned, and who
  // owns it"): the session's parameters and every policy of the
  // conversation, the generalize command's too, from this one owner.
  auto task = std::make_shared<LearnedTask>(model);
  Mode mode = opt.mode;
  InterruptHandler interrupts;
  bool finished = false;
  {
    std::unique_ptr<LineSource> in;
    if (::isatty(STDIN_FILENO) != 0 && ::isatty(STDOUT_FILENO) != 0) {
      in = std::make_unique<EditSource>();
    } else {
      in = std::make_unique<PlainSource>(std::cout, ::isatty(STDIN_FILENO) != 0);
    }
    finished =
        Conversation(task, mode, constraints, opt.seed, world, *in, std::cout).run();
  }
  std::cout.flush();
  if (!std::cout) throw SystemError("<stdout>", "cannot write", errno != 0 ? errno : EIO);
  if (!finished) throw Failure("interrupted", kExitInterrupted);
}

}  // namespace

void add_interactive_command(CLI::App& app) {
  auto opt = std::make_shared<InteractiveOptions>();
  CLI::App* cmd = app.add_subcommand(
      "interactive", "Perform the task together with a person at the terminal");
  add_source_option(*cmd, opt->source);
  add_log_options(*cmd, opt->log);
  add_seed_option(*cmd, opt->seed);
  add_mode_option(*cmd, opt->mode);
  add_constraint_options(*cmd, opt->constraints);
  cmd->add_option("--world", opt->world,
                  "The scene to start in, for a task with parameters: \"[t1 t2 "
                  "box.open=true]\" or a file holding it (default: the task's objects)");
  cmd->callback([opt, cmd] {
    warn_if_constraint_flags_unused(*cmd, opt->mode);
    run_interactive(*opt);
  });
}

}  // namespace precon::cli
