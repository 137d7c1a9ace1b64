"""Process mining from Python (docs/python.md, "Process mining"; issue 33):
precon.learn of a DataFrame or a file, Model.check_log's DataFrame of
conformance results, the Declare, XES and CSV exports, numeric amounts in
every frame, and help() text without C++ or private names."""

import json
import pydoc
import random
import shutil
import subprocess
import xml.etree.ElementTree as ET
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

import precon
from conftest import THESIS

SIM7A = next(str(p) for p in THESIS if p.stem == "sim-7a")



def without_cases(model_file):
    """A model file without its case IDs ("cases") and checksum: what a frame
    of case numbers adds to a Task's model."""
    content = json.loads(model_file)
    content.pop("cases", None)
    content.pop("checksum")
    return content

def random_frame(rng):
    """A random log of cases numbered in order of first appearance (so every
    case order precon has is the rows' order), rows in that order."""
    rows = []
    for case in range(rng.randint(1, 25)):
        for _ in range(rng.randint(1, 8)):
            rows.append((case, rng.choice(["A", "B", "C", "add flour", "D"]),
                         rng.choice([1, 2, 0.5, 0.1])))
    return pd.DataFrame(rows, columns=["case:concept:name", "concept:name", "amount"])


def test_learn_of_a_frame_is_learn_of_its_csv_file(tmp_path):
    rng = random.Random(20261224)
    for trial in range(20):
        df = random_frame(rng)
        path = tmp_path / f"log{trial}.csv"
        df.to_csv(path, index=False)
        from_frame = precon.learn(df, amount="amount")
        assert from_frame.model_file() == precon.learn(str(path), amount="amount").model_file()
        assert from_frame.model_file() == precon.load(str(path), amount="amount").model_file()
        assert from_frame.model_file() == \
            precon.from_dataframe(df, amount="amount").learn().model_file()
    # Without amounts every step does 1; a pathlib path and a Task work too.
    assert precon.learn(df).model_file() == precon.learn(path).model_file()
    task = precon.load_task(SIM7A)
    assert precon.learn(task).model_file() == task.learn().model_file()


def test_learn_refuses_options_of_the_other_kind_of_log(tmp_path):
    df = pd.DataFrame({"case:concept:name": [1, 1], "concept:name": ["A", "B"]})
    with pytest.raises(TypeError, match="amount_key"):
        precon.learn(df, amount_key="cups")
    with pytest.raises(TypeError, match="catalogue"):
        precon.learn(SIM7A, catalogue={"A": [1]})
    with pytest.raises(TypeError, match="expected a pandas DataFrame"):
        precon.learn(["A B"])
    with pytest.raises(TypeError, match="behavior cannot be used with a file"):
        known_model().check_log(SIM7A, behavior="precon:behavior")
    with pytest.raises(TypeError, match="told cannot be used with a Task"):
        precon.learn(precon.load_task(SIM7A), told="told.yaml")
    assert precon.learn(df, name="two", threshold="1/3").name == "two"
    dd = pytest.importorskip("dask.dataframe")
    with pytest.raises(TypeError, match="precon.dask.learn"):
        precon.learn(dd.from_pandas(df, npartitions=1))


# The log of known results, from the semantics of docs/constraints.md: the
# model learned from "A B C", "B A C", "A B C" has C always 3rd (fixed
# position) and no required order between A and B. Imitate: a case is
# complete when it is a whole demonstrated history; generalize: when every
# required instance is done ("Done means one thing in check"), so a case
# that does all three in a wrong order is complete and inconsistent.
KNOWN = [("ok", "B A C"), ("swapped", "A C B"), ("c first", "C A B"), ("prefix", "A B")]
EXPECTED = {  # mode: case -> (consistent, complete, first_error)
    "imitate": {"ok": (True, True, None), "swapped": (False, False, 2),
                "c first": (False, False, 1), "prefix": (True, False, None)},
    "generalize": {"ok": (True, True, None), "swapped": (False, True, 2),
                   "c first": (False, True, 1), "prefix": (True, False, None)},
}


def known_model():
    return precon.Task(demonstrations=["A B C", "B A C", "A B C"]).learn()


def known_frame(shuffle_seed=None):
    rows = [(case, step, position) for case, steps in KNOWN
            for position, step in enumerate(steps.split())]
    df = pd.DataFrame(rows, columns=["case:concept:name", "concept:name", "time:timestamp"])
    if shuffle_seed is not None:
        df = df.sample(frac=1, random_state=shuffle_seed)
    return df


@pytest.mark.parametrize("mode", ["imitate", "generalize"])
def test_check_log_finds_the_broken_cases(mode):
    model = known_model()
    for seed in (None, 1, 2):
        result = model.check_log(known_frame(seed), mode=mode)
        assert list(result.columns) == ["case", "consistent", "complete", "first_error",
                                        "reports"]
        assert result["first_error"].dtype == "Int64"
        got = {row.case: (bool(row.consistent), bool(row.complete),
                          None if pd.isna(row.first_error) else int(row.first_error))
               for row in result.itertuples()}
        assert got == EXPECTED[mode], seed
        for row in result.itertuples():
            report = json.loads(row.reports)
            assert report["mode"] == mode and report["first_error"] == (
                None if pd.isna(row.first_error) else int(row.first_error))
    broken = json.loads(result.set_index("case").loc["swapped", "reports"])
    if mode == "generalize":
        assert [b["constraint"] for b in broken["broken"]] == ["C always 3rd"]
    else:
        assert broken["leaves"].startswith("step 2: C fits no demonstration")


def test_check_log_of_a_file_is_the_cli_check_file(tmp_path, cli):
    model = known_model()
    model_path = tmp_path / "model.json"
    model.save(str(model_path))
    log = tmp_path / "log.csv"  # rows in order: a CSV's timestamps are ISO 8601
    known_frame().drop(columns="time:timestamp").to_csv(log, index=False)
    for mode in ("imitate", "generalize"):
        result = model.check_log(str(log), mode=mode)
        expected = json.loads(cli("check", str(model_path), "--file", str(log), "--mode", mode,
                                  "--format", "json"))
        cases = []
        for report in expected:
            del report["line"]
            cases.append(report.pop("case"))  # the frame's own column
        assert [json.loads(r) for r in result["reports"]] == expected
        assert list(result["case"]) == cases  # the file's case IDs
        assert [bool(c) for c in result["consistent"]] == [e["consistent"] for e in expected]


def test_check_log_of_many_cases_matches_check():
    model = precon.load(SIM7A)
    runs = [model.run(seed=s, mode="generalize") for s in range(30)]
    rows = [(f"case {k}", s.behavior, s.amount) for k, run in enumerate(runs)
            for s in run.steps[:len(run.steps) - k % 3]]
    df = pd.DataFrame(rows, columns=["case:concept:name", "concept:name", "amount"])
    result = model.check_log(df, mode="generalize", amount="amount")
    for k, row in enumerate(result.itertuples()):
        steps = [(s.behavior, s.amount) for s in runs[k].steps[:len(runs[k].steps) - k % 3]]
        one = model.check(steps, mode="generalize")
        assert row.case == f"case {k}"
        assert (row.consistent, row.complete) == (one.consistent, one.complete)
        assert row.reports == one.to_json()


def test_check_log_warns_of_amounts_a_task_without_catalogue_never_did():
    model = known_model()
    df = pd.DataFrame({"case:concept:name": [1, 1, 1], "concept:name": ["A", "B", "C"],
                       "amount": [2, 1, 1]})
    with pytest.warns(UserWarning, match=r"A\(2\)") as caught:
        result = model.check_log(df, amount="amount")
    assert caught[0].filename == __file__  # the caller's line, not precon's
    assert len(result) == 1


def test_check_log_refuses_a_step_the_catalogue_does_not_allow():
    model = precon.load(SIM7A)
    df = pd.DataFrame({"case:concept:name": [1], "concept:name": ["Add Flour"],
                       "amount": [7]})
    with pytest.raises(precon.InputError, match="F"):
        model.check_log(df, amount="amount")


@pytest.mark.parametrize("path", THESIS[:6], ids=[p.stem for p in THESIS[:6]])
def test_to_decl_is_explain_decl(path, cli):
    model = precon.load(str(path))
    assert model.to_decl() == cli("explain", str(path), "--format", "decl")
    assert model.to_decl(confidence="0.5") == \
        cli("explain", str(path), "--format", "decl", "--confidence", "0.5")


def test_to_xes_and_to_csv_are_the_cli_export_and_read_back(tmp_path, cli):
    model = precon.load(SIM7A)
    cli("learn", SIM7A, "-o", str(tmp_path / "m.json"), "--export-log",
        str(tmp_path / "cli.xes"))
    cli("learn", SIM7A, "-o", str(tmp_path / "m2.json"), "--export-log",
        str(tmp_path / "cli.csv"))
    model.to_xes(str(tmp_path / "py.xes"))
    model.to_csv(str(tmp_path / "py.csv"))
    assert (tmp_path / "py.xes").read_bytes() == (tmp_path / "cli.xes").read_bytes()
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    # Read back by precon, as the docs say, and by pandas as PM4Py reads a CSV.
    from_xes = precon.load(str(tmp_path / "py.xes"), amount_key="amount")
    from_csv = precon.load(str(tmp_path / "py.csv"), amount="amount")
    frame = pd.read_csv(tmp_path / "py.csv")
    assert frame["amount"].dtype == np.float64
    from_frame = precon.learn(frame, amount="amount")
    assert from_csv.model_file() == from_frame.model_file()
    assert from_xes.demonstration_count == model.demonstration_count
    assert [d for d in from_xes.task.demonstrations] == \
        [d for d in model.task.demonstrations]
    assert precon.learn(frame, amount="amount", name=from_xes.name).model_file() == \
        from_xes.model_file()
    # Written atomically: a file that cannot be written leaves the old one.
    with pytest.raises(precon.PreconSystemError):
        model.to_csv(str(tmp_path / "no such folder" / "x.csv"))


def test_to_xes_validates_against_the_xes_schema(tmp_path, source_dir):
    if shutil.which("xmllint") is None:
        pytest.skip("xmllint (libxml2-utils) is not installed")
    schema = source_dir / "tests" / "data" / "schemas" / "xes-ieee-1849-2016-namespaced.xsd"
    model = precon.Task(demonstrations=["F(1/3) St(2) F(0.1)", "St(1) F(2)"],
                        catalogue={"F": {"name": "Add Flour", "amounts": ["1/3", "0.1", 2]},
                                   "St": [1, 2]}).learn()
    path = tmp_path / "log.xes"
    model.to_xes(str(path))
    done = subprocess.run(["xmllint", "--noout", "--schema", str(schema), str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    events = ET.parse(path).getroot().iter("{http://www.xes-standard.org/}event")
    assert sum(1 for _ in events) == model.event_count


def test_amounts_are_numeric_in_every_frame_and_exact_through_them():
    model = precon.Task(demonstrations=["F(1/3) St(2) F(0.1)", "St(1) F(2)"]).learn()
    df = model.to_dataframe()
    assert df["amount"].dtype == np.float64
    assert list(df["amount"]) == [1 / 3, 2.0, 0.1, 1.0, 2.0]
    # 1/3 is no float's decimal: its exact text is beside it.
    assert list(df["precon:amount"]) == ["1/3", "2", "0.1", "1", "2"]
    # The same model, the frame's case numbers (0, 1) kept as case IDs.
    assert without_cases(precon.from_dataframe(df, amount="amount").learn().model_file()) == \
        without_cases(model.model_file())
    # Without it, a float column reads as each float's decimal text: 0.1 is 1/10.
    plain = precon.Task(demonstrations=["F(0.1) St(2)", "St(0.5)"]).learn()
    frame = plain.to_dataframe()
    assert "precon:amount" not in frame.columns and frame["amount"].dtype == np.float64
    assert precon.from_dataframe(frame, amount="amount").demonstrations[0][0].amount == \
        Fraction(1, 10)
    assert without_cases(precon.learn(frame, amount="amount").model_file()) == \
        without_cases(plain.model_file())
    execution = plain.run().to_dataframe()
    assert execution["amount"].dtype == np.float64
    assert list(execution.columns) == ["concept:name", "amount", "org:resource", "ignored"]


def test_help_has_no_cxx_or_private_names():
    text = pydoc.render_doc(precon, renderer=pydoc.plaintext)
    for cls in (precon.Model, precon.Task, precon.Session, precon.Step, precon.Execution,
                precon.ExecutedStep, precon.CheckResult):
        text += pydoc.render_doc(cls, renderer=pydoc.plaintext)
    for function in (precon.Task.learn, precon.Model.check_log, precon.learn,
                     precon.Model.to_decl, precon.Model.to_xes, precon.Model.to_csv):
        text += pydoc.render_doc(function, renderer=pydoc.plaintext)
    for bad in ("precon::", "std::", "_precon.", "PyModel", "PyTask"):
        assert bad not in text, (bad, [line for line in text.splitlines() if bad in line][:3])
    assert "learn(self: precon.Task) -> precon.Model" in text
    # Model's and CheckResult's arguments and results are named by what they
    # hold (python/src/signatures.hpp), not as any object.
    for cls in (precon.Model, precon.CheckResult):
        signatures = pydoc.render_doc(cls, renderer=pydoc.plaintext)
        assert ": object" not in signatures and "-> object" not in signatures, [
            line for line in signatures.splitlines() if "object" in line][:3]
    assert "order_support: Union[int, Fraction, str] = 1" in text
    for name in ("check_log", "to_decl", "to_xes", "to_csv", "learn(log"):
        assert name in text, name
