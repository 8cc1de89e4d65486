"""Summarise `make paper` runs from Snakemake's `benchmark:` files (not a test).

Each rule of the workflow writes a `benchmark:` TSV (wall seconds, peak RSS, CPU
time); this script groups them per rule and prints the table of the report,
optionally beside a baseline run (another revision, timed in the same session).

Usage (after the runs; the wall times are measured around `make paper`):

    python benchmarks/bench_paper.py --results results --wall-cold 216 --wall-warm 155 \
        --baseline-results /tmp/base/results --baseline-wall-cold 367 \
        --baseline-wall-warm 368 --baseline-rev f7f7e63 --report /tmp/table.md
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path


def collect(results):
    """{rule: [(wall s, max_rss MB, cpu s), ...]} from ``results/benchmarks``."""
    per_rule = defaultdict(list)
    for tsv in Path(results, "benchmarks").rglob("*.tsv"):
        rel = tsv.relative_to(Path(results, "benchmarks"))
        rule = rel.parts[0].removesuffix(".tsv") if len(rel.parts) > 1 else rel.stem
        if rule == "chunks":
            rule = f"sweep_chunk ({rel.parts[1]})"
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
    p.add_argument("--wall-cold", type=float, required=True)
    p.add_argument("--wall-warm", type=float, required=True)
    p.add_argument("--baseline-results")
    p.add_argument("--baseline-wall-cold", type=float)
    p.add_argument("--baseline-wall-warm", type=float)
    p.add_argument("--baseline-rev", default="baseline")
    p.add_argument("--report", default="-")
    a = p.parse_args(argv)
    base = collect(a.baseline_results) if a.baseline_results else None
    lines = [f"* this revision: cold numba cache **{a.wall_cold:.0f} s**, warm "
             f"**{a.wall_warm:.0f} s**"]
    if base is not None:
        lines.append(f"* `{a.baseline_rev}`: cold **{a.baseline_wall_cold:.0f} s**, warm "
                     f"**{a.baseline_wall_warm:.0f} s**")
    lines += ["", "Per-rule job times of the warm runs, from Snakemake's `benchmark:` files "
              "(wall seconds per job; peak RSS is the largest of the rule's jobs):", ""]
    lines += table(collect(a.results), base)
    text = "\n".join(lines) + "\n"
    if a.report == "-":
        print(text, end="")
    else:
        Path(a.report).write_text(text)


if __name__ == "__main__":
    main()
