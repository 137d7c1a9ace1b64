#!/usr/bin/python3
"""precon on real cooking recordings: the CaptainCook4D development half.

Runs the two measurements of bench/data/captaincook4d-dev/README.md on precon
and on the README's baselines (computed here, in Python, and checked against
the README's figures):

1. Task graph: learn from the first k normal recordings of a recipe
   (k = 1, 3, 5, all), `precon graph TASK --precedence --format json`, and
   compare its edges over steps (START and END included) with the annotated
   task graph: precision, recall, F1 per recipe, macro-averaged.
2. Mistake detection: check every recording (learned from the recipe's normal
   recordings, the checked one left out when it is normal) with
   `precon check TASK --file F --mode MODE --format json`; flagged when `ok`
   is false; a mistake when `order_error` or `missing_step`. Precision,
   recall, F1 and the false-alarm rate (flagged normal recordings / normal
   recordings), pooled over all recordings of all recipes.
3. The simulated teacher (issue 31): the annotation answers `precon ask`'s
   questions in precon's order, one at a time; the task-graph F1 and the
   mistake detection after n answers per recipe. With --oracle-order, the
   same teacher and questions also in the order an oracle that knows the
   annotated graph picks (greedy by the F1 gain of each answer): the ceiling
   of any ranking of these questions, against precon's ranking.

Usage:
  /usr/bin/python3 scripts/captaincook_bench.py --precon build/precon
      [--data DIR] [--short] [--confidence C ...] [--modes imitate generalize]
      [--json OUT.json] [--markdown OUT.md] [--plot-data OUT.dat] [--workdir DIR]
      [--no-teacher | --oracle-order]

Standard library only. Exit 0 on success, 2 for bad input (no binary, no
data, a malformed recipe file, a --confidence precon rejects), 1 when a precon
call fails or prints something unexpected.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DATA = ROOT / "bench" / "data" / "captaincook4d-dev"
SHORT_RECIPE = "tomatomozzarellasalad"  # the fewest steps (9) of the 12
KS_FULL = [1, 3, 5, "all"]
KS_SHORT = [1, 3, "all"]
MODES = ("imitate", "generalize")
THRESHOLD = "0.5"
CALL_TIMEOUT = 300  # seconds per precon call

# The README's figures for the 12 recipes of the development half.
README_RECIPES = frozenset({
    "blenderbananapancakes", "broccolistirfry", "capresebruschetta", "coffee",
    "dressedupmeatballs", "microwaveeggsandwich", "microwavemugpizza",
    "panfriedtofu", "ramen", "scrambledeggs", "spicytunaavocadowraps",
    "tomatomozzarellasalad"})
README_GRAPH_F1 = {1: 52.3, 3: 74.2, 5: 82.5, "all": 83.6}
README_DETECTION = {"annotated_graph": (93.9, 9.1), "always_before": (80.2, 42.0)}


class BenchError(Exception):
    code = 1


class InputError(BenchError):
    code = 2


class PreconFailed(BenchError):
    code = 1


# ----------------------------------------------------------------------------
# Data

def load_recipe(path):
    """One recipe file, validated: ids as ints, END = the largest id."""
    try:
        with open(path, encoding="utf-8") as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot read a recipe: {e}") from e
    try:
        steps = {int(k): str(v) for k, v in d["steps"].items()}
        end = max(steps)
        if 0 not in steps or len(steps) < 3:
            raise ValueError("steps must have 0 (START), END and at least one step")

        def recording(r, erroneous):
            seq = [int(s) for s in r["steps"]]
            if any(s <= 0 or s >= end or s not in steps for s in seq):
                raise ValueError(f"recording {r['recording']}: a step that is not a step id")
            if len(set(seq)) != len(seq):
                raise ValueError(f"recording {r['recording']}: a step twice")
            if not seq:
                raise ValueError(f"recording {r['recording']}: no steps")
            out = {"recording": str(r["recording"]), "steps": seq}
            if erroneous:
                out["mistake"] = bool(r["order_error"]) or bool(r["missing_step"])
                out["order_error"] = bool(r["order_error"])
                out["missing_step"] = bool(r["missing_step"])
            return out

        recipe = {
            "recipe": str(d["recipe"]),
            "steps": steps,
            "end": end,
            "edges": sorted({(int(a), int(b)) for a, b in d["edges"]}),
            "normal": [recording(r, False) for r in d["normal"]],
            "errors": [recording(r, True) for r in d["errors"]],
        }
        if not recipe["normal"]:
            raise ValueError("no normal recordings")
        if not re.fullmatch(r"[A-Za-z0-9_]+", recipe["recipe"]):
            raise ValueError(f"recipe name {recipe['recipe']!r}: letters, digits and _ only")
    except (KeyError, TypeError, ValueError) as e:
        raise InputError(f"{path}: not a recipe file of the expected form: {e}") from e
    return recipe


def load_data(data_dir, short):
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        raise InputError(f"{data_dir}: no such data directory")
    files = sorted(p for p in data_dir.glob("*.json"))
    if not files:
        raise InputError(f"{data_dir}: no recipe files (*.json)")
    if short:
        pick = [p for p in files if p.stem == SHORT_RECIPE]
        files = pick or files[:1]
    return [load_recipe(p) for p in files]


# ----------------------------------------------------------------------------
# Conversion to a precon task

def behavior(step):
    """Step id 7 -> behavior s7 (letters, digits, _; starting with a letter)."""
    return f"s{step}"


def step_of(name):
    m = re.fullmatch(r"s([0-9]+)", name)
    if not m:
        raise PreconFailed(f"unexpected behavior name {name!r} in precon's output")
    return int(m.group(1))


def demonstration(steps):
    return " ".join(f"{behavior(s)}(1)" for s in steps)


def yaml_string(text):
    # A JSON string is a valid YAML double-quoted scalar (YAML 1.2 is a
    # superset of JSON): quotes, backslashes, ':' and '#' are all safe.
    return json.dumps(text, ensure_ascii=False)


def task_yaml(recipe, recordings, title, told=None):
    """The task file: every step of the recipe in the catalogue (named by its
    description), one demonstration per recording, threshold 0.5; and the
    teacher's answers, when given."""
    lines = [
        "# Generated by scripts/captaincook_bench.py from CaptainCook4D "
        "(Peddi et al., NeurIPS 2024 D&B; MIT).",
        f"name: {yaml_string(title)}",
        f"threshold: {THRESHOLD}",
        "behaviors:",
    ]
    for s in range(1, recipe["end"]):
        if s in recipe["steps"]:
            lines.append(f"  {behavior(s)}: {{name: {yaml_string(recipe['steps'][s])}, amounts: [1]}}")
    lines.append("demonstrations:")
    for r in recordings:
        lines.append(f"  - {yaml_string(demonstration(r['steps']))}")
    return "\n".join(lines) + "\n" + (told_yaml(told) if told else "")


def told_yaml(told):
    """The told facts as the task file's keys (docs/formats.md, "Told
    facts"): told = {"preconditions": {step: [steps]}, "required": [steps],
    "alternatives": [[steps]], ...}."""
    lines = []
    if told["preconditions"]:
        lines.append("preconditions:")
        for y, needs in told["preconditions"].items():
            lines.append(f"  {behavior(y)}: [{', '.join(behavior(x) for x in sorted(needs))}]")
    for key in ("required", "optional"):
        if told.get(key):
            lines.append(f"{key}: [{', '.join(behavior(x) for x in told[key])}]")
    for key in ("alternatives", "not_alternatives"):
        if told.get(key):
            groups = ", ".join("[" + ", ".join(behavior(x) for x in g) + "]" for g in told[key])
            lines.append(f"{key}: [{groups}]")
    return "\n".join(lines) + ("\n" if lines else "")


def parse_task_yaml(text):
    """Reads back what task_yaml writes (that subset of YAML only): the
    threshold, the catalogue {step: description} and the demonstrations as
    lists of step ids. For the round-trip test."""
    catalogue, demos, threshold, section = {}, [], None, None
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if not line.startswith(" "):
            key, _, value = line.partition(":")
            section = key
            if key in ("preconditions", "required", "optional", "alternatives",
                       "not_alternatives"):
                break
            if key == "threshold":
                threshold = value.strip()
            continue
        if section == "behaviors":
            m = re.fullmatch(r"  (s[0-9]+): \{name: (\".*\"), amounts: \[1\]\}", line)
            catalogue[step_of(m.group(1))] = json.loads(m.group(2))
        elif section == "demonstrations":
            m = re.fullmatch(r"  - (\".*\")", line)
            demo = []
            for tok in json.loads(m.group(1)).split():
                mm = re.fullmatch(r"(s[0-9]+)\(1\)", tok)
                demo.append(step_of(mm.group(1)))
            demos.append(demo)
    return {"threshold": threshold, "catalogue": catalogue, "demonstrations": demos}


# ----------------------------------------------------------------------------
# Running precon

class Precon:
    def __init__(self, path, workdir):
        self.path = str(path)
        self.workdir = Path(workdir)
        self.calls = 0
        self.seconds = 0.0

    def run(self, args, what):
        """precon ARGS; its stdout. A nonzero exit raises PreconFailed."""
        cmd = [self.path] + [str(a) for a in args]
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=CALL_TIMEOUT,
                               encoding="utf-8", errors="replace")
        except FileNotFoundError as e:
            raise InputError(f"{self.path}: cannot run precon: {e.strerror}") from e
        except PermissionError as e:
            raise InputError(f"{self.path}: cannot run precon: {e.strerror}") from e
        except OSError as e:
            raise InputError(f"{self.path}: cannot run precon: {e}") from e
        except subprocess.TimeoutExpired as e:
            raise PreconFailed(f"{what}: precon took more than {CALL_TIMEOUT} s: "
                               f"{' '.join(cmd)}") from e
        finally:
            self.calls += 1
            self.seconds += time.monotonic() - t0
        if p.returncode != 0:
            err = PreconFailed(f"{what}: precon exited with {p.returncode}: {' '.join(cmd)}\n"
                               f"  {p.stderr.strip() or '(nothing on stderr)'}")
            err.returncode = p.returncode
            err.stderr = p.stderr
            raise err
        return p.stdout

    def json(self, args, what):
        out = self.run(args, what)
        try:
            return json.loads(out)
        except ValueError as e:
            raise PreconFailed(f"{what}: precon did not print JSON ({e}): {out[:200]!r}") from e

    def version(self):
        return self.run(["--version"], "precon --version").strip()

    def write(self, relpath, text):
        path = self.workdir / relpath
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path


def confidence_args(confidence):
    return [] if confidence is None else ["--confidence", confidence]


UNSUPPORTED = re.compile(r"not expected|unknown option|unrecognized|not recognized|"
                         r"no such option|not implemented|not supported", re.I)


def probe_confidence(precon, recipe, confidence):
    """None when `graph` and `check` accept --confidence C; otherwise why not
    (precon does not know the flag). A value precon rejects is bad input."""
    task = precon.write(f"probe/{recipe['recipe']}.yaml",
                        task_yaml(recipe, recipe["normal"], "probe"))
    line = precon.write("probe/check.txt", demonstration(recipe["normal"][0]["steps"]) + "\n")
    for args in (["graph", task, "--precedence", "--format", "json"],
                 ["check", task, "--file", line, "--format", "json"]):
        try:
            precon.run(args + confidence_args(confidence), "probe --confidence")
        except PreconFailed as e:
            stderr = getattr(e, "stderr", "")
            if UNSUPPORTED.search(stderr or ""):
                precon.run(args, "probe without --confidence")  # the rest works
                return (f"precon {args[0]} does not accept --confidence "
                        f"(not implemented yet?): {stderr.strip()}")
            raise InputError(f"--confidence {confidence}: precon {args[0]} rejects it:\n"
                             f"  {(stderr or '').strip()}") from e
    return None


# ----------------------------------------------------------------------------
# Graphs and metrics

def reachable_without(adj, a, b):
    """Is b reachable from a without the direct edge a -> b?"""
    stack, seen = [v for v in adj.get(a, ()) if v != b], set()
    while stack:
        u = stack.pop()
        if u == b:
            return True
        if u in seen:
            continue
        seen.add(u)
        stack.extend(adj.get(u, ()))
    return False


def transitive_reduction(rel):
    adj = {}
    for a, b in rel:
        adj.setdefault(a, set()).add(b)
    return {(a, b) for a, b in rel if not reachable_without(adj, a, b)}


def with_terminals(nodes, edges, end):
    """START (0) before every node without a predecessor, END after every
    node without a successor."""
    out = set(edges)
    has_pred = {b for _, b in edges}
    has_succ = {a for a, _ in edges}
    for n in nodes:
        if n not in has_pred:
            out.add((0, n))
        if n not in has_succ:
            out.add((n, end))
    return out


def positions_of(recordings):
    """Per recording, {step: its index}."""
    return [{s: i for i, s in enumerate(r)} for r in recordings]


def always_before(recordings):
    """(steps seen, {(x, y)}: x came first in every recording with both; they
    co-occur at least once)."""
    positions = positions_of(recordings)
    seen = sorted({s for r in recordings for s in r})
    rel = set()
    for x in seen:
        for y in seen:
            if x != y:
                both = [p for p in positions if x in p and y in p]
                if both and all(p[x] < p[y] for p in both):
                    rel.add((x, y))
    return seen, rel


def always_before_graph(recordings, end):
    """The README's "always before" task graph: over the steps seen,
    transitively reduced, with START and END."""
    seen, rel = always_before(recordings)
    return with_terminals(seen, transitive_reduction(rel), end)


def prf(learned, reference):
    """Precision, recall, F1 (in %) of two edge sets; None when undefined."""
    learned, reference = set(learned), set(reference)
    m = len(learned & reference)
    p = 100.0 * m / len(learned) if learned else None
    r = 100.0 * m / len(reference) if reference else None
    f = 100.0 * 2 * m / (len(learned) + len(reference)) if learned or reference else None
    return {"precision": p, "recall": r, "f1": f, "matched": m,
            "learned_edges": len(learned), "reference_edges": len(reference)}


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def node_steps(name, members, end):
    """A node of precon's task graph as the list of step ids it covers."""
    if name == "START":
        return [0]
    if name == "END":
        return [end]
    if members and name in members:
        parts = list(members[name])
    else:
        # A generalized behavior is `s1+s2+s3`; an instance `U#k` (not in
        # this data: no step is done twice) keeps the unit's name.
        parts = name.split("#")[0].split("+")
    if not parts:
        raise PreconFailed(f"precon's task graph has a node with no members: {name!r}")
    return [step_of(p.split("#")[0]) for p in parts]


def precon_graph_edges(graph, end):
    """Step edges of `precon graph --precedence --format json`: a unit node
    becomes the chain of its members (incoming edges to the first, outgoing
    from the last). Also what it shows: units, steps covered."""
    try:
        nodes, edges = graph["nodes"], graph["edges"]
        members = graph.get("members") or {}
        cover = {n: node_steps(n, members, end) for n in nodes}
        out = set()
        for chain in cover.values():
            out.update(zip(chain, chain[1:]))
        for a, b in edges:
            if a not in cover or b not in cover:
                raise PreconFailed(f"precon's task graph has an edge to an unlisted node: {a} -> {b}")
            out.add((cover[a][-1], cover[b][0]))
    except (KeyError, TypeError, ValueError) as e:
        raise PreconFailed(f"precon's task graph is not {{nodes, edges}}: {e}") from e
    out = {(a, b) for a, b in out if a != b}
    units = sorted(n for n, c in cover.items() if len(c) > 1)
    steps = sorted({s for c in cover.values() for s in c} - {0, end})
    return out, {"units": units, "steps": steps,
                 "reduced": transitive_reduction(out) == out}


def measure_graphs(recipes, ks, precon, confidences):
    """Measurement 1. {setting: {k: {"recipes": {...}, macro averages}}}."""
    results = {"always_before": {}}
    for c in confidences:
        results[setting_name(None, c)] = {}
    for k in ks:
        per = {name: {} for name in results}
        for recipe in recipes:
            n = len(recipe["normal"]) if k == "all" else min(k, len(recipe["normal"]))
            train = recipe["normal"][:n]
            ref = set(recipe["edges"])
            end = recipe["end"]
            ab = prf(always_before_graph([r["steps"] for r in train], end), ref)
            ab["k"] = n
            per["always_before"][recipe["recipe"]] = ab
            if precon is None:
                continue
            task = precon.write(f"{recipe['recipe']}/graph_k{k}.yaml",
                                task_yaml(recipe, train, f"{recipe['recipe']}, first {n} normal recordings"))
            seen = {s for r in train for s in r["steps"]}
            for c in confidences:
                graph = precon.json(["graph", task, "--precedence", "--format", "json"]
                                    + confidence_args(c),
                                    f"{recipe['recipe']}, k = {k}: precon graph")
                edges, shown = precon_graph_edges(graph, end)
                m = prf(edges, ref)
                m["k"] = n
                m["units"] = shown["units"]
                m["not_in_graph"] = sorted(seen - set(shown["steps"]))
                m["reduced"] = shown["reduced"]
                per[setting_name(None, c)][recipe["recipe"]] = m
        for name, rs in per.items():
            if rs:
                results[name][k] = {
                    "precision": mean(r["precision"] for r in rs.values()),
                    "recall": mean(r["recall"] for r in rs.values()),
                    "f1": mean(r["f1"] for r in rs.values()),
                    "recipes": rs,
                }
    return {name: r for name, r in results.items() if r}


def setting_name(mode, confidence):
    name = "precon" if mode is None else f"precon {mode}"
    return name if confidence is None else f"{name} --confidence {confidence}"


# ----------------------------------------------------------------------------
# Mistake detection

def check_items(recipe):
    """(training recordings, checked recording, is normal) for every recording."""
    normal = recipe["normal"]
    for i, r in enumerate(normal):
        yield normal[:i] + normal[i + 1:], r, True
    for r in recipe["errors"]:
        yield normal, r, False


def annotated_predecessors(recipe):
    """The annotated graph's predecessors of each step, over the steps that
    some recording of the recipe contains: a step nobody did
    (dressedupmeatballs 5 and 8) is left out and its edges bridged (7 -> 8 ->
    5 -> 14 becomes 7 -> 14). START is no constraint."""
    done = {s for r in recipe["normal"] + recipe["errors"] for s in r["steps"]}
    preds = {}
    for a, b in recipe["edges"]:
        preds.setdefault(b, set()).add(a)

    def effective(s, visiting):
        out = set()
        for p in preds.get(s, ()):
            if p == 0 or p in visiting:
                continue
            if p in done:
                out.add(p)
            else:
                out |= effective(p, visiting | {p})
        return out

    return {s: effective(s, {s}) for s in done}, done


def annotated_flag(preds, required, steps):
    """Flag a step whose predecessors were not all done before it, or a
    finished recording that lacks a step."""
    done = set()
    for s in steps:
        if preds.get(s, set()) - done:
            return True
        done.add(s)
    return bool(required - done)


def always_before_flag(train, steps, keep=lambda pair: True):
    """Flag a pair done against "always before" (of the pairs `keep` keeps),
    or a step seen in every training recording missing."""
    _, rel = always_before(train)
    required = set(train[0]).intersection(*train[1:]) if train else set()
    pos = {s: i for i, s in enumerate(steps)}
    if any(x in pos and y in pos and pos[y] < pos[x] for x, y in rel if keep((x, y))):
        return True
    return bool(required - set(pos))


def detection_metrics(outcomes):
    """outcomes: [(flagged, mistake, normal)] -> pooled metrics in %."""
    tp = sum(1 for f, m, _ in outcomes if f and m)
    fp = sum(1 for f, m, _ in outcomes if f and not m)
    fn = sum(1 for f, m, _ in outcomes if not f and m)
    normal = [f for f, _, n in outcomes if n]
    return {
        "precision": 100.0 * tp / (tp + fp) if tp + fp else None,
        "recall": 100.0 * tp / (tp + fn) if tp + fn else None,
        "f1": 100.0 * 2 * tp / (2 * tp + fp + fn) if tp + fp + fn else None,
        "false_alarm_rate": 100.0 * sum(normal) / len(normal) if normal else None,
        "tp": tp, "fp": fp, "fn": fn, "tn": len(outcomes) - tp - fp - fn,
        "flagged_normal": sum(normal), "normal": len(normal), "recordings": len(outcomes),
    }


def detect_baselines(recipes):
    out = {}
    for name in ("annotated_graph", "always_before"):
        pooled, per = [], {}
        for recipe in recipes:
            preds, required = annotated_predecessors(recipe)
            rows = []
            for train, r, is_normal in check_items(recipe):
                if name == "annotated_graph":
                    flagged = annotated_flag(preds, required, r["steps"])
                else:
                    flagged = always_before_flag([t["steps"] for t in train], r["steps"])
                rows.append((flagged, r.get("mistake", False), is_normal))
            pooled += rows
            per[recipe["recipe"]] = detection_metrics(rows)
        out[name] = dict(detection_metrics(pooled), recipes=per)
    return out


def check_reports(precon, task, recordings, mode, confidence, what):
    """precon check --file: {recording: report}."""
    lines = precon.write(task.with_suffix(".txt").relative_to(precon.workdir),
                         "".join(demonstration(r["steps"]) + "\n" for r in recordings))
    reports = precon.json(["check", task, "--file", lines, "--mode", mode, "--format", "json"]
                          + confidence_args(confidence), what)
    if isinstance(reports, dict):
        reports = [reports]
    if not isinstance(reports, list) or len(reports) != len(recordings):
        raise PreconFailed(f"{what}: expected {len(recordings)} reports, got "
                           f"{len(reports) if isinstance(reports, list) else type(reports).__name__}")
    out = {}
    for i, (rep, r) in enumerate(zip(reports, recordings)):
        line = rep.get("line", i + 1) if isinstance(rep, dict) else None
        if not isinstance(rep, dict) or "ok" not in rep or line != i + 1:
            raise PreconFailed(f"{what}: report {i + 1} has no `ok` or the wrong `line`: {rep!r:.200}")
        out[r["recording"]] = rep
    return out


def detect_precon(recipes, precon, mode, confidence, told_of=None, told_tag=""):
    pooled, per, flagged_at = [], {}, {}
    for recipe in recipes:
        name = recipe["recipe"]
        told = (told_of or {}).get(name)
        tag = ("" if confidence is None else f"_c{confidence}") + told_tag
        reports = {}
        for i, r in enumerate(recipe["normal"]):
            train = recipe["normal"][:i] + recipe["normal"][i + 1:]
            task = precon.write(f"{name}/check_without_{r['recording']}{tag}_{mode}.yaml",
                                task_yaml(recipe, train, f"{name}, normal recordings but {r['recording']}", told))
            reports.update(check_reports(precon, task, [r], mode, confidence,
                                         f"{name}, {r['recording']} left out: precon check --mode {mode}"))
        if recipe["errors"]:
            task = precon.write(f"{name}/check_errors{tag}_{mode}.yaml",
                                task_yaml(recipe, recipe["normal"], f"{name}, all normal recordings", told))
            reports.update(check_reports(precon, task, recipe["errors"], mode, confidence,
                                         f"{name}, erroneous recordings: precon check --mode {mode}"))
        rows = []
        for _, r, is_normal in check_items(recipe):
            rep = reports[r["recording"]]
            flagged = rep["ok"] is False
            rows.append((flagged, r.get("mistake", False), is_normal))
            if flagged and is_normal:
                flagged_at.setdefault(name, []).append(
                    {"recording": r["recording"], "first_error": rep.get("first_error"),
                     "why": summarize_report(rep)})
        pooled += rows
        per[name] = detection_metrics(rows)
    return dict(detection_metrics(pooled), recipes=per, false_alarms=flagged_at)


def summarize_report(rep):
    """A few words on why a report is not ok (for the false alarms list)."""
    why = []
    for b in rep.get("broken", []) or []:
        why.append(f"{b.get('kind')}: {b.get('constraint')}")
    if rep.get("missing"):
        why.append("missing " + " ".join(map(str, rep["missing"])))
    if rep.get("extra"):
        why.append("extra " + " ".join(str(e.get("instance")) for e in rep["extra"]))
    if rep.get("leaves"):
        why.append(f"leaves: {rep['leaves']}" if not isinstance(rep["leaves"], dict)
                   else "leaves: " + str(rep["leaves"].get("message", rep["leaves"])))
    if not why and rep.get("complete") is False:
        why.append("not complete")
    return "; ".join(why)[:300]


# ----------------------------------------------------------------------------
# The simulated teacher (issue 31)

ANSWER_COUNTS = [0, 1, 2, 3, 5, 8, "all"]
MAX_QUESTIONS = 200  # a recipe has at most 2 questions per step


def teacher_answer(question, preds, annotated, recordings=()):
    """The annotation's answer to one of precon's questions: "what must be
    done before Y?" is Y's annotated direct predecessors (START left out,
    steps nobody did bridged); "is Y needed every time?" is yes for a step
    of the annotated graph; "are L and M alternatives?" is no when two of
    them are steps of the annotated graph done together in one of the
    recipe's `recordings` (the annotation has no choices, so it never says
    yes). None: the annotation cannot say (skip)."""
    y = step_of(question["behavior"])
    if question["kind"] == "preconditions":
        return ("preconditions", y, sorted(preds.get(y, set())))
    if question["kind"] == "required":
        return ("required", y, y in annotated)
    if question["kind"] == "alternatives":
        options = [step_of(o["behavior"]) for o in question["options"]]
        known = [o for o in options if o in annotated]
        for r in recordings:
            if len(set(known) & set(r["steps"])) >= 2:
                return ("not_alternatives", y, options)
    return None


def question_key(q):
    """A question once: its kind, behavior and (alternatives) options."""
    return (q["kind"], q["behavior"], tuple(o["behavior"] for o in q.get("options", [])))


def answer_key(answer):
    """The question_key of the question an answer answers."""
    kind, y, value = answer
    if kind == "not_alternatives":
        return ("alternatives", behavior(y), tuple(behavior(o) for o in value))
    return (kind, behavior(y), ())


def new_told():
    return {"preconditions": {}, "required": [], "optional": [], "alternatives": [],
            "not_alternatives": []}


def add_answer(told, answer):
    kind, y, value = answer
    if kind == "preconditions":
        told["preconditions"][y] = value
    elif kind in ("alternatives", "not_alternatives"):
        told[kind].append(value)
    else:
        told["required" if value else "optional"].append(y)


def ask_teacher(precon, recipe, train, tag, limit):
    """Asks precon's questions in its order and answers them from the
    annotation, one at a time, up to `limit` answers (None: all it asks).
    The told facts after each answer: [told after 0, after 1, ...]."""
    preds, annotated = annotated_predecessors(recipe)
    told = new_told()
    history = [json.loads(json.dumps(told))]
    skipped = set()
    while limit is None or len(history) - 1 < limit:
        if len(history) > MAX_QUESTIONS:
            raise PreconFailed(f"{recipe['recipe']}: precon asked more than {MAX_QUESTIONS} questions")
        task = precon.write(f"{recipe['recipe']}/ask_{tag}_{len(history) - 1}.yaml",
                            task_yaml(recipe, train, f"{recipe['recipe']}, asking", told))
        questions = precon.json(["ask", task, "--format", "json"],
                                f"{recipe['recipe']}: precon ask")
        answer = None
        for q in questions:
            key = question_key(q)
            if key in skipped:
                continue
            answer = teacher_answer(q, preds, annotated, recipe["normal"])
            if answer is not None:
                break
            skipped.add(key)
        if answer is None:
            break
        add_answer(told, answer)
        history.append(json.loads(json.dumps(told)))
    return history


def told_after(history, n):
    return history[-1] if n == "all" or n >= len(history) else history[n]


def measure_teacher(recipes, ks, precon, counts):
    """Task-graph F1 after n answers (per k), and mistake detection after n
    answers (the answers asked by the model of all normal recordings)."""
    graph = {}
    asked = {}
    for k in ks:
        graph[k] = {}
        per_recipe = {}
        for recipe in recipes:
            n = len(recipe["normal"]) if k == "all" else min(k, len(recipe["normal"]))
            train = recipe["normal"][:n]
            history = ask_teacher(precon, recipe, train, f"k{k}", None)
            asked.setdefault(k, {})[recipe["recipe"]] = len(history) - 1
            per_recipe[recipe["recipe"]] = (train, history)
        for c in counts:
            rows = {}
            for recipe in recipes:
                train, history = per_recipe[recipe["recipe"]]
                told = told_after(history, c)
                task = precon.write(f"{recipe['recipe']}/graph_k{k}_told{c}.yaml",
                                    task_yaml(recipe, train, f"{recipe['recipe']}", told))
                g = precon.json(["graph", task, "--precedence", "--format", "json"],
                                f"{recipe['recipe']}, k = {k}, {c} answers: precon graph")
                edges, _ = precon_graph_edges(g, recipe["end"])
                m = prf(edges, set(recipe["edges"]))
                m["answers"] = sum(len(v) if isinstance(v, (list, dict)) else 0 for v in told.values())
                rows[recipe["recipe"]] = m
            graph[k][c] = {"f1": mean(r["f1"] for r in rows.values()),
                           "precision": mean(r["precision"] for r in rows.values()),
                           "recall": mean(r["recall"] for r in rows.values()),
                           "answers": mean(r["answers"] for r in rows.values()),
                           "recipes": rows}
    detection = {}
    histories = {r["recipe"]: ask_teacher(precon, r, r["normal"], "detect", None) for r in recipes}
    for c in counts:
        told_of = {name: told_after(h, c) for name, h in histories.items()}
        detection[c] = detect_precon(recipes, precon, "generalize", None, told_of, f"_told{c}")
    return {"graph": graph, "detection": detection, "asked": asked}



# ----------------------------------------------------------------------------
# The oracle order: the ceiling of any ranking of precon's questions

ORACLE_COUNTS = [0, 1, 2, 3, 5, 8]


def teacher_options(questions, preds, annotated, answered, recordings=()):
    """The answers the teacher can give to precon's questions (the ones it
    would skip left out, each question once), in precon's order."""
    out, seen = [], set(answered)
    for q in questions:
        key = question_key(q)
        if key in seen:
            continue
        seen.add(key)
        answer = teacher_answer(q, preds, annotated, recordings)
        if answer is not None:
            out.append(answer)
    return out


def told_graph_f1(precon, recipe, train, told, relpath, what):
    """The task graph's F1 against the annotation, learned from `train` with
    the told facts `told`."""
    task = precon.write(relpath, task_yaml(recipe, train, recipe["recipe"], told))
    g = precon.json(["graph", task, "--precedence", "--format", "json"], what)
    edges, _ = precon_graph_edges(g, recipe["end"])
    return prf(edges, set(recipe["edges"]))["f1"]


def oracle_teacher(precon, recipe, train, tag, limit):
    """The same teacher and the same questions as ask_teacher, in the order
    an oracle that knows the annotated graph picks: after each answer, the
    question whose answer raises the task graph's F1 most (ties: precon's
    order), up to `limit` answers. Greedy, so a lower bound on the best
    order's F1 after n answers: [F1 after 0, after 1, ...]."""
    preds, annotated = annotated_predecessors(recipe)
    name = recipe["recipe"]
    told = new_told()
    answered = set()
    f1 = told_graph_f1(precon, recipe, train, told, f"{name}/oracle_{tag}_0.yaml",
                       f"{name}: precon graph (oracle, no answers)")
    curve = [f1]
    while len(curve) - 1 < limit:
        task = precon.write(f"{name}/oracle_{tag}_ask.yaml", task_yaml(recipe, train, name, told))
        questions = precon.json(["ask", task, "--format", "json"], f"{name}: precon ask (oracle)")
        best = None
        for i, answer in enumerate(teacher_options(questions, preds, annotated, answered,
                                                   recipe["normal"])):
            trial = json.loads(json.dumps(told))
            add_answer(trial, answer)
            f = told_graph_f1(precon, recipe, train, trial, f"{name}/oracle_{tag}_try.yaml",
                              f"{name}: precon graph (oracle, trying an answer)")
            if best is None or f > best[0] + 1e-9:
                best = (f, answer, trial)
        if best is None:
            break
        curve.append(best[0])
        told = best[2]
        answered.add(answer_key(best[1]))
    return curve


def curve_at(curve, n):
    return curve[min(n, len(curve) - 1)]


def measure_oracle(recipes, ks, precon, counts):
    """Task-graph F1 after n answers per recipe in the oracle's order, per k:
    {k: {n: {"f1", "answers", "recipes": {recipe: F1}}}}."""
    out = {}
    for k in ks:
        curves = {}
        for recipe in recipes:
            n = len(recipe["normal"]) if k == "all" else min(k, len(recipe["normal"]))
            curves[recipe["recipe"]] = oracle_teacher(precon, recipe, recipe["normal"][:n],
                                                      f"k{k}", max(counts))
        out[k] = {c: {"f1": mean(curve_at(v, c) for v in curves.values()),
                      "answers": mean(min(c, len(v) - 1) for v in curves.values()),
                      "recipes": {r: curve_at(v, c) for r, v in curves.items()}}
                  for c in counts}
    return out

# ----------------------------------------------------------------------------
# Output

def fmt(v, width=5):
    return f"{v:{width}.1f}" if isinstance(v, (int, float)) else f"{'n/a':>{width}}"


def readme_check(value, expected):
    if expected is None:
        return ""
    return "ok" if value is not None and round(value, 1) == expected else f"DIFFERS (README {expected})"


def text_report(res):
    out = []
    meta = res["data"]
    out.append(f"CaptainCook4D dev half: {meta['recipes']} recipe(s), {meta['normal']} normal and "
               f"{meta['erroneous']} erroneous recordings ({meta['mistakes']} with an order or "
               f"missing-step mistake)")
    out.append(f"precon: {res.get('precon', {}).get('version', 'not run')}")
    for s in res.get("skipped", []):
        out.append(f"skipped: {s}")
    out.append("")
    out.append(f"1. Task graph: macro average over {meta['recipes']} recipe(s), %, "
               f"START/END edges included")
    g = res["graph"]
    names = [n for n in g if n != "always_before"] + ["always_before"]
    out.append(f"  {'k':>4}  {'learner':<34} {'P':>5} {'R':>5} {'F1':>5}  README F1")
    for k in res["ks"]:
        for n in names:
            row = g[n].get(str(k)) or g[n].get(k)
            if row is None:
                continue
            label = "always before (baseline)" if n == "always_before" else n
            check = readme_check(row["f1"], res["readme"]["graph_f1"].get(str(k))) \
                if n == "always_before" else ""
            out.append(f"  {str(k):>4}  {label:<34} {fmt(row['precision'])} {fmt(row['recall'])} "
                       f"{fmt(row['f1'])}  {check}")
    out.append("")
    out.append(f"2. Mistake detection: pooled over all {meta['normal'] + meta['erroneous']} recordings "
               f"of {meta['recipes']} recipe(s), %")
    out.append(f"  {'learner':<44} {'P':>5} {'R':>5} {'F1':>5} {'FA':>5}  "
               f"{'TP':>3} {'FP':>3} {'FN':>3}  README F1 / FA")
    d = res["detection"]
    for n, row in d.items():
        label = {"annotated_graph": "annotated graph (baseline)",
                 "always_before": "always before, all-seen required (baseline)"}.get(n, n)
        exp = res["readme"]["detection"].get(n)
        check = ""
        if exp:
            ok = readme_check(row["f1"], exp[0]) == "ok" and readme_check(row["false_alarm_rate"], exp[1]) == "ok"
            check = "ok" if ok else f"DIFFERS (README {exp[0]} / {exp[1]})"
        out.append(f"  {label:<44} {fmt(row['precision'])} {fmt(row['recall'])} {fmt(row['f1'])} "
                   f"{fmt(row['false_alarm_rate'])}  {row['tp']:>3} {row['fp']:>3} {row['fn']:>3}  {check}")
    out.append("  (FA: false alarms, the % of normal recordings flagged; a mistake = order_error or "
               "missing_step)")
    if not res["readme"]["comparable"]:
        out.append("  (README figures not compared: not the 12 recipes of the development half)")
    t = res.get("teacher")
    if t:
        out.append("")
        out.append("3. With a simulated teacher (the annotation answers precon's questions in its order):")
        out.append("   task-graph F1 after n answers per recipe (mean answers given in brackets when fewer)")
        out.append(f"  {'k':>4}  " + " ".join(f"{str(c):>12}" for c in ANSWER_COUNTS))
        for k in res["ks"]:
            row = t["graph"][str(k)]
            cells = []
            for c in ANSWER_COUNTS:
                r = row[str(c)]
                cells.append(f"{fmt(r['f1'])} ({r['answers']:4.1f})")
            out.append(f"  {str(k):>4}  " + " ".join(f"{c:>12}" for c in cells))
        if t.get("oracle"):
            out += oracle_text(res["ks"], t)
        out.append("   mistake detection (generalize, default confidence) after n answers:")
        out.append(f"  {'answers':>8} {'P':>5} {'R':>5} {'F1':>5} {'FA':>5}   TP  FP  FN")
        for c in ANSWER_COUNTS:
            r = t["detection"][str(c)]
            out.append(f"  {str(c):>8} {fmt(r['precision'])} {fmt(r['recall'])} {fmt(r['f1'])} "
                       f"{fmt(r['false_alarm_rate'])}  {r['tp']:>3} {r['fp']:>3} {r['fn']:>3}")
    notes = res.get("notes", [])
    if notes:
        out.append("")
        out.append("Notes on precon's output:")
        out += [f"  - {n}" for n in notes]
    out.append("")
    out.append(f"{res['run']['precon_calls']} precon calls, {res['run']['precon_seconds']:.1f} s in precon, "
               f"{res['run']['seconds']:.1f} s in all")
    return "\n".join(out) + "\n"


def oracle_text(ks, teacher):
    """The oracle's order against precon's, per k: F1 after n answers."""
    out = ["   the same teacher in the oracle's order (greedy by true F1 gain), against precon's order:",
           f"  {'k':>4}  " + " ".join(f"{str(c):>13}" for c in ORACLE_COUNTS) + "   (precon / oracle)"]
    for k in ks:
        ours, best = teacher["graph"][str(k)], teacher["oracle"][str(k)]
        out.append(f"  {str(k):>4}  " + " ".join(
            f"{fmt(ours[str(c)]['f1'])}/{fmt(best[str(c)]['f1'])}".rjust(13) for c in ORACLE_COUNTS))
    return out


def oracle_markdown(ks, teacher):
    out = ["", "The same teacher and questions in the order an oracle that knows the annotated "
               "graph picks (greedy: after each answer, the question whose answer raises the "
               "task-graph F1 most): precon's order / the oracle's, task-graph F1 after n answers "
               "per recipe (%):", "",
           "| k | " + " | ".join(f"{c} answers" for c in ORACLE_COUNTS) + " |",
           "|---|" + "---|" * len(ORACLE_COUNTS)]
    for k in ks:
        ours, best = teacher["graph"][str(k)], teacher["oracle"][str(k)]
        out.append(f"| {k} | " + " | ".join(
            f"{fmt(ours[str(c)]['f1'], 0)} / {fmt(best[str(c)]['f1'], 0)}" for c in ORACLE_COUNTS)
            + " |")
    return out


def markdown_report(res):
    meta = res["data"]
    g, d = res["graph"], res["detection"]
    names = [n for n in g if n != "always_before"] + ["always_before"]
    label = {"always_before": "always before (baseline)"}
    out = [f"Task graph (macro average over {meta['recipes']} recipes; F1, with precision / recall; %):",
           "",
           "| k | " + " | ".join(label.get(n, n) for n in names) + " |",
           "|---|" + "---|" * len(names)]
    for k in res["ks"]:
        cells = []
        for n in names:
            row = g[n].get(str(k))
            cells.append("" if row is None else
                         f"{fmt(row['f1'], 0)} ({fmt(row['precision'], 0)} / {fmt(row['recall'], 0)})")
        out.append(f"| {k} | " + " | ".join(cells) + " |")
    out += ["", f"Mistake detection (pooled over all {meta['normal'] + meta['erroneous']} recordings "
                f"of {meta['recipes']} recipes; %):", "",
            "| learner | precision | recall | F1 | false alarms |", "|---|---|---|---|---|"]
    dl = {"annotated_graph": "annotated task graph (baseline)",
          "always_before": "always before, all-seen steps required (baseline)"}
    for n, row in d.items():
        out.append(f"| {dl.get(n, n)} | {fmt(row['precision'], 0)} | {fmt(row['recall'], 0)} | "
                   f"{fmt(row['f1'], 0)} | {fmt(row['false_alarm_rate'], 0)} "
                   f"({row['flagged_normal']}/{row['normal']}) |")
    t = res.get("teacher")
    if t:
        counts = [str(c) for c in ANSWER_COUNTS]
        out += ["", "With the simulated teacher: task-graph F1 after n answers per recipe "
                    "(mean answers given, when fewer than n; %):", "",
                "| k | " + " | ".join(f"{c} answers" for c in counts) + " |",
                "|---|" + "---|" * len(counts)]
        for k in res["ks"]:
            row = t["graph"][str(k)]
            out.append(f"| {k} | " + " | ".join(
                fmt(row[c]["f1"], 0) + ("" if c == "all" or row[c]["answers"] >= float(c)
                                        else f" ({row[c]['answers']:.1f})")
                + (f" ({row[c]['answers']:.1f})" if c == "all" else "")
                for c in counts) + " |")
        if t.get("oracle"):
            out += oracle_markdown(res["ks"], t)
        out += ["", "Mistake detection (`check --mode generalize`, default confidence) after n "
                    "answers per recipe (asked by the model of all correct recordings; %):", "",
                "| answers | precision | recall | F1 | false alarms |", "|---|---|---|---|---|"]
        for c in counts:
            row = t["detection"][c]
            out.append(f"| {c} | {fmt(row['precision'], 0)} | {fmt(row['recall'], 0)} | "
                       f"{fmt(row['f1'], 0)} | {fmt(row['false_alarm_rate'], 0)} "
                       f"({row['flagged_normal']}/{row['normal']}) |")
    last = str(res["ks"][-1])
    out += ["", f"Task graph F1 per recipe at k = {last}:", "",
            "| recipe | " + " | ".join(label.get(n, n) for n in names) + " |",
            "|---|" + "---|" * len(names)]
    for recipe in sorted(g["always_before"][last]["recipes"]):
        out.append(f"| {recipe} | " + " | ".join(
            fmt(g[n][last]["recipes"][recipe]["f1"], 0) if last in g[n] else "" for n in names) + " |")
    return "\n".join(out) + "\n"


def plot_data(res):
    out = ["# label false_alarm_rate recall  (mistake detection, %; scripts/captaincook_bench.py)"]
    for n, row in res["detection"].items():
        lab = re.sub(r"[^A-Za-z0-9_.]+", "_", n.replace("precon ", "precon_")).strip("_")
        out.append(f"{lab} {fmt(row['false_alarm_rate'], 0).strip()} {fmt(row['recall'], 0).strip()}")
    return "\n".join(out) + "\n"


def write_output(path, text):
    """Replaces `path` with `text` atomically and durably: a temporary file in
    the same directory, flushed and synced, renamed over it; never half
    written."""
    path = Path(path)
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or ".")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
        tmp = None
        dir_fd = os.open(path.parent or ".", os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError as e:
        raise InputError(f"{path}: cannot write: {e.strerror or e}") from e
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def keys_as_strings(obj):
    if isinstance(obj, dict):
        return {str(k): keys_as_strings(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [keys_as_strings(v) for v in obj]
    return obj


# ----------------------------------------------------------------------------

def collect_notes(res):
    """What precon's output showed that a reader of the figures should know."""
    notes = []
    for n, per_k in res["graph"].items():
        if n == "always_before":
            continue
        for k, row in per_k.items():
            missing = {r: m["not_in_graph"] for r, m in row["recipes"].items() if m["not_in_graph"]}
            units = {r: m["units"] for r, m in row["recipes"].items() if m["units"]}
            unreduced = [r for r, m in row["recipes"].items() if not m["reduced"]]
            if missing:
                total = sum(len(v) for v in missing.values())
                notes.append(f"{n}, k = {k}: {total} step(s) seen in training missing from the graph "
                             f"(relevance threshold 0.5) in {len(missing)} recipe(s)")
            if units:
                total = sum(len(v) for v in units.values())
                example = next(iter(units.values()))[0]
                notes.append(f"{n}, k = {k}: {total} generalized behavior(s) (e.g. {example}) in "
                             f"{len(units)} recipe(s), expanded into chains")
            if unreduced:
                notes.append(f"{n}, k = {k}: the expanded graph is not transitively reduced in "
                             f"{', '.join(unreduced)}")
    return notes


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="precon on CaptainCook4D (development half): task graphs and mistake detection.")
    ap.add_argument("--precon", required=True, help="the precon binary")
    ap.add_argument("--data", default=str(DEFAULT_DATA), help="the recipe files (default %(default)s)")
    ap.add_argument("--short", action="store_true",
                    help=f"one recipe ({SHORT_RECIPE}), k = 1, 3, all: for CI")
    ap.add_argument("--confidence", nargs="+", default=[], metavar="C",
                    help="also run precon with --confidence C (each C given)")
    ap.add_argument("--modes", nargs="+", default=list(MODES), choices=MODES,
                    help="precon check modes (default: both)")
    ap.add_argument("--json", metavar="OUT.json", help="write every figure, per recipe too")
    ap.add_argument("--markdown", metavar="OUT.md", help="write the tables as Markdown")
    ap.add_argument("--plot-data", metavar="OUT.dat",
                    help="write label, false-alarm rate, recall (for scripts/plot_learning.sh)")
    ap.add_argument("--no-teacher", action="store_true",
                    help="leave out measurement 3, the simulated teacher")
    ap.add_argument("--oracle-order", action="store_true",
                    help="also measure the ceiling of any ranking of precon's questions: the same "
                         "teacher answering them in the order an oracle that knows the annotated "
                         "graph picks (greedy by F1 gain); with the teacher only")
    ap.add_argument("--workdir", help="keep the generated task files here (default: a temporary "
                                      "directory, removed at the end)")
    args = ap.parse_args(argv)
    if args.oracle_order and args.no_teacher:
        ap.error("--oracle-order measures the teacher's questions: not with --no-teacher")
    t0 = time.monotonic()

    binary = Path(args.precon)
    if not binary.is_file() or not os.access(binary, os.X_OK):
        raise InputError(f"{binary}: no such executable (build precon first, or give --precon PATH)")
    recipes = load_data(args.data, args.short)
    ks = KS_SHORT if args.short else KS_FULL

    if args.workdir:
        workdir = Path(args.workdir)
        try:
            workdir.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise InputError(f"{workdir}: cannot create the work directory: {e.strerror}") from e
        cleanup = False
    else:
        workdir = Path(tempfile.mkdtemp(prefix="captaincook-bench-"))
        cleanup = True
    try:
        precon = Precon(binary.resolve(), workdir)
        version = precon.version()
        confidences, skipped = [None], []
        for c in dict.fromkeys(args.confidence):
            why = probe_confidence(precon, recipes[0], c)
            if why:
                print(f"captaincook_bench: skipping --confidence {c}: {why}", file=sys.stderr)
                skipped.append(f"--confidence {c}: {why}")
            else:
                confidences.append(c)

        graph = measure_graphs(recipes, ks, precon, confidences)
        detection = {}
        for c in confidences:
            for mode in args.modes:
                detection[setting_name(mode, c)] = detect_precon(recipes, precon, mode, c)
        detection.update(detect_baselines(recipes))
        teacher = None if args.no_teacher else measure_teacher(recipes, ks, precon, ANSWER_COUNTS)
        if teacher is not None and args.oracle_order:
            teacher["oracle"] = measure_oracle(recipes, ks, precon, ORACLE_COUNTS)
    finally:
        if cleanup:
            shutil.rmtree(workdir, ignore_errors=True)

    names = {r["recipe"] for r in recipes}
    comparable = names == README_RECIPES and not args.short
    res = {
        "benchmark": "CaptainCook4D development half (Peddi et al., NeurIPS 2024 D&B; MIT)",
        "data": {"dir": str(args.data), "recipes": len(recipes),
                 "recipe_names": sorted(names),
                 "normal": sum(len(r["normal"]) for r in recipes),
                 "erroneous": sum(len(r["errors"]) for r in recipes),
                 "mistakes": sum(e["mistake"] for r in recipes for e in r["errors"])},
        "precon": {"binary": str(binary), "version": version, "threshold": THRESHOLD,
                   "confidences": [c for c in confidences if c is not None], "modes": args.modes},
        "skipped": skipped,
        "ks": ks,
        "graph": keys_as_strings(graph),
        "detection": detection,
        "teacher": keys_as_strings(teacher) if teacher else None,
        "readme": {"comparable": comparable,
                   "graph_f1": {str(k): v for k, v in README_GRAPH_F1.items()} if comparable else {},
                   "detection": {k: list(v) for k, v in README_DETECTION.items()} if comparable else {}},
        "metrics": "percent; task graph: per recipe, then the mean over recipes (macro); "
                   "mistake detection: pooled over all recordings of all recipes",
    }
    res["notes"] = collect_notes(res)
    res["run"] = {"seconds": time.monotonic() - t0, "precon_calls": precon.calls,
                  "precon_seconds": precon.seconds}
    if comparable:
        diffs = [r for r in text_report(res).splitlines() if "DIFFERS" in r and "baseline" in r]
        for line in diffs:
            print(f"captaincook_bench: warning: a baseline does not reproduce the README:{line}",
                  file=sys.stderr)
    # The files first: a file that cannot be written fails before stdout.
    if args.json:
        write_output(args.json, json.dumps(res, indent=1, ensure_ascii=False) + "\n")
    if args.markdown:
        write_output(args.markdown, markdown_report(res))
    if args.plot_data:
        write_output(args.plot_data, plot_data(res))
    sys.stdout.write(text_report(res))
    return 0


def entry():
    try:
        return main()
    except BenchError as e:
        print(f"captaincook_bench: {e}", file=sys.stderr)
        return e.code
    except KeyboardInterrupt:
        print("captaincook_bench: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(entry())
