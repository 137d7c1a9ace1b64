#!/usr/bin/env python3
"""Runs the tests ctest would run, with each GoogleTest program's cases in a
few processes instead of one process a case.

  scripts/batched_ctest.py [-j JOBS] [--cost-hints FILE] -- CTEST_ARGS...

CTEST_ARGS select the tests as they would for ctest (`--preset asan`, run
from the source directory; or `--test-dir build-asan -LE slow`).

Why: ctest starts a test program for every case (gtest_discover_tests), and
under the sanitizers a test program takes 0.3 to 0.7 s to start (its 100 MB
or more relocated, every global registered with AddressSanitizer, the heap
scanned by LeakSanitizer at exit): about 400 of the sanitizer pass's 1,250
test-seconds were starts (docs/development.md, "CI times").

What stays as with ctest:
- the same tests: ctest's own list (--show-only=json-v1) for CTEST_ARGS;
- their working directory and environment (WORKING_DIRECTORY, ENVIRONMENT);
- every case's timeout (TIMEOUT): a watchdog follows gtest's `[ RUN      ]`
  lines and kills a program whose current case runs past its timeout;
- a skipped case is skipped (gtest's `[  SKIPPED ]`, as the
  SKIP_REGULAR_EXPRESSION of gtest_discover_tests);
- a crash or a timeout fails only the case that was running: the rest of its
  batch goes on in a new process;
- tests that are not GoogleTest cases (the scripts) run through ctest itself,
  one a job.
Cases of one program that share a process run one after another, as they do
when the program is run by hand.

Order: the longest jobs first, by the costs ctest recorded in the build
directory (Testing/Temporary/CTestCostData.txt) or, on a fresh build
directory, by --cost-hints (CI passes the plain build's, made minutes
before): a long case that starts last would make the whole pass wait for it.

Exit status: 0 when every test passed or was skipped, 1 otherwise.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

# A case's cost when nothing recorded it (seconds, plain build).
DEFAULT_COST = 0.05
# What starting a program adds to a job's estimated cost (seconds): enough
# that a batch of many quick cases is not thought free.
START_COST = 0.5
# A batch holds at most this many cases, and at most this share of the
# whole estimated cost, so that the jobs can be spread over the workers.
MAX_CASES_PER_BATCH = 60
MAX_SHARE_PER_BATCH = 1 / 16
# ... but a batch may always hold this much (seconds): a few quick cases are
# not worth a process each.
MIN_BATCH_COST = 2.0

GTEST_FILTER = "--gtest_filter="
CASE_END = re.compile(r"^\[ +(OK|FAILED|SKIPPED) +\] (\S+)")
CASE_RUN = re.compile(r"^\[ RUN +\] (\S+)")


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-j", "--jobs", type=int, default=2)
    parser.add_argument("--cost-hints", help="a CTestCostData.txt to order the jobs by")
    parser.add_argument("ctest_args", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    if args.ctest_args[:1] == ["--"]:
        args.ctest_args = args.ctest_args[1:]
    return args


def listed_tests(ctest_args):
    shown = subprocess.run(["ctest", *ctest_args, "--show-only=json-v1"], check=True,
                           stdout=subprocess.PIPE, text=True)
    return json.loads(shown.stdout)["tests"]


def properties_of(test):
    return {p["name"]: p["value"] for p in test.get("properties", [])}


def write_costs(path, cases):
    """Adds the cases' times to ctest's cost file, as ctest does (a running
    average), so that the next run orders its jobs by them."""
    entries, tail = {}, []
    if os.path.isfile(path):
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
        for i, line in enumerate(lines):
            if line.startswith("---"):
                tail = lines[i:]
                break
            parts = line.rsplit(" ", 2)
            if len(parts) == 3:
                entries[parts[0]] = (parts[1], parts[2])
    for case in cases:
        if case.result != "passed":
            continue
        runs, cost = entries.get(case.name, ("0", "0"))
        try:
            n, average = int(runs), float(cost)
        except ValueError:
            n, average = 0, 0.0
        entries[case.name] = (str(n + 1), f"{(average * n + case.seconds) / (n + 1):g}")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        for name, (runs, cost) in entries.items():
            f.write(f"{name} {runs} {cost}\n")
        f.write("\n".join(tail or ["---"]) + "\n")


def read_costs(path):
    """name -> average seconds, from a ctest cost file ("NAME RUNS COST" lines)."""
    costs = {}
    if not path or not os.path.isfile(path):
        return costs
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("---"):
                break
            parts = line.rstrip("\n").rsplit(" ", 2)
            if len(parts) == 3:
                try:
                    costs[parts[0]] = float(parts[2])
                except ValueError:
                    pass
    return costs


class Case:
    def __init__(self, test, gtest_name, cost):
        self.name = test["name"]  # ctest's name (a parameter's comment included)
        self.gtest_name = gtest_name
        self.timeout = float(properties_of(test).get("TIMEOUT", 1500))
        self.cost = cost
        self.result = None  # "passed", "skipped", "failed", "timeout", "crashed"
        self.seconds = 0.0


def gtest_case_name(test):
    """The case's gtest name when the test is one GoogleTest case as
    gtest_discover_tests registers it, else None."""
    command = test.get("command") or []
    if len(command) < 2 or not command[1].startswith(GTEST_FILTER):
        return None
    if any(a != "--gtest_also_run_disabled_tests" for a in command[2:]):
        return None
    name = command[1][len(GTEST_FILTER):]
    # One exact name: a pattern or a list would not batch by name.
    if not name or any(c in name for c in "*?:-"):
        return None
    return name


def group_key(test):
    """Cases batch together only when ctest would run them alike."""
    props = properties_of(test)
    shared = {k: v for k, v in props.items() if k not in ("LABELS", "TIMEOUT")}
    return (test["command"][0], tuple(test["command"][2:]), json.dumps(shared, sort_keys=True))


class Job:
    def __init__(self, key, cases=None, test=None):
        self.key = key
        self.cases = cases or []
        self.test = test  # a test ctest runs itself
        self.output = ""
        self.ok = True
        self.seconds = 0.0

    @property
    def cost(self):
        if self.test is not None:
            return self.test_cost
        return START_COST + sum(c.cost for c in self.cases)

    @property
    def label(self):
        if self.test is not None:
            return self.test["name"]
        return f"{os.path.basename(self.key[0])} ({len(self.cases)} cases)"


def make_jobs(tests, costs):
    groups, jobs = {}, []
    for test in tests:
        gtest_name = gtest_case_name(test)
        if gtest_name is None:
            job = Job(None, test=test)
            # A script without a recorded cost is thought long: scripts are.
            job.test_cost = costs.get(test["name"], 60.0)
            jobs.append(job)
            continue
        key = group_key(test)
        groups.setdefault(key, []).append(Case(test, gtest_name,
                                               costs.get(test["name"], DEFAULT_COST)))
    total = sum(c.cost for cases in groups.values() for c in cases) or 1.0
    limit = max(total * MAX_SHARE_PER_BATCH, MIN_BATCH_COST)
    for key, cases in groups.items():
        batch, batch_cost = [], 0.0
        for case in cases:
            if batch and (len(batch) >= MAX_CASES_PER_BATCH or batch_cost + case.cost > limit):
                jobs.append(Job(key, batch))
                batch, batch_cost = [], 0.0
            batch.append(case)
            batch_cost += case.cost
        if batch:
            jobs.append(Job(key, batch))
    # The scripts first: each runs many programs, which the sanitizers slow
    # down more than they do a test program's own work, so that their plain
    # costs understate them most.
    jobs.sort(key=lambda j: (j.test is not None, j.cost), reverse=True)
    return jobs


def environment_of(props):
    env = dict(os.environ)
    for item in props.get("ENVIRONMENT", []) or []:
        name, _, value = item.partition("=")
        env[name] = value
    return env


def run_batch_once(job, cases, out):
    """Runs CASES in one process; returns when it ends or is killed. Sets the
    result of every case that ended; a case left without one did not run to
    its end (crash or timeout) or did not start."""
    exe, extra, shared = job.key
    props = json.loads(shared)
    by_name = {c.gtest_name: c for c in cases}
    command = [exe, GTEST_FILTER + ":".join(c.gtest_name for c in cases), *extra]
    proc = subprocess.Popen(command, cwd=props.get("WORKING_DIRECTORY") or None,
                            env=environment_of(props), stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, start_new_session=True)
    state = {"case": None, "since": time.monotonic(), "timed_out": None}
    lock = threading.Lock()

    def read():
        for raw in proc.stdout:
            line = raw.decode("utf-8", errors="replace")
            out.append(line)
            now = time.monotonic()
            run = CASE_RUN.match(line)
            end = CASE_END.match(line)
            with lock:
                if run and run.group(1) in by_name:
                    state["case"], state["since"] = by_name[run.group(1)], now
                elif end and state["case"] is not None and end.group(2) == state["case"].gtest_name:
                    case = state["case"]
                    case.result = {"OK": "passed", "SKIPPED": "skipped"}.get(end.group(1), "failed")
                    case.seconds = now - state["since"]
                    state["case"] = None

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    while proc.poll() is None:
        time.sleep(0.2)
        with lock:
            case = state["case"]
            if case is not None and time.monotonic() - state["since"] > case.timeout:
                state["timed_out"] = case
                os.killpg(proc.pid, signal.SIGKILL)
                break
    proc.wait()
    reader.join()
    with lock:
        if state["timed_out"] is not None:
            case = state["timed_out"]
            case.result, case.seconds = "timeout", case.timeout
            out.append(f"*** {case.name}: no end after its timeout of {case.timeout:g} s: killed\n")
        elif state["case"] is not None:
            case = state["case"]
            case.result, case.seconds = "crashed", time.monotonic() - state["since"]
            out.append(f"*** {case.name}: the program ended (status {proc.returncode}) "
                       "before the case did\n")
    return proc.returncode


def run_batch(job):
    out = []
    pending = list(job.cases)
    while pending:
        status = run_batch_once(job, pending, out)
        ran = [c for c in pending if c.result is not None]
        rest = [c for c in pending if c.result is None]
        if not ran and rest:
            # The program ended before any case began: it cannot run them.
            for c in rest:
                c.result = "crashed"
            out.append(f"*** the program ended (status {status}) before its first case\n")
            break
        if status != 0 and all(c.result in ("passed", "skipped") for c in ran):
            # Every case passed, yet the program failed: a report at exit
            # (LeakSanitizer's leaks), which ctest would have put on the case
            # its process ran. Here any of these cases may be the cause.
            for c in ran:
                c.result = "failed at exit"
            out.append(f"*** the program exited with status {status} after its cases passed "
                       "(a report at exit, above): each of its cases fails\n")
        pending = rest
    job.ok = all(c.result in ("passed", "skipped") for c in job.cases)
    job.output = "".join(out)


def run_ctest_test(job, ctest_args):
    name = job.test["name"]
    regex = "^" + re.sub(r"([.^$*+?()\[\]\\|{}])", r"\\\1", name) + "$"
    done = subprocess.run(["ctest", *ctest_args, "--output-on-failure", "-R", regex],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    job.output = done.stdout.decode("utf-8", errors="replace")
    job.ok = done.returncode == 0


def main():
    args = parse_args()
    started = time.monotonic()
    tests = listed_tests(args.ctest_args)
    build_dir = None
    for test in tests:
        wd = properties_of(test).get("WORKING_DIRECTORY")
        if wd:
            build_dir = wd
            break
    costs = read_costs(args.cost_hints)
    # The build directory's own record is the better one when there is one.
    own = None
    probe = build_dir
    while probe and probe != os.path.dirname(probe):
        if os.path.isfile(os.path.join(probe, "CTestTestfile.cmake")) and \
                os.path.isfile(os.path.join(probe, "CMakeCache.txt")):
            own = os.path.join(probe, "Testing", "Temporary", "CTestCostData.txt")
            break
        probe = os.path.dirname(probe)
    costs.update(read_costs(own))
    jobs = make_jobs(tests, costs)
    print(f"batched_ctest: {len(tests)} tests in {len(jobs)} jobs, {args.jobs} at a time",
          flush=True)
    printing = threading.Lock()
    finished = [0]

    def run(job):
        begin = time.monotonic()
        if job.test is not None:
            run_ctest_test(job, args.ctest_args)
        else:
            run_batch(job)
        job.seconds = time.monotonic() - begin
        with printing:
            finished[0] += 1
            verdict = "passed" if job.ok else "FAILED"
            print(f"{finished[0]:3d}/{len(jobs)} {job.label:.<70} {verdict} {job.seconds:7.2f} s",
                  flush=True)
            if not job.ok:
                print(job.output, flush=True)

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        list(pool.map(run, jobs))

    cases = [c for j in jobs for c in j.cases]
    if own:
        write_costs(own, cases)
    failed = [c.name for c in cases if c.result not in ("passed", "skipped")]
    failed += [j.test["name"] for j in jobs if j.test is not None and not j.ok]
    skipped = [c.name for c in cases if c.result == "skipped"]
    print("\nThe slowest cases:")
    for c in sorted(cases, key=lambda c: c.seconds, reverse=True)[:15]:
        print(f"  {c.seconds:7.2f} s  {c.name}")
    scripts = sorted((j for j in jobs if j.test is not None), key=lambda j: j.seconds,
                     reverse=True)
    for j in scripts:
        print(f"  {j.seconds:7.2f} s  {j.test['name']} (through ctest)")
    passed = len(tests) - len(failed)
    print(f"\n{100 * passed // max(1, len(tests))}% tests passed, {len(failed)} tests failed "
          f"out of {len(tests)} ({len(skipped)} skipped)")
    for name in skipped:
        print(f"  skipped: {name}")
    for name in failed:
        print(f"  FAILED: {name}")
    print(f"Total Test time (real) = {time.monotonic() - started:.2f} sec")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
