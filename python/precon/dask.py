"""Sharded learning on Dask: one model per partition, merged in a tree.

``precon.dask.learn(collection)`` learns each partition of a Dask bag of
demonstrations or of a Dask DataFrame event log where it lies, then merges
the models pairwise up a tree (``split_every`` at a time), keeping the
partitions' order. The merge is precon's exact one (``Model.merge``,
include/precon/io/merge.hpp), so the result is byte-identical to learning
all demonstrations at once, in partition order.

Models travel between workers pickled as their model file text.

A merge relearns the union of its inputs (docs/performance.md, "Incremental
learning and merging"): what runs in parallel is each partition's reading,
sorting and learning; the last merge learns everything once more on one
worker. docs/python.md has the measured speed-up and the same recipe with
the CLI alone.
"""

from fractions import Fraction
from typing import Any, Dict, Optional

from . import _frames
from ._errors import InputError
from ._precon import Task

__all__ = ["learn"]


def _learn_bag_partition(demonstrations, catalogue, threshold, name):
    demonstrations = list(demonstrations)
    if not demonstrations:
        return None
    return (Task(demonstrations, catalogue=catalogue, threshold=threshold, name=name).learn(),
            None)


def _learn_frame_partition(frame, case, activity, timestamp, amount, catalogue, threshold,
                           name):
    if len(frame) == 0:
        return None
    task = _frames.from_dataframe(frame, case=case, activity=activity, timestamp=timestamp,
                                  amount=amount, catalogue=catalogue, threshold=threshold,
                                  name=name)
    return task.learn(), frame[case].unique()


def _merge(*parts):
    import numpy as np

    parts = [p for p in parts if p is not None]
    if not parts:
        return None
    model = parts[0][0]
    for other, _ in parts[1:]:
        model = model.merge(other)
    cases = None
    if parts[0][1] is not None:
        cases = np.concatenate([p[1] for p in parts])
    return model, cases


def _finish(result, case):
    import pandas as pd

    if result is None:
        raise InputError("the task has no demonstrations (every partition is empty)",
                         "the task has no demonstrations")
    model, cases = result
    if cases is not None:
        index = pd.Index(cases)
        if index.has_duplicates:
            label = index[index.duplicated()][0]
            raise InputError(
                f"<dataframe>: case {label!r} is in more than one partition; each case "
                f"must lie in one partition (e.g. shuffle or set_index on '{case}' first)",
                f"case {label!r} is in more than one partition", "<dataframe>")
    return model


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

    The models are merged ``split_every`` at a time, in partition order:
    the result is byte-identical (``model_file()``) to learning the
    concatenated partitions at once. ``compute=False`` returns a
    ``dask.delayed`` object instead of the Model (compute it, or combine it
    with other work, on any scheduler or ``distributed.Client``).
    """
    import dask
    import dask.bag
    import dask.dataframe

    if split_every < 2:
        raise ValueError("split_every: expected at least 2")
    if isinstance(collection, dask.dataframe.DataFrame):
        parts = [dask.delayed(_learn_frame_partition, pure=True)(
            p, case, activity, timestamp, amount, catalogue, threshold, name)
            for p in collection.to_delayed()]
    elif isinstance(collection, dask.bag.Bag):
        parts = [dask.delayed(_learn_bag_partition, pure=True)(p, catalogue, threshold, name)
                 for p in collection.to_delayed()]
    else:
        raise TypeError("precon.dask.learn: expected a dask.bag.Bag or a "
                        f"dask.dataframe.DataFrame, got {type(collection).__name__}")
    while len(parts) > 1:
        parts = [dask.delayed(_merge, pure=True)(*parts[i:i + split_every])
                 for i in range(0, len(parts), split_every)]
    if len(parts) == 1:
        parts = [dask.delayed(_merge, pure=True)(parts[0])]
    result = dask.delayed(_finish, pure=True)(parts[0], case)
    return result.compute() if compute else result




