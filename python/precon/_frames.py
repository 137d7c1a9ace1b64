"""Event logs as pandas DataFrames, with process mining's column names.

``from_dataframe`` turns a log into a Task in one call into C++ (no Python
loop over rows); ``Task.to_dataframe``, ``Model.to_dataframe`` and
``Execution.to_dataframe`` give DataFrames back.
"""

from fractions import Fraction
from typing import Any, Dict, Optional

from . import _precon
from ._errors import InputError

CASE = "case:concept:name"
ACTIVITY = "concept:name"
TIMESTAMP = "time:timestamp"
RESOURCE = "org:resource"
BEHAVIOR = "precon:behavior"
EXACT_AMOUNT = "precon:amount"

_INT64_MIN = -(2**63)


def behavior_id(label: Any) -> str:
    """The behavior ID an activity label becomes in ``from_dataframe``.

    The mapping every precon log reader uses (docs/formats.md, "Activity
    names"): a label that is a valid ID (letters, digits and ``_``, starting
    with an ASCII letter) stays as it is; in any other, each byte of its
    UTF-8 other than an ASCII letter or digit becomes ``_`` and two hex
    digits, with ``x__`` in front when it does not start with a letter:
    ``"register request"`` -> ``"register_20request"``, ``3`` ->
    ``"x__3"``. It depends on the label alone (every shard of a log maps it
    the same way) and is reversible: the label is kept as the behavior's
    name. Values other than ``str`` are written with ``str()`` first.
    """
    return _precon._activity_id(label if isinstance(label, str) else str(label))


def _column(df, name: str, what: str) -> int:
    if name not in df.columns:
        raise InputError(
            f"<dataframe>: no {what} column '{name}' (the frame has: "
            f"{', '.join(map(str, df.columns))})",
            f"no {what} column '{name}'", "<dataframe>")
    return int(df.columns.get_loc(name)) + 1


def _factorize(column):
    """pandas.factorize(column, sort=False); for a column of Python strings
    the same codes from C++, several times faster on large logs."""
    import pandas as pd

    if column.dtype == object:
        done = _precon._factorize_strings(column.to_numpy())
        if done is not None:
            return done
    return pd.factorize(column, sort=False)


def from_dataframe(df, case: str = CASE, activity: str = ACTIVITY,
                   timestamp: Optional[str] = TIMESTAMP, amount: Optional[str] = None,
                   *, behavior: Optional[str] = BEHAVIOR,
                   catalogue: Optional[Dict[str, Any]] = None,
                   threshold: Any = Fraction(1, 2), name: str = "") -> _precon.Task:
    """A Task from an event log in a pandas DataFrame, one row per step.

    Column names follow process mining's conventions (XES, pm4py) and can all
    be overridden:

    - ``case``: which demonstration a row belongs to, its case ID (kept:
      ``to_dataframe`` and the model file give it back). Demonstrations are
      in the order of their case IDs, as precon's CSV reader and
      :func:`precon.dask.learn` order them, so that the same rows in any
      order give the same model (docs/formats.md, "Case order"): IDs of
      digits only first, by their number (``"2"`` before ``"10"``), then the
      others by their UTF-8 bytes. A label that is not a ``str`` is its
      ``str()`` (``7`` is ``"7"``).
    - ``activity``: the behavior. Labels that are not behavior IDs are
      mapped by :func:`behavior_id` (``"register request"`` ->
      ``"register_20request"``, ``3`` -> ``"x__3"``), as every precon log
      reader maps them, and kept as the behavior's name; two labels that map
      to the same ID are an InputError.
    - ``behavior``: a column of behavior IDs, as ``to_dataframe`` and
      precon's CSV and XES exports write it when an activity does not map to
      its behavior's ID (F named "Add Flour"); used when the frame has it
      (a column named other than the default must exist). A row's ID there
      is its behavior and its activity the behavior's name; an empty one
      (None, NaN) maps the activity. One ID with two names, or one name with
      two IDs, is an InputError.
    - ``timestamp``: the order within a case. Rows need not be sorted: each
      case's rows are sorted by timestamp, **stably**, so rows with equal
      timestamps keep their row order. Datetimes, integers and any other
      ordered values work. When the frame has no column of the default name
      ``"time:timestamp"`` (or ``timestamp=None``), the row order is the
      order; a column named explicitly must exist.
    - ``amount``: the amount of each step (int, Fraction, a string such as
      ``"1/4"``, or a float only when exactly the decimal it prints as:
      TypeError otherwise). A float64 column (what pandas reads a file's
      decimals into, and ``to_dataframe`` writes) is read by each value's
      shortest decimal text instead: 0.1 is 1/10. A ``precon:amount``
      column of exact texts, when the frame has one, wins over it. None
      (the default): every step does 1.

    ``catalogue``, ``threshold`` and ``name`` are as in :class:`Task`. A
    missing value (NaN, None, NaT) is an InputError whose ``file`` is
    ``"<dataframe>"``, ``line`` the row's position + 1 and ``column`` the
    column's position + 1.

    The rows are read as numpy arrays (``pandas.factorize``, or a
    categorical's codes) and handed to C++ in one call: millions of rows a
    second (docs/python.md).
    """
    import numpy as np
    import pandas as pd

    positions = {"case": _column(df, case, "case"),
                 "activity": _column(df, activity, "activity"), "timestamp": 0, "amount": 0}
    if timestamp is not None and timestamp not in df.columns and timestamp == TIMESTAMP:
        timestamp = None
    if timestamp is not None:
        positions["timestamp"] = _column(df, timestamp, "timestamp")
    if amount is not None:
        positions["amount"] = _column(df, amount, "amount")

    if behavior is not None and behavior not in df.columns and behavior == BEHAVIOR:
        behavior = None
    if behavior is not None:
        _column(df, behavior, "behavior")

    cases, case_labels = _factorize(df[case])
    case_ids = [label if isinstance(label, str) else str(label)
                for label in _as_list(case_labels)]
    activities, labels = _factorize(df[activity])
    labels = [label if isinstance(label, str) else str(label) for label in _as_list(labels)]
    ids = None
    if behavior is not None:
        # One code per distinct (activity, ID) pair: the C++ side checks
        # that each ID has one name and each name one ID.
        given, given_ids = _factorize(df[behavior])
        given_ids = ["" if v is None or v != v else str(v) for v in _as_list(given_ids)]
        given_ids.append("")  # a missing ID (-1): the activity is mapped
        given = np.where(given < 0, len(given_ids) - 1, given)
        activities = np.asarray(activities, dtype=np.int64)
        present = activities >= 0  # a missing activity stays missing (-1)
        pairs = activities[present] * len(given_ids) + np.asarray(given)[present]
        codes, uniques = pd.factorize(pairs, sort=False)
        activities = np.full(len(present), -1, dtype=np.int64)
        activities[present] = codes
        uniques = np.asarray(uniques, dtype=np.int64)
        ids = [given_ids[int(u) % len(given_ids)] for u in uniques]
        labels = [labels[int(u) // len(given_ids)] for u in uniques]

    times = None
    missing_time = None
    if timestamp is not None:
        column = df[timestamp]
        if pd.api.types.is_datetime64_any_dtype(column) or \
                pd.api.types.is_timedelta64_dtype(column):
            kind = "datetime64[ns]" if pd.api.types.is_datetime64_any_dtype(column) \
                else "timedelta64[ns]"
            values = column
            if getattr(column.dtype, "tz", None) is not None:
                values = column.dt.tz_convert("UTC").dt.tz_localize(None)
            times = np.ascontiguousarray(values.to_numpy(kind).view(np.int64))
            missing_time = _INT64_MIN
        elif pd.api.types.is_integer_dtype(column) and not column.hasnans:
            times = np.ascontiguousarray(column.to_numpy(np.int64))
        else:
            # Ranks keep the order of any comparable values (floats, strings).
            times, _ = pd.factorize(column, sort=True)
            missing_time = -1

    amount_codes = None
    amounts: list = []
    if amount is not None:
        amount_codes, amounts = _amount_codes(df, amount)

    names = [str(case), str(activity), str(timestamp or ""), str(amount or "")]
    order = [positions["case"], positions["activity"], positions["timestamp"],
             positions["amount"]]
    return _precon._task_from_codes(
        np.ascontiguousarray(cases, dtype=np.int64), case_ids, times, missing_time,
        np.ascontiguousarray(activities, dtype=np.int64), labels, ids,
        None if amount_codes is None else np.ascontiguousarray(amount_codes, dtype=np.int64),
        amounts, catalogue, threshold, name, names, order)


def _amount_codes(df, amount: str):
    """The amount column as codes and its distinct values, exactly.

    The exact text of ``precon:amount`` (to_dataframe's, beside a float that
    is not its amount: 1/3) wins where the frame has it. A float column is
    read by each value's shortest decimal text, as the XES reader reads a
    float attribute (0.1 is 1/10): what pandas and PM4Py make of a file's
    decimals, and what to_dataframe writes.
    """
    import pandas as pd

    column = df[amount]
    if EXACT_AMOUNT in df.columns and amount != EXACT_AMOUNT:
        exact = df[EXACT_AMOUNT]
        column = exact.where(exact.notna(), column)
    codes, uniques = pd.factorize(column, sort=False)
    values = _as_list(uniques)
    if pd.api.types.is_float_dtype(column):
        values = [_decimal_text(v) for v in values]
    return codes, values


def _decimal_text(value) -> str:
    """A float's shortest decimal text without an exponent (1e-05 is
    "0.00001"): the step notation's decimal; NaN stays NaN (missing)."""
    import numpy as np

    if value != value:
        return value
    return np.format_float_positional(float(value), unique=True, trim="-")


def _amount_text(amount: Fraction) -> str:
    """An amount as the step notation writes it: a decimal when it has one
    ("0.1", "2"), else a fraction ("1/3")."""
    from decimal import Decimal, localcontext

    rest, places = amount.denominator, 0
    for factor in (2, 5):
        count = 0
        while rest % factor == 0:
            rest //= factor
            count += 1
        places = max(places, count)
    if rest != 1:
        return f"{amount.numerator}/{amount.denominator}"
    with localcontext() as context:
        # numerator * 10**places / denominator is an integer: exact at this
        # precision.
        context.prec = len(str(amount.numerator)) + places + 1
        quotient = Decimal(amount.numerator) / Decimal(amount.denominator)
    return format(quotient.normalize(), "f")


def _amount_columns(amounts: list, amount: str) -> dict:
    """Amounts as PM4Py reads them: a float column, one type; and when some
    amount is not the float's shortest decimal text (1/3), the exact text of
    every amount beside it as ``precon:amount``, which from_dataframe reads."""
    import numpy as np

    floats = np.array([float(a) for a in amounts], dtype=np.float64)
    out = {amount: floats}
    if any(Fraction(_decimal_text(f)) != a for f, a in zip(floats.tolist(), amounts)):
        texts = np.empty(len(amounts), dtype=object)
        texts[:] = [_amount_text(a) for a in amounts]
        out[EXACT_AMOUNT] = texts
    return out


def _as_list(values) -> list:
    return values.tolist() if hasattr(values, "tolist") else list(values)


def _log_frame(columns, case: str, activity: str, amount: str):
    import numpy as np
    import pandas as pd

    symbols = columns["symbol"]
    behaviors = np.asarray(columns["symbol_behavior"], dtype=np.int64)[symbols] \
        if len(symbols) else np.zeros(0, dtype=np.int64)
    cases = columns["case"]
    if columns["case_ids"] is not None:
        # The case IDs read from a log, as str (PM4Py's type for them).
        ids = np.empty(len(columns["case_ids"]), dtype=object)
        ids[:] = columns["case_ids"]
        cases = ids[cases]
    frame = {
        case: cases,
        activity: pd.Categorical.from_codes(behaviors, categories=columns["activities"]),
    }
    if columns["needs_id"]:
        frame[BEHAVIOR] = pd.Categorical.from_codes(behaviors, categories=columns["behaviors"])
    for key, values in _amount_columns(columns["symbol_amount"], amount).items():
        frame[key] = values[symbols]
    return pd.DataFrame(frame)


def task_to_dataframe(self, case: str = CASE, activity: str = ACTIVITY,
                      amount: str = "amount"):
    """The demonstrations as an event log: one row per step, in order.

    Columns ``case`` (the demonstration's case ID when it was read from a log,
    a DataFrame or a CSV or XES file, else its position, 0-based), ``activity``
    (categorical: each behavior's name, or its ID when it has none, as
    precon's log exports write it), ``precon:behavior`` (the behavior IDs,
    only when some activity does not map back to its ID: F named "Add
    Flour") and ``amount`` (float64, as PM4Py reads amounts; with
    ``precon:amount``, each amount's exact text such as ``"1/3"``, only
    when some amount is not its float's shortest decimal).
    ``precon.from_dataframe(df, amount="amount")`` reads it back into the
    same task.
    """
    return _log_frame(self._log_columns(), case, activity, amount)


def execution_to_dataframe(self, activity: str = ACTIVITY, amount: str = "amount",
                           resource: str = RESOURCE):
    """The steps done as a DataFrame, one row per step, in order.

    Columns ``activity`` (behavior ID), ``amount`` (float64; with
    ``precon:amount``, the exact texts, when some amount is not its float's
    shortest decimal, as in ``Task.to_dataframe``), ``resource`` (who did
    it: "robot" or "helper", process mining's ``org:resource``) and
    ``ignored`` (a step the model did not place).
    """
    import pandas as pd

    steps = self.steps
    frame = {activity: [s.behavior for s in steps]}
    frame.update(_amount_columns([s.amount for s in steps], amount))
    frame[resource] = [s.actor for s in steps]
    frame["ignored"] = [s.ignored for s in steps]
    return pd.DataFrame(frame)
