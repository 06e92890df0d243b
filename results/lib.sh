# Shared by the results/ scripts that run comparisons on top of the frozen configuration of
# "The target's bearing and a speed action" (README Measurements): source it after setting OUT.
# C is the contain/cloning configuration, D the demonstrations, BS the bearing and speed action.
B=${MADDPG_E:-target/release/maddpg-e}
C="--preset touch --set train.actor_lr=0.001 --set task.evade.lookahead=0.5 --set task.evade.clearance=0.4 --set task.evade.turn_brake=0.75 --set task.criterion=contain --set task.obs_frame=body --set train.success_ramp=2500 --set train.noise_corr=0.7"
D="--set train.demo_episodes=500 --set train.demo_bc=10 --set train.demo_batch=128"
BS="--set task.chaser_action=speed --set task.obs_target=bearing"
A=maddpg-e,maddpg-icm,maddpg

shares() { # eval --seed 7, 200 greedy episodes of every run in $1: algo seed success share time
  local d=$1 ex
  ex=$(python3 -c "import json;print(json.load(open('$d/compare.json'))['experiment'])")
  for m in "$d"/*/seed*/model.safetensors; do
    a=$(basename "$(dirname "$(dirname "$m")")"); s=$(basename "$(dirname "$m")")
    nice "$B" eval --model "$m" --experiment "$ex" --episodes 200 --seed 7 | tail -1 |
      python3 -c "import json,sys;j=json.load(sys.stdin);print('$a $s',j['success_rate'],j['team_catch_share'],round(j['mean_search_time'],2))"
  done
}

# One comparison in OUT/name, resumed if it was cut. Two runners of one script (JOBS=1 each)
# share the work: each takes the next comparison no other holds (OUT/name.lock; a runner that
# was killed leaves its lock behind: remove it before running again).
run() { # name experiment seeds algorithms extra...
  local out=$OUT/$1 ex=$2 seeds=$3 algos=$4; shift 4
  if [ -f "$out/summary.md" ]; then echo "skip $out"; return; fi
  mkdir -p "$OUT"
  if ! mkdir "$out.lock" 2>/dev/null; then echo "busy $out (another runner holds $out.lock)"; return; fi
  if [ -d "$out" ]; then nice "$B" compare --resume "$out" --jobs "${JOBS:-2}"
  else nice "$B" compare --experiment "$ex" --seeds "$seeds" --algos "$algos" $C $D "$@" --out "$out" --jobs "${JOBS:-2}"; fi
  rmdir "$out.lock"
}
