"""An event log as a pandas DataFrame, into precon and back (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/dataframe_roundtrip.py

The rows are shuffled and carry timestamps in process mining's columns
(case:concept:name, concept:name, time:timestamp); from_dataframe sorts each
case by time, learns the task, and model.to_dataframe() gives the
demonstrations back as a log, which reads back into the same model.
"""

from fractions import Fraction

import pandas as pd

import precon

rows = [
    # case, activity, timestamp, amount
    ("d1", "F", "2024-05-01 10:00", Fraction(2)),
    ("d1", "St", "2024-05-01 10:01", 1),
    ("d1", "St", "2024-05-01 10:02", "1/2"),
    ("d2", "St", "2024-05-01 11:00", 3),
    ("d2", "F", "2024-05-01 11:05", 1),
    ("d2", "F", "2024-05-01 11:06", 1),
    ("d3", "F", "2024-05-01 12:00", 2),
    ("d3", "St", "2024-05-01 12:03", 2),
]
log = pd.DataFrame(rows, columns=["case:concept:name", "concept:name", "time:timestamp",
                                  "amount"])
log["time:timestamp"] = pd.to_datetime(log["time:timestamp"])
shuffled = log.sample(frac=1, random_state=7)  # rows in any order

task = precon.from_dataframe(shuffled, amount="amount")
print(task)
for demo in task.demonstrations:
    print("  ", " ".join(str(step) for step in demo))
model = task.learn()
print(model.explain())

back = model.to_dataframe()  # case, activity, amount (Fractions)
print(back)
again = precon.from_dataframe(back, amount="amount").learn()
assert again.model_file() == model.model_file()
print("round trip: the same model")

execution = model.run(seed=0)
print(execution.to_dataframe())
