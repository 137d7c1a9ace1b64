#!/usr/bin/python3
"""What the orders of a few recordings can tell: habits among the orders
always kept, and the ceilings an oracle that knew them would reach.

On the CaptainCook4D development half (bench/data/captaincook4d-dev), for the
first k normal recordings of each recipe (k = 1, 3, 5, all):

1. Habits. The candidate orders ("always before": x first in every recording
   that has both, and they co-occur) that the annotated task graph does not
   require (not in its transitive closure), in all and by the pair's smallest
   gap (how many positions apart the two steps ever came) and by how many
   recordings have both. When every group is mostly required, no rule that
   decides an order from its own counts and gaps can drop the habits without
   dropping more required orders.
2. Ceilings. The task-graph F1 (the README's measurement) of the candidate
   orders with the habits removed, and the mistake detection of the README's
   always-before checker (a step in every training recording required) with
   the habits removed from its orders: what a learner reading only orders
   could reach at best.
3. A rule of the kind, picked with the truth in hand. The candidates put in
   cells by three things a learner sees (the smallest gap, how much the gap
   varies, how much the two steps' positions vary), and every cell where
   habits outnumber required orders dropped: of the rules that decide an
   order by its cell, the one with the fewest wrong orders. How many of each
   it drops, and the graph F1 left.
   The same cells (chosen on all normal recordings) dropped from the
   README's always-before checker: what these features buy the check.

Usage:
  /usr/bin/python3 scripts/captaincook_ceiling.py [--data DIR] [--short]
      [--markdown OUT.md]

Standard library only (the data and measurement functions come from
scripts/captaincook_bench.py). Exit 0 on success, 2 for bad input (no data,
a malformed recipe file) or a --markdown file it cannot write.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import captaincook_bench as cb  # noqa: E402

KS = [1, 3, 5, "all"]
GAP_GROUPS = [(1, 1, "1 (adjacent)"), (2, 2, "2"), (3, 4, "3-4"), (5, 7, "5-7"), (8, None, "8+")]


def closure(edges):
    """The transitive closure of a set of (a, b) edges."""
    succ = {}
    for a, b in edges:
        succ.setdefault(a, set()).add(b)
    out = set()
    for a in list(succ):
        stack, seen = list(succ[a]), set()
        while stack:
            u = stack.pop()
            if u in seen:
                continue
            seen.add(u)
            out.add((a, u))
            stack.extend(succ.get(u, ()))
    return out


def gaps_of(positions, x, y):
    """How far y came after x, in each recording that has both."""
    return [p[y] - p[x] for p in positions if x in p and y in p]


def candidate_pairs(recordings):
    """{(x, y): (smallest gap, recordings with both)} of the always-before
    orders of these recordings."""
    _, rel = cb.always_before(recordings)
    positions = cb.positions_of(recordings)
    out = {}
    for x, y in rel:
        gaps = gaps_of(positions, x, y)
        out[(x, y)] = (min(gaps), len(gaps))
    return out


def order_features(positions, x, y):
    """(smallest gap, how much the gap varies, how much the positions of x and
    y vary) over the recordings that have x (y, both)."""
    gaps = gaps_of(positions, x, y)

    def spread(s):
        at = [p[s] for p in positions if s in p]
        return max(at) - min(at)

    return min(gaps), max(gaps) - min(gaps), max(spread(x), spread(y))


def feature_cell(features):
    """The cell of an order: each feature capped, so that cells stay filled."""
    gap, gap_varies, positions_vary = features
    return min(gap, 4), min(gap_varies, 4), min(positions_vary, 6)


def habit_majority_rule(recipes, k):
    """Drop the candidates of every cell where habits outnumber required
    orders (cells chosen with the annotated graphs in hand): (habits dropped,
    required dropped, macro graph F1 left)."""
    cells, per_recipe = {}, []
    for recipe in recipes:
        recs = first(recipe, k)
        positions = cb.positions_of(recs)
        truth = closure(recipe["edges"])
        seen, rel = cb.always_before(recs)
        cell_of = {pair: feature_cell(order_features(positions, *pair)) for pair in rel}
        for pair, c in cell_of.items():
            cells.setdefault(c, {"required": 0, "habit": 0})[
                "required" if pair in truth else "habit"] += 1
        per_recipe.append((recipe, seen, cell_of))
    dropped = {c for c, n in cells.items() if n["habit"] > n["required"]}
    habits = sum(cells[c]["habit"] for c in dropped)
    required = sum(cells[c]["required"] for c in dropped)
    f1 = []
    for recipe, seen, cell_of in per_recipe:
        kept = {pair for pair, c in cell_of.items() if c not in dropped}
        f1.append(cb.prf(cb.with_terminals(seen, cb.transitive_reduction(kept), recipe["end"]),
                         set(recipe["edges"]))["f1"])
    return habits, required, cb.mean(f1)


def first(recipe, k):
    recs = [r["steps"] for r in recipe["normal"]]
    return recs if k == "all" else recs[:k]


def habits(recipes, k):
    """Counts of candidate orders, required and habits, in all and by group."""
    total = {"required": 0, "habit": 0}
    by_gap = {label: {"required": 0, "habit": 0} for _, _, label in GAP_GROUPS}
    by_together = {}
    for recipe in recipes:
        truth = closure(recipe["edges"])
        for pair, (gap, together) in candidate_pairs(first(recipe, k)).items():
            kind = "required" if pair in truth else "habit"
            total[kind] += 1
            for lo, hi, label in GAP_GROUPS:
                if gap >= lo and (hi is None or gap <= hi):
                    by_gap[label][kind] += 1
            by_together.setdefault(together, {"required": 0, "habit": 0})[kind] += 1
    return {"total": total, "by_gap": by_gap, "by_together": dict(sorted(by_together.items()))}


def ceiling_graph(recipes, k):
    """Macro F1 of always-before, and of always-before without its habits."""
    ab, oracle = [], []
    for recipe in recipes:
        recs = first(recipe, k)
        end = recipe["end"]
        ref = set(recipe["edges"])
        seen, rel = cb.always_before(recs)
        kept = rel & closure(recipe["edges"])
        ab.append(cb.prf(cb.always_before_graph(recs, end), ref)["f1"])
        oracle.append(cb.prf(cb.with_terminals(seen, cb.transitive_reduction(kept), end), ref)["f1"])
    return cb.mean(ab), cb.mean(oracle)


def ceiling_detection(recipes):
    """(always before, without habits): detection metrics, pooled, by the
    README's protocol (cb.check_items) and checker (cb.always_before_flag)."""
    rows = {"always_before": [], "without_habits": []}
    for recipe in recipes:
        truth = closure(recipe["edges"])
        for train, r, is_normal in cb.check_items(recipe):
            train = [t["steps"] for t in train]
            mistake = r.get("mistake", False)
            rows["always_before"].append((cb.always_before_flag(train, r["steps"]), mistake,
                                          is_normal))
            rows["without_habits"].append(
                (cb.always_before_flag(train, r["steps"], lambda p: p in truth), mistake,
                 is_normal))
    return {name: cb.detection_metrics(r) for name, r in rows.items()}


def dropped_cells(recipes):
    """The cells (feature_cell) where habits outnumber required orders among
    the always-before orders of all normal recordings of every recipe,
    chosen with the annotated graphs in hand."""
    cells = {}
    for recipe in recipes:
        recs = first(recipe, "all")
        positions = cb.positions_of(recs)
        truth = closure(recipe["edges"])
        _, rel = cb.always_before(recs)
        for pair in rel:
            c = feature_cell(order_features(positions, *pair))
            cells.setdefault(c, {"required": 0, "habit": 0})[
                "required" if pair in truth else "habit"] += 1
    return {c for c, n in cells.items() if n["habit"] > n["required"]}


def cell_rule_detection(recipes):
    """The README's always-before checker without the orders of the dropped
    cells (each order's cell read from the checked model's own training
    recordings): the best the gaps and position variation can do for the
    check, pooled."""
    dropped = dropped_cells(recipes)
    rows = []
    for recipe in recipes:
        for train, r, is_normal in cb.check_items(recipe):
            train = [t["steps"] for t in train]
            positions = cb.positions_of(train)

            def keep(pair, positions=positions):
                return feature_cell(order_features(positions, *pair)) not in dropped

            rows.append((cb.always_before_flag(train, r["steps"], keep),
                         r.get("mistake", False), is_normal))
    return cb.detection_metrics(rows)


def pct(part, whole):
    return f"{100.0 * part / whole:.1f}" if whole else "-"


def report(recipes, ks):
    lines = ["# Habits among the orders always kept, and the ceilings of reading orders", ""]
    lines += ["Candidate orders (always before) that the annotated graph does not require:", "",
              "| k | candidates | habits | % habits | graph F1: always before | without the habits |",
              "|---|---|---|---|---|---|"]
    counted = {k: habits(recipes, k) for k in ks}
    graphs = {k: ceiling_graph(recipes, k) for k in ks}
    for k in ks:
        h = counted[k]["total"]
        n = h["required"] + h["habit"]
        ab, oracle = graphs[k]
        lines.append(f"| {k} | {n} | {h['habit']} | {pct(h['habit'], n)} | {ab:.1f} | {oracle:.1f} |")
    for k in [k for k in ks if k in (3, "all")]:
        h = counted[k]
        lines += ["", f"k = {k}, by the smallest gap between the two steps:", "",
                  "| smallest gap | candidates | % required |", "|---|---|---|"]
        for label, c in h["by_gap"].items():
            n = c["required"] + c["habit"]
            lines.append(f"| {label} | {n} | {pct(c['required'], n)} |")
        lines += ["", f"k = {k}, by the recordings that have both:", "",
                  "| recordings | candidates | % required |", "|---|---|---|"]
        for together, c in h["by_together"].items():
            n = c["required"] + c["habit"]
            lines.append(f"| {together} | {n} | {pct(c['required'], n)} |")
    lines += ["", "The best rule reading the smallest gap, how much it varies and how much the",
              "steps' positions vary (drop every cell where habits are the majority, chosen",
              "with the annotated graphs in hand):", "",
              "| k | habits dropped | required dropped | graph F1: always before | with the rule |",
              "|---|---|---|---|---|"]
    for k in ks:
        habits_dropped, required_dropped, f1 = habit_majority_rule(recipes, k)
        lines.append(f"| {k} | {habits_dropped} | {required_dropped} | "
                     f"{graphs[k][0]:.1f} | {f1:.1f} |")
    d = ceiling_detection(recipes)
    lines += ["", "Mistake detection (the README's protocol), pooled:", "",
              "| checker | precision | recall | false alarms |", "|---|---|---|---|"]
    d["cell_rule"] = cell_rule_detection(recipes)
    for name, label in (("always_before", "always before, all-seen steps required"),
                        ("cell_rule", "the same without the cells of habits (gaps, positions)"),
                        ("without_habits", "the same without the habits (an oracle)")):
        m = d[name]
        lines.append(f"| {label} | {cb.fmt(m['precision']).strip()} | "
                     f"{cb.fmt(m['recall']).strip()} | {cb.fmt(m['false_alarm_rate']).strip()} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=str(cb.DEFAULT_DATA))
    ap.add_argument("--short", action="store_true", help="one recipe")
    ap.add_argument("--markdown", help="also write the report here")
    args = ap.parse_args(argv)
    try:
        recipes = cb.load_data(args.data, args.short)
        text = report(recipes, KS)
        sys.stdout.write(text)
        if args.markdown:
            cb.write_output(args.markdown, text)
    except cb.BenchError as e:
        print(f"captaincook_ceiling: {e}", file=sys.stderr)
        return e.code
    return 0


if __name__ == "__main__":
    sys.exit(main())
