"""Event logs as DataFrames: from_dataframe's ordering rules, its errors, and
the round trip through to_dataframe."""

import csv
import json
import random
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

import precon


def without_cases(model_file):
    """A model file without its demonstrations' case IDs ("cases"), which a
    Task of lists has none of: the rest is compared."""
    content = json.loads(model_file)
    content.pop("cases", None)
    content.pop("checksum")
    return content


def task_of(demonstrations, **kw):
    return without_cases(precon.Task(demonstrations=demonstrations, **kw).learn()
                         .model_file())


def learned(task):
    return without_cases(task.learn().model_file())


def case_key(case_id):
    """docs/formats.md, "Case order": digits only first, by number, then
    the other IDs by their UTF-8 bytes."""
    if case_id.isascii() and case_id.isdigit():
        return (0, int(case_id), case_id.encode())
    return (1, 0, case_id.encode())


def test_unsorted_rows_are_sorted_by_timestamp_within_each_case():
    df = pd.DataFrame({
        "case:concept:name": ["b", "a", "b", "a", "a", "b"],
        "concept:name": ["St", "F", "F", "St", "E", "E"],
        "time:timestamp": pd.to_datetime(["2024-01-01 10:02", "2024-01-01 09:05",
                                          "2024-01-01 10:01", "2024-01-01 09:01",
                                          "2024-01-01 09:03", "2024-01-01 10:00"]),
    })
    task = precon.from_dataframe(df)
    # Cases in case order (a, then b: not first appearance); steps by time.
    assert [[str(s) for s in d] for d in task.demonstrations] == \
        [["St(1)", "E(1)", "F(1)"], ["E(1)", "F(1)", "St(1)"]]
    assert learned(task) == task_of(["St E F", "E F St"])
    assert task.to_dataframe()["case:concept:name"].tolist() == ["a"] * 3 + ["b"] * 3


def test_equal_timestamps_keep_row_order():
    df = pd.DataFrame({"case:concept:name": [1, 1, 1, 1],
                       "concept:name": ["c", "b", "a", "d"],
                       "time:timestamp": [5, 3, 3, 1]})
    assert [str(s) for s in precon.from_dataframe(df).demonstrations[0]] == \
        ["d(1)", "b(1)", "a(1)", "c(1)"]
    # Tied rows in any other order come out in that order: the sort is stable.
    df2 = df.iloc[[0, 2, 1, 3]]
    assert [str(s) for s in precon.from_dataframe(df2).demonstrations[0]] == \
        ["d(1)", "a(1)", "b(1)", "c(1)"]


def test_without_a_timestamp_column_row_order_is_the_order():
    df = pd.DataFrame({"case:concept:name": ["x", "y", "x"], "concept:name": ["B", "A", "A"]})
    assert learned(precon.from_dataframe(df)) == task_of(["B A", "A"])
    df["time:timestamp"] = [2, 0, 1]
    assert learned(precon.from_dataframe(df, timestamp=None)) == task_of(["B A", "A"])
    assert learned(precon.from_dataframe(df)) == task_of(["A B", "A"])
    with pytest.raises(precon.InputError, match="no timestamp column 'when'"):
        precon.from_dataframe(df, timestamp="when")


def test_non_string_activities_and_cases():
    df = pd.DataFrame({"case": [10, 10, 20, 20], "act": [3, 7, 7, 3],
                       "t": [0.5, 0.25, 1.0, 2.0]})
    task = precon.from_dataframe(df, case="case", activity="act", timestamp="t")
    assert [[s.behavior for s in d] for d in task.demonstrations] == \
        [["x__7", "x__3"], ["x__7", "x__3"]]
    assert precon.behavior_id("register request") == "register_20request"
    assert precon.behavior_id("Stir") == "Stir" and precon.behavior_id(3) == "x__3"
    assert precon.behavior_id("Café") == "Caf_C3_A9"
    cat = pd.DataFrame({"case:concept:name": pd.Categorical(["k", "k", "j"]),
                        "concept:name": pd.Categorical(["pour water", "boil", "boil"])})
    model = precon.from_dataframe(cat).learn()
    assert [[s.behavior for s in d] for d in model.task.demonstrations] == \
        [["boil"], ["pour_20water", "boil"]]  # case j before k
    clash = pd.DataFrame({"case:concept:name": [1, 1],
                          "concept:name": ["Add butter", "Add_20butter"]})
    with pytest.raises(precon.InputError, match="both map to the behavior ID 'Add_20butter'"):
        precon.from_dataframe(clash)


def test_activity_names_map_and_read_back_as_the_cli_reads_them(tmp_path):
    """The same log as a CSV file (the CLI's reader) and as a DataFrame: one
    model, names kept; to_dataframe writes names, and the IDs beside them
    where a name does not map to its ID, and reads back to the same model."""
    path = tmp_path / "named.csv"
    path.write_text("case:concept:name,concept:name,precon:behavior\n"
                    "1,Add Flour,F\n1,stir gently,\n2,Add Flour,F\n2,Café,\n"
                    "2,stir gently,\n", encoding="utf-8")
    cli = precon.load(str(path))
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    model = precon.from_dataframe(frame).learn()
    assert model.model_file() == cli.model_file()
    out = model.to_dataframe()
    assert out["concept:name"].tolist() == ["Add Flour", "stir gently", "Add Flour", "Café",
                                             "stir gently"]
    assert out["precon:behavior"].tolist() == ["F", "stir_20gently", "F", "Caf_C3_A9",
                                               "stir_20gently"]
    assert precon.from_dataframe(out, amount="amount").learn().model_file() == \
        model.model_file()
    # Names that map to their IDs need no ID column.
    plain = precon.from_dataframe(frame.drop(columns=["precon:behavior"]).iloc[1:2]).learn()
    assert "precon:behavior" not in plain.to_dataframe().columns
    # One ID with two names is an error at its row.
    bad = pd.DataFrame({"case:concept:name": [1, 1], "concept:name": ["Add Flour", "Flour"],
                        "precon:behavior": ["F", "F"]})
    with pytest.raises(precon.InputError, match="two names") as e:
        precon.from_dataframe(bad)
    assert e.value.line == 2


def test_amounts_column_is_exact():
    df = pd.DataFrame({"case:concept:name": [1, 1, 1, 2],
                       "concept:name": ["F", "F", "St", "St"],
                       "amount": [Fraction(1, 2), "1/2", 2, 0.25]})
    task = precon.from_dataframe(df, amount="amount")
    assert task.demonstrations[0] == [("F", "1/2"), ("F", "1/2"), ("St", 2)]
    assert task.demonstrations[1][0].amount == Fraction(1, 4)
    df.loc[3, "amount"] = 0.1
    with pytest.raises(TypeError, match="not an exact amount"):
        precon.from_dataframe(df, amount="amount")
    ints = pd.DataFrame({"case:concept:name": [1, 1], "concept:name": ["F", "F"],
                         "amount": np.array([2, 3], dtype=np.int32)})
    assert precon.from_dataframe(ints, amount="amount").demonstrations[0] == [("F", 2),
                                                                            ("F", 3)]


def test_missing_values_name_the_row_and_column():
    df = pd.DataFrame({"case:concept:name": [1, 1, 2],
                       "concept:name": ["F", None, "St"],
                       "time:timestamp": pd.to_datetime(["2024-01-01", "2024-01-02", None])})
    with pytest.raises(precon.InputError) as e:
        precon.from_dataframe(df)
    assert (e.value.file, e.value.line, e.value.column) == ("<dataframe>", 2, 2)
    assert str(e.value) == "<dataframe>:2:2: missing value in column 'concept:name'"
    df.loc[1, "concept:name"] = "F"
    with pytest.raises(precon.InputError, match=r"<dataframe>:3:3: missing value in column"):
        precon.from_dataframe(df)
    with pytest.raises(precon.InputError, match="no case column 'case'"):
        precon.from_dataframe(df, case="case")
    with pytest.raises(precon.InputError, match="no demonstrations"):
        precon.from_dataframe(df.iloc[0:0])
    with pytest.raises(precon.InputError, match=r"<dataframe>:1:2: unknown behavior 'F'"):
        precon.from_dataframe(df.iloc[0:1], catalogue={"St": [1]})


def test_round_trip_and_equality_with_lists_on_random_logs():
    rng = random.Random(20261213)
    for _ in range(20):
        demos = [[(rng.choice("ABCDE"), rng.choice([1, 2, "1/2"]))
                  for _ in range(rng.randint(1, 8))] for _ in range(rng.randint(1, 30))]
        model = precon.Task(demonstrations=demos).learn()
        df = model.to_dataframe()
        assert list(df.columns) == ["case:concept:name", "concept:name", "amount"]
        assert len(df) == model.event_count
        assert df["amount"].dtype == np.float64  # numeric, as PM4Py reads amounts
        again = precon.from_dataframe(df, amount="amount")
        assert learned(again) == without_cases(model.model_file())
        # Shuffled rows with timestamps give the same task back.
        df["time:timestamp"] = df.groupby("case:concept:name").cumcount()
        first = df.drop_duplicates("case:concept:name").index
        shuffled = pd.concat([df.loc[first], df.drop(first).sample(frac=1, random_state=1)])
        assert learned(precon.from_dataframe(shuffled, amount="amount")) == \
            without_cases(model.model_file())


def test_catalogue_round_trip_of_a_thesis_task(source_dir):
    model = precon.load(str(source_dir / "examples" / "thesis" / "sim-7a.yaml"))
    task = precon.from_dataframe(model.to_dataframe(), amount="amount",
                                 catalogue=model.catalogue, threshold=model.threshold,
                                 name=model.name)
    assert learned(task) == without_cases(model.model_file())
    # The task's demonstrations, numbered from 0, are case IDs "0", "1", ...
    assert task.to_dataframe().drop(columns="case:concept:name").equals(
        model.to_dataframe().drop(columns="case:concept:name"))
    assert task.to_dataframe()["case:concept:name"].tolist() == \
        [str(c) for c in model.to_dataframe()["case:concept:name"]]


def test_execution_to_dataframe(source_dir):
    model = precon.load(str(source_dir / "examples" / "thesis" / "sim-7a.yaml"))
    df = model.run(seed=0, helpers=[(0, "B(2)")]).to_dataframe()
    assert list(df.columns) == ["concept:name", "amount", "org:resource", "ignored"]
    assert df.loc[0, "org:resource"] == "helper" and df.loc[0, "amount"] == 2


def test_string_factorize_is_pandas_factorize():
    rng = random.Random(5)
    for _ in range(20):
        values = [rng.choice(["a", "b", "ü", "long activity name " * 3, None, float("nan"),
                              "a" + str(rng.randint(0, 2000))]) for _ in range(3000)]
        column = pd.Series(values, dtype=object)
        codes, uniques = precon._precon._factorize_strings(column.to_numpy())
        expected_codes, expected_uniques = pd.factorize(column, sort=False)
        assert codes.tolist() == expected_codes.tolist()
        assert uniques == list(expected_uniques)
    assert precon._precon._factorize_strings(np.array([1, "a"], dtype=object)) is None


def _expected_demonstrations(cases, activities, times, amounts):
    """The rules from_dataframe documents, row by row: cases in case order
    (of their IDs as text), each case's rows stably by time (row order
    without times); as (case ID, steps)."""
    rows_of = {}
    for row, case in enumerate(cases):
        rows_of.setdefault(str(case), []).append(row)
    demonstrations = []
    for case in sorted(rows_of, key=case_key):
        rows = rows_of[case]
        if times is not None:
            rows = sorted(rows, key=lambda r: times[r])  # sorted() is stable
        demonstrations.append((case, [(activities[r], 1 if amounts is None else amounts[r])
                                      for r in rows]))
    return demonstrations


def _reference_model(demonstrations, tmp_path):
    """The model file of demonstrations, (case ID, [(activity label,
    amount)]), read by the CLI's CSV reader, rows in order (no timestamp
    column)."""
    path = tmp_path / "reference.csv"
    with open(path, "w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(["case:concept:name", "concept:name", "amount"])
        for case, steps in demonstrations:
            for label, amount in steps:
                out.writerow([case, label, amount])
    return precon.load(str(path), amount="amount").model_file()


def test_random_frames_of_any_column_kind_give_the_task_of_their_sorted_rows(tmp_path):
    rng = random.Random(20261218)
    labels = ["Stir", "pour water", "ü-boil", "a" * 30, "x1", "7", "B"]
    for trial in range(40):
        size = rng.randint(1, 400)
        case_names = [rng.choice(["c", "case ", "ü"]) + str(k)
                      for k in range(rng.randint(1, 25))]
        cases = [rng.choice(case_names) for _ in range(size)]
        activities = [rng.choice(labels) for _ in range(size)]
        times = [rng.randint(0, 6) for _ in range(size)]  # many ties
        amounts = [rng.choice([1, 2, "1/2"]) for _ in range(size)]
        # Equal strings as distinct objects (as after a join or a computation)
        # and as one shared object (as pandas' CSV reader gives).
        if trial % 2:
            cases = ["".join(list(c)) for c in cases]
            activities = [(a + ".")[:-1] for a in activities]
        with_amounts = trial % 3 == 0
        def reference(case_ids):
            return _reference_model(_expected_demonstrations(
                case_ids, activities, times, amounts if with_amounts else None), tmp_path)

        expected = reference(cases)
        kinds = {
            "object": lambda v: pd.Series(v, dtype=object),
            "category": lambda v: pd.Series(v, dtype="category"),
        }
        for case_kind, activity_kind in [("object", "object"), ("category", "category"),
                                         ("object", "category"), ("int", "object")]:
            if case_kind == "int":
                codes = {name: rng.randint(-10**12, 10**12) for name in case_names}
                case_column = pd.Series([codes[c] for c in cases], dtype=np.int64)
                expected_here = reference([codes[c] for c in cases])  # their str()
            else:
                expected_here = expected
                case_column = kinds[case_kind](cases)
            for time_kind in ("int", "datetime"):
                time_column = pd.Series(times, dtype=np.int64) if time_kind == "int" else \
                    pd.Timestamp("2024-01-01") + pd.to_timedelta(times, unit="s")
                df = pd.DataFrame({"case:concept:name": case_column,
                                   "concept:name": kinds[activity_kind](activities),
                                   "time:timestamp": time_column})
                kw = {}
                if with_amounts:
                    df["amount"] = pd.Series(amounts, dtype=object)
                    kw["amount"] = "amount"
                got = precon.from_dataframe(df, **kw).learn().model_file()
                assert got == expected_here, (trial, case_kind, activity_kind, time_kind)


def test_shuffled_rows_give_the_task_of_the_rows_sorted_by_case(tmp_path):
    """A frame large enough that its string objects span many pages, shuffled:
    the same task as its rows sorted by case first (timestamps kept)."""
    rng = np.random.default_rng(7)
    size = 60000
    cases = np.array([f"case {k}" for k in rng.integers(0, 3000, size)], dtype=object)
    activities = np.array([f"act {k}" for k in rng.integers(0, 40, size)], dtype=object)
    times = rng.integers(0, 20, size)
    df = pd.DataFrame({"case:concept:name": cases, "concept:name": activities,
                       "time:timestamp": times})
    shuffled = df.iloc[rng.permutation(size)].reset_index(drop=True)
    expected = _reference_model(_expected_demonstrations(
        shuffled["case:concept:name"].tolist(), shuffled["concept:name"].tolist(),
        shuffled["time:timestamp"].tolist(), None), tmp_path)
    assert precon.from_dataframe(shuffled).learn().model_file() == expected
    # Rows grouped by case (in the shuffled frame's case order) are the same task.
    order = pd.factorize(shuffled["case:concept:name"], sort=False)[0]
    grouped = shuffled.iloc[np.argsort(order, kind="stable")]
    assert precon.from_dataframe(grouped).learn().model_file() == expected
    # The factorizer reads objects in address order when rows jump through
    # memory, in row order when they do not: pandas' codes either way.
    for column in (df["case:concept:name"], shuffled["case:concept:name"],
                   shuffled["concept:name"]):
        codes, uniques = precon._precon._factorize_strings(column.to_numpy())
        expected_codes, expected_uniques = pd.factorize(column, sort=False)
        assert codes.tolist() == expected_codes.tolist() and uniques == list(expected_uniques)
