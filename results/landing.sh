#!/usr/bin/env bash
# The runs of the README's "Who lands" and "Eq. 15 from the first episode" (2026-12-17, fifth
# sitting): the frozen configuration of "The target's bearing and a speed action" (C D BS in
# results/lib.sh) with one change at a time, on the tuning seeds 1-10 first
# (results/landing-NAME), then, frozen, on the report seeds 11-20 (results/report-landing-NAME).
# Each comparison runs in OUT/NAME and resumes there if it was interrupted; copy its small
# files into results/ (no episodes.csv, no networks). results/landing-ramp0-all-{random,fixed1}
# are ramp0-ei-E's MADDPG-E and MADDPG-ICM beside ramp0-E's MADDPG, merged by `compare --gather`
# (ramp0-all-fixed2 ran as one); each report folder's shares.txt is `shares` on its runs.
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   OUT=runs/t21 results/landing.sh              # all, in this order; finished ones are skipped
#   results/landing.sh shares DIR                # team catch share of every run in DIR
#   results/landing.sh misses RUN                # RUN/episodes.csv: how the last 500 episodes fail
set -euo pipefail
OUT=${OUT:-runs/landing}
. "$(dirname "$0")/lib.sh"
if [ "${1:-}" = shares ]; then shares "$2"; exit; fi
if [ "${1:-}" = misses ]; then # failed episodes: mean closest approach, share that reached eq. 15
  python3 - "$2/episodes.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))[-500:]
fail = [r for r in rows if float(r["score"]) == 0]
closest = sum(float(r["closest"]) for r in fail) / len(fail)
inside = sum(float(r["closest"]) <= 0.025 for r in fail) / len(fail)
print(f"{len(fail)} of {len(rows)} failed; closest {closest:.3f} on average; "
      f"{100 * inside:.1f} % of them had a chaser inside the window (blocked)")
PY
  exit
fi

# MADDPG, tuning seeds: how high a floor
for f in 0.15 0.3; do
  run floor$f-random random 1-10 maddpg $BS --set reward.distance_floor=$f
  run floor$f-fixed1 fixed1 1-10 maddpg $BS --set reward.distance_floor=$f
done
# MADDPG, tuning seeds, random starts: more of the encircling script (a heavier cloning term,
# more demonstration episodes)
run bc100-random random 1-10 maddpg $BS --set train.demo_bc=100
run demo1500-random random 1-10 maddpg $BS --set train.demo_episodes=1500
# What the actors hold of the script when they take over: MADDPG, random starts, seeds 1-4,
# runs cut short at E episodes (500 of them demonstrations; train.success_ramp = E, since the
# ramp may not outlast the run), greedy success at the end (results/landing-handover-E-NAME)
for e in 600 1000 1500; do
  run handover-$e random 1-4 maddpg $BS --episodes $e --set train.success_ramp=$e
done
H="--episodes 600 --set train.success_ramp=600"
run handover-600-hidden128 random 1-4 maddpg $BS $H --set train.hidden=128
run handover-600-hidden256 random 1-4 maddpg $BS $H --set train.hidden=256
run handover-600-bc100 random 1-4 maddpg $BS $H --set train.demo_bc=100
run handover-600-bc1000 random 1-4 maddpg $BS $H --set train.demo_bc=1000
run handover-600-nearest random 1-4 maddpg $BS $H --set train.demo_policy=nearest
run handover-600-noqf random 1-4 maddpg $BS $H --set train.demo_q_filter=false
run handover-1000-noqf-bc1000 random 1-4 maddpg $BS --episodes 1000 --set train.success_ramp=1000 \
  --set train.demo_q_filter=false --set train.demo_bc=1000
# ... and with quieter demonstrations (train.demo_noise: the noise of the demonstration episodes
# as a multiple of sigma)
run handover-600-dn0 random 1-4 maddpg $BS $H --set train.demo_noise=0
run handover-600-dn03 random 1-4 maddpg $BS $H --set train.demo_noise=0.3
# MADDPG, tuning seeds, random starts: potential-based shaping on the distance
# (train.approach_shaping = k, Phi = -k d_i), which pays the aim on every step
for k in 1 5; do run shape$k-random random 1-10 maddpg $BS --set train.approach_shaping=$k; done
# MADDPG, tuning seeds, random starts: an actor kept off tanh's flat ends (train.actor_reg, the
# pre-tanh penalty), and eq. 15's window from the first episode or shrinking faster
# (train.success_ramp)
run reg001-random random 1-10 maddpg $BS --set train.actor_reg=0.01
run reg01-random random 1-10 maddpg $BS --set train.actor_reg=0.1
run ramp0-random random 1-10 maddpg $BS --set train.success_ramp=0
run ramp1000-random random 1-10 maddpg $BS --set train.success_ramp=1000
# eq. 15 from the first episode (train.success_ramp = 0) on fixed1, and beside the remedies that
# gave random starts 6-8 points before (update_every 10 and noise_start 0.15; the individual reward)
run ramp0-fixed1 fixed1 1-10 maddpg $BS --set train.success_ramp=0
run ramp0-un-random random 1-10 maddpg $BS --set train.success_ramp=0 --set train.update_every=10 --set train.noise_start=0.15
run ramp0-ind-random random 1-10 maddpg $BS --set train.success_ramp=0 --set reward.mode=individual
# eq. 15 from the first episode for MADDPG-E and MADDPG-ICM on the tuning seeds
# (results/landing-ramp0-E with MADDPG's ramp0-random / ramp0-fixed1 beside them)
run ramp0-ei-random random 1-10 maddpg-e,maddpg-icm $BS --set train.success_ramp=0
run ramp0-ei-fixed1 fixed1 1-10 maddpg-e,maddpg-icm $BS --set train.success_ramp=0
# The frozen configuration with eq. 15 from the first episode, kept on the tuning seeds above
# (all three algorithms rose on random starts and their mean on fixed1): once on the report
# seeds 11-20 (results/report-landing-ramp0-E), and fixed2 on the tuning seeds
R0="--set train.success_ramp=0"
for ex in random fixed1 fixed2; do run report-ramp0-$ex $ex 11-20 $A $BS $R0; done
run ramp0-all-fixed2 fixed2 1-10 $A $BS $R0
# ... and the individual reward with it on fixed1 (MADDPG, tuning seeds)
run ramp0-ind-fixed1 fixed1 1-10 maddpg $BS $R0 --set reward.mode=individual
# Last probes on top of eq. 15 from the first episode (MADDPG, random starts, tuning seeds):
# the one cloning change that helped at the handover (demo_noise 0.3), and wider networks
run ramp0-dn03-random random 1-10 maddpg $BS $R0 --set train.demo_noise=0.3
run ramp0-h128-random random 1-10 maddpg $BS $R0 --set train.hidden=128
