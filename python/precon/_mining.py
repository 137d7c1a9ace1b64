"""Process mining's entry points: ``precon.learn(log)`` of a DataFrame or a
file, as PM4Py's ``discover_*`` take one, and ``Model.check_log(log)``, a
conformance check of every case at once that returns a DataFrame, as PM4Py's
conformance checks do (docs/python.md, "Process mining")."""

import os
import warnings
from typing import Any, Dict, Optional

from . import _frames
from ._errors import InternalError
from ._precon import Model, Task, load, load_task

# The reading options of a file (precon.load's) and of a frame
# (from_dataframe's) beyond the four column names both take.
_FILE_OPTIONS = ("input_format", "amount_key", "sort_by_time", "lifecycle", "actor", "told")
_FRAME_OPTIONS = ("behavior", "catalogue", "threshold", "name")


def _is_path(log) -> bool:
    return isinstance(log, (str, bytes, os.PathLike))


def _given(options: Dict[str, Any], names) -> Dict[str, Any]:
    return {k: v for k, v in options.items() if k in names and v is not None}


def _refuse(what: str, options: Dict[str, Any], names, log: str) -> None:
    """TypeError for the options among `names` that were given: options of
    another kind of log than `log` ("a file", "a DataFrame", "a Task")."""
    wrong = sorted(_given(options, names))
    if wrong:
        raise TypeError(f"{what}: {', '.join(wrong)} cannot be used with {log}")


def _columns(case, activity, timestamp, amount) -> Dict[str, Any]:
    return {"case": case, "activity": activity, "timestamp": timestamp, "amount": amount}


def _file_columns(columns: Dict[str, Any]) -> Dict[str, Any]:
    # precon.load's: "" is "no amount column", a timestamp column that is
    # not there is not an error.
    out = dict(columns)
    out["amount"] = out["amount"] or ""
    out["timestamp"] = out["timestamp"] or _frames.TIMESTAMP
    return out


def _frame_of(log, what: str):
    if type(log).__module__.split(".")[0] == "dask":  # partitions, not rows
        raise TypeError(f"{what}: a Dask collection, not a pandas DataFrame "
                        f"(precon.dask.learn learns one; compute() gives the frame)")
    if not hasattr(log, "columns"):
        raise TypeError(f"{what}: expected a pandas DataFrame, a Task or the path of a "
                        f"task file or event log, got {type(log).__name__}")
    return log


def learn(log, *, case: str = _frames.CASE, activity: str = _frames.ACTIVITY,
          timestamp: Optional[str] = _frames.TIMESTAMP, amount: Optional[str] = None,
          behavior: Optional[str] = None, catalogue: Optional[Dict[str, Any]] = None,
          threshold: Any = None, name: Optional[str] = None,
          input_format: Optional[str] = None, amount_key: Optional[str] = None,
          sort_by_time: Optional[bool] = None, lifecycle: Optional[str] = None,
          actor: Optional[str] = None, told: Optional[str] = None) -> Model:
    """Learns a task from an event log: a Model, as PM4Py's ``discover_*``.

    log: a pandas DataFrame with PM4Py's column names (read as
    :func:`from_dataframe` reads it), the path of any file precon reads (a
    task file, a model file, an XES, CSV or interval log: as
    :func:`load` reads it), or a :class:`Task`. ``learn(df)`` and
    ``learn("log.csv")`` of the same rows, cases in the same order, give
    the same model.

    Column names, for both: ``case`` (``"case:concept:name"``), ``activity``
    (``"concept:name"``), ``timestamp`` (``"time:timestamp"``, used when
    there) and ``amount`` (None: every step does 1).
    A DataFrame only: ``behavior``, ``catalogue``, ``threshold``, ``name``
    (as :func:`from_dataframe`). A file only: ``input_format``,
    ``amount_key``, ``sort_by_time``, ``lifecycle``, ``actor``, ``told``
    (as :func:`load`, the CLI's flags). An option of the other kind is a
    TypeError.
    """
    options = {"behavior": behavior, "catalogue": catalogue, "threshold": threshold,
               "name": name, "input_format": input_format, "amount_key": amount_key,
               "sort_by_time": sort_by_time, "lifecycle": lifecycle, "actor": actor,
               "told": told}
    columns = _columns(case, activity, timestamp, amount)
    if isinstance(log, Task):
        _refuse("learn", options, _FILE_OPTIONS + _FRAME_OPTIONS, "a Task")
        return log.learn()
    if _is_path(log):
        _refuse("learn", options, _FRAME_OPTIONS, "a file")
        return load(os.fsdecode(log), **_file_columns(columns),
                    **_given(options, _FILE_OPTIONS))
    _refuse("learn", options, _FILE_OPTIONS, "a DataFrame")
    frame = _frame_of(log, "learn")
    return _frames.from_dataframe(frame, **columns,
                                  **_given(options, _FRAME_OPTIONS)).learn()


def _case_codes(frame, case: str):
    """The frame with its cases numbered 0, 1, ... in order of first
    appearance, and the case labels in that order: numbered so, the
    demonstrations come in that order whether they are ordered by first
    appearance or by case ID, and report i is the case of label i."""
    import pandas as pd

    _frames._column(frame, case, "case")
    codes, labels = pd.factorize(frame[case], sort=False)
    if (codes < 0).any():  # a missing case: from_dataframe's InputError, at its row
        return frame, None
    return frame.assign(**{case: codes}), labels


def _logged_task(log, what: str, columns: Dict[str, Any], options: Dict[str, Any]):
    """The task of a log to check, and its case labels (None: numbered)."""
    if isinstance(log, Task):
        return log, None
    if _is_path(log):
        return load_task(os.fsdecode(log), **_file_columns(columns),
                         **_given(options, _FILE_OPTIONS)), None
    frame, labels = _case_codes(_frame_of(log, what), columns["case"])
    return _frames.from_dataframe(frame, **columns, **_given(options, ("behavior",))), labels


def check_log(self, log, mode: str = "imitate", *, order_support: Any = 1,
              confidence: Any = None, case: str = _frames.CASE,
              activity: str = _frames.ACTIVITY,
              timestamp: Optional[str] = _frames.TIMESTAMP, amount: Optional[str] = None,
              behavior: Optional[str] = None, input_format: Optional[str] = None,
              amount_key: Optional[str] = None, sort_by_time: Optional[bool] = None,
              lifecycle: Optional[str] = None, actor: Optional[str] = None):
    """Checks every case of an event log against the model: a DataFrame.

    One row per case, in the log's order: ``case`` (the case's label in a
    DataFrame; for a file or a Task, its case ID when it was read from a log,
    else the demonstration's position, 1-based, as precon's exports number
    traces), ``consistent`` (nothing broken),
    ``complete`` (a whole execution, nothing missing), ``first_error`` (the
    first step, 1-based, that broke something, or missing: pandas' Int64)
    and ``reports`` (per case the JSON text of ``precon check --format
    json``, as ``check(steps).to_json()`` gives it: ``json.loads`` it for
    ``broken``, ``missing``, ``extra``, ``amounts``, ``notes``, ...; left as
    text, the check runs at the CLI's speed).

    log and the column and file options are as in :func:`learn`; mode,
    order_support, confidence as in :meth:`check`. The cases are checked by
    one checker in C++, as ``precon check --file LOG --format json`` does,
    not one ``check()`` call at a time. A step that the model's catalogue
    does not allow is an InputError at its place; notes about amounts
    never seen are UserWarnings.
    """
    import pandas as pd

    columns = _columns(case, activity, timestamp, amount)
    options = {"behavior": behavior, "input_format": input_format,
               "amount_key": amount_key, "sort_by_time": sort_by_time,
               "lifecycle": lifecycle, "actor": actor}
    if isinstance(log, Task):
        _refuse("check_log", options, _FILE_OPTIONS + ("behavior",), "a Task")
    elif _is_path(log):
        _refuse("check_log", options, ("behavior",), "a file")
    else:
        _refuse("check_log", options, _FILE_OPTIONS, "a DataFrame")
    task, labels = _logged_task(log, "check_log", columns, options)
    checked = self._check_log(task, mode, order_support, confidence)
    for note in checked["notes"]:
        warnings.warn(note, UserWarning, stacklevel=2)
    count = len(checked["reports"])
    if labels is None and checked["case_ids"] is not None:
        labels = checked["case_ids"]  # a file's (or a Task's) case IDs
    cases = pd.Series(range(1, count + 1) if labels is None else labels)
    if len(cases) != count:
        raise InternalError(f"check_log: {count} reports of {len(cases)} cases")
    return pd.DataFrame({
        "case": cases,
        "consistent": pd.Series(checked["consistent"], dtype=bool),
        "complete": pd.Series(checked["complete"], dtype=bool),
        "first_error": pd.array(checked["first_error"], dtype="Int64"),
        "reports": pd.Series(checked["reports"], dtype=object),
    })
