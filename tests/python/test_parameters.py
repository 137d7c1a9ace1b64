"""Parameters, objects and the world in Python (issue 36; docs/parameters.md,
docs/python.md): a task's objects, states and worlds, pickles that keep
them, and sessions that take a world and give steps their arguments."""

import json
import pickle

import pytest

import precon
from conftest import SOURCE

FUTURE = SOURCE / "examples" / "future-work"
TOYS = str(FUTURE / "toys-box-shelf.yaml")


def test_a_task_file_gives_its_objects_states_and_arguments():
    task = precon.load_task(TOYS)
    assert task.objects["duck"] == {"kind": "toy", "color": "yellow"}
    assert task.objects["box"] == {"kind": "place"}
    assert task.demonstrations[0][1] == precon.Step("Put", 1, {"toy": "duck", "place": "box"})
    # The scene before step 0: exactly the objects it names.
    assert task.states[0] == {0: {"duck": {}, "car": {}, "box": {}, "shelf": {}}}
    assert task.world_before(0) == {
        "box": {"kind": "place"}, "car": {"kind": "toy", "color": "red"},
        "duck": {"kind": "toy", "color": "yellow"}, "shelf": {"kind": "place"}}
    with pytest.raises(IndexError):
        task.world_before(99)
    with pytest.raises(IndexError):
        task.world_before(0, 99)


def test_a_state_before_a_later_step_changes_the_world_from_there():
    task = precon.Task(demonstrations=["[b1.empty=true b2.empty=false] Take(bowl=b1) "
                                       "[b1.empty=false] Take(bowl=b2)"])
    assert task.states == [{0: {"b1": {"empty": "true"}, "b2": {"empty": "false"}},
                            1: {"b1": {"empty": "false"}}}]
    assert task.world_before(0, 0)["b1"] == {"empty": "true"}
    assert task.world_before(0, 1)["b1"] == {"empty": "false"}
    assert task.world_before(0, 2)["b2"] == {"empty": "false"}


def test_a_task_without_parameters_has_none_and_pickles_as_before():
    task = precon.Task(demonstrations=["F(2) St(1)"])
    assert task.objects == {} and task.states == [{}]
    assert isinstance(task.__reduce_ex__(2)[2], bytes)  # the binary format, unchanged
    assert pickle.loads(pickle.dumps(task)).demonstrations == task.demonstrations


def test_a_task_pickle_keeps_arguments_objects_and_states():
    task = precon.load_task(TOYS)
    again = pickle.loads(pickle.dumps(task))
    assert again.demonstrations == task.demonstrations
    assert again.objects == task.objects
    assert again.states == task.states
    assert again.catalogue == task.catalogue
    assert again.learn().explain(format="dict")["parameters"] == \
        task.learn().explain(format="dict")["parameters"]
    # A task made in Python keeps its arguments too (number ones as numbers).
    made = precon.Task(demonstrations=["Clean(toy=a) Push(chair=c, distance=10)"])
    assert pickle.loads(pickle.dumps(made)).demonstrations == made.demonstrations
    assert made.demonstrations[0][1].arguments == {"chair": "c", "distance": 10}


def test_a_corrupt_task_pickle_is_an_input_error():
    state = precon.load_task(TOYS).__reduce_ex__(2)[2]
    with pytest.raises(precon.InputError, match="malformed Task pickle"):
        pickle.loads(pickle.dumps(precon.load_task(TOYS)).replace(b'"objects"', b'"objectz"'))
    assert isinstance(state, tuple) and isinstance(state[0], bytes)


def test_parse_steps_keeps_arguments():
    assert precon.parse_steps("Clean(toy=a) F(2)") == [
        precon.Step("Clean", 1, {"toy": "a"}), precon.Step("F", 2)]


def run_to_the_end(session):
    """The robot does every step proposed; the Put steps' (toy, place)."""
    put = {}
    for _ in range(40):
        step = session.next()
        if step is None:
            break
        if step.behavior == "Put":
            assert step.arguments["toy"] not in put
            put[step.arguments["toy"]] = step.arguments["place"]
        session.record(step, "robot")
    return put


def test_a_session_in_a_world_gives_its_steps_their_arguments():
    session = precon.load(TOYS).session(seed=0)
    assert sorted(session.world) == ["ball", "banana", "box", "car", "duck", "frog", "shelf",
                                     "star"]
    session.observe("[banana frog ball box shelf]")
    assert session.world["banana"] == {"kind": "toy", "color": "yellow"}
    assert sorted(session.world) == ["ball", "banana", "box", "frog", "shelf"]
    assert run_to_the_end(session) == {"ball": "shelf", "banana": "box", "frog": "shelf"}
    assert session.outcome == "done"
    puts = [s for s in session.state().steps if s.behavior == "Put"]
    assert [s.arguments["toy"] for s in puts] == sorted(s.arguments["toy"] for s in puts)
    assert all(s.arguments for s in puts)


def test_observe_takes_a_dict_and_a_state_changes_only_what_it_names():
    session = precon.load(TOYS).session(seed=0)
    session.observe({"duck": None, "box": {"open": True}})
    assert session.world == {"box": {"kind": "place", "open": "true"},
                             "duck": {"kind": "toy", "color": "yellow"}}
    session.observe(state={"car": {}, "duck": {"distance": 2}})
    assert session.world["duck"]["distance"] == "2" and "car" in session.world
    assert session.world["box"]["open"] == "true"
    with pytest.raises(precon.InputError, match="unknown object 'teddy'"):
        session.observe({"teddy": None})
    with pytest.raises(TypeError, match="one of them"):
        session.observe()
    with pytest.raises(precon.InputError, match="duck.open"):
        session.observe({"duck": {"open": None}})
    # A copy is a session of its own, world and all.
    other = session.copy()
    other.observe("[duck]")
    assert "box" in session.world and "box" not in other.world


def test_a_helpers_step_keeps_its_arguments_and_the_robot_goes_on_from_it():
    session = precon.load(TOYS).session(seed=0)
    session.observe("[banana frog box shelf]")
    session.record("Open", "robot")
    session.record(precon.Step("Put", 1, {"toy": "frog", "place": "box"}), "helper")
    assert session.state().steps[1].arguments == {"toy": "frog", "place": "box"}
    assert session.next() == precon.Step("Put", 1, {"toy": "banana", "place": "box"})


def test_a_helpers_value_outside_what_was_learned_is_a_warning():
    session = precon.load(str(FUTURE / "blue-or-yellow-toy.yaml")).session(seed=0)
    assert session.next().arguments["toy"] in ("blue_toy", "yellow_toy")
    session.record("Find(toy=red_toy)", "helper")
    assert any("red_toy" in w for w in session.state().warnings)


def test_a_session_of_a_task_without_parameters_has_no_world():
    session = precon.Task(demonstrations=["F(2) St(1)"]).learn().session()
    assert session.world == {}
    assert session.next().arguments == {}
    with pytest.raises(precon.InputError, match="no parameters or objects"):
        session.observe("[a]")


BLUE_OR_YELLOW = str(FUTURE / "blue-or-yellow-toy.yaml")


def test_check_checks_arguments_as_the_cli_does(cli):
    model = precon.load(BLUE_OR_YELLOW)
    for steps in ("Find(toy=red_toy) Clean(toy=red_toy) Store",
                  "Find(toy=yellow_toy) Clean(toy=yellow_toy) Store"):
        result = model.check(steps)
        assert result.to_json() == cli("check", BLUE_OR_YELLOW, steps, "--format", "json")
    # The red toy is not a toy that is blue or yellow: broken at its first step.
    bad = model.check("Find(toy=red_toy) Clean(toy=red_toy) Store")
    assert not bad.consistent and bad.first_error == 1  # step 1, as the CLI says
    assert "parameters" in bad.to_dict()
    assert model.check("Find(toy=yellow_toy) Clean(toy=yellow_toy) Store").ok


def test_check_file_checks_arguments_as_the_cli_does(tmp_path, cli):
    model = precon.load(BLUE_OR_YELLOW)
    path = tmp_path / "seqs.txt"
    path.write_text("Find(toy=red_toy) Clean(toy=red_toy) Store\n"
                    "Find(toy=blue_toy) Clean(toy=blue_toy) Store\n")
    for fmt in ("text", "json"):
        out = model.check_file(str(path), format=fmt)
        assert out == cli("check", BLUE_OR_YELLOW, "--file", str(path), "--format", fmt)
    assert "red_toy" in model.check_file(str(path))


def test_check_log_checks_a_logs_arguments_as_the_cli_does(tmp_path, cli):
    model = precon.load(BLUE_OR_YELLOW)
    log = tmp_path / "demos.csv"
    cli("learn", BLUE_OR_YELLOW, "-o", str(tmp_path / "m.json"), "--export-log", str(log))
    # One demonstration done with the red toy instead: outside the category.
    text = log.read_text()
    assert "yellow_toy" in text
    log.write_text(text.replace("yellow_toy", "red_toy"))
    rows = model.check_log(str(log))
    cli_reports = json.loads(
        cli("check", BLUE_OR_YELLOW, "--file", str(log), "--format", "json"))
    assert list(rows["consistent"]) == [r["consistent"] for r in cli_reports]
    assert list(rows["consistent"]).count(False) == 1


def test_an_executions_dict_carries_its_steps_arguments():
    session = precon.load(TOYS).session(seed=0)
    session.observe("[banana frog box shelf]")
    session.record("Open", "robot")
    session.record(precon.Step("Put", 1, {"toy": "frog", "place": "box"}), "helper")
    run_to_the_end(session)
    steps = session.state().to_dict()["steps"]
    assert "arguments" not in steps[0] and steps[0]["behavior"] == "Open"
    assert steps[1]["actor"] == "helper"
    assert steps[1]["arguments"] == {"toy": "frog", "place": "box"}
    assert steps[2]["arguments"] == {"toy": "banana", "place": "box"}
    assert [s["behavior"] for s in steps] == ["Open", "Put", "Put", "Close"]
    # Without parameters, the dict of before: no step has arguments.
    plain = precon.Task(demonstrations=["F(2) St(1)"]).learn().run()
    assert all("arguments" not in s for s in plain.to_dict()["steps"])
    assert plain.to_dict() == json.loads(plain.to_json())
