"""One case order for every ingestion path, case IDs kept (issue 33): random
logs, their rows shuffled, give one model file byte for byte read as a CSV
file by the CLI's reader, as a pandas DataFrame and as a Dask DataFrame
(partitioned by case at random, on the 2-process cluster: the rounds travel
as pickles); each demonstration's case ID comes back out of the model, its
file, its pickle and its exports."""

import csv
import pickle
import random
import subprocess

import dask
import dask.dataframe as dd
import pandas as pd

import precon

TIMEOUT = 60  # seconds for one computation on the cluster

# Case IDs whose order by number differs from their order by bytes, and some
# that are no numbers.
CASE_IDS = ["1", "2", "10", "01", "007", "a", "B", "c10", "c9", "case 3", "ü", "x,y",
            "-1", "1.5"]
ACTIVITIES = ["Add flour", "Stir", "pour, milk", "B", "Café"]


def case_key(case_id):
    """docs/formats.md, "Case order", written again: digits only first, by
    number (then bytes), the rest by UTF-8 bytes."""
    if case_id.isascii() and case_id.isdigit():
        return (0, int(case_id), case_id.encode())
    return (1, 0, case_id.encode())


def random_log(rng):
    ids = rng.sample(CASE_IDS, rng.randint(1, len(CASE_IDS)))
    rows = []
    for case in ids:
        second = rng.randint(0, 100)
        for _ in range(rng.randint(1, 6)):
            second += rng.randint(1, 3)  # distinct times within a case
            rows.append((case, rng.choice(ACTIVITIES), second))
    rng.shuffle(rows)
    return pd.DataFrame({
        "case:concept:name": [r[0] for r in rows],
        "concept:name": [r[1] for r in rows],
        "time:timestamp": pd.Timestamp("2024-05-01") + pd.to_timedelta(
            [r[2] for r in rows], unit="s"),
    })


def write_csv(df, path):
    with open(path, "w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(df.columns)
        for case, activity, time in df.itertuples(index=False):
            out.writerow([case, activity, time.isoformat()])


def partitioned(df, rng):
    """Each case in a random partition, as ddf.shuffle puts them."""
    parts = rng.randint(1, 4)
    where = {case: rng.randrange(parts) for case in df["case:concept:name"].unique()}
    shards = [df[df["case:concept:name"].map(where) == p] for p in range(parts)]
    return dd.from_delayed([dask.delayed(s) for s in shards], meta=df.iloc[:0])


def test_csv_dataframe_and_dask_give_one_model_in_case_order(cluster, tmp_path):
    rng = random.Random(33)
    for trial in range(8):
        df = random_log(rng)
        path = tmp_path / f"log{trial}.csv"
        write_csv(df, path)
        expected = precon.load(str(path)).model_file()
        model = precon.from_dataframe(df).learn()
        assert model.model_file() == expected, trial
        again = df.sample(frac=1, random_state=trial)
        assert precon.from_dataframe(again).learn().model_file() == expected, trial
        result = cluster.compute(precon.dask.learn(partitioned(again, rng), compute=False))
        assert result.result(timeout=TIMEOUT).model_file() == expected, trial
        # The demonstrations are in case order, each with its case ID.
        cases = list(dict.fromkeys(model.to_dataframe()["case:concept:name"]))
        assert cases == sorted(set(df["case:concept:name"]), key=case_key), trial


def test_case_ids_round_trip_through_the_model_pickles_and_exports(
        tmp_path, precon_binary):
    rng = random.Random(34)
    df = random_log(rng)
    model = precon.from_dataframe(df).learn()
    cases = model.to_dataframe()["case:concept:name"]
    ids = list(dict.fromkeys(cases))
    assert all(isinstance(c, str) for c in ids)
    assert precon.from_dataframe(df).to_dataframe()["case:concept:name"].tolist() == \
        cases.tolist()
    # The model file and the pickles keep them.
    model.save(str(tmp_path / "m.json"))
    assert precon.load_model(str(tmp_path / "m.json")).to_dataframe()[
        "case:concept:name"].tolist() == cases.tolist()
    assert pickle.loads(pickle.dumps(model)).to_dataframe()[
        "case:concept:name"].tolist() == cases.tolist()
    # The frame read back is the model, case IDs and all.
    assert precon.from_dataframe(model.to_dataframe(), amount="amount").learn() \
        .model_file() == model.model_file()
    # The CLI's exports name each case by its ID.
    for log in ("e.csv", "e.xes"):
        subprocess.run([precon_binary, "learn", str(tmp_path / "m.json"), "-o",
                        str(tmp_path / "again.json"), "--export-log", str(tmp_path / log)],
                       check=True, timeout=60)
        assert precon.load(str(tmp_path / log)).model_file() == model.model_file(), log
    exported = pd.read_csv(tmp_path / "e.csv", dtype=str, keep_default_na=False)
    assert list(dict.fromkeys(exported["case:concept:name"])) == ids


def test_a_task_without_case_ids_numbers_its_demonstrations():
    task = precon.Task(demonstrations=["A B", "B"])
    assert task.to_dataframe()["case:concept:name"].tolist() == [0, 0, 1]
    assert '"cases"' not in task.learn().model_file()
