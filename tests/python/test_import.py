"""Event logs through the Python module (docs/formats.md, "Event logs"):
precon.load and precon.load_task read XES, CSV and interval annotations with
the CLI's options as keyword arguments, and learn what the CLI learns."""

import gzip
import json
import os
import subprocess

import pytest

import precon
from conftest import SOURCE

LOGS = SOURCE / "examples" / "logs"


def cli_model(tmp_path, *args):
    out = tmp_path / "cli.json"
    subprocess.run([os.environ.get("PRECON_BINARY", "precon"), "learn", *args, "-o", str(out),
                    "--quiet"], check=True, capture_output=True)
    return json.loads(out.read_text())


def test_xes_with_the_cli_options_learns_what_the_cli_learns(tmp_path):
    model = precon.load(str(LOGS / "dough.xes"), amount_key="cups", sort_by_time=True)
    saved = tmp_path / "py.json"
    model.save(str(saved))
    assert json.loads(saved.read_text()) == cli_model(
        tmp_path, str(LOGS / "dough.xes"), "--amount-key", "cups", "--sort-by-time")


def test_an_error_about_an_option_names_the_keyword_argument(tmp_path):
    # The library names the field ("amount key"), the CLI its flag
    # (--amount-key), Python the keyword argument.
    with pytest.raises(precon.InputError) as e:
        precon.load(str(LOGS / "dough.xes"), amount_key="litres")
    assert "(amount_key=)" in str(e.value), str(e.value)
    assert "--amount-key" not in str(e.value)
    assert e.value.message in str(e.value)
    csv = tmp_path / "no-case.csv"
    csv.write_text("case,activity\n1,F\n")
    with pytest.raises(precon.InputError) as e:
        precon.load(str(csv))
    assert str(e.value).endswith("name the column with case="), str(e.value)


def test_gzipped_xes_and_the_lifecycle(tmp_path):
    packed = tmp_path / "dough.xes.gz"
    packed.write_bytes(gzip.compress((LOGS / "dough.xes").read_bytes()))
    plain = precon.load(str(LOGS / "dough.xes"), lifecycle="all")
    assert precon.load(str(packed), lifecycle="all").model_file() == plain.model_file()
    assert plain.model_file() != precon.load(str(packed)).model_file()


def test_csv_columns_and_the_names_kept(tmp_path):
    model = precon.load(str(LOGS / "dough.csv"), amount="cups", actor="org:resource")
    saved = tmp_path / "py.json"
    model.save(str(saved))
    written = json.loads(saved.read_text())
    names = {b["id"]: b["name"] for b in written["behaviors"]}
    assert names["Add_20sugar_2C_20brown"] == "Add sugar, brown"
    assert written == cli_model(tmp_path, str(LOGS / "dough.csv"), "--amount", "cups",
                                "--actor", "org:resource")


def test_interval_annotations_warn_about_overlaps():
    with pytest.warns(UserWarning, match="overlaps step 'whisk'"):
        task = precon.load_task(str(LOGS / "breakfast-segments.csv"), input_format="intervals")
    with pytest.warns(UserWarning):
        model = precon.load(str(LOGS / "breakfast-segments.csv"), input_format="intervals")
    assert model.demonstration_count == 2
    assert len(task.demonstrations) == 2


def test_bad_options_and_bad_logs_raise_input_error(tmp_path):
    with pytest.raises(precon.InputError, match="input_format"):
        precon.load(str(LOGS / "dough.csv"), input_format="parquet")
    with pytest.raises(precon.InputError, match="lifecycle"):
        precon.load(str(LOGS / "dough.xes"), lifecycle="sometimes")
    bad = tmp_path / "bad.csv"
    bad.write_text("case:concept:name,concept:name,time:timestamp\n1,a,noon\n")
    with pytest.raises(precon.InputError) as e:
        precon.load(str(bad))
    assert (e.value.line, e.value.column) == (2, 5)
