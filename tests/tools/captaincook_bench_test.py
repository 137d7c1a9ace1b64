#!/usr/bin/python3
"""Tests of scripts/captaincook_bench.py (standard library only).

  /usr/bin/python3 tests/tools/captaincook_bench_test.py [PRECON_BINARY] [unittest args]

Without PRECON_BINARY the tests that run precon are skipped. The baselines
are pure Python and are checked against the README's figures on the full
development half.
"""
import contextlib
import io
import json
import os
import stat
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "captaincook_bench.py"
DATA = ROOT / "bench" / "data" / "captaincook4d-dev"
sys.path.insert(0, str(SCRIPT.parent))
import captaincook_bench as cb  # noqa: E402

# The binary, when given: read before the classes, whose skips depend on it.
PRECON = None
if __name__ == "__main__" and len(sys.argv) > 1 and not sys.argv[1].startswith("-"):
    PRECON = os.path.abspath(sys.argv.pop(1))


def run_script(*args, env=None):
    return subprocess.run(["/usr/bin/python3", str(SCRIPT)] + [str(a) for a in args],
                          capture_output=True, text=True, timeout=600, env=env)


def in_range(test, value):
    if value is not None:
        test.assertGreaterEqual(value, 0.0)
        test.assertLessEqual(value, 100.0)


class Baselines(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.recipes = cb.load_data(DATA, short=False)

    def test_the_data_is_the_development_half(self):
        self.assertEqual({r["recipe"] for r in self.recipes}, cb.README_RECIPES)
        self.assertTrue((DATA / "LICENSE").is_file())
        self.assertIn("MIT License", (DATA / "LICENSE").read_text())

    def test_always_before_graph_reproduces_the_readme(self):
        res = cb.measure_graphs(self.recipes, cb.KS_FULL, None, [None])
        for k, expected in cb.README_GRAPH_F1.items():
            row = res["always_before"][k]
            self.assertEqual(round(row["f1"], 1), expected, f"k = {k}")
            for m in ("precision", "recall", "f1"):
                in_range(self, row[m])
                for per in row["recipes"].values():
                    in_range(self, per[m])

    def test_detection_baselines_reproduce_the_readme(self):
        res = cb.detect_baselines(self.recipes)
        for name, (f1, false_alarms) in cb.README_DETECTION.items():
            self.assertEqual(round(res[name]["f1"], 1), f1, name)
            self.assertEqual(round(res[name]["false_alarm_rate"], 1), false_alarms, name)
            for m in ("precision", "recall", "f1", "false_alarm_rate"):
                in_range(self, res[name][m])
        self.assertEqual(res["annotated_graph"]["recordings"], 88 + 111)
        self.assertEqual(res["annotated_graph"]["normal"], 88)

    def test_transitive_reduction_and_terminals(self):
        self.assertEqual(cb.transitive_reduction({(1, 2), (2, 3), (1, 3)}), {(1, 2), (2, 3)})
        self.assertEqual(cb.always_before_graph([[1, 2, 3], [1, 3, 2]], 9),
                         {(0, 1), (1, 2), (1, 3), (2, 9), (3, 9)})

    def test_unit_nodes_expand_into_chains(self):
        graph = {"nodes": ["START", "s1+s2+s3", "s4", "END"],
                 "edges": [["START", "s1+s2+s3"], ["START", "s4"], ["s1+s2+s3", "END"], ["s4", "END"]]}
        edges, shown = cb.precon_graph_edges(graph, 5)
        self.assertEqual(edges, {(0, 1), (1, 2), (2, 3), (3, 5), (0, 4), (4, 5)})
        self.assertEqual(shown["units"], ["s1+s2+s3"])
        graph = {"nodes": ["START", "u", "END"], "edges": [["START", "u"], ["u", "END"]],
                 "members": {"u": ["s2", "s1"]}}
        self.assertEqual(cb.precon_graph_edges(graph, 3)[0], {(0, 2), (2, 1), (1, 3)})


import captaincook_ceiling as ceiling  # noqa: E402


class Ceiling(unittest.TestCase):
    """scripts/captaincook_ceiling.py on a recipe whose answer is known."""

    # Steps 1 -> 2 annotated; 3 free. The recordings keep 1 before 3 (a
    # habit) and put 2 and 3 both ways.
    RECIPE = {"recipe": "toy", "steps": {"0": "START", "1": "a", "2": "b", "3": "c", "4": "END"},
              "edges": [[0, 1], [1, 2], [2, 4], [0, 3], [3, 4]],
              "normal": [{"recording": "n1", "steps": [1, 3, 2]},
                         {"recording": "n2", "steps": [1, 2, 3]}],
              "errors": [{"recording": "e1", "steps": [2, 1, 3], "order_error": True,
                          "missing_step": False, "other_errors": [], "flagged_steps": [2],
                          "missing": []},
                         {"recording": "e2", "steps": [3, 1, 2], "order_error": False,
                          "missing_step": False, "other_errors": ["Technique Error"],
                          "flagged_steps": [], "missing": []}]}

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        (Path(self.dir.name) / "toy.json").write_text(json.dumps(self.RECIPE))
        self.recipes = cb.load_data(self.dir.name, short=False)

    def tearDown(self):
        self.dir.cleanup()

    def test_the_habit_is_counted_with_its_gap(self):
        h = ceiling.habits(self.recipes, "all")
        self.assertEqual(h["total"], {"required": 1, "habit": 1})
        # Both orders come adjacent once: 1 3 in n1, 1 2 in n2.
        self.assertEqual(h["by_gap"]["1 (adjacent)"], {"required": 1, "habit": 1})
        self.assertEqual(h["by_gap"]["2"], {"required": 0, "habit": 0})
        self.assertEqual(h["by_together"], {2: {"required": 1, "habit": 1}})

    def test_without_the_habit_the_graph_is_the_annotated_one(self):
        ab, oracle = ceiling.ceiling_graph(self.recipes, "all")
        self.assertEqual(oracle, 100.0)
        self.assertLess(ab, 100.0)

    def test_without_the_habit_a_correct_order_is_no_alarm(self):
        d = ceiling.ceiling_detection(self.recipes)
        # e1 breaks 1 before 2: caught by both. Learned from the other one,
        # each normal recording breaks "2 before 3" or "3 before 2", and e2
        # (3 first; not an order mistake) breaks the habit 1 before 3:
        # always before flags all three, the oracle none.
        self.assertEqual((d["without_habits"]["tp"], d["without_habits"]["fp"]), (1, 0))
        self.assertEqual((d["always_before"]["tp"], d["always_before"]["fp"]), (1, 3))

    def test_a_check_without_a_cell_of_habits_is_always_before(self):
        # The habit's cell is no majority (the test below): the checker that
        # drops the cells of habits checks as always before does.
        self.assertEqual(ceiling.cell_rule_detection(self.recipes),
                         ceiling.ceiling_detection(self.recipes)["always_before"])

    def test_a_cell_without_a_majority_of_habits_is_kept(self):
        # 1 before 2 and the habit 1 before 3 share their cell (smallest gap
        # 1, varying by 1, positions by 1): a tie, so nothing is dropped.
        ab, _ = ceiling.ceiling_graph(self.recipes, "all")
        self.assertEqual(ceiling.habit_majority_rule(self.recipes, "all"), (0, 0, ab))

    def test_the_habits_alone_in_their_cells_are_dropped(self):
        # 1 -> 2 annotated and always adjacent; 3 and 4 free. The recordings
        # keep 1, 2 and 3 before 4, three habits, each in a cell of its own
        # (gaps 2-3, 1-2 and 1-3): dropped, and the graph is the annotated one.
        recipe = {"recipe": "toy2",
                  "steps": {"0": "START", "1": "a", "2": "b", "3": "c", "4": "d", "5": "END"},
                  "edges": [[0, 1], [1, 2], [2, 5], [0, 3], [3, 5], [0, 4], [4, 5]],
                  "normal": [{"recording": "n1", "steps": [1, 2, 3, 4]},
                             {"recording": "n2", "steps": [3, 1, 2, 4]}],
                  "errors": []}
        (Path(self.dir.name) / "toy.json").write_text(json.dumps(recipe))
        recipes = cb.load_data(self.dir.name, short=False)
        self.assertEqual(ceiling.habits(recipes, "all")["total"], {"required": 1, "habit": 3})
        self.assertEqual(ceiling.habit_majority_rule(recipes, "all"), (3, 0, 100.0))
        self.assertLess(ceiling.ceiling_graph(recipes, "all")[0], 100.0)

    def test_the_report_is_written_whole(self):
        out = Path(self.dir.name) / "out.md"
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed), contextlib.redirect_stderr(io.StringIO()):
            self.assertEqual(ceiling.main(["--data", self.dir.name, "--markdown", str(out)]), 0)
            self.assertEqual(ceiling.main(["--data", str(Path(self.dir.name) / "none")]), 2)
        self.assertIn("| all | 2 | 1 | 50.0 |", out.read_text())
        self.assertEqual(printed.getvalue(), out.read_text())


class Converter(unittest.TestCase):
    def test_a_recipe_round_trips(self):
        for recipe in cb.load_data(DATA, short=False):
            text = cb.task_yaml(recipe, recipe["normal"], f'{recipe["recipe"]}: "all" #1')
            back = cb.parse_task_yaml(text)
            self.assertEqual(back["threshold"], "0.5")
            self.assertEqual(back["demonstrations"], [r["steps"] for r in recipe["normal"]])
            self.assertEqual(back["catalogue"],
                             {s: d for s, d in recipe["steps"].items() if 0 < s < recipe["end"]})

    def test_behavior_names_follow_the_step_notation(self):
        for s in (1, 7, 26):
            self.assertRegex(cb.behavior(s), r"^[A-Za-z][A-Za-z0-9_]*$")
            self.assertEqual(cb.step_of(cb.behavior(s)), s)

    @unittest.skipUnless(PRECON, "no precon binary given")
    def test_precon_reads_the_task_back(self):
        recipe = cb.load_data(DATA, short=True)[0]
        with tempfile.TemporaryDirectory() as tmp:
            task = Path(tmp) / "t.yaml"
            task.write_text(cb.task_yaml(recipe, recipe["normal"], "round trip"), encoding="utf-8")
            model = Path(tmp) / "m.json"
            subprocess.run([PRECON, "learn", str(task), "-o", str(model)], check=True,
                           capture_output=True, timeout=60)
            m = json.loads(model.read_text(encoding="utf-8"))
        self.assertEqual({cb.step_of(b["id"]): b["name"] for b in m["behaviors"]},
                         {s: d for s, d in recipe["steps"].items() if 0 < s < recipe["end"]})
        demos = [[cb.step_of(t.split("(")[0]) for t in d.split()] for d in m["demonstrations"]]
        self.assertEqual(demos, [r["steps"] for r in recipe["normal"]])


class OracleOrder(unittest.TestCase):
    QUESTIONS = [{"kind": "preconditions", "behavior": "s3"},
                 {"kind": "required", "behavior": "s3"},
                 {"kind": "preconditions", "behavior": "s3"},
                 {"kind": "preconditions", "behavior": "s2"},
                 {"kind": "choice", "behavior": "s2"}]

    def test_the_options_are_the_teachers_answers_once_each_in_precons_order(self):
        preds, annotated = {3: {1, 2}, 2: set()}, {1, 2, 3}
        self.assertEqual(cb.teacher_options(self.QUESTIONS, preds, annotated, set()),
                         [("preconditions", 3, [1, 2]), ("required", 3, True),
                          ("preconditions", 2, [])])
        self.assertEqual(cb.teacher_options(self.QUESTIONS, preds, annotated,
                                            {("preconditions", "s3", ())}),
                         [("required", 3, True), ("preconditions", 2, [])])

    def test_alternatives_are_no_when_a_recording_does_two_annotated_options(self):
        q = {"kind": "alternatives", "behavior": "s4",
             "options": [{"behavior": "s4"}, {"behavior": "s5"}]}
        preds, annotated = {}, {4, 5}
        self.assertEqual(cb.teacher_answer(q, preds, annotated, [{"steps": [1, 4, 5]}]),
                         ("not_alternatives", 4, [4, 5]))
        # Never together, or one option outside the annotated graph: skipped.
        self.assertIsNone(cb.teacher_answer(q, preds, annotated, [{"steps": [4]}, {"steps": [5]}]))
        self.assertIsNone(cb.teacher_answer(q, preds, {4}, [{"steps": [4, 5]}]))
        told = cb.new_told()
        cb.add_answer(told, ("not_alternatives", 4, [4, 5]))
        self.assertEqual(cb.told_yaml(told),
                         f"not_alternatives: [[{cb.behavior(4)}, {cb.behavior(5)}]]\n")
        self.assertEqual(cb.answer_key(("not_alternatives", 4, [4, 5])), cb.question_key(q))

    def test_not_without_the_teacher(self):
        p = run_script("--precon", sys.executable, "--short", "--no-teacher", "--oracle-order")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("--oracle-order", p.stderr)

    @unittest.skipUnless(PRECON, "no precon binary given")
    def test_the_oracles_first_answer_is_at_least_precons(self):
        # The oracle tries every answer precon's order could give first,
        # precon's own among them.
        recipe = cb.load_data(DATA, short=True)[0]
        train = recipe["normal"][:3]
        with tempfile.TemporaryDirectory() as tmp:
            precon = cb.Precon(PRECON, tmp)
            curve = cb.oracle_teacher(precon, recipe, train, "t", 2)
            history = cb.ask_teacher(precon, recipe, train, "t", 1)
            ours = [cb.told_graph_f1(precon, recipe, train, told, f"t{i}.yaml", "graph")
                    for i, told in enumerate(history)]
        self.assertEqual(len(curve), 3)
        self.assertEqual(curve[0], ours[0])
        self.assertGreaterEqual(curve[1], ours[1])
        for f in curve:
            in_range(self, f)


class Failures(unittest.TestCase):
    def test_a_missing_binary_is_bad_input(self):
        p = run_script("--precon", "/nonexistent/precon", "--short")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("/nonexistent/precon", p.stderr)
        self.assertEqual(p.stdout, "")

    def test_a_missing_data_dir_is_bad_input(self):
        p = run_script("--precon", sys.executable, "--data", "/nonexistent/data", "--short")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("/nonexistent/data", p.stderr)

    def test_a_failing_precon_call_exits_nonzero(self):
        with tempfile.TemporaryDirectory() as tmp:
            fake = Path(tmp) / "precon"
            # Answers --version, fails on everything else.
            fake.write_text('#!/bin/sh\n[ "$1" = --version ] && { echo "precon 0"; exit 0; }\n'
                            'echo "precon: internal error: boom" >&2\nexit 1\n')
            fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
            p = run_script("--precon", fake, "--short")
            self.assertEqual(p.returncode, 1, p.stderr)
            self.assertIn("boom", p.stderr)
            self.assertEqual(p.stdout, "")

    @unittest.skipUnless(PRECON, "no precon binary given")
    def test_a_precon_fault_exits_nonzero(self):
        env = dict(os.environ, PRECON_TEST_FAULT="internal")
        p = run_script("--precon", PRECON, "--short", env=env)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("internal error", p.stderr)

    def test_the_workdir_is_removed(self):
        with tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, TMPDIR=tmp)
            fake = Path(tmp) / "precon"
            fake.write_text("#!/bin/sh\nexit 1\n")
            fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
            p = run_script("--precon", fake, "--short", env=env)
            self.assertNotEqual(p.returncode, 0)
            self.assertEqual(sorted(x.name for x in Path(tmp).iterdir()), ["precon"])


@unittest.skipUnless(PRECON, "no precon binary given")
class ShortRun(unittest.TestCase):
    def test_short_run_gives_figures_in_range(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "r.json"
            dat = Path(tmp) / "r.dat"
            md = Path(tmp) / "r.md"
            p = run_script("--precon", PRECON, "--short", "--json", out, "--plot-data", dat,
                           "--markdown", md)
            self.assertEqual(p.returncode, 0, p.stderr)
            res = json.loads(out.read_text())
            self.assertEqual(res["data"]["recipe_names"], [cb.SHORT_RECIPE])
            self.assertEqual(res["ks"], cb.KS_SHORT)
            for k in ("1", "3", "all"):
                for m in ("precision", "recall", "f1"):
                    in_range(self, res["graph"]["precon"][k][m])
            for mode in cb.MODES:
                row = res["detection"][f"precon {mode}"]
                self.assertEqual(row["recordings"], res["data"]["normal"] + res["data"]["erroneous"])
                for m in ("precision", "recall", "f1", "false_alarm_rate"):
                    in_range(self, row[m])
            rows = [line.split() for line in dat.read_text().splitlines() if not line.startswith("#")]
            self.assertTrue(rows and all(len(r) == 3 for r in rows))
            self.assertIn("| k |", md.read_text())
            self.assertIn("Mistake detection", p.stdout)


if __name__ == "__main__":
    unittest.main()
