"""The Python API: tasks, exact amounts, models, sessions, checks, graphs, stubs."""

import ast
import copy
import pickle
from fractions import Fraction
from pathlib import Path

import networkx
import pytest

import precon
from conftest import SOURCE

SIM7A = str(SOURCE / "examples" / "thesis" / "sim-7a.yaml")


def test_task_from_strings_and_pairs_learns_as_the_text_file(tmp_path, cli):
    text = "F(2) St(1) St(2)\nSt(3) F(1) F(1)\n"
    (tmp_path / "t.txt").write_text(text)
    from_file = precon.load(str(tmp_path / "t.txt"))
    task = precon.Task(demonstrations=["F(2) St(1) St(2)",
                                       [("St", 3), ("F", 1), precon.Step("F", 1)]])
    assert len(task) == 2 and task.event_count == 6
    assert task.demonstrations[1] == [("St", 3), ("F", 1), ("F", 1)]
    assert task.learn().model_file() == from_file.model_file()
    assert precon.load_task(str(tmp_path / "t.txt")).learn().model_file() == \
        from_file.model_file()


def test_catalogue_threshold_and_name():
    task = precon.Task(demonstrations=["F(2) St(1)", "St(3) F(1/2)"],
                       catalogue={"F": {"name": "Add Flour", "amounts": ["1/2", 1, 2],
                                        "unit": "cup"},
                                  "St": [1, 2, 3]},
                       threshold=Fraction(3, 4), name="dough")
    assert task.catalogue["F"] == {"name": "Add Flour",
                                   "amounts": [Fraction(1, 2), 1, 2], "unit": "cup"}
    assert task.threshold == Fraction(3, 4) and task.name == "dough"
    model = task.learn()
    assert model.name == "dough" and model.catalogue["St"]["amounts"] == [1, 2, 3]
    with pytest.raises(precon.InputError, match=r"cannot do 4 in one step"):
        precon.Task(demonstrations=["St(4)"], catalogue={"St": [1, 2, 3]})
    with pytest.raises(precon.InputError) as e:
        precon.Task(demonstrations=["F(1)", "F(1) Q(1)"], catalogue={"F": [1]})
    assert (e.value.file, e.value.line, e.value.column) == ("<demonstrations>", 2, 6)
    assert str(e.value).startswith("<demonstrations>:2:6: unknown behavior 'Q'")
    with pytest.raises(precon.InputError, match="threshold must be a number from 0 to 1"):
        precon.Task(demonstrations=["F"], threshold=2)


def test_amounts_are_exact():
    assert precon.Step("F", "1/4").amount == Fraction(1, 4)
    assert isinstance(precon.Step("F", 2).amount, Fraction)
    assert precon.Step("F", 0.5).amount == Fraction(1, 2)  # exactly representable
    assert precon.Step("F", Fraction(2, 6)).amount == Fraction(1, 3)
    with pytest.raises(TypeError, match="not an exact amount"):
        precon.Step("F", 0.1)
    with pytest.raises(TypeError):
        precon.Step("F", True)
    with pytest.raises(precon.InputError, match="invalid amount '-1'"):
        precon.Step("F", -1)
    with pytest.raises(precon.InputError, match="greater than 0"):
        precon.Step("F", "0")
    with pytest.raises(precon.InputError, match="invalid amount"):
        precon.Step("F", 2**70)
    with pytest.raises(ValueError):  # InputError is a ValueError
        precon.Step("F", "1/0")
    model = precon.Task(demonstrations=["St(1/3) St(2/3)"]).learn()
    steps = model.run().steps
    assert [s.amount for s in steps] == [Fraction(1)] or all(
        isinstance(s.amount, Fraction) for s in steps)
    behavior, amount, actor = steps[0]
    assert (behavior, actor) == ("St", "robot") and isinstance(amount, Fraction)


def test_step_value_semantics():
    s = precon.Step("E", 2)
    assert str(s) == "E(2)" and s == ("E", 2) and s == precon.Step("E", "2")
    assert hash(s) == hash(precon.Step("E", 2)) and s != ("E", 1)
    behavior, amount = s
    assert (behavior, amount) == ("E", 2)
    assert pickle.loads(pickle.dumps(s)) == s
    assert precon.parse_steps("F(2) St St(1/4)") == [("F", 2), ("St", 1), ("St", "1/4")]


def test_save_load_and_pickle(tmp_path):
    model = precon.load(SIM7A)
    path = tmp_path / "m.json"
    model.save(str(path))
    assert precon.load_model(str(path)).model_file() == model.model_file()
    assert precon.load(str(path)).model_file() == model.model_file()
    assert precon.loads_model(model.model_file()).model_file() == model.model_file()
    again = pickle.loads(pickle.dumps(model))
    assert again.model_file() == model.model_file()
    assert again.run(seed=4).to_json() == model.run(seed=4).to_json()
    with pytest.raises(precon.PreconSystemError) as e:
        model.save(str(tmp_path / "no-such-dir" / "m.json"))
    assert e.value.errno != 0 and isinstance(e.value, OSError)


def test_merge_is_learning_at_once():
    a = precon.Task(demonstrations=["F(2) St(1)", "St(1) F(2)"]).learn()
    b = precon.Task(demonstrations=["F(1) F(1) St(1)"]).learn()
    whole = precon.Task(demonstrations=["F(2) St(1)", "St(1) F(2)", "F(1) F(1) St(1)"]).learn()
    assert a.merge(b).model_file() == whole.model_file()
    assert precon.merge(a, b).model_file() == whole.model_file()
    other = precon.Task(demonstrations=["F(1)"], threshold=Fraction(1, 3)).learn()
    with pytest.raises(precon.InputError, match="thresholds differ"):
        a.merge(other)


def test_session_loop_with_helpers_matches_run():
    model = precon.load(SIM7A)
    for mode in ("imitate", "generalize"):
        for helpers in ([(0, "B(2)"), (5, "St(2)")], [(3, "St(1)")]):
            session = model.session(seed=1, mode=mode)
            events = dict(helpers)
            done = 0
            while (step := session.next()) is not None:
                assert session.next() == step  # the same until record()
                if done in events:
                    session.record(events.pop(done), "helper")
                else:
                    assert session.record(step, "robot") in ("in_progress", "done")
                done += 1
            state = session.state()
            expected = model.run(seed=1, helpers=helpers, mode=mode)
            assert state.to_json() == expected.to_json()
            assert state.outcome == expected.outcome
            if state.outcome == "done":
                assert [s.actor for s in state.steps].count("helper") == len(helpers)


def test_session_diverges_on_a_step_it_cannot_place_and_copies():
    model = precon.load(SIM7A)
    session = model.session(seed=0)
    trial = session.copy()
    assert trial.record("St(1)", "helper") == "diverged"  # no demonstration starts so
    assert trial.state().divergence["step"] == 0
    assert session.outcome == "in_progress"  # the copy is independent
    with pytest.raises(precon.InputError, match="actor: expected robot or helper"):
        session.record(session.next(), "dog")
    assert copy.copy(session).next() == session.next()


def test_run_arguments_are_checked():
    model = precon.load(SIM7A)
    with pytest.raises(precon.InputError, match="mode: expected one of imitate, generalize"):
        model.run(mode="fast")
    with pytest.raises(precon.InputError, match="seed: expected a whole number"):
        model.run(seed=-1)
    with pytest.raises(precon.InputError, match="seed: expected a whole number"):
        model.run(seed=2**64)
    assert model.run(seed=2**64 - 1).outcome == "done"
    with pytest.raises(TypeError):
        model.run(helpers="7: E(1)")
    with pytest.raises(precon.InputError, match="helper 1: expected a whole number"):
        model.run(helpers=[(-1, "E(1)")])
    # The library names the option in words; Python spells it as its keyword
    # argument, never as the CLI's flag (issue 30, item 5).
    with pytest.raises(precon.InputError, match="^order_support: expected a fraction"):
        model.run(mode="generalize", order_support=2)
    with pytest.raises(precon.InputError, match="^confidence: expected a probability"):
        model.explain(confidence="0")


def test_format_arguments_list_what_they_take():
    # One library parse per format, its ValueError listing the formats (item 7).
    model = precon.load(SIM7A)
    with pytest.raises(ValueError, match=r"^format: expected one of text, json, dict, got 'yaml'$"):
        model.explain(format="yaml")
    with pytest.raises(ValueError, match=r"^format: expected one of text, json, got 'dict'$"):
        model.check_file(str(SIM7A), format="dict")
    with pytest.raises(ValueError,
                       match=r"^format: expected one of text, json, dot, svg, png, btcpp, got 'pdf'$"):
        model.graph(format="pdf")
    with pytest.raises(ValueError, match=r"^mode: expected one of imitate, generalize, got 'x'$"):
        model.check("F(1)", mode="x")


def test_explain_check_graph_precedence():
    model = precon.load(SIM7A)
    assert "before" in model.explain() or "fixed" in model.explain()
    assert isinstance(model.explain(format="dict"), dict)
    good = model.check(str(model.run(seed=0)))
    assert good.ok and good.consistent and good.complete and good.first_error is None
    bad = model.check([("St", 4), ("St", 4)], mode="generalize")
    assert not bad.ok and bad.first_error == 1 and bad.to_dict()["ok"] is False
    assert model.graph().startswith(model.graph(behavior="F")[:0])
    assert model.graph(format="dot").startswith("digraph")
    assert model.graph(format="svg").lstrip().startswith("<?xml")
    assert model.graph(format="png")[:4] == b"\x89PNG"
    with pytest.raises(precon.InputError, match="behavior Q: no such behavior"):
        model.graph(behavior="Q")
    g = model.precedence()
    assert isinstance(g, networkx.DiGraph)
    assert networkx.is_directed_acyclic_graph(g)
    assert set(networkx.ancestors(g, "END")) == set(g.nodes) - {"END"}
    j = model._precedence_json()
    assert sorted(map(tuple, j["edges"])) == sorted(g.edges)


def test_check_file_is_the_cli_check_file(tmp_path, cli):
    model = precon.load(SIM7A)
    lines = [str(model.run(seed=s)) for s in range(3)] + ["", "# a comment", "St(4) St(4)"]
    path = tmp_path / "seqs.txt"
    path.write_text("\n".join(lines) + "\n")
    for mode in ("imitate", "generalize"):
        for fmt in ("text", "json"):
            assert model.check_file(str(path), mode=mode, format=fmt) == cli(
                "check", SIM7A, "--file", str(path), "--mode", mode, "--format", fmt)
    (tmp_path / "bad.txt").write_text("F(1)\nF(x\n")
    with pytest.raises(precon.InputError, match="bad.txt:2:"):
        model.check_file(str(tmp_path / "bad.txt"))


def test_stubs_match_the_module():
    stub = Path(precon.__file__).with_name("_precon.pyi")
    tree = ast.parse(stub.read_text())
    names = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    names |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign)
              for t in [n.target] if isinstance(t, ast.Name)}
    public = {n for n in dir(precon._precon) if not n.startswith("__")}
    assert public <= names | {"MODEL_FORMAT_VERSION"}, public - names
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        members = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)}
        actual = {m for m in dir(getattr(precon, cls.name))
                  if not m.startswith("__") or m in ("__len__", "__getitem__", "__copy__")}
        assert actual <= members | {"_pybind11_conduit_v1_"}, (cls.name, actual - members)
        assert members - {"__init__", "__eq__", "__hash__", "__bool__"} <= actual | {
            "__len__", "__getitem__", "__copy__"}, (cls.name, members - actual)


def test_help_reads_well():
    import pydoc
    text = pydoc.render_doc(precon, renderer=pydoc.plaintext)
    for name in ("class Model", "class Session", "class Task", "from_dataframe",
                 "class InputError", "Amounts are exact"):
        assert name in text, name
    for cls in (precon.Model, precon.Session, precon.Task, precon.Step, precon.Execution,
                precon.CheckResult, precon.ExecutedStep):
        assert cls.__doc__ and cls.__module__ == "precon"
        for member in dir(cls):
            if not member.startswith("_"):
                assert getattr(cls, member).__doc__, (cls.__name__, member)
    for function in (precon.load, precon.load_model, precon.load_task, precon.from_dataframe,
                     precon.merge, precon.dask.learn):
        assert function.__doc__


def test_model_repr_counts_in_words():
    one = precon.Task(demonstrations=["F(1)"]).learn()
    assert repr(one) == "<precon.Model '': 1 unit from 1 demonstration>"
    two = precon.Task(demonstrations=["F(1) St(1)", "St(1) F(1)"]).learn()
    assert repr(two) == "<precon.Model '': 2 units from 2 demonstrations>"


def test_step_arguments_are_a_dict_and_part_of_the_step():
    step = precon.Step("Push", 1, {"chair": "chair_1", "distance": 10})
    assert step.arguments == {"chair": "chair_1", "distance": Fraction(10)}
    assert step.behavior == "Push" and step.amount == 1
    assert step != precon.Step("Push", 1, {"chair": "chair_2", "distance": 10})
    assert step != ("Push", 1)
    assert step == precon.Step("Push", 1, {"chair": "chair_1", "distance": "10"})
    assert hash(step) == hash(precon.Step("Push", 1, {"chair": "chair_1", "distance": "10"}))
    assert pickle.loads(pickle.dumps(step)) == step
    assert repr(step) == "Step('Push', 1, {'chair': 'chair_1', 'distance': Fraction(10, 1)})"
    assert precon.Step("F", 2).arguments == {}
    assert repr(precon.Step("F", 2)) == "Step('F', 2)"
    with pytest.raises(ValueError, match="object's name"):
        precon.Step("Push", 1, {"chair": "a chair"})
    with pytest.raises(ValueError, match="parameter's name"):
        precon.Step("Push", 1, {"2x": "chair_1"})
    with pytest.raises(TypeError, match="dict"):
        precon.Step("Push", 1, ["chair_1"])


def test_a_task_with_parameters_explains_them_and_pickles_with_them():
    path = str(SOURCE / "examples" / "future-work" / "toys-box-shelf.yaml")
    model = precon.load(path)
    found = model.explain(format="dict")["parameters"]
    assert [q["behavior"] for q in found["quantifiers"]] == ["Put"]
    assert found["quantifiers"][0]["counts"] == [2, 3, 4]
    assert "every toy" in model.explain()
    again = pickle.loads(pickle.dumps(model))
    assert again.explain(format="dict")["parameters"] == found
    assert str(precon.Step("Push", 1, {"chair": "chair_1", "distance": 10})) == \
        "Push(1, chair=chair_1, distance=10)"
