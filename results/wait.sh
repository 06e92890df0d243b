#!/usr/bin/env bash
# The runs of the README's "A catcher that waits" (2026-12-18, ninth sitting): the `browser`
# preset with the `wait` script's demonstrations and DAgger labels in place of `nearest`'s,
# MADDPG-E on the tuning seeds 1-10 of every start (results/wait-E); the report on 11-20 is
# the preset's, results/page-E (`maddpg-e compare --preset browser --experiment E --seeds
# 11-20`). results/wait0-E are the same tuning runs with the script as first written, whose
# standing chasers kept their heading instead of turning to face the target (one condition in
# `Policy::actions`; this tree no longer makes them). Each comparison runs in
# OUT/NAME and resumes there if it was interrupted; copy its small files into results/ (no
# episodes.csv, no networks), the team share and the learners' windows beside them.
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   OUT=runs results/wait.sh                        # all, in this order; finished ones are skipped
#   . results/lib.sh; shares runs/NAME > runs/NAME/shares.txt
#   python3 results/windows.py runs/NAME > runs/NAME/windows.txt
#   tar -C runs --exclude episodes.csv --exclude '*.safetensors' -cf - NAME | tar -C results -xf -
set -euo pipefail
OUT=${OUT:-runs}
. "$(dirname "$0")/lib.sh"
# The browser preset (lib.sh's run() passes $C $D before the extras). The tuning runs name the
# script with --set, as they were made before the preset taught it; the config is the same.
C="--preset browser"
D=""
for ex in fixed1 fixed2 random; do run wait-$ex $ex 1-10 maddpg-e --set train.demo_policy=wait; done
# Kept (`wait` is the browser preset's script now): the report seeds, once; the page's reference
for ex in fixed1 fixed2 random; do run page-$ex $ex 11-20 $A; done
