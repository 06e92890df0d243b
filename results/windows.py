#!/usr/bin/env python3
"""The learners' windows of every run in a comparison, as tests/browser/bench.mjs computes them
for the page: the success (score > 0) of the training episodes themselves, exploration noise and
all, in every window of 100 episodes that starts after the last demonstration. Per run: the first
episode whose window reaches 60 %, the lowest window from there on (and where), and the last
window; "held" when a window reached 60 % and none fell below it after.

Usage: python3 results/windows.py DIR [DIR...]   (needs the runs' episodes.csv)
"""
import csv
import glob
import json
import os
import sys


def windows(path, demos):
    ok = [1 if float(r["score"]) > 0 else 0 for r in csv.DictReader(open(path))]
    first = low = low_at = None
    rolling = 0
    for i in range(demos, len(ok)):
        rolling += ok[i] - (ok[i - 100] if i - 100 >= demos else 0)
        if i - demos + 1 < 100:
            continue
        r = rolling / 100
        if first is None and r >= 0.6:
            first, low, low_at = i + 1, r, i + 1
        if first is not None and r < low:
            low, low_at = r, i + 1
    return first, low, low_at, rolling / 100


def main(dirs):
    for d in dirs:
        held = {}
        for algo in ("maddpg-e", "maddpg-icm", "maddpg"):
            runs = glob.glob(f"{d}/{algo}/seed*/episodes.csv")
            for p in sorted(runs, key=lambda p: int(p.split("seed")[-1].split("/")[0])):
                demos = json.load(open(os.path.join(os.path.dirname(p), "config.json")))["train"]["demo_episodes"]
                first, low, at, end = windows(p, demos)
                ok = first is not None and low >= 0.6
                held.setdefault(algo, []).append(ok)
                seed = p.split("/")[-2]
                low_s = f"{low:.2f} (episode {at})" if low is not None else "-"
                print(f"{algo:10s} {seed:7s} first 60 %: {first or '-'}, lowest after: {low_s}, end {end:.2f}, {'held' if ok else 'not held'}")
        for algo, h in held.items():
            print(f"{d}: {algo} held on {sum(h)} of {len(h)} runs")


if __name__ == "__main__":
    main(sys.argv[1:])
