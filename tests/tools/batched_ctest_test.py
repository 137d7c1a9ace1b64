#!/usr/bin/env python3
"""scripts/batched_ctest.py: the tests ctest lists, GoogleTest cases batched.

Usage: batched_ctest_test.py SOURCE_DIR

A CMake project in a temporary directory registers tests as
gtest_discover_tests does (`PROGRAM --gtest_filter=NAME
--gtest_also_run_disabled_tests`), for a fake test program that prints
gtest's lines and passes, fails, skips, crashes, hangs or fails at exit as
its case names say, and one script test. The runner must give each test
ctest's verdict: a crash or a hang fails that case only, the others of its
batch still run, a hang is stopped by its TIMEOUT, a failure at exit fails
the batch. Standard-library Python only (and cmake, ctest).
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import textwrap
import unittest

ROOT = None

FAKE_GTEST = textwrap.dedent('''\
    #!/usr/bin/env python3
    import os, sys, time
    names = sys.argv[1][len("--gtest_filter="):].split(":")
    with open(os.environ["RUNS_LOG"], "a") as log:
        log.write(" ".join(names) + "\\n")
    failed = False
    for name in names:
        print("[ RUN      ] " + name, flush=True)
        if "Crash" in name:
            os.abort()
        if "Hang" in name:
            time.sleep(600)
        if "Fail" in name:
            failed = True
            print("[  FAILED  ] " + name + " (0 ms)", flush=True)
        elif "Skip" in name:
            print("[  SKIPPED ] " + name + " (0 ms)", flush=True)
        else:
            print("[       OK ] " + name + " (0 ms)", flush=True)
    if failed:
        print("[  FAILED  ] 1 test, listed below:", flush=True)
    sys.exit(1 if failed else int(os.environ.get("EXIT_STATUS", "0")))
''')

PROJECT = textwrap.dedent('''\
    cmake_minimum_required(VERSION 3.20)
    project(fake NONE)
    enable_testing()
    function(fake_case name)
      add_test(NAME ${name} COMMAND ${CMAKE_SOURCE_DIR}/fake_gtest.py
               --gtest_filter=${name} --gtest_also_run_disabled_tests)
      set_tests_properties(${name} PROPERTIES TIMEOUT 5 LABELS unit
                           ENVIRONMENT "RUNS_LOG=${CMAKE_BINARY_DIR}/runs.log;${ARGN}")
    endfunction()
    foreach(name A.Passes B.Crashes C.Passes D.Hangs E.Passes F.Skips G.Fails H.Passes)
      fake_case(${name})
    endforeach()
    # Another environment: another program, so another batch; it exits 23
    # (as LeakSanitizer does) after its case passed.
    fake_case(Leaky.Passes EXIT_STATUS=23)
    add_test(NAME script.Passes COMMAND sh -c "exit 0")
    add_test(NAME slow.Excluded COMMAND sh -c "exit 1")
    set_tests_properties(script.Passes PROPERTIES LABELS script)
    set_tests_properties(slow.Excluded PROPERTIES LABELS slow.x)
''')


class BatchedCtest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        source = pathlib.Path(cls.dir.name) / "source"
        build = pathlib.Path(cls.dir.name) / "build"
        source.mkdir()
        (source / "CMakeLists.txt").write_text(PROJECT)
        fake = source / "fake_gtest.py"
        fake.write_text(FAKE_GTEST)
        fake.chmod(0o755)
        subprocess.run(["cmake", "-S", source, "-B", build], check=True,
                       stdout=subprocess.DEVNULL)
        cls.build = build
        cls.done = subprocess.run(
            [sys.executable, str(ROOT / "scripts" / "batched_ctest.py"), "-j", "2", "--",
             "--test-dir", str(build), "-LE", "slow"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
        cls.out = cls.done.stdout
        cls.runs = (build / "runs.log").read_text().splitlines()

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_fails_when_a_test_fails(self):
        self.assertEqual(self.done.returncode, 1, self.out)

    def test_names_each_failure_and_only_those(self):
        failed = sorted(line.split("FAILED: ")[1] for line in self.out.splitlines()
                        if line.startswith("  FAILED: "))
        self.assertEqual(failed, ["B.Crashes", "D.Hangs", "G.Fails",
                                  "Leaky.Passes"],
                         self.out)
        self.assertIn("4 tests failed out of 10 (1 skipped)", self.out)
        self.assertIn("  skipped: F.Skips", self.out)

    def test_a_hang_is_stopped_by_its_timeout(self):
        self.assertIn("*** D.Hangs: no end after its timeout of 5 s: killed", self.out)

    def test_a_crash_is_put_on_the_case_that_was_running(self):
        self.assertIn("*** B.Crashes: the program ended (status", self.out)

    def test_every_case_runs_and_the_rest_of_a_batch_goes_on(self):
        # One process for the batch, one after B's crash (C on), one after
        # D's hang (E on); one for the other batch.
        self.assertEqual(sorted(self.runs), [
            "A.Passes B.Crashes C.Passes D.Hangs E.Passes F.Skips G.Fails H.Passes",
            "C.Passes D.Hangs E.Passes F.Skips G.Fails H.Passes",
            "E.Passes F.Skips G.Fails H.Passes",
            "Leaky.Passes",
        ])

    def test_cases_share_processes(self):
        self.assertIn("10 tests in 3 jobs", self.out)

    def test_a_script_runs_through_ctest_and_slow_ones_are_left_out(self):
        self.assertIn("script.Passes (through ctest)", self.out)
        self.assertNotIn("slow.Excluded", self.out)

    def test_the_times_are_recorded_for_the_next_run(self):
        costs = (self.build / "Testing" / "Temporary" / "CTestCostData.txt").read_text()
        names = [line.rsplit(" ", 2)[0] for line in costs.splitlines() if line.count(" ") >= 2]
        self.assertIn("A.Passes", names)
        self.assertNotIn("B.Crashes", names)


if __name__ == "__main__":
    ROOT = pathlib.Path(sys.argv.pop(1)).resolve()
    unittest.main()
