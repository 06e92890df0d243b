#!/usr/bin/env bash
# The runs of the README's "Half the noise after the demonstrations" (2026-12-18, eighth
# sitting): the `browser` preset as it stood (exploration sigma from 0.3), with sigma from 0.15
# and from 0.1, all three algorithms on the tuning seeds 1-10 (results/noise-NAME-E); then the
# preset with 0.15 (kept) on the report seeds 11-20, the page's reference curves until "A
# catcher that waits" (results/report-near-noise015-E, once results/page-E). Each comparison
# runs in OUT/NAME and resumes there if it was interrupted; copy its small files into
# results/ (no episodes.csv, no networks), and the learners' windows
# (results/windows.py, which needs the episodes.csv files) beside them.
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   OUT=runs/noise results/noise.sh              # all, in this order; finished ones are skipped
#   python3 results/windows.py DIR > DIR/windows.txt
set -euo pipefail
OUT=${OUT:-runs/noise}
. "$(dirname "$0")/lib.sh"
# Every run here is the browser preset as it stood (the `nearest` script's labels, before "A
# catcher that waits") with at most the noise changed (lib.sh's run() passes $C $D before the
# extras).
C="--preset browser"
D="--set train.demo_policy=nearest"
for s in 030 015 010; do # the name's digits are sigma's: 030 is 0.30
  for ex in fixed1 random fixed2; do run noise-ns$s-$ex $ex 1-10 $A --set train.noise_start=0.${s#0}; done
done
# MADDPG-E alone, fixed1 (the page's defaults): sigma from 0.2, and 0.3 decaying over 30 %
run noise-ns020-fixed1 fixed1 1-10 maddpg-e --set train.noise_start=0.2
run noise-nd03-fixed1 fixed1 1-10 maddpg-e --set train.noise_start=0.3 --set train.noise_decay=0.3
# MADDPG, the `gather` script's labels on the kept preset (then: `. results/lib.sh; shares DIR`)
for ex in fixed1 random; do run noise-gather-$ex $ex 1-10 maddpg --set train.demo_policy=gather; done
# Kept (0.15 was the browser preset then): the report seeds, once (the page's reference until
# "A catcher that waits")
for ex in fixed1 fixed2 random; do run report-near-noise015-$ex $ex 11-20 $A; done
