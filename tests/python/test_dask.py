"""precon.dask.learn: one model per partition merged in a tree equals one
learn of everything, on random shardings, on a 2-process LocalCluster bound
to 127.0.0.1 (conftest.py), each computation bounded in time."""

import random

import dask
import dask.bag as db
import dask.dataframe as dd
import pandas as pd
import pytest

import precon

TIMEOUT = 60  # seconds for one computation on the cluster


def random_demonstrations(rng, n):
    return [" ".join(f"{rng.choice('ABCDEFG')}({rng.choice(['1', '2', '1/2'])})"
                     for _ in range(rng.randint(1, 10))) for _ in range(n)]


def cuts(rng, n, parts):
    points = sorted(rng.sample(range(1, n), parts - 1)) if parts > 1 else []
    return [0, *points, n]


def test_bag_shardings_equal_one_learn(cluster):
    rng = random.Random(17)
    for trial in range(4):
        demos = random_demonstrations(rng, rng.randint(20, 120))
        whole = precon.Task(demonstrations=demos, name="t").learn().model_file()
        bounds = cuts(rng, len(demos), rng.randint(1, 7))
        bag = db.concat([db.from_sequence(demos[a:b], npartitions=1)
                         for a, b in zip(bounds, bounds[1:])])
        result = cluster.compute(
            precon.dask.learn(bag, name="t", split_every=rng.choice([2, 3]), compute=False))
        assert result.result(timeout=TIMEOUT).model_file() == whole, (trial, bounds)


def test_dataframe_shardings_equal_one_learn(cluster):
    rng = random.Random(29)
    for trial in range(4):
        model = precon.Task(demonstrations=random_demonstrations(rng, rng.randint(20, 120)))\
            .learn()
        df = model.to_dataframe()
        df["time:timestamp"] = df.groupby("case:concept:name").cumcount()
        df = df.sample(frac=1, random_state=trial)  # rows unsorted within each shard
        cases = df["case:concept:name"].unique()
        bounds = cuts(rng, len(cases), rng.randint(1, 6))
        shards = [df[df["case:concept:name"].isin(cases[a:b])]
                  for a, b in zip(bounds, bounds[1:])]
        ddf = dd.from_delayed([dask.delayed(s) for s in shards], meta=df.iloc[:0])
        whole = precon.from_dataframe(pd.concat(shards), amount="amount").learn()
        result = cluster.compute(precon.dask.learn(ddf, amount="amount", compute=False))
        assert result.result(timeout=TIMEOUT).model_file() == whole.model_file(), trial


def test_a_case_split_over_partitions_is_an_error(cluster):
    df = pd.DataFrame({"case:concept:name": [1, 1, 2, 2], "concept:name": list("ABAB")})
    ddf = dd.from_delayed([dask.delayed(df.iloc[:1]), dask.delayed(df.iloc[1:])],
                          meta=df.iloc[:0])
    with pytest.raises(precon.InputError, match="case 1 is in more than one partition"):
        cluster.compute(precon.dask.learn(ddf, compute=False)).result(timeout=TIMEOUT)


def test_empty_partitions_and_local_scheduler():
    demos = ["A B", "B A", "A"]
    bag = db.concat([db.from_sequence([], npartitions=1), db.from_sequence(demos[:2]),
                     db.from_sequence(demos[2:])])
    expected = precon.Task(demonstrations=demos).learn().model_file()
    assert precon.dask.learn(bag, split_every=2).model_file() == expected
    with dask.config.set(scheduler="threads"):
        assert precon.dask.learn(bag).model_file() == expected
    with pytest.raises(TypeError, match="expected a dask.bag.Bag"):
        precon.dask.learn(demos)
    with pytest.raises(precon.InputError, match="no demonstrations"):
        precon.dask.learn(db.from_sequence([], npartitions=1))


def test_cluster_is_on_loopback(cluster):
    assert cluster.scheduler.address.startswith("tcp://127.0.0.1:")
    for worker in cluster.scheduler_info()["workers"]:
        assert worker.startswith("tcp://127.0.0.1:")


def test_tasks_and_models_pickle_as_arrays_and_a_corrupt_pickle_raises():
    import pickle

    task = precon.Task(["A B(2) C", "A C", "B A(1/2)", "A A C"], name="t")
    model = task.learn()
    assert pickle.loads(pickle.dumps(task)).demonstrations == task.demonstrations
    again = pickle.loads(pickle.dumps(model))
    assert again.model_file() == model.model_file()
    assert again.units == model.units and again.removed == model.removed
    rng = random.Random(5)
    for obj in (task, model):
        state = obj.__getstate__()
        for n in range(len(state)):  # every truncation is refused
            with pytest.raises(precon.InputError, match="not a precon pickle"):
                type(obj).__new__(type(obj)).__setstate__(state[:n])
        for _ in range(300):  # a changed byte is refused or still a whole object
            broken = bytearray(state)
            broken[rng.randrange(len(broken))] = rng.randrange(256)
            fresh = type(obj).__new__(type(obj))
            try:
                fresh.__setstate__(bytes(broken))
            except precon.InputError:
                continue
            try:
                repr(fresh)
                if isinstance(fresh, precon.Model):
                    fresh.model_file()
                    fresh.run(seed=1)
            except ValueError:  # a name that is no longer UTF-8, or a bad run
                pass
