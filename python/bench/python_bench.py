#!/usr/bin/env python3
"""The Python module's figures (docs/python.md): DataFrame import throughput,
the Python overhead of Session.next()/record(), and the Dask speed-up.

    PYTHONPATH=build/python /usr/bin/python3 python/bench/python_bench.py \\
        --precon build/precon [--only dataframe|session|dask] [--demonstrations N]

A benchmark, not a test: it prints figures and checks only that the results
agree (the sharded model equals the one learned at once). Temporary files go
to a fresh folder under $TMPDIR, removed at the end.
"""

import argparse
import gc
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import precon


def best_of(n, fn):
    best = float("inf")
    result = None
    for _ in range(n):
        gc.collect()
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def generate(binary, work, behaviors, demonstrations):
    path = work / f"log-{behaviors}-{demonstrations}.txt"
    if not path.exists():
        subprocess.run([binary, "generate", "-a", str(behaviors), "-n", str(demonstrations),
                        "--seed", "1", "-o", str(path)], check=True, capture_output=True)
    return path


def bench_dataframe(binary, work, demonstrations):
    import numpy as np
    import pandas as pd

    log = generate(binary, work, 50, demonstrations)
    model = precon.load(str(log))
    events = model.event_count
    print(f"== from_dataframe: A = 50, N = {demonstrations:,}, {events:,} events "
          "(best of 3)")
    base = model.to_dataframe()  # int cases, categorical activities, Fraction amounts
    rng = np.random.default_rng(1)
    step = base.groupby("case:concept:name").cumcount().to_numpy()
    variants = {
        "int case, categorical activity, row order": (
            base[["case:concept:name", "concept:name"]], {}),
        "string case and activity, int64 timestamps, rows in order (as read from a file)": (
            pd.DataFrame({
                "case:concept:name": ("c" + base["case:concept:name"].astype(str)).to_numpy(
                    dtype=object),
                "concept:name": base["concept:name"].astype(str).to_numpy(dtype=object),
                "time:timestamp": step,
            }), {}),
        "string case and activity, int64 timestamps, rows shuffled": (
            pd.DataFrame({
                "case:concept:name": ("c" + base["case:concept:name"].astype(str)).to_numpy(
                    dtype=object),
                "concept:name": base["concept:name"].astype(str).to_numpy(dtype=object),
                "time:timestamp": step,
            }).iloc[rng.permutation(len(base))], {}),
        "the same with datetime64 timestamps": (None, {}),
        "categorical activity and amount (as to_dataframe, amount categorical)": (
            base.assign(amount=base["amount"].astype(str).astype("category")),
            {"amount": "amount"}),
    }
    shuffled = variants["string case and activity, int64 timestamps, rows shuffled"][0]
    variants["the same with datetime64 timestamps"] = (
        shuffled.assign(**{"time:timestamp": pd.Timestamp("2024-01-01") +
                           pd.to_timedelta(shuffled["time:timestamp"], unit="s")}), {})
    reference = model.model_file()
    for name, (frame, kw) in variants.items():
        seconds, task = best_of(3, lambda: precon.from_dataframe(frame, **kw))
        if not kw:
            assert task.event_count == events
        else:
            assert task.learn().model_file() == reference
        print(f"  {name}: {seconds * 1000:.0f} ms, {events / seconds / 1e6:.1f} M events/s")
    seconds, _ = best_of(3, lambda: model.to_dataframe())
    print(f"  model.to_dataframe(): {seconds * 1000:.0f} ms, "
          f"{events / seconds / 1e6:.1f} M events/s")


def bench_session(binary, work):
    print("== Session.next()/record() from Python against the C++ loop (model.run)")
    for label, path in (("sim-7a (13 steps)", Path(__file__).resolve().parents[2] /
                         "examples" / "thesis" / "sim-7a.yaml"),
                        ("A = 50, N = 100,000", generate(binary, work, 50, 100000))):
        model = precon.load(str(path))
        for mode in ("imitate", "generalize"):
            runs = 2000 if mode == "imitate" else 20
            steps = sum(len(model.run(seed=s, mode=mode).steps) for s in range(runs))
            model.session(seed=0, mode=mode)  # the policy is made once per model and mode

            def python_loop():
                for s in range(runs):
                    session = model.session(seed=s, mode=mode)
                    while (step := session.next()) is not None:
                        session.record(step, "robot")

            def sessions_only():
                for s in range(runs):
                    model.session(seed=s, mode=mode)

            def cpp_loop():
                for s in range(runs):
                    model.run(seed=s, mode=mode)

            t_python, _ = best_of(3, python_loop)
            t_sessions, _ = best_of(3, sessions_only)
            t_cpp, _ = best_of(3, cpp_loop)
            calls = 2 * steps  # one next() and one record() per step
            per_python = (t_python - t_sessions) / calls * 1e9
            per_cpp = t_cpp / calls * 1e9  # includes building each Execution
            session = model.session(seed=0, mode=mode)
            n = 200000 if mode == "imitate" else 2000

            def next_only():
                for _ in range(n):
                    session.next()

            t_next, _ = best_of(3, next_only)
            print(f"  {label}, {mode}: Python {per_python:.0f} ns a call, C++ {per_cpp:.0f} "
                  f"ns (execute), overhead {per_python - per_cpp:.0f} ns a call; "
                  f"next() alone from Python {t_next / n * 1e9:.0f} ns")


def bench_dask(binary, work, demonstrations, workers):
    import dask.bag as db
    import distributed

    log = generate(binary, work, 50, demonstrations)
    lines = [line for line in log.read_text().splitlines() if line and line[0] != "#"]
    print(f"== Dask: A = 50, N = {demonstrations:,} ({log.stat().st_size / 1e6:.0f} MB), "
          f"{workers} worker processes on 127.0.0.1 against one process (best of 3)")
    shards = []
    per = (len(lines) + 2 * workers - 1) // (2 * workers)
    for i in range(0, len(lines), per):
        path = work / f"shard-{i // per}.txt"
        path.write_text("\n".join(lines[i:i + per]) + "\n")
        shards.append(str(path))
    del lines
    t_load, whole = best_of(3, lambda: precon.load(str(log)))
    print(f"  one process, precon.load (C++ parse + learn): {t_load:.2f} s")

    def one_process_shards():
        model = None
        for path in shards:
            part = precon.Task([l for l in Path(path).read_text().splitlines() if l]).learn()
            model = part if model is None else model.merge(part)
        return model

    t_serial, serial = best_of(1, one_process_shards)
    assert serial.model_file() == whole.model_file()
    print(f"  one process, the same shards learned and merged in turn: {t_serial:.2f} s")
    with distributed.LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None,
                                  silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        bag = db.read_text(shards, blocksize=None).map(str.rstrip).filter(None)

        # The client is the default scheduler inside its `with`: learn()
        # computes the rounds on the workers and assembles here.
        t_dask, model = best_of(3, lambda: precon.dask.learn(bag))
        assert model.model_file() == whole.model_file()
        print(f"  precon.dask.learn, {len(shards)} shards read by the workers, assembled by "
              f"the caller: {t_dask:.2f} s (speed-up {t_load / t_dask:.2f} against "
              f"precon.load, {t_serial / t_dask:.2f} against the shards in turn)")

        def on_a_worker():
            return client.compute(precon.dask.learn(bag, compute=False)).result()

        t_worker, model = best_of(3, on_a_worker)
        assert model.model_file() == whole.model_file()
        print(f"  the same, compute=False, assembled on a worker and shipped back: "
              f"{t_worker:.2f} s (speed-up {t_load / t_worker:.2f})")
        t_read, _ = best_of(3, lambda: client.compute(
            bag.map_partitions(lambda p: [len(precon.Task(list(p)))])).result())
        print(f"  of which reading the shards into tasks alone, in parallel: {t_read:.2f} s")
        t_parts, _ = best_of(3, lambda: client.compute(
            bag.map_partitions(lambda p: [precon.Task(list(p)).learn().event_count])
            ).result())
        print(f"  of which the per-shard learning alone, in parallel: {t_parts:.2f} s")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--precon", required=True, help="the precon program")
    parser.add_argument("--only", choices=["dataframe", "session", "dask"])
    parser.add_argument("--demonstrations", type=int, default=100000,
                        help="N of the DataFrame log (A = 50)")
    parser.add_argument("--dask-demonstrations", type=int, default=400000)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="precon-python-bench-") as tmp:
        work = Path(tmp)
        if args.only in (None, "dataframe"):
            bench_dataframe(args.precon, work, args.demonstrations)
        if args.only in (None, "session"):
            bench_session(args.precon, work)
        if args.only in (None, "dask"):
            bench_dask(args.precon, work, args.dask_demonstrations, args.workers)


if __name__ == "__main__":
    sys.exit(main())
