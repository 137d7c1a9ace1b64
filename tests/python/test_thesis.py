"""The thesis scenarios through Python give exactly the CLI's JSON.

For every scenario of examples/thesis/: run (both modes, two seeds, with and
without the scenario's helper), explain, graph, graph --precedence and check,
each compared byte for byte with what `precon ... --format json` prints.
"""

import json

import pytest
import yaml

import precon
from conftest import THESIS


def helpers_of(path):
    return yaml.safe_load(path.read_text())["thesis"].get("helper", [])


@pytest.mark.parametrize("path", THESIS, ids=[p.stem for p in THESIS])
def test_run_is_the_cli_json(path, cli):
    model = precon.load(str(path))
    helpers = helpers_of(path)
    for mode in ("imitate", "generalize"):
        for seed in (0, 1):
            for events in ([], helpers):
                flags = [a for e in events for a in ("--helper", e)]
                expected = cli("run", str(path), "--format", "json", "--seed", str(seed),
                               "--mode", mode, *flags)
                got = model.run(seed=seed, helpers=events, mode=mode)
                assert got.to_json() == expected, (mode, seed, events)
                assert got.to_dict() == json.loads(expected)


@pytest.mark.parametrize("path", THESIS, ids=[p.stem for p in THESIS])
def test_explain_graph_check_are_the_cli_json(path, cli):
    model = precon.load(str(path))
    assert model.explain(format="json") == cli("explain", str(path), "--format", "json")
    assert model.explain() == cli("explain", str(path))
    assert model.graph(format="json") == cli("graph", str(path), "--format", "json")
    assert model.graph(format="dot") == cli("graph", str(path), "--format", "dot")
    assert model.graph(format="json", precedence=True) == \
        cli("graph", str(path), "--precedence", "--format", "json")
    executed = str(model.run(seed=0))
    reversed_steps = " ".join(reversed(executed.split()))
    for steps in (executed, reversed_steps):
        for mode in ("imitate", "generalize"):
            assert model.check(steps, mode=mode).to_json() == \
                cli("check", str(path), steps, "--mode", mode, "--format", "json")


@pytest.mark.parametrize("path", THESIS, ids=[p.stem for p in THESIS])
def test_what_the_thesis_printed_is_reproduced(path):
    thesis = yaml.safe_load(path.read_text())["thesis"]
    model = precon.load(str(path))
    valid = set(thesis.get("valid_outputs") or
                ([thesis["output"]] if "output" in thesis else []))
    if not valid:
        pytest.skip("the thesis printed no execution for this scenario")
    for seed in range(10):
        assert str(model.run(seed=seed)) in valid
    if "helper_output" in thesis:
        outputs = {str(model.run(seed=s, helpers=thesis["helper"])).replace("[", "")
                   .replace("]", "") for s in range(10)}
        assert thesis["helper_output"] in outputs


def test_same_seed_same_execution_and_model_file_as_cli(cli, tmp_path):
    path = THESIS[0]
    model = precon.load(str(path))
    out = tmp_path / "cli.json"
    cli("learn", str(path), "-o", str(out))
    assert model.model_file() == out.read_text()
    assert [model.run(seed=3).to_json() for _ in range(3)] == [model.run(seed=3).to_json()] * 3
