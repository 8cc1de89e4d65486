"""Summarise a `make paper` run from Snakemake's `benchmark:` files (not a test).

Usage: python benchmarks/bench_paper.py --results results --wall-cold 268 --wall-warm 200 \
           --report benchmarks/REPORT-paper.md
"""

from __future__ import annotations

import argparse
import csv
import platform
from collections import defaultdict
from pathlib import Path


def collect(results):
    per_rule = defaultdict(list)
    for tsv in Path(results, "benchmarks").rglob("*.tsv"):
        rel = tsv.relative_to(Path(results, "benchmarks"))
        rule = rel.parts[0].removesuffix(".tsv") if len(rel.parts) > 1 else rel.stem
        if rule == "chunks":
            rule = f"sweep_chunk ({rel.parts[1]})"
        with open(tsv) as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if rows:
            per_rule[rule].append(float(rows[-1]["s"]))
    return per_rule


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--results", default="results")
    p.add_argument("--wall-cold", type=float, required=True)
    p.add_argument("--wall-warm", type=float, required=True)
    p.add_argument("--report", default="benchmarks/REPORT-paper.md")
    a = p.parse_args(argv)
    per_rule = collect(a.results)
    total = sum(sum(v) for v in per_rule.values())
    lines = [
        "# `make paper` benchmark (default config)",
        "",
        f"Machine: {platform.machine()}, 2 cores (shared, noisy), Python "
        f"{platform.python_version()}.  Wall times of `make paper` from an empty `results/`:",
        "",
        f"* cold numba cache (`rm -rf .numba_cache results`): **{a.wall_cold:.0f} s**",
        f"* warm numba cache (`rm -rf results`): **{a.wall_warm:.0f} s**",
        "",
        "Per-rule job times of the warm run, from Snakemake's `benchmark:` files "
        "(seconds; jobs run two at a time when they use one thread):",
        "",
        "| rule | jobs | total s | max s | share |",
        "|---|---|---|---|---|",
    ]
    for rule, v in sorted(per_rule.items(), key=lambda kv: -sum(kv[1])):
        lines.append(f"| {rule} | {len(v)} | {sum(v):.1f} | {max(v):.1f} | "
                     f"{100 * sum(v) / total:.0f}% |")
    lines += ["", f"Sum of job times: {total:.0f} s."]
    Path(a.report).write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
