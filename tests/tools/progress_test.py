#!/usr/bin/env python3
"""The progress line of long commands (docs/cli.md#progress).

Usage: progress_test.py PRECON_BINARY SOURCE_DIR

On a terminal (a pseudo-terminal as standard error) a long `simulate` shows
its progress line and erases it; with --quiet, or when standard error is a
pipe, nothing but what it printed without one. Standard output is the same
either way. Standard-library Python only.
"""

import os
import pathlib
import pty
import subprocess
import sys
import time
import unittest

PRECON = None
ROOT = None


def run_with_terminal_stderr(args):
    """(exit code, stdout, what the terminal on stderr received)."""
    leader, follower = pty.openpty()
    try:
        process = subprocess.Popen([PRECON] + args, stdout=subprocess.PIPE,
                                   stderr=follower, stdin=subprocess.DEVNULL)
        os.close(follower)
        follower = -1
        received = b""
        while True:
            try:
                chunk = os.read(leader, 65536)
            except OSError:  # EIO: the program closed its end
                break
            if not chunk:
                break
            received += chunk
        out = process.stdout.read()
        process.stdout.close()
        code = process.wait(timeout=600)
        return code, out, received.decode("utf-8", "replace")
    finally:
        if follower >= 0:
            os.close(follower)
        os.close(leader)


def simulation(trials):
    return ["simulate", str(ROOT / "examples" / "thesis" / "sim-7a.yaml"),
            "--trials", str(trials)]


def trials_lasting(seconds):
    """Trials that take about `seconds` with this binary: a fixed count would
    take minutes under the sanitizers (CI: 337 s for three runs under ASan)
    and might end before the first line on a fast machine."""
    probe = 2000
    start = time.monotonic()
    subprocess.run([PRECON] + simulation(probe), capture_output=True, check=True)
    elapsed = max(time.monotonic() - start, 1e-3)
    return max(probe, min(100000, int(probe * seconds / elapsed)))


class Progress(unittest.TestCase):
    trials = None

    @classmethod
    def setUpClass(cls):
        # Long enough to pass the half second before the first line.
        cls.trials = trials_lasting(3.0)

    def long_simulation(self):
        return simulation(self.trials)

    def test_a_terminal_sees_the_progress_line_and_then_a_clean_line(self):
        code, out, terminal = run_with_terminal_stderr(self.long_simulation())
        self.assertEqual(code, 0, terminal)
        self.assertRegex(terminal, r"simulate: [\d,]+ of " + f"{self.trials:,}" +
                         r" trials \(\d+%\), \d+ s")
        self.assertTrue(terminal.endswith("\r\033[K"), repr(terminal[-40:]))
        piped = subprocess.run([PRECON] + self.long_simulation(), capture_output=True)
        self.assertEqual(piped.returncode, 0)
        self.assertEqual(out, piped.stdout, "the same report with or without progress")
        self.assertEqual(piped.stderr, b"", "no progress when stderr is not a terminal")

    def test_quiet_turns_it_off(self):
        code, _, terminal = run_with_terminal_stderr(self.long_simulation() + ["--quiet"])
        self.assertEqual(code, 0, terminal)
        self.assertEqual(terminal, "")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    PRECON = os.path.abspath(sys.argv.pop(1))
    ROOT = pathlib.Path(sys.argv.pop(1)).resolve()
    unittest.main(verbosity=1)
