"""Event logs as DataFrames: from_dataframe's ordering rules, its errors, and
the round trip through to_dataframe."""

import random
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

import precon


def task_of(demonstrations, **kw):
    return precon.Task(demonstrations=demonstrations, **kw).learn().model_file()


def test_unsorted_rows_are_sorted_by_timestamp_within_each_case():
    df = pd.DataFrame({
        "case:concept:name": ["b", "a", "b", "a", "a", "b"],
        "concept:name": ["St", "F", "F", "St", "E", "E"],
        "time:timestamp": pd.to_datetime(["2024-01-01 10:02", "2024-01-01 09:05",
                                          "2024-01-01 10:01", "2024-01-01 09:01",
                                          "2024-01-01 09:03", "2024-01-01 10:00"]),
    })
    task = precon.from_dataframe(df)
    # Cases in order of first appearance (b, then a); steps by time.
    assert [[str(s) for s in d] for d in task.demonstrations] == \
        [["E(1)", "F(1)", "St(1)"], ["St(1)", "E(1)", "F(1)"]]
    assert task.learn().model_file() == task_of(["E F St", "St E F"])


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
    assert precon.from_dataframe(df).learn().model_file() == task_of(["B A", "A"])
    df["time:timestamp"] = [2, 0, 1]
    assert precon.from_dataframe(df, timestamp=None).learn().model_file() == \
        task_of(["B A", "A"])
    assert precon.from_dataframe(df).learn().model_file() == task_of(["A B", "A"])
    with pytest.raises(precon.InputError, match="no timestamp column 'when'"):
        precon.from_dataframe(df, timestamp="when")


def test_non_string_activities_and_cases():
    df = pd.DataFrame({"case": [10, 10, 20, 20], "act": [3, 7, 7, 3],
                       "t": [0.5, 0.25, 1.0, 2.0]})
    task = precon.from_dataframe(df, case="case", activity="act", timestamp="t")
    assert [[s.behavior for s in d] for d in task.demonstrations] == \
        [["a7", "a3"], ["a7", "a3"]]
    assert precon.behavior_id("register request") == "register_request"
    assert precon.behavior_id("Stir") == "Stir" and precon.behavior_id(3) == "a3"
    cat = pd.DataFrame({"case:concept:name": pd.Categorical(["k", "k", "j"]),
                        "concept:name": pd.Categorical(["pour water", "boil", "boil"])})
    assert precon.from_dataframe(cat).learn().model_file() == \
        task_of(["pour_water boil", "boil"])
    clash = pd.DataFrame({"case:concept:name": [1, 1], "concept:name": ["a b", "a_b"]})
    with pytest.raises(precon.InputError, match="are both behavior 'a_b'"):
        precon.from_dataframe(clash)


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
        assert all(isinstance(a, Fraction) for a in df["amount"])
        again = precon.from_dataframe(df, amount="amount").learn()
        assert again.model_file() == model.model_file()
        # Shuffled rows with timestamps give the same task back.
        df["time:timestamp"] = df.groupby("case:concept:name").cumcount()
        first = df.drop_duplicates("case:concept:name").index
        shuffled = pd.concat([df.loc[first], df.drop(first).sample(frac=1, random_state=1)])
        assert precon.from_dataframe(shuffled, amount="amount").learn().model_file() == \
            model.model_file()


def test_catalogue_round_trip_of_a_thesis_task(source_dir):
    model = precon.load(str(source_dir / "examples" / "thesis" / "sim-7a.yaml"))
    task = precon.from_dataframe(model.to_dataframe(), amount="amount",
                                 catalogue=model.catalogue, threshold=model.threshold,
                                 name=model.name)
    assert task.learn().model_file() == model.model_file()
    assert task.to_dataframe().equals(model.to_dataframe())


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
