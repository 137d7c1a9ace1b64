#!/usr/bin/env python3
"""Model.check_log's figures (docs/python.md, "Figures"): N cases of an event
log checked from Python against ``precon check --file LOG --format json``,
the same cases with one ``model.check()`` call each for comparison.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/check_log_bench.py \\
        --precon build/precon [--cases 20000] [--runs 3]

Two logs of N cases of 10 behaviors (``precon generate``): the model's own
demonstrations (every case consistent) and another task's (nearly every case
broken), each CSV as ``learn --export-log`` writes it. Medians of --runs
runs. A benchmark, not a test: it checks only that the Python and CLI
verdicts agree. Files go to a fresh folder under $TMPDIR, removed at the end.
"""

import argparse
import json
import statistics
import subprocess
import tempfile
import time
import warnings
from pathlib import Path

import pandas as pd

import precon


def median_time(runs, fn):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def make_log(binary, work, seed, cases):
    text, log = work / f"g{seed}.txt", work / f"g{seed}.csv"
    subprocess.run([binary, "generate", "-a", "10", "-n", str(cases), "--seed", str(seed),
                    "-o", str(text)], check=True, capture_output=True)
    subprocess.run([binary, "learn", str(text), "-o", str(work / f"m{seed}.json"),
                    "--export-log", str(log), "-q"], check=True, capture_output=True)
    return log


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--precon", required=True, help="the precon program")
    parser.add_argument("--cases", type=int, default=20000)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    warnings.simplefilter("ignore", UserWarning)  # amounts the other task never did
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        own, other = make_log(args.precon, work, 1, args.cases), \
            make_log(args.precon, work, 2, args.cases)
        model_path = str(work / "m1.json")
        model = precon.load_model(model_path)
        for name, log in (("its own demonstrations", own), ("another task's", other)):
            frame = pd.read_csv(log)
            for mode in ("imitate", "generalize"):
                command = [args.precon, "check", model_path, "--file", str(log),
                           "--amount", "amount", "--mode", mode, "--format", "json"]
                cli = median_time(args.runs, lambda: subprocess.run(
                    command, check=True, capture_output=True))
                path = median_time(args.runs, lambda: model.check_log(
                    str(log), mode=mode, amount="amount"))
                df = median_time(args.runs, lambda: model.check_log(
                    frame, mode=mode, amount="amount"))
                result = model.check_log(frame, mode=mode, amount="amount")
                expected = json.loads(subprocess.run(command, check=True, capture_output=True,
                                                     text=True).stdout)
                assert [r["consistent"] for r in expected] == list(result["consistent"])
                sample = [[(s.behavior, s.amount) for s in d]
                          for d in precon.load_task(str(log), amount="amount")
                          .demonstrations[:2000]]
                loop = median_time(1, lambda: [model.check(s, mode=mode) for s in sample])
                print(f"{name}, {mode}: {len(result)} cases, "
                      f"{int((~result['consistent']).sum())} inconsistent | "
                      f"precon check --file {cli:.2f} s | check_log(path) {path:.2f} s | "
                      f"check_log(DataFrame) {df:.2f} s | check() per case "
                      f"{loop / len(sample) * len(result):.2f} s", flush=True)


if __name__ == "__main__":
    main()
