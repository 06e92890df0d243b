#!/usr/bin/env bash
# The runs of the README's "The target's bearing and a speed action" (2026-12-17, fourth
# sitting): the cloning configuration plus `task.obs_target = bearing` and
# `task.chaser_action = speed`, on the tuning seeds 1-10 (results/bearing-speed-E), on the
# report seeds 11-20 (results/report-bearing-speed-E), and the 2 x 2 ablation of the two
# fields for MADDPG (results/{bearing,offset}-{speed,accel}-{static,random}; offset-accel on
# random starts is results/demo-bc-random), generic remedies on top (results/bs-variant-NAME)
# and SPEC 2's individual reward (results/*bearing-speed-individual-E). Each comparison runs
# in OUT/NAME and resumes there if it was interrupted; copy its small files into results/NAME
# (no episodes.csv, no networks). bearing-speed-individual-random is ind-tune-random-ei's
# MADDPG-E and MADDPG-ICM beside v-individual's MADDPG, merged by `compare --gather` (and so
# bearing-speed-ue10-n015-random: un-tune-random-ei beside v-ue10-n015).
#
# Usage (from the repository root, after `cargo build --release --bin maddpg-e`):
#   OUT=runs/t20 results/bearing-speed.sh          # all, in this order; finished ones are skipped
#   results/bearing-speed.sh shares DIR            # team catch share of every run in DIR
set -euo pipefail
OUT=${OUT:-runs/bearing-speed}
. "$(dirname "$0")/lib.sh"
if [ "${1:-}" = shares ]; then shares "$2"; exit; fi

run tune-bs-random random 1-10 $A $BS
for ex in random fixed1 fixed2; do run report-bs-$ex $ex 11-20 $A $BS; done
run tune-bs-fixed1 fixed1 1-10 $A $BS
run tune-bs-fixed2 fixed2 1-10 $A $BS
run abl-static-bs random 1-10 maddpg $BS --set task.target=static
run abl-static-ba random 1-10 maddpg --set task.obs_target=bearing --set task.target=static
run abl-static-os random 1-10 maddpg --set task.chaser_action=speed --set task.target=static
run abl-static-oa random 1-10 maddpg --set task.target=static
run abl-random-ba random 1-10 maddpg --set task.obs_target=bearing
run abl-random-os random 1-10 maddpg --set task.chaser_action=speed
# Generic remedies on top, random starts, MADDPG, tuning seeds (results/bs-variant-NAME)
run v-individual random 1-10 maddpg $BS --set reward.mode=individual
run v-matd3 random 1-10 maddpg $BS --set train.twin_critics=true --set train.target_noise=0.2 --set train.policy_delay=2
run v-nstep3 random 1-10 maddpg $BS --set train.n_step=3
run v-noise015 random 1-10 maddpg $BS --set train.noise_start=0.15
run v-ue10 random 1-10 maddpg $BS --set train.update_every=10
run v-gamma095 random 1-10 maddpg $BS --set train.gamma=0.95
# SPEC 2's other reward mode for all three algorithms: tuning seeds
# (results/bearing-speed-individual-E; MADDPG on random starts is bs-variant-individual), then
# the report seeds (results/report-bearing-speed-individual-E)
IND="--set reward.mode=individual"
run ind-tune-random-ei random 1-10 maddpg-e,maddpg-icm $BS $IND
run ind-tune-fixed1 fixed1 1-10 $A $BS $IND
run ind-tune-fixed2 fixed2 1-10 $A $BS $IND
for ex in random fixed1 fixed2; do run ind-report-$ex $ex 11-20 $A $BS $IND; done
run v-ind-ue10-n015 random 1-10 maddpg $BS $IND --set train.update_every=10 --set train.noise_start=0.15
run v-ue10-n015 random 1-10 maddpg $BS --set train.update_every=10 --set train.noise_start=0.15
run v-ind-ue5-n01 random 1-10 maddpg $BS $IND --set train.update_every=5 --set train.noise_start=0.1
# update rounds every 10 steps and half the noise, team reward, all algorithms on tuning seeds
# (results/bearing-speed-ue10-n015-E; MADDPG on random starts is bs-variant-ue10-n015)
UN="--set train.update_every=10 --set train.noise_start=0.15"
run un-tune-random-ei random 1-10 maddpg-e,maddpg-icm $BS $UN
run un-tune-fixed1 fixed1 1-10 $A $BS $UN
# ... and the same on the report seeds (results/report-bearing-speed-ue10-n015-E)
for ex in random fixed1 fixed2; do run un-report-$ex $ex 11-20 $A $BS $UN; done
