#!/usr/bin/env python3
"""The commands the docs show, run: what a reader copies must work as shown.

Usage: docs_commands_test.py PRECON_BINARY [SOURCE_DIR]

- docs/cli.md's synopsis names every flag of every command, and no flag a
  command does not have (each `precon CMD --help` is the reference).
- Every other synopsis (a `precon CMD ...` line with placeholders, in any
  block of README.md and docs/*.md: docs/protocol.md's serve and web,
  docs/simulate.md's, docs/sensing.md's, README's tour) names only flags the
  command has and only choices (`--mode imitate|generalize`) its `--help`
  lists; one in a reference block of docs/ (not a ```sh example) also names
  every flag of the docs/cli.md line it repeats (of the same command, the one
  sharing the most flags with it), so it cannot fall behind the CLI.
- Every `precon ...` line of a ```sh block in README.md and docs/*.md whose
  arguments are all real (no placeholder such as TASK or FILE, no "...") runs
  and exits 0, the lines of one file in order in one folder (so a file one
  line writes is there for the next).
- A `$ precon ...` block that shows output (README's first run, docs/cli.md's
  eval, docs/protocol.md's serve transcript) prints exactly that output.

Standard-library Python only (run by ctest with /usr/bin/python3).
"""

import atexit
import json
import os
import pathlib
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

PRECON = None
ROOT = pathlib.Path(__file__).resolve().parents[2]

# Files a doc's example reads that the doc describes in words rather than
# ships: (doc, file name) -> content.
FIXTURES = {
    ("cli.md", "demos.txt"): "a(1) b(1) c(1)\na(1) b(1) c(1)\na(1) b(1) c(1)\na(1) x(1) b(1) c(1)\n",
}

# A synopsis, not a command: a placeholder word (TASK, FILE), a flag's
# one-letter placeholder (--seed N), an optional part ([...]), a choice (a|b).
PLACEHOLDER = re.compile(
    r"\b(TASK|MODEL|FILE|DIR|STEPS?|TRACK|ID|CMD|COMMAND)\b|(?:^| )--?[\w-]+ [A-Z]\b(?!\()"
    r"|\[|\.\.\.|\w\|\w")
# Long or interactive commands a test elsewhere covers, and commands that
# draw with Graphviz into the source tree's build folder.
SKIPPED = re.compile(r"^precon (interactive|serve|demo --reports)\b|-n 100000")


def doc_files():
    return [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))


def code_blocks(text):
    """(language, lines) of every fenced block."""
    return [(m.group(1), m.group(2).splitlines())
            for m in re.finditer(r"^```(\w*)\n(.*?)^```", text, re.S | re.M)]


def joined_lines(lines):
    """Lines with trailing-backslash continuations joined."""
    out, pending = [], ""
    for line in lines:
        if line.rstrip().endswith("\\"):
            pending += line.rstrip()[:-1] + " "
            continue
        out.append(pending + line)
        pending = ""
    if pending:
        out.append(pending)
    return out


def without_comment(line):
    """The command without a trailing `# comment` (outside quotes)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def precon_command(line):
    """`precon ARGS` of a line that runs precon, else None."""
    line = without_comment(line.strip())
    m = re.match(r"^(?:\$ )?(?:\./)?(?:build/)?precon (.*)$", line)
    return "precon " + m.group(1) if m else None


def run_shell(command, cwd, stdin=None):
    command = re.sub(r"^precon ", shlex.quote(PRECON) + " ", command)
    return subprocess.run(command, shell=True, cwd=cwd, input=stdin, capture_output=True,
                          text=True, timeout=120)


def workspace(doc_name):
    """A fresh folder with the repository's examples and the doc's fixtures."""
    folder = tempfile.mkdtemp(prefix="precon-docs-")
    atexit.register(shutil.rmtree, folder, ignore_errors=True)
    os.symlink(ROOT / "examples", pathlib.Path(folder) / "examples")
    for (doc, name), content in FIXTURES.items():
        if doc == doc_name:
            (pathlib.Path(folder) / name).write_text(content)
    return folder


class Synopsis(unittest.TestCase):
    def test_every_flag_of_every_command_is_in_the_synopsis(self):
        help_text = subprocess.run([PRECON, "--help"], capture_output=True, text=True).stdout
        commands = re.findall(r"^  (\S+)\s", help_text.split("Subcommands:")[-1], re.M)
        self.assertIn("run", commands)
        synopsis = code_blocks((ROOT / "docs" / "cli.md").read_text())[0][1]
        for command in commands:
            if command == "help":
                continue
            with self.subTest(command=command):
                lines = [l for l in synopsis if l.startswith("precon " + command + " ")]
                self.assertTrue(lines, f"docs/cli.md's synopsis has no line for {command}")
                documented = set(re.findall(r"(?<![\w-])(--?[a-z][\w-]*)", " ".join(lines)))
                usage = subprocess.run([PRECON, command, "--help"], capture_output=True,
                                       text=True).stdout
                options = usage.split("Options:")[-1] if "Options:" in usage else ""
                # One flag's names (-o,--output): the synopsis needs one of them.
                flags = [set(names.split(",")) for names in
                         re.findall(r"^  (-\S+)", options, re.M) if names != "-h,--help"]
                missing = [sorted(names) for names in flags if not names & documented]
                self.assertFalse(missing,
                                 f"{command}: flags missing from docs/cli.md's synopsis")
                real = set().union(*flags) if flags else set()
                self.assertFalse(documented - real - {"-h", "--help", "--version"},
                                 f"{command}: the synopsis names flags the command lacks")


def command_names():
    help_text = subprocess.run([PRECON, "--help"], capture_output=True, text=True).stdout
    return re.findall(r"^  (\S+)\s", help_text.split("Subcommands:")[-1], re.M)


def help_flags(command):
    """{flag name: set of choices (empty when free)} of `precon CMD --help`."""
    usage = subprocess.run([PRECON, command, "--help"], capture_output=True, text=True).stdout
    options = usage.split("Options:")[-1] if "Options:" in usage else ""
    flags = {}
    for names, rest in re.findall(r"^  (-\S+)(.*)$", options, re.M):
        m = re.match(r"\s+\w+:\{([^}]*)\}", rest)
        choices = set(m.group(1).split(",")) if m else set()
        for name in names.split(","):
            flags[name] = choices
    return flags


def synopsis_flags(line):
    """The flags a synopsis line names, each with the choices it shows."""
    named = {}
    for flag, value in re.findall(r"(?<![\w-])(--?[a-z][\w-]*)(?:[ =]([^\s\]\[]+))?", line):
        alternatives = value.split("|") if value else []
        words = alternatives and all(re.fullmatch(r"[a-z]+", a) for a in alternatives)
        named[flag] = set(alternatives) if words else set()
    return named


def synopses(commands):
    """(doc, kind, command, line) of every synopsis outside docs/cli.md: kind
    "reference" in a plain block of docs/, "example" otherwise. A line
    indented under a synopsis continues it."""
    for doc in doc_files():
        if doc.name == "cli.md":
            continue
        for language, lines in code_blocks(doc.read_text()):
            merged = []
            for line in lines:
                if merged and line.startswith(" ") and line.strip().startswith("["):
                    merged[-1] += " " + line.strip()
                else:
                    merged.append(line)
            for line in merged:
                line = without_comment(line)
                m = re.match(r"^precon (\S+) (.*)$", line)
                if not m or m.group(1) not in commands or not PLACEHOLDER.search(m.group(2)):
                    continue
                kind = "reference" if language in ("", "text") and doc.parent.name == "docs" \
                    else "example"
                yield doc.name, kind, m.group(1), line


class Synopses(unittest.TestCase):
    def test_every_synopsis_in_the_docs_is_the_commands(self):
        commands = [c for c in command_names() if c != "help"]
        cli = [l for l in code_blocks((ROOT / "docs" / "cli.md").read_text())[0][1]
               if not re.match(r"^precon \S+ LOG ", l)]
        helps = {}
        for line in cli:
            command = line.split()[1]
            if command not in commands:
                continue
            real = helps.setdefault(command, help_flags(command))
            for flag, choices in synopsis_flags(line).items():
                with self.subTest(doc="cli.md", line=line, flag=flag):
                    self.assertFalse(choices - real.get(flag, choices),
                                     f"cli.md: {flag} has no such choice")
        seen = 0
        for doc, kind, command, line in synopses(commands):
            with self.subTest(doc=doc, line=line):
                seen += 1
                real = helps.setdefault(command, help_flags(command))
                named = synopsis_flags(line)
                self.assertFalse(set(named) - set(real) - {"-h", "--help"},
                                 f"{doc}: flags {command} does not have")
                for flag, choices in named.items():
                    if flag in real and real[flag]:
                        self.assertFalse(choices - real[flag],
                                         f"{doc}: {flag} has no such choice")
                if kind != "reference":
                    continue
                # The docs/cli.md line it repeats: of the same command, the
                # one sharing the most flags with it.
                candidates = [synopsis_flags(l) for l in cli
                              if l.startswith("precon " + command + " ")]
                self.assertTrue(candidates, f"{doc}: no line for {command} in docs/cli.md")
                best = max(candidates, key=lambda flags: len(set(flags) & set(named)))
                self.assertFalse(set(best) - set(named),
                                 f"{doc}: flags of docs/cli.md's {command} synopsis missing")
                for flag, choices in best.items():
                    self.assertFalse(choices - named.get(flag, choices),
                                     f"{doc}: {flag} lacks choices docs/cli.md shows")
        self.assertGreaterEqual(seen, 8, "the synopses outside docs/cli.md")


class CommandsRun(unittest.TestCase):
    def test_every_runnable_command_in_the_docs_exits_0(self):
        ran = 0
        for doc in doc_files():
            folder = workspace(doc.name)
            for language, lines in code_blocks(doc.read_text()):
                if language != "sh":
                    continue
                for line in joined_lines(lines):
                    command = precon_command(line)
                    if command is None or PLACEHOLDER.search(command.split(" ", 1)[1]):
                        continue
                    if SKIPPED.search(command):
                        continue
                    with self.subTest(doc=doc.name, command=command):
                        r = run_shell(command, folder)
                        self.assertEqual(r.returncode, 0, f"{doc.name}: {command}\n{r.stderr}")
                        ran += 1
        self.assertGreaterEqual(ran, 12, "fewer runnable commands than the docs have")


class Formats(unittest.TestCase):
    def test_the_model_file_example_is_what_learn_writes_for_the_task_example(self):
        text = (ROOT / "docs" / "formats.md").read_text()
        task = re.search(r"^## Task file.*?^```yaml\n(.*?)^```", text, re.S | re.M).group(1)
        model = re.search(r"^## Model file.*?^```json\n(.*?)^```", text, re.S | re.M).group(1)
        folder = pathlib.Path(workspace("formats.md"))
        (folder / "task.yaml").write_text(task)
        r = run_shell("precon learn task.yaml -o model.json", folder)
        self.assertEqual(r.returncode, 0, r.stderr)
        written = json.loads((folder / "model.json").read_text())
        self.assertEqual(list(written), list(json.loads(model)), "keys or their order")
        self.assertEqual(written, json.loads(model))


class ShownOutput(unittest.TestCase):
    def shown_runs(self):
        """(doc, command, output lines) of each `$ precon` block with output."""
        for doc in doc_files():
            for language, lines in code_blocks(doc.read_text()):
                if language or not lines or not lines[0].startswith("$ precon "):
                    continue
                if lines[0].startswith("$ precon serve"):
                    continue  # a transcript: test_the_serve_transcript
                if len(lines) > 1:
                    yield doc, lines[0][2:], lines[1:]

    def test_each_shown_output_is_what_precon_prints(self):
        seen = 0
        for doc, command, shown in self.shown_runs():
            with self.subTest(doc=doc.name, command=command):
                r = run_shell(command, workspace(doc.name))
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertEqual(r.stdout.splitlines(), shown)
                seen += 1
        self.assertGreaterEqual(seen, 2)

    def test_the_serve_transcript(self):
        seen = 0
        for doc in doc_files():
            for language, lines in code_blocks(doc.read_text()):
                if not lines or not lines[0].startswith("$ precon serve "):
                    continue
                requests = [l[2:] for l in lines if l.startswith("> ")]
                replies = [l[2:] for l in lines if l.startswith("< ")]
                self.assertEqual(len(requests), len(replies))
                r = run_shell(lines[0][2:], workspace(doc.name),
                              stdin="".join(q + "\n" for q in requests))
                self.assertEqual(r.returncode, 0, r.stderr)
                got = r.stdout.splitlines()
                self.assertEqual(len(got), len(replies), r.stdout)
                for request, shown, printed in zip(requests, replies, got):
                    with self.subTest(doc=doc.name, request=request):
                        self.assertEqual(json.loads(printed), json.loads(shown))
                seen += 1
        self.assertGreaterEqual(seen, 2, "the serve transcripts in the docs")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    PRECON = os.path.abspath(sys.argv.pop(1))
    if len(sys.argv) > 1:
        ROOT = pathlib.Path(sys.argv.pop(1)).resolve()
    unittest.main(verbosity=1)
