#!/usr/bin/env bash
# The runs of the README's "DAgger: the script's labels on the actors' own states" (2026-12-18,
# sixth sitting): the frozen configuration (C D BS in results/lib.sh) with eq. 15 from the first
# episode (R0, kept in "Eq. 15 from the first episode") and `train.dagger = W` on top, on the
# tuning seeds 1-10 first (results/dagger-NAME), then, frozen, on the report seeds 11-20
# (results/report-dagger-NAME). Each comparison runs in OUT/NAME and resumes there if it was
# interrupted; copy its small files into results/ (no episodes.csv, no networks).
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   OUT=runs/t22 results/dagger.sh               # all, in this order; finished ones are skipped
#   results/dagger.sh shares DIR                 # team catch share of every run in DIR
set -euo pipefail
OUT=${OUT:-runs/dagger}
. "$(dirname "$0")/lib.sh"
if [ "${1:-}" = shares ]; then shares "$2"; exit; fi
R0="--set train.success_ramp=0"

# MADDPG, tuning seeds, random starts: how heavy a label term, with and without the Q-filter
run w10-random random 1-10 maddpg $BS $R0 --set train.dagger=10
run w100-random random 1-10 maddpg $BS $R0 --set train.dagger=100
run w100-noqf-random random 1-10 maddpg $BS $R0 --set train.dagger=100 --set train.demo_q_filter=false
run w1000-random random 1-10 maddpg $BS $R0 --set train.dagger=1000
run w100-fixed1 fixed1 1-10 maddpg $BS $R0 --set train.dagger=100
# Kept on the tuning seeds (MADDPG: fixed1 39.5 -> 91.5 %, random 25.5 -> 29.9 %): the other
# two algorithms on the tuning seeds, then all three, frozen, on the report seeds 11-20
W="--set train.dagger=100"
run w100-ei-fixed1 fixed1 1-10 maddpg-e,maddpg-icm $BS $R0 $W
run w100-ei-random random 1-10 maddpg-e,maddpg-icm $BS $R0 $W
for ex in fixed1 random fixed2; do run report-w100-$ex $ex 11-20 $A $BS $R0 $W; done
run w100-all-fixed2 fixed2 1-10 $A $BS $R0 $W
# The nearest script as the labeller (it clones: results/bc-probe), MADDPG, tuning seeds
N="--set train.demo_policy=nearest"
run w100-near-random random 1-10 maddpg $BS $R0 $W $N
run w100-near-noqf-random random 1-10 maddpg $BS $R0 $W $N --set train.demo_q_filter=false
# ... without the Q-filter (MADDPG random 29.9 -> 60.5 % with the nearest labels): the other two
# algorithms on random starts and all three on fixed1, tuning seeds
NQ="$W $N --set train.demo_q_filter=false"
run near-noqf-ei-random random 1-10 maddpg-e,maddpg-icm $BS $R0 $NQ
run near-noqf-all-fixed1 fixed1 1-10 $A $BS $R0 $NQ
# Kept on the tuning seeds (random: 60.6, 62.4, 60.5 % for MADDPG-E, MADDPG-ICM, MADDPG against
# 27.6, 28.0, 29.9; fixed1 mean of the three 89.7 % against 81.4): all three, frozen, on the
# report seeds 11-20, and fixed2 on the tuning seeds
for ex in random fixed1 fixed2; do run report-near-noqf-$ex $ex 11-20 $A $BS $R0 $NQ; done
run near-noqf-all-fixed2 fixed2 1-10 $A $BS $R0 $NQ
# The close script as the labeller (a team catch, but a clone of 30 %: results/bc-probe),
# MADDPG, tuning seeds, everywhere and Q-filtered
CL="$W --set train.demo_policy=close"
run close-noqf-random random 1-10 maddpg $BS $R0 $CL --set train.demo_q_filter=false
run close-noqf-fixed1 fixed1 1-10 maddpg $BS $R0 $CL --set train.demo_q_filter=false
run close-random random 1-10 maddpg $BS $R0 $CL
# The catcher flag (task.obs_catcher: 1 on the chaser nearest the target), MADDPG, tuning seeds:
# the close labels (a team) and the nearest ones (kept above) with it
F="--set task.obs_catcher=true"
run flag-close-noqf-random random 1-10 maddpg $BS $R0 $CL --set train.demo_q_filter=false $F
run flag-near-noqf-random random 1-10 maddpg $BS $R0 $NQ $F
run flag-close-random random 1-10 maddpg $BS $R0 $CL $F
run flag-close-noqf-fixed1 fixed1 1-10 maddpg $BS $R0 $CL --set train.demo_q_filter=false $F
run flag-close-fixed1 fixed1 1-10 maddpg $BS $R0 $CL $F
run flag-near-noqf-fixed1 fixed1 1-10 maddpg $BS $R0 $NQ $F
# Kept on the tuning seeds (MADDPG: random 60.5 -> 75.5 %, fixed1 86.8 -> 99.3 %): the nearest
# labels with the flag, all three, frozen, on the report seeds 11-20; and, not kept (its fixed1
# fails: the close script's own 23.5 %), the close labels with the flag, Q-filtered, whose
# catches are the team's, on random starts
for ex in random fixed1 fixed2; do run report-flag-near-noqf-$ex $ex 11-20 $A $BS $R0 $NQ $F; done
run report-flag-close-random random 11-20 $A $BS $R0 $CL $F
