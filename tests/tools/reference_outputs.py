#!/usr/bin/env python3
"""Independent reference computation of the thesis experiments.

For every scenario of ../shared/thesis/scenarios.yaml this script computes,
with the algorithm of Browne & Nicolescu (2012), Chapter 3 / Section 3.4:
  * the set of all execution sequences possible without a helper (every
    tie-break of the "imitate" loop is enumerated), and
  * the sequence(s) produced with the scenario's helper events,
writes them to tests/data/thesis_expected.yaml and prints a table comparing
them with what the thesis printed.  CI does not run this script; it only
documents how the expected data was derived.

Usage: python3 tests/tools/reference_outputs.py [scenarios.yaml] [output.yaml]
"""
import json
import sys
from collections import Counter
from decimal import Decimal
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT.parent / "shared" / "thesis" / "scenarios.yaml"
OUTPUT = ROOT / "tests" / "data" / "thesis_expected.yaml"


def parse_step(text):
    """'F(2.5)' -> ('F', Fraction(5, 2)); bare 'a' -> ('a', 1)."""
    ident, _, amount = text.strip().rstrip(")").partition("(")
    return ident.strip(), Fraction(amount.strip() or 1)


def fmt(amount):
    if amount.denominator == 1:
        return str(amount.numerator)
    return str(Decimal(amount.numerator) / Decimal(amount.denominator))


def show(steps):
    return " ".join(f"{b}({fmt(a)})" for b, a in steps)


def decompose(total, amounts):
    """Fewest allowed amounts summing exactly to total, larger first (DP)."""
    amounts = tuple(sorted(set(amounts), reverse=True))

    @lru_cache(maxsize=None)
    def best(t):
        if t == 0:
            return ()
        candidates = [tuple(sorted((a,) + best(t - a), reverse=True))
                      for a in amounts if a <= t and best(t - a) is not None]
        return min(candidates, key=lambda c: (len(c), [-x for x in c]), default=None)

    result = best(total)
    if result is None:
        raise ValueError(f"{fmt(total)} cannot be made from {amounts}")
    return result


class Model:
    """Demonstrations normalized into units (Section 3.3 generalizations)."""

    def __init__(self, demonstrations, catalogue, threshold):
        raw = [[parse_step(s) for s in d.split()] for d in demonstrations]
        if catalogue is None:   # worked examples: amounts seen per primitive step
            self.allowed = {}
            for b, a in (step for demo in raw for step in demo):
                self.allowed.setdefault(b, set()).add(a)
        else:
            self.allowed = {b: {Fraction(str(a)) for a in e["amounts"]}
                            for b, e in catalogue.items()}
        seen = {b for demo in raw for b, _ in demo}
        assert seen <= set(self.allowed), f"unknown behaviors {seen - set(self.allowed)}"
        # Relevance: strictly fewer than threshold of the demonstrations -> removed.
        n = len(raw)
        presence = Counter(b for demo in raw for b in {b for b, _ in demo})
        self.removed = sorted(b for b in seen if Fraction(presence[b], n) < threshold)
        self.kept = seen - set(self.removed)
        # Repeats: consecutive steps of one behavior become one step (total amount).
        demos = []
        for demo in raw:
            agg = []
            for b, a in demo:
                if b in self.removed:
                    continue
                if agg and agg[-1][0] == b:
                    agg[-1][1] += a
                else:
                    agg.append([b, a])
            demos.append(agg)
        # Generalized behaviors: x -> y when every y follows x and every x precedes y.
        nxt = {x: y for x in self.kept for y in self.kept - {x}
               if self._always_next(demos, x, y) and self._always_next(demos, x, y, back=True)}
        self.units = {}                       # unit id -> tuple of members
        for b in self.kept - set(nxt.values()):   # heads of chains
            chain = [b]
            while chain[-1] in nxt:
                chain.append(nxt[chain[-1]])
            self.units["+".join(chain)] = tuple(chain)
        first = {m[0]: u for u, m in self.units.items()}
        # Each demonstration -> list of (unit id, member totals).
        self.demos = []
        for d in demos:
            seq, i = [], 0
            while i < len(d):
                u = first[d[i][0]]
                k = len(self.units[u])
                assert [b for b, _ in d[i:i + k]] == list(self.units[u])
                seq.append((u, tuple(a for _, a in d[i:i + k])))
                i += k
            self.demos.append(seq)

    @staticmethod
    def _always_next(demos, x, y, back=False):
        """Every x is immediately followed by y (back: every y preceded by x)."""
        if back:
            demos, x, y = [d[::-1] for d in demos], y, x
        return all(i + 1 < len(d) and d[i + 1][0] == y
                   for d in demos for i in range(len(d)) if d[i][0] == x)

    def applicable(self, hist):
        """unit -> weight (# demonstrations starting with hist + unit)."""
        h = len(hist)
        return Counter(d[h][0] for d in self.demos
                       if len(d) > h and tuple(u for u, _ in d[:h]) == hist)

    def targets(self, hist, unit):
        h = len(hist)
        vectors = [d[h][1] for d in self.demos if len(d) > h
                   and tuple(u for u, _ in d[:h + 1]) == hist + (unit,)]
        counts = Counter(vectors)
        return max(vectors, key=lambda v: (counts[v], -vectors.index(v)))

    def execute(self, events=()):
        """All runs: set of (full sequence, robot steps, outcome)."""
        events = [(int(k), parse_step(s)) for k, s in
                  (e.split(":", 1) for e in events)]
        results = set()

        def run(hist, seq, ev, cur):
            # cur = (unit, remaining amount per member) while a unit is in progress
            while ev < len(events) and events[ev][0] <= len(seq):
                (b, a), ev = events[ev][1], ev + 1
                seq = seq + ((b, a, True),)
                if b not in self.kept:
                    continue                                  # ignored
                if cur is None:
                    starts = [u for u in self.applicable(hist) if self.units[u][0] == b]
                    if not starts:
                        return finish(seq, "diverged")
                    cur = (starts[0], self.targets(hist, starts[0]))
                unit, rem = cur
                i = next(j for j, r in enumerate(rem) if r > 0)
                if self.units[unit][i] != b:
                    return finish(seq, "diverged")
                rem = rem[:i] + (max(rem[i] - a, Fraction(0)),) + rem[i + 1:]
                cur = (unit, rem)
                if not any(rem):
                    hist, cur = hist + (unit,), None
            if cur is None:
                weights = self.applicable(hist)
                if not weights:
                    return finish(seq, "done")
                top = max(weights.values())
                for u in sorted(u for u, w in weights.items() if w == top):
                    run(hist, seq, ev, (u, self.targets(hist, u)))
                return
            unit, rem = cur                                   # robot's next step
            i = next(j for j, r in enumerate(rem) if r > 0)
            b = self.units[unit][i]
            a = decompose(rem[i], self.allowed[b])[0]
            rem = rem[:i] + (rem[i] - a,) + rem[i + 1:]
            seq = seq + ((b, a, False),)
            if any(rem):
                run(hist, seq, ev, (unit, rem))
            else:
                run(hist + (unit,), seq, ev, None)

        def finish(seq, outcome):
            results.add((show((b, a) for b, a, _ in seq),
                         show((b, a) for b, a, helper in seq if not helper), outcome))

        run((), (), 0, None)
        return results


def check(condition):
    return "ok" if condition else "MISMATCH"


def evaluate(sc, catalogues):
    cat = catalogues[sc["catalogue"]] if "catalogue" in sc else None
    model = Model(sc["demonstrations"], cat, Fraction(str(sc.get("threshold", 0.5))))
    valid = sorted({full for full, _, _ in model.execute()})
    out = {"units": sorted(model.units), "removed": model.removed, "valid_outputs": valid}
    row = {"thesis in valid": "-", "valid == listed": "-", "helper": "-", "structure": "-"}
    if "thesis_output" in sc:
        row["thesis in valid"] = check(sc["thesis_output"] in valid)
    if "valid_outputs" in sc:
        row["valid == listed"] = check(set(sc["valid_outputs"]) == set(valid))
    helper = sc.get("with_helper")
    if helper:
        runs = sorted(model.execute(helper["helper"]))
        outcomes = sorted({o for _, _, o in runs})
        out.update(helper=helper["helper"], helper_outputs=[f for f, _, _ in runs],
                   helper_robot_steps=[r for _, r, _ in runs],
                   helper_outcome=outcomes[0] if len(outcomes) == 1 else outcomes)
        key = "thesis_output" if "thesis_output" in helper else "robot_steps"
        mine = out["helper_outputs" if key == "thesis_output" else "helper_robot_steps"]
        row["helper"] = check(mine == [helper[key]] and outcomes == ["done"])
    structure = []
    if "generalized_behaviors" in sc:
        structure.append(sorted("+".join(g) for g in sc["generalized_behaviors"])
                         == sorted(u for u in model.units if "+" in u))
    if "removed_behaviors" in sc:
        structure.append(sorted(sc["removed_behaviors"]) == model.removed)
    for w in sc.get("walkthrough", []):
        structure.append(sorted(model.applicable(tuple(w["history"].split())))
                         == sorted(w["qualify"]))
    if structure:
        row["structure"] = check(all(structure))
    return out, row


def write_yaml(path, results):
    q = json.dumps   # a JSON string is a valid double-quoted YAML scalar
    lines = ["# Derived by tests/tools/reference_outputs.py from ../shared/thesis/scenarios.yaml",
             "# (all tie-breaks enumerated; helper_robot_steps[i] belongs to helper_outputs[i])",
             "scenarios:"]
    for sid, out in results.items():
        lines.append(f"  {sid}:")
        for key, value in out.items():
            if isinstance(value, str):
                lines.append(f"    {key}: {value}")
            elif key in ("units", "removed", "helper"):
                lines.append(f"    {key}: [{', '.join(q(v) for v in value)}]")
            else:
                lines.append(f"    {key}:")
                lines.extend(f"      - {q(v)}" for v in value)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def main():
    source = Path(sys.argv[1]) if len(sys.argv) > 1 else SCENARIOS
    target = Path(sys.argv[2]) if len(sys.argv) > 2 else OUTPUT
    data = yaml.safe_load(source.read_text())
    scenarios = [sc for section in ("examples", "simulation", "robot")
                 for sc in data.get(section, []) if sc.get("demonstrations")]
    results, rows = {}, {}
    for sc in scenarios:
        results[sc["id"]], rows[sc["id"]] = evaluate(sc, data["catalogues"])
    write_yaml(target, results)
    assert yaml.safe_load(target.read_text())["scenarios"] == results
    columns = list(next(iter(rows.values())))
    print(f"{'scenario':26}" + "".join(f"{c:>18}" for c in columns))
    for sid, row in rows.items():
        print(f"{sid:26}" + "".join(f"{row[c]:>18}" for c in columns))
    bad = [sid for sid, row in rows.items() if "MISMATCH" in row.values()]
    print(f"\nwrote {target}; mismatches: {', '.join(bad) if bad else 'none'}")


if __name__ == "__main__":
    main()
