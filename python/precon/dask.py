"""Sharded learning on Dask: exact, in a few map/reduce rounds.

``precon.dask.learn(collection)`` reads each partition of a Dask bag of
demonstrations or of a Dask DataFrame event log into a task where it lies,
and learns all of them as one (src/learn/shard.hpp): normalization
needs three global facts, each a reduction of small per-partition
statistics, so the partitions stay on their workers and only these travel:

1. relevance: each partition counts the demonstrations that contain each
   behavior; one reduction sums them into the plan (the catalogue, the
   removed behaviors), sent back to every partition;
2. neighbours: each partition's table of which behavior follows and
   precedes which, merged ``split_every`` at a time up a tree (an exact
   join), gives the generalized behaviors (the units);
3. unit logs: each partition rewrites its demonstrations as unit steps.

The last step merges the partitions' event logs and unit logs and builds
the prefix index: on the caller's process (``compute=True``), or on a
worker. A DataFrame's demonstrations are merged in case order (the order
of their case IDs, as ``precon.from_dataframe`` and the CSV reader order
them; docs/formats.md, "Case order"), so the result is byte-identical
(``model_file()``) to ``from_dataframe(ddf.compute()).learn()`` and to
learning the same rows as a CSV file, however the rows are shuffled and
partitioned; a bag's demonstrations are concatenated in partition order. Tasks and models pickle as arrays (no text is parsed on the way).
docs/python.md has the measured speed-up.
"""

from fractions import Fraction
from typing import Any, Dict, Optional

from . import _frames
from . import _precon
from ._errors import InputError
from ._precon import Task

__all__ = ["learn"]

_NO_DEMONSTRATIONS = "the task has no demonstrations"


def _read_bag_partition(demonstrations, catalogue, threshold, name):
    demonstrations = list(demonstrations)
    if not demonstrations:
        return None
    return Task(demonstrations, catalogue=catalogue, threshold=threshold, name=name)


def _read_frame_partition(frame, case, activity, timestamp, amount, catalogue, threshold,
                          name):
    if len(frame) == 0:
        return None
    return _frames.from_dataframe(frame, case=case, activity=activity, timestamp=timestamp,
                                  amount=amount, catalogue=catalogue, threshold=threshold,
                                  name=name)


def _frame_cases(frame, case):
    return frame[case].unique() if len(frame) > 0 else None


def _relevance(task):
    if task is None:
        return None
    return _precon._shard_relevance(task), _precon._shard_first_cases(task)


def _check_cases(cases, case):
    import numpy as np
    import pandas as pd

    cases = [c for c in cases if c is not None]
    if not cases:
        return
    index = pd.Index(np.concatenate(cases))
    if index.has_duplicates:
        label = index[index.duplicated()][0]
        raise InputError(
            f"<dataframe>: case {label!r} is in more than one partition; each case "
            f"must lie in one partition (e.g. shuffle or set_index on '{case}' first)",
            f"case {label!r} is in more than one partition", "<dataframe>")


def _plan(relevance, cases, case):
    relevance = [r for r in relevance if r is not None]
    if not relevance:
        raise InputError(f"{_NO_DEMONSTRATIONS} (every partition is empty)",
                         _NO_DEMONSTRATIONS)
    _check_cases(cases, case)
    return _precon._shard_plan([r for r, _ in relevance], [f for _, f in relevance])


def _neighbours(task, plan):
    return None if task is None else _precon._shard_neighbours(task, plan)


def _merge_neighbours(*tables):
    tables = [t for t in tables if t is not None]
    return _precon._shard_merge_neighbours(tables) if tables else None


def _units(plan, table):
    return _precon._shard_units(plan, table)


def _unit_log(task, plan, units):
    return None if task is None else _precon._shard_unit_log(task, plan, units)


def _assemble(plan, units, tasks, unit_logs):
    kept = [(t, u) for t, u in zip(tasks, unit_logs) if t is not None]
    return _precon._shard_assemble(plan, units, [t for t, _ in kept], [u for _, u in kept])


def learn(collection, *, case: str = _frames.CASE, activity: str = _frames.ACTIVITY,
          timestamp: Optional[str] = _frames.TIMESTAMP, amount: Optional[str] = None,
          catalogue: Optional[Dict[str, Any]] = None, threshold: Any = Fraction(1, 2),
          name: str = "", split_every: int = 2, compute: bool = True):
    """Learns a Dask collection, one model per partition, merged in a tree.

    collection: a ``dask.bag.Bag`` of demonstrations (step strings or lists
    of steps, as :class:`precon.Task` takes them), or a
    ``dask.dataframe.DataFrame`` event log read as
    :func:`precon.from_dataframe` reads a pandas one (``case``,
    ``activity``, ``timestamp``, ``amount``: the same column names and
    defaults). Each case must lie in one partition (InputError otherwise;
    ``ddf.shuffle(case)`` or ``ddf.set_index(case)`` arrange it).

    The partitions' neighbour tables are merged ``split_every`` at a time.
    The result is byte-identical (``model_file()``) to learning all the
    demonstrations at once: a DataFrame's in case order (by case ID, as
    :func:`precon.from_dataframe` reads them, whatever the partitioning),
    a bag's in partition order. ``compute=False`` returns a
    ``dask.delayed`` object instead of the Model, whose last step assembles
    the model on a worker (compute it, or combine it with other work, on any
    scheduler or ``distributed.Client``); ``compute=True`` assembles it in
    this process, saving the model's trip back from a worker.
    """
    import dask
    import dask.bag
    import dask.dataframe

    if split_every < 2:
        raise ValueError("split_every: expected at least 2")
    cases = []
    if isinstance(collection, dask.dataframe.DataFrame):
        frames = collection.to_delayed()
        tasks = [dask.delayed(_read_frame_partition, pure=True)(
            p, case, activity, timestamp, amount, catalogue, threshold, name)
            for p in frames]
        cases = [dask.delayed(_frame_cases, pure=True)(p, case) for p in frames]
    elif isinstance(collection, dask.bag.Bag):
        tasks = [dask.delayed(_read_bag_partition, pure=True)(p, catalogue, threshold, name)
                 for p in collection.to_delayed()]
    else:
        raise TypeError("precon.dask.learn: expected a dask.bag.Bag or a "
                        f"dask.dataframe.DataFrame, got {type(collection).__name__}")
    relevance = [dask.delayed(_relevance, pure=True)(t) for t in tasks]
    plan = dask.delayed(_plan, pure=True)(relevance, cases, case)
    tables = [dask.delayed(_neighbours, pure=True)(t, plan) for t in tasks]
    while len(tables) > 1:
        tables = [dask.delayed(_merge_neighbours, pure=True)(*tables[i:i + split_every])
                  for i in range(0, len(tables), split_every)]
    units = dask.delayed(_units, pure=True)(plan, tables[0])
    unit_logs = [dask.delayed(_unit_log, pure=True)(t, plan, units) for t in tasks]
    if not compute:
        return dask.delayed(_assemble, pure=True)(plan, units, tasks, unit_logs)
    return _assemble(*dask.compute(plan, units, tasks, unit_logs))
