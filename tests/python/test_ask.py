"""Asking and telling (issue 31): Model.questions is `precon ask --format json`,
told facts (Model.tell, Task.tell, load(told=...)) change what is asked,
explained and checked, bad facts raise InputError, and pickles, model files
and loads keep them."""

import json
import pickle
import re
import subprocess
from pathlib import Path

import pytest

import precon
from conftest import SOURCE, THESIS

SIM7A = str(SOURCE / "examples" / "thesis" / "sim-7a.yaml")
# V needs E: the demonstrations leave it open (E before V in one of three).
TOLD_YAML = "preconditions:\n  V: [E]\nrequired: [B]\noptional: [N]\n"
TOLD = {"preconditions": {"V": ["E"]}, "required": ["B"], "optional": ["N"],
        "alternatives": [], "not_alternatives": []}
EMPTY = {"preconditions": {}, "required": [], "optional": [], "alternatives": [],
         "not_alternatives": []}
SANDWICH = str(SOURCE / "tests" / "data" / "sandwich.yaml")


def ask_json(cli, *args):
    return json.loads(cli("ask", *args, "--format", "json"))


@pytest.mark.parametrize("path", [str(p) for p in THESIS[:6]] + [SIM7A],
                         ids=lambda p: Path(p).stem)
def test_questions_are_the_cli_ask_json(path, cli):
    model = precon.load(str(path))
    assert model.questions() == ask_json(cli, str(path))
    assert model.questions(max=2) == ask_json(cli, str(path), "--max", "2")


def test_questions_take_the_constraint_options(cli):
    model = precon.load(SIM7A)
    assert model.questions(confidence="0.9", order_support="2/3") == ask_json(
        cli, SIM7A, "--confidence", "0.9", "--order-support", "2/3")
    for q in model.questions():
        assert set(q) >= {"kind", "behavior", "instance", "text", "score", "decides",
                          "candidates", "evidence"}
        if q["kind"] == "required":
            assert {"demonstrations", "of"} <= set(q)
    for bad in (0, -1):
        with pytest.raises(precon.InputError, match="max: expected a positive number"):
            model.questions(max=bad)
    with pytest.raises(TypeError, match="max"):
        model.questions(max="3")


def test_told_facts_are_not_asked_again_and_match_the_cli_told(tmp_path, cli):
    model = precon.load(SIM7A)
    assert model.told == EMPTY
    asked = {(q["kind"], q["behavior"]) for q in model.questions()}
    assert ("required", "B") in asked
    told = model.tell(preconditions={"V": ["E"]}, required=["B"], optional=["N"])
    assert told is not model and model.told == EMPTY  # a new model; this one unchanged
    assert told.told == TOLD
    again = {(q["kind"], q["behavior"]) for q in told.questions()}
    assert ("required", "B") not in again and ("preconditions", "V") not in again
    # The same as the CLI's --told FILE, for every command that reads a task.
    path = tmp_path / "told.yaml"
    path.write_text(TOLD_YAML)
    assert told.questions() == ask_json(cli, SIM7A, "--told", str(path))
    assert told.explain(format="json") == cli("explain", SIM7A, "--told", str(path),
                                              "--format", "json")
    assert told.explain() != model.explain()
    assert any(line.strip().startswith("E before V") and line.endswith(": told")
               for line in told.explain().splitlines())  # told: strength 1
    assert told.model_file() == precon.load(SIM7A, told=str(path)).model_file()
    assert precon.load_task(SIM7A, told=str(path)).told == TOLD


def test_told_preconditions_are_checked():
    model = precon.load(SIM7A)
    assert model.check("V(1)", mode="generalize").consistent
    told = model.tell(preconditions={"V": ["E"]})
    assert not told.check("V(1)", mode="generalize").consistent
    assert told.check("E(2) V(1)", mode="generalize").consistent


def test_telling_adds_to_what_was_told():
    model = precon.load(SIM7A).tell(required=["B"])
    both = model.tell(preconditions={"V": ["E"]}, optional=["N"])
    assert both.told == {"preconditions": {"V": ["E"]}, "required": ["B"],
                         "optional": ["N"], "alternatives": [], "not_alternatives": []}
    assert both.tell(required=["B"]).told == both.told  # the same fact once
    assert both.tell().model_file() == both.model_file()
    assert both.tell(preconditions={"CC": []}).told["preconditions"] == {"V": ["E"],
                                                                          "CC": []}


def test_bad_facts_raise_input_error_with_the_message():
    model = precon.load(SIM7A)
    cases = [
        (dict(required=["X"]),
         "<told>:1: required names 'X', which is not a behavior of the task"),
        (dict(required=["B", "B"]), "<told>:2: required: 'B' is told twice"),
        (dict(required=["B"], optional=["B"]), "'B' is told both required"),
        (dict(preconditions={"V": ["V"]}), "'V' cannot need itself"),
        (dict(preconditions={"V": ["E"], "E": ["V"]}),
         "the told preconditions close a cycle"),
        (dict(preconditions={"Q": []}), "names 'Q', which is not a behavior"),
    ]
    for kwargs, message in cases:
        with pytest.raises(precon.InputError) as error:
            model.tell(**kwargs)
        assert message in str(error.value), (kwargs, str(error.value))
        assert error.value.file == "<told>"
        with pytest.raises(precon.InputError):
            model.task.tell(**kwargs)
    # An answer that differs from one told before.
    with pytest.raises(precon.InputError, match="told required at <told>:1 and optional"):
        model.tell(required=["B"]).tell(optional=["B"])
    with pytest.raises(precon.InputError, match="the told preconditions of 'V' disagree"):
        model.tell(preconditions={"V": ["E"]}).tell(preconditions={"V": []})
    for kwargs in (dict(required="B"), dict(required=[1]), dict(preconditions=["V"]),
                   dict(preconditions={"V": "E"}), dict(preconditions={1: []})):
        with pytest.raises(TypeError):
            model.tell(**kwargs)


def test_told_facts_survive_pickles_model_files_and_tasks(tmp_path):
    model = precon.load(SIM7A).tell(**TOLD)
    again = pickle.loads(pickle.dumps(model))
    assert again.told == TOLD
    assert again.model_file() == model.model_file()
    assert again.questions() == model.questions()
    path = tmp_path / "model.json"
    model.save(str(path))
    for loaded in (precon.load_model(str(path)), precon.load(str(path)),
                   precon.loads_model(model.model_file())):
        assert loaded.told == TOLD
        assert loaded.questions() == model.questions()
    # A Task's told facts: kept by tell, pickles and learn.
    task = precon.load_task(SIM7A).tell(**TOLD)
    assert task.told == TOLD and precon.load_task(SIM7A).told == EMPTY
    assert pickle.loads(pickle.dumps(task)).told == TOLD
    assert task.learn().model_file() == model.model_file()
    assert model.task.told == TOLD
    assert pickle.loads(pickle.dumps(model.task)).learn().model_file() == model.model_file()
    # Without told facts a pickle is the earlier format's bytes (version 1).
    assert pickle.dumps(precon.load(SIM7A)) == pickle.dumps(
        pickle.loads(pickle.dumps(precon.load(SIM7A))))


def test_a_task_file_s_told_facts_are_read(tmp_path, cli):
    text = open(SIM7A).read().replace("demonstrations:", TOLD_YAML + "demonstrations:", 1)
    path = tmp_path / "told-task.yaml"
    path.write_text(text)
    model = precon.load(str(path))
    assert model.told == TOLD
    assert model.questions() == ask_json(cli, str(path))
    other = tmp_path / "other.yaml"
    other.write_text("optional: [B]\n")
    with pytest.raises(precon.InputError, match="'B' is told required at .*optional at"):
        precon.load(str(path), told=str(other))


def test_alternatives_are_asked_told_and_kept(tmp_path, cli):
    """"Are Ha and Tu alternatives?" (the sandwich's filling): asked as the
    CLI asks it; told yes, a told choice that is not asked again and is kept
    by pickles, model files and tasks; told no, no choice."""
    model = precon.load(SANDWICH)
    assert model.questions() == ask_json(cli, SANDWICH)
    asked = [q for q in model.questions() if q["kind"] == "alternatives"]
    assert asked[0]["text"] == "Are Ha and Tu alternatives?"
    assert asked[0]["choice"] and [o["behavior"] for o in asked[0]["options"]] == ["Ha", "Tu"]
    told = model.tell(alternatives=[["Ha", "Tu"]])
    assert told.told["alternatives"] == [["Ha", "Tu"]]
    assert not any(q["kind"] == "alternatives" for q in told.questions())
    assert "Ha or Tu (told): one of them, never two" in told.explain()
    assert pickle.loads(pickle.dumps(told)).told == told.told
    path = tmp_path / "sandwich.json"
    told.save(str(path))
    assert precon.load_model(str(path)).told == told.told
    assert precon.load_task(SANDWICH).tell(alternatives=[["Ha", "Tu"]]).learn().model_file() \
        == told.model_file()
    no = model.tell(not_alternatives=[["Tu", "Ha"]])
    assert json.loads(no.explain(format="json"))["choices"] == []
    assert not any(q["kind"] == "alternatives" for q in no.questions())
    with pytest.raises(precon.InputError, match="two behaviors or more"):
        model.tell(alternatives=[["Ha"]])
    with pytest.raises(precon.InputError, match="are told alternatives"):
        told.tell(not_alternatives=[["Ha", "Tu"]])
    with pytest.raises(TypeError):
        model.tell(alternatives=["Ha", "Tu"])


# Issue 36: "Would red_toy do as Clean's toy?", the category question, and
# its answers told from Python (fits=, does_not_fit=).
TOYS = str(SOURCE / "examples" / "future-work" / "blue-or-yellow-toy.yaml")


def told_objects_yaml(name, told):
    return "".join(f"{name}: {{{key}: [{', '.join(objects)}]}}\n"
                   for key, objects in told.items())


def test_a_category_question_is_answered_from_python(tmp_path, cli):
    """Asked by Model.questions as `precon ask` asks it; answered yes (fits)
    or no (does_not_fit) by Model.tell: told, not asked again, and the same
    model, questions and explanation as the CLI's --told file of that key."""
    model = precon.load(TOYS)
    asked = model.questions()
    assert asked == ask_json(cli, TOYS)
    q = asked[0]
    assert q["kind"] == "category"
    assert q["text"] == f"Would {q['object']} do as {q['behavior']}'s {q['parameter']}?"
    key = q["behavior"] + "." + q["parameter"]
    for name in ("fits", "does_not_fit"):
        answer = {key: [q["object"]]}
        told = model.tell(**{name: answer})
        assert told.told[name] == answer and name not in model.told
        assert ("fits" if name == "does_not_fit" else "does_not_fit") not in told.told
        again = told.questions()
        assert not any(x["kind"] == "category" and x["behavior"] == q["behavior"]
                       and x["object"] == q["object"] for x in again)
        path = tmp_path / f"{name}.yaml"
        path.write_text(told_objects_yaml(name, answer))
        assert again == ask_json(cli, TOYS, "--told", str(path))
        assert told.explain(format="json") == cli("explain", TOYS, "--told", str(path),
                                                  "--format", "json")
        assert told.model_file() == precon.load(TOYS, told=str(path)).model_file()
        # The next question answered too: both kept, in the order told.
        following = again[0]
        assert following["kind"] == "category"
        next_key = following["behavior"] + "." + following["parameter"]
        both = told.tell(**{name: {next_key: [following["object"]]}})
        if next_key == key:
            assert both.told[name] == {key: [q["object"], following["object"]]}
        else:
            assert list(both.told[name]) == [key, next_key]
        # A Task told the same learns the same model.
        assert precon.load_task(TOYS).tell(**{name: answer}).learn().model_file() \
            == told.model_file()


def cli_error(precon_binary, *args):
    done = subprocess.run([precon_binary, *args], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 2, (args, done.stdout, done.stderr)
    return done.stderr.strip()


def without_place(message):
    """The message without its place ("<told>:3: ", "FILE:1:8: ")."""
    return re.sub(r"^.*?:\d+(:\d+)?: ", "", message, count=1)


def places_aside(message):
    return re.sub(r"\(at [^)]*\)", "(at ...)", without_place(message))


def test_bad_told_objects_raise_the_cli_s_message(tmp_path, precon_binary):
    """An unknown behavior, parameter or object, a key that is not
    BEHAVIOR.PARAMETER, an object told both ways: InputError at "<told>:N"
    whose message is the CLI's for the same --told file, from Model.tell and
    Task.tell alike."""
    model = precon.load(TOYS)
    cases = [
        (dict(fits={"Wash.toy": ["red_toy"]}),
         "fits names 'Wash', which is not a behavior of the task"),
        (dict(fits={"Clean.ball": ["red_toy"]}), "fits: 'Clean' has no parameter 'ball'"),
        (dict(does_not_fit={"Clean.toy": ["green_toy"]}),
         "does_not_fit of 'Clean.toy': unknown object 'green_toy'"),
        (dict(fits={"Clean": ["red_toy"]}),
         "fits: expected a key BEHAVIOR.PARAMETER, such as Clean.toy, got 'Clean'"),
        (dict(fits={"Clean.toy": ["red_toy"]}, does_not_fit={"Clean.toy": ["red_toy"]}),
         "'red_toy' is told to fit Clean.toy (at <told>:2) and not to fit it"),
        (dict(fits={"Clean.toy": ["red_toy", "red_toy"]}),
         "fits of 'Clean.toy': 'red_toy' is listed twice"),
    ]
    for i, (kwargs, message) in enumerate(cases):
        path = tmp_path / f"told{i}.yaml"
        path.write_text("".join(told_objects_yaml(name, value)
                                for name, value in kwargs.items()))
        expected = without_place(cli_error(precon_binary, "explain", TOYS, "--told",
                                           str(path)))
        for teller in (model, model.task):
            with pytest.raises(precon.InputError) as error:
                teller.tell(**kwargs)
            assert error.value.file == "<told>"
            assert str(error.value).startswith("<told>:"), str(error.value)
            assert message in str(error.value), (kwargs, str(error.value))
            # The CLI's words, the places aside (the first answer's too).
            assert places_aside(str(error.value)) == places_aside(expected), \
                (expected, str(error.value))
    # Told yes, then told no: the answers disagree.
    with pytest.raises(precon.InputError, match="'red_toy' is told to fit Clean.toy"):
        model.tell(fits={"Clean.toy": ["red_toy"]}).tell(
            does_not_fit={"Clean.toy": ["red_toy"]})
    for kwargs in (dict(fits=["Clean.toy"]), dict(fits={"Clean.toy": "red_toy"}),
                   dict(does_not_fit={1: ["red_toy"]}), dict(fits={"Clean.toy": [1]})):
        with pytest.raises(TypeError):
            model.tell(**kwargs)


def test_told_objects_survive_pickles_of_models_and_tasks():
    """A model or a task told objects pickles with them: the same told, the
    same questions and outputs after pickle.loads(pickle.dumps(...))."""
    told = {"fits": {"Clean.toy": ["red_toy"]}, "does_not_fit": {"Find.toy": ["red_toy"]}}
    model = precon.load(TOYS).tell(**told)
    again = pickle.loads(pickle.dumps(model))
    assert again.told == model.told and again.told["fits"] == told["fits"]
    assert again.questions() == model.questions()
    assert again.model_file() == model.model_file()
    assert again.explain() == model.explain()
    for seed in range(3):
        assert again.run(seed=seed, mode="generalize").to_dict() \
            == model.run(seed=seed, mode="generalize").to_dict()
    task = precon.load_task(TOYS).tell(**told)
    back = pickle.loads(pickle.dumps(task))
    assert back.told == task.told
    assert back.learn().model_file() == task.learn().model_file() == model.model_file()
    assert pickle.loads(pickle.dumps(model.task)).told == model.told
    # A task's pickle without told objects is the bytes it was before them.
    plain = precon.load_task(TOYS)
    assert pickle.dumps(plain) == pickle.dumps(pickle.loads(pickle.dumps(plain)))


def test_a_model_s_task_keeps_its_steps_arguments():
    """Model.task of a task with parameters is the task learned from, its
    steps' arguments too: it pickles and learns the model again (before, its
    steps had lost their arguments and its pickle did not load)."""
    model = precon.load(TOYS)
    assert model.task.demonstrations == precon.load_task(TOYS).demonstrations
    assert pickle.loads(pickle.dumps(model.task)).learn().model_file() == model.model_file()
