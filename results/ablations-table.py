#!/usr/bin/env python3
"""The ablation table of docs/RESULTS.md, from the committed comparisons.

Reads the arms from results/ablations.sh, each arm's runs.csv (written by `compare --gather`)
and the baseline's rows, results/paper-fixed1/runs.csv restricted to the arms' seeds, and prints
one markdown row per arm and algorithm: mean and standard deviation (n - 1) over seeds, and the
difference from the baseline's same algorithm in standard errors of the difference. Arms whose
comparison has no runs.csv yet are listed as not run. Standard library only.

Usage: results/ablations-table.py > results/ablations.md
"""

import csv
import math
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent
BASELINE = ROOT / "paper-fixed1"
NAMES = {"maddpg-e": "MADDPG-E", "maddpg-icm": "MADDPG-ICM", "maddpg": "MADDPG"}
# (column of runs.csv, heading, format)
METRICS = [
    ("avg_score", "avg score", "{:.2f}"),
    ("avg_search_time", "search time s", "{:.2f}"),
    ("avg_reward_ext", "avg reward, extrinsic", "{:.2f}"),
    ("greedy_success", "greedy success", "{:.2f}"),
]


def arms():
    """(name, preset, algos, sets) per line of ARMS in ablations.sh."""
    text = (ROOT / "ablations.sh").read_text()
    body = re.search(r"^ARMS=\((.*?)^\)", text, re.S | re.M).group(1)
    return [tuple(m.split("|")) for m in re.findall(r'"([^"]*)"', body)]


def runs(path, seeds=None):
    """runs.csv's rows by algorithm, as floats; None if the comparison has not been gathered."""
    f = path / "runs.csv"
    if not f.exists():
        return None
    out = {}
    for row in csv.DictReader(f.open()):
        if seeds is not None and int(row["seed"]) not in seeds:
            continue
        out.setdefault(row["algorithm"], []).append(row)
    return out


def mean_std(xs):
    m = sum(xs) / len(xs)
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, s


def cell(rows, base, key, fmt):
    xs = [float(r[key]) for r in rows]
    m, s = mean_std(xs)
    text = f"{fmt.format(m)} ± {fmt.format(s)}"
    if base:
        bm, bs = mean_std([float(r[key]) for r in base])
        se = math.sqrt(s * s / len(xs) + bs * bs / len(base))
        d = m - bm
        text += f" ({d:+.2f}, {d / se:+.1f} SE)" if se > 0 else f" ({d:+.2f})"
    return text


def seed_list(text):
    seeds = set()
    for part in text.split(","):
        a, _, b = part.partition("-")
        seeds.update(range(int(a), int(b or a) + 1))
    return seeds


def main():
    seeds = seed_list(sys.argv[1] if len(sys.argv) > 1 else "11-13")
    base = runs(BASELINE, seeds) or {}
    heads = [h for _, h, _ in METRICS]
    print("| arm | change | algorithm | seeds | " + " | ".join(heads)
          + " | seeds >= 60 % greedy | greedy success per seed |")
    print("|" + "---|" * (len(heads) + 6))
    table = [("baseline", "paper", "maddpg-e,maddpg-icm,maddpg", "none (results/paper-fixed1)")]
    for name, preset, algos, sets in table + arms():
        got = base if name == "baseline" else runs(ROOT / f"ablation-{name}")
        change = sets if name == "baseline" else (
            f"`--preset {preset}" + (f" {sets}`" if sets else "`"))
        for algo in algos.split(","):
            rows = (got or {}).get(algo)
            if not rows:
                print(f"| {name} | {change} | {NAMES[algo]} | - | not run yet |"
                      + " |" * (len(heads) + 1))
                continue
            rows.sort(key=lambda r: int(r["seed"]))
            ref = None if name == "baseline" else base.get(algo)
            cells = [cell(rows, ref, k, f) for k, _, f in METRICS]
            good = sum(float(r["greedy_success"]) >= 0.6 for r in rows)
            per = ", ".join(f"{r['seed']}: {float(r['greedy_success']):.2f}" for r in rows)
            print(f"| {name} | {change} | {NAMES[algo]} | {len(rows)} | " + " | ".join(cells)
                  + f" | {good} / {len(rows)} | {per} |")


if __name__ == "__main__":
    main()
