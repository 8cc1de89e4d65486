"""Summarise `make paper` runs from Snakemake's `benchmark:` files (not a test).

Each rule of the workflow writes a `benchmark:` TSV (wall seconds, peak RSS, CPU
time); this script groups them per rule and prints the table of the report,
optionally beside a baseline run (another revision, timed in the same session).
Where the jobs' logs have their ``job times:`` line (stickslip.workflow.support),
the table also splits each rule's time into the solver and classifier (the scene
kinds' compute steps), the analytic maps, and the rest (start-up, imports, I/O,
figures).

Usage (after the runs; the wall times are measured around `make paper`):

    python benchmarks/bench_paper.py --results results --wall-cold 216 --wall-warm 155 \
        --baseline-results /tmp/base/results --baseline-wall-cold 367 \
        --baseline-wall-warm 368 --baseline-rev f7f7e63 --report /tmp/table.md

Alternating warm runs of two clones (each `make clean && make paper`, timed):

    python benchmarks/bench_paper.py --alternate /tmp/base /tmp/new --runs 3
"""

from __future__ import annotations

import argparse
import csv
import re
import statistics
import subprocess
import time
from collections import defaultdict
from pathlib import Path

_TIMES = re.compile(r"job times: wall (?P<wall>[\d.naNinf]+) s, cpu (?P<cpu>[\d.naNinf]+) s, "
                    r"body wall [\d.naNinf]+ s, solver wall (?P<solver>[\d.]+) s, "
                    r"solver cpu (?P<solver_cpu>[\d.]+) s, analytic wall (?P<analytic>[\d.]+) s, "
                    r"analytic cpu (?P<analytic_cpu>[\d.]+) s, server (?P<server>\w+)")


def _rule_of(rel):
    rule = rel.parts[0].removesuffix(".tsv") if len(rel.parts) > 1 else rel.stem
    return f"sweep_chunk ({rel.parts[1]})" if rule == "chunks" else rule


def collect_times(results):
    """{rule: [dict of the job's ``job times:`` line, ...]} from ``results/logs``."""
    per_rule = defaultdict(list)
    root = Path(results, "logs")
    for log in root.rglob("*.log"):
        found = list(_TIMES.finditer(log.read_text(errors="replace")))
        if found:
            m = found[-1]
            d = {k: (v if k == "server" else float(v)) for k, v in m.groupdict().items()}
            per_rule[_rule_of(log.relative_to(root).with_suffix(".tsv"))].append(d)
    return per_rule


def physics_share(results):
    """(share of the summed job wall, share of the summed job CPU) inside the solver and
    classifier, for the run whose ``results`` folder is given; None where its logs hold
    no ``job times:`` lines."""
    per_rule, times = collect(results), collect_times(results)
    if not times:
        return None
    wall = sum(w for v in per_rule.values() for w, _, _ in v)
    got = [d for t in times.values() for d in t]
    return (sum(d["solver"] for d in got) / wall,
            sum(d["solver_cpu"] for d in got) / sum(d["cpu"] for d in got))


def physics_table(per_rule, times):
    """Per rule: jobs, summed job wall, its solver/classifier, analytic and other parts."""
    lines = ["| rule | jobs | job wall s | solver + classifier s | analytic maps s | "
             "rest s | in solver + classifier | job CPU s | solver + classifier CPU s |",
             "|---|---|---|---|---|---|---|---|---|"]
    tot = defaultdict(float)
    for rule, v in sorted(per_rule.items(), key=lambda kv: -sum(w for w, _, _ in kv[1])):
        wall = sum(w for w, _, _ in v)
        t = times.get(rule, [])
        solver = sum(d["solver"] for d in t)
        analytic = sum(d["analytic"] for d in t)
        cpu = sum(d["cpu"] for d in t)
        solver_cpu = sum(d["solver_cpu"] for d in t)
        for k, x in (("wall", wall), ("solver", solver), ("analytic", analytic),
                     ("cpu", cpu), ("solver_cpu", solver_cpu)):
            tot[k] += x
        lines.append(f"| {rule} | {len(v)} | {wall:.1f} | {solver:.1f} | {analytic:.1f} | "
                     f"{wall - solver - analytic:.1f} | {100 * solver / wall:.0f}% | "
                     f"{cpu:.1f} | {solver_cpu:.1f} |")
    w = tot["wall"] or float("nan")
    lines.append(f"| **all** | {sum(len(v) for v in per_rule.values())} | {tot['wall']:.1f} | "
                 f"{tot['solver']:.1f} | {tot['analytic']:.1f} | "
                 f"{tot['wall'] - tot['solver'] - tot['analytic']:.1f} | "
                 f"**{100 * tot['solver'] / w:.0f}%** | {tot['cpu']:.1f} | "
                 f"{tot['solver_cpu']:.1f} |")
    return lines


def alternate(trees, runs, target="paper"):
    """Time ``make clean && make <target>`` in each tree in turn, ``runs`` rounds."""
    import resource

    walls, cpus = defaultdict(list), defaultdict(list)
    for r in range(runs):
        for tree in (trees if r % 2 == 0 else trees[::-1]):
            subprocess.run(["make", "clean"], cwd=tree, check=True, capture_output=True)
            u0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(["make", target], cwd=tree, check=True, capture_output=True)
            walls[tree].append(time.perf_counter() - t0)
            u1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            # every process of the run that was waited for (jobs, forks, Snakemake)
            cpus[tree].append(u1.ru_utime + u1.ru_stime - u0.ru_utime - u0.ru_stime)
            share = physics_share(Path(tree, "results"))
            print(f"round {r + 1}: {tree}: {walls[tree][-1]:.1f} s wall, "
                  f"{cpus[tree][-1]:.1f} s CPU"
                  + ("" if share is None else
                     f"; solver + classifier {100 * share[0]:.1f}% of the job wall, "
                     f"{100 * share[1]:.1f}% of the job CPU"), flush=True)
    for tree in trees:
        print(f"{tree}: median {statistics.median(walls[tree]):.1f} s wall of "
              f"{', '.join(f'{w:.1f}' for w in walls[tree])}; median CPU "
              f"{statistics.median(cpus[tree]):.1f} s")
    return walls


def collect(results):
    """{rule: [(wall s, max_rss MB, cpu s), ...]} from ``results/benchmarks``."""
    per_rule = defaultdict(list)
    for tsv in Path(results, "benchmarks").rglob("*.tsv"):
        rule = _rule_of(tsv.relative_to(Path(results, "benchmarks")))
        with open(tsv) as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if rows:
            r = rows[-1]
            rss = float(r["max_rss"]) if r.get("max_rss", "NA") != "NA" else float("nan")
            cpu = float(r["cpu_time"]) if r.get("cpu_time", "NA") != "NA" else float("nan")
            per_rule[rule].append((float(r["s"]), rss, cpu))
    return per_rule


def table(per_rule, base=None):
    total = sum(w for v in per_rule.values() for w, _, _ in v)
    head = "| rule | jobs | total s | max s | peak RSS MB (max) | share |"
    sep = "|---|---|---|---|---|---|"
    if base is not None:
        head += " baseline jobs | baseline total s |"
        sep += "---|---|"
    lines = [head, sep]
    for rule, v in sorted(per_rule.items(), key=lambda kv: -sum(w for w, _, _ in kv[1])):
        walls = [w for w, _, _ in v]
        row = (f"| {rule} | {len(v)} | {sum(walls):.1f} | {max(walls):.1f} | "
               f"{max(r for _, r, _ in v):.0f} | {100 * sum(walls) / total:.0f}% |")
        if base is not None:
            b = base.get(rule)
            row += (f" {len(b)} | {sum(w for w, _, _ in b):.1f} |" if b else " - | - |")
        lines.append(row)
    if base is not None:
        for rule in sorted(set(base) - set(per_rule)):
            b = base[rule]
            lines.append(f"| {rule} | - | - | - | - | - | {len(b)} | "
                         f"{sum(w for w, _, _ in b):.1f} |")
    lines += ["", f"Sum of job times: {total:.0f} s"
              + ("" if base is None else
                 f" (baseline: {sum(w for v in base.values() for w, _, _ in v):.0f} s)") + "."]
    return lines


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--results", default="results")
    p.add_argument("--wall-cold", type=float)
    p.add_argument("--wall-warm", type=float)
    p.add_argument("--baseline-results")
    p.add_argument("--baseline-wall-cold", type=float)
    p.add_argument("--baseline-wall-warm", type=float)
    p.add_argument("--baseline-rev", default="baseline")
    p.add_argument("--report", default="-")
    p.add_argument("--alternate", nargs="+", metavar="TREE",
                   help="time `make clean && make paper` in these clones, alternating")
    p.add_argument("--runs", type=int, default=3)
    a = p.parse_args(argv)
    if a.alternate:
        alternate(a.alternate, a.runs)
        return
    base = collect(a.baseline_results) if a.baseline_results else None
    lines = []
    if a.wall_warm is not None:
        lines.append(f"* this revision: cold numba cache **{a.wall_cold or float('nan'):.0f} "
                     f"s**, warm **{a.wall_warm:.0f} s**")
    if base is not None and a.baseline_wall_warm is not None:
        lines.append(f"* `{a.baseline_rev}`: cold **{a.baseline_wall_cold or float('nan'):.0f}"
                     f" s**, warm **{a.baseline_wall_warm:.0f} s**")
    lines += ["", "Per-rule job times of the warm runs, from Snakemake's `benchmark:` files "
              "(wall seconds per job; peak RSS is the largest of the rule's jobs):", ""]
    per_rule = collect(a.results)
    lines += table(per_rule, base)
    times = collect_times(a.results)
    if times:
        lines += ["", "Where the job time goes (the jobs' `job times:` log lines):", ""]
        lines += physics_table(per_rule, times)
    text = "\n".join(lines) + "\n"
    if a.report == "-":
        print(text, end="")
    else:
        Path(a.report).write_text(text)


if __name__ == "__main__":
    main()
