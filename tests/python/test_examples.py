"""The Python examples (examples/python/) run and do what they say."""

import os
import subprocess
import sys

from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run(script, tmp_path, *args):
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_robot_loop(tmp_path, cli):
    out = run("robot_loop.py", tmp_path)
    task = str(SOURCE / "examples" / "thesis" / "sim-7a.yaml")
    expected = cli("run", task, "--helper", "5: St(2)").splitlines()[0]
    assert expected in out
    assert "outcome: done (13 steps)" in out
    assert "same as model.run" in out


def test_dataframe_round_trip(tmp_path):
    out = run("dataframe_roundtrip.py", tmp_path)
    assert "round trip: the same model" in out
    assert "F(2) St(1) St(0.5)" in out
    assert list(tmp_path.iterdir()) == []  # writes nothing
