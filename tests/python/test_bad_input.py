"""Every case of the bad-input catalogue (tests/data/bad/cases.yaml) that the
Python API can express raises InputError (or PreconSystemError for a missing
file) with the message, and so the location, that the CLI prints."""

import os
import pathlib
import re

import pytest
import yaml

import precon
from conftest import SOURCE

BAD = SOURCE / "tests" / "data" / "bad"
CASES = yaml.safe_load((BAD / "cases.yaml").read_text())


def generate(kind, path):
    if kind == "deep-flow":
        path.write_text("demonstrations: " + "[" * 100000 + "\n")
    elif kind == "deep-block":
        path.write_text("demonstrations:\n" + "".join(
            " " * (2 * d) + "- \n" for d in range(1, 2000)))
    elif kind == "deep-json":
        path.write_text('{"format": ' + "[" * 100000 + "\n")
    elif kind == "long-line":
        chunk = "F(1) " * 1024
        path.write_text(chunk * (100 * 1024 * 1024 // len(chunk)) + "\n")
    else:
        raise AssertionError(kind)


def expressible(case):
    """learn and run of a file, with --helper or --seed: precon.load and
    Model.run. Not the other commands, the CLI's own flags (--frobnicate) or
    sensing (--tracks)."""
    args = case["args"].split()
    return args[0] in ("learn", "run") and args[1] == "{}" and \
        not any(a in args for a in ("--frobnicate", "--tracks", "--task", "--export-log"))


@pytest.mark.parametrize("case", [c for c in CASES if expressible(c)],
                         ids=[c["name"] for c in CASES if expressible(c)])
def test_bad_input_raises_with_the_cli_location(case, tmp_path):
    # os.path.join, not pathlib's "/": a case's file may be "." (the folder
    # itself), which pathlib would drop from the path the message names.
    folder = tmp_path if "generate" in case else BAD
    path = os.path.join(str(folder), case["file"])
    if "generate" in case:
        generate(case["generate"], pathlib.Path(path))
    args = case["args"]
    pattern = case["error"]
    helpers = re.findall(r"--helper '([^']*)'", args)
    seed = re.search(r"--seed (\S+)", args)
    if helpers or seed:
        model = precon.load(str(path))
        with pytest.raises(precon.InputError) as e:
            if helpers:
                model.run(helpers=helpers)
            else:
                model.run(seed=int(seed.group(1)))
        # The CLI names its flag, the API its argument.
        pattern = pattern.replace("--helper", "helper 1").replace("--seed", "seed")
        assert re.search(pattern, str(e.value)), (pattern, str(e.value))
        return
    output = re.search(r"-o (\S+)", args)
    if output and output.group(1) != "{out}":
        # Writing the model where it cannot go: Model.save.
        model = precon.load(str(path))
        with pytest.raises((precon.InputError, precon.PreconSystemError)) as e:
            model.save(output.group(1))
        assert re.search(pattern, str(e.value)), (pattern, str(e.value))
        return
    if case["file"] == "does-not-exist.yaml":
        with pytest.raises(precon.PreconSystemError) as e:
            precon.load(str(path))
        assert e.value.errno == 2 and e.value.filename == str(path)
        assert re.search(pattern, str(e.value))
        return
    # The event log flags (docs/formats.md) are load()'s keyword arguments.
    options = {key.replace("-", "_"): value for key, value in
               re.findall(r"--(input-format|amount-key) (\S+)", args)}
    with pytest.raises(precon.InputError) as e:
        model = precon.load(str(path), **options)
        model.run()  # some (amounts too large to plan) fail only when executed
    error = e.value
    # An error about an event log option names the CLI's flag there, the
    # keyword argument here (docs/python.md).
    pattern = re.sub(r"--(input-format|amount-key|sort-by-time|lifecycle|case|activity|"
                     r"timestamp|amount|actor)(?![-\w])",
                     lambda m: m.group(1).replace("-", "_") +
                     ("=True" if m.group(1) == "sort-by-time" else "="), pattern)
    assert re.search(pattern, str(error)), (pattern, str(error))
    # The location apart, as the message has it.
    where = re.match(r"(.*?):(\d+):(\d+): ", str(error))
    if where:
        assert error.file == where.group(1)
        assert (error.line, error.column) == (int(where.group(2)), int(where.group(3)))
        assert str(error) == f"{error.file}:{error.line}:{error.column}: {error.message}"
    elif str(error).startswith(str(path)):
        assert error.file == str(path)
