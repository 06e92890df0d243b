# The two commands: `make serve` (build everything, serve the playground on localhost) and
# `make test` (every test). Both install what is missing and skip what is there.

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
# Slurm and munge install their daemons under sbin, which a non-login root shell may lack.
export PATH := $(HOME)/.cargo/bin:$(PATH):/usr/sbin:/sbin
PORT ?= 8080

# wasm-pack and wasm-bindgen-test-runner must match the wasm-bindgen pinned in Cargo.toml.
WASM_BINDGEN_VERSION := $(shell sed -n 's/^wasm-bindgen = "=\(.*\)"/\1/p' Cargo.toml)
WASM_PACK_VERSION := 0.15.1
MPE2_VERSION := 1.1.1
VENV := target/mpe2-venv
PY := $(VENV)/bin/python

.PHONY: serve test tools tools-rust tools-node pkg dist check-fmt test-rust test-wasm bench-scaling bench-ratios \
        test-browser pkg-relaxed tools-chromium tools-cluster test-cluster \
        mpe2-fixtures native bench-env bench-update bench-browser bench-first-chart reference results bench \
        ablations ablations-table map map-paper ladder mpe2-fixtures-commit rliable-fixtures rliable-fixtures-commit

serve: tools pkg
	cd www && npx vite --port $(PORT)

test: tools mpe2-fixtures rliable-fixtures check-fmt test-rust test-cluster test-wasm test-browser
	@echo "make test: all tiers passed"

# --- installs (idempotent, quick when present) -------------------------------------------
tools: tools-rust tools-node

# Debian's packages, each installed only if what it provides is missing: Chromium for the browser
# tests (Playwright cannot download its own here); GNU parallel, Slurm and munge for the
# cluster-engine test; DejaVu Sans for the figures' text.
APT_NEEDS := chromium:chromium parallel:parallel slurmctld:slurmctld slurmd:slurmd sbatch:slurm-client \
             munged:munge
define apt_install
	@missing=""; for pair in $(1); do cmd=$${pair%%:*}; pkg=$${pair#*:}; \
	  command -v $$cmd >/dev/null || missing="$$missing $$pkg"; done; \
	if [ -n "$(2)" ] && [ ! -e "$(2)" ]; then missing="$$missing fonts-dejavu-core"; fi; \
	if [ -n "$$missing" ]; then echo "apt-get install$$missing"; apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; fi
endef
FONT := /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf

tools-chromium:
	$(call apt_install,chromium:chromium,)

tools-cluster:
	$(call apt_install,$(filter-out chromium:chromium,$(APT_NEEDS)),$(FONT))

tools-rust:
	@rustup target list --installed | grep -qx wasm32-unknown-unknown \
	  || rustup target add wasm32-unknown-unknown
	@wasm-bindgen --version 2>/dev/null | grep -qF "$(WASM_BINDGEN_VERSION)" \
	  || cargo install --locked wasm-bindgen-cli --version $(WASM_BINDGEN_VERSION)
	@wasm-pack --version 2>/dev/null | grep -qF "$(WASM_PACK_VERSION)" \
	  || cargo install --locked wasm-pack --version $(WASM_PACK_VERSION)

tools-node: www/node_modules/.package-lock.json

www/node_modules/.package-lock.json: www/package.json www/package-lock.json
	cd www && npm ci --no-audit --no-fund
	@touch $@

$(VENV)/.installed:
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check mpe2==$(MPE2_VERSION)
	@touch $@

# rliable, the oracle of the field's statistics, in the same venv (its own marker, so that a venv
# made before it gains it). arch 7.2 breaks with pandas 3, so the three are pinned together.
RLIABLE_PINS := rliable==1.2.0 arch==7.2.0 pandas==2.3.3
$(VENV)/.rliable: $(VENV)/.installed
	$(PY) -m pip install --quiet --disable-pip-version-check $(RLIABLE_PINS)
	@touch $@

# --- builds --------------------------------------------------------------------------------
pkg: tools-rust
	wasm-pack build --release --target web --out-dir pkg

dist: tools pkg
	cd www && npx vite build --logLevel warn

# The opt-in relaxed package (src/learn/matmul.rs): wasm with relaxed SIMD, whose multiply-add
# the engine fuses where the CPU has FMA (faster; a seed's bits then depend on the machine).
# For Node (needs --experimental-wasm-relaxed-simd on Node 20) and for the web; its own target
# folder, so that it never mixes with the default build's.
RELAXED_ENV := CARGO_TARGET_DIR=target/relaxed RUSTFLAGS="-C target-feature=+simd128,+relaxed-simd"
pkg-relaxed: tools-rust
	$(RELAXED_ENV) wasm-pack build --release --target nodejs --out-dir target/pkg-node-relaxed
	$(RELAXED_ENV) wasm-pack build --release --target web --out-dir target/pkg-web-relaxed

# --- tests ---------------------------------------------------------------------------------
# The real MPE2 is the oracle: fresh fixtures under target/ (MPE2_CASES) before the Rust tests
# compare with them, so that a clean checkout stays clean. `make mpe2-fixtures-commit` refreshes
# the committed copy that the wasm build compiles in.
MPE2_CASES := target/mpe2/cases.json
mpe2-fixtures: $(VENV)/.installed
	@mkdir -p $(dir $(MPE2_CASES))
	$(PY) tests/python/mpe2_oracle.py $(MPE2_CASES)

mpe2-fixtures-commit: $(VENV)/.installed
	$(PY) tests/python/mpe2_oracle.py tests/fixtures/mpe2/cases.json

# The same for rliable: fresh fixtures under target/ (RLIABLE_CASES); `make
# rliable-fixtures-commit` refreshes the committed copy.
RLIABLE_CASES := target/rliable/cases.json
rliable-fixtures: $(VENV)/.rliable
	@mkdir -p $(dir $(RLIABLE_CASES))
	$(PY) tests/python/rliable_oracle.py $(RLIABLE_CASES)

rliable-fixtures-commit: $(VENV)/.rliable
	$(PY) tests/python/rliable_oracle.py tests/fixtures/rliable/cases.json

check-fmt:
	cargo fmt --check

test-rust: tools-cluster
	$(if $(wildcard $(MPE2_CASES)),MPE2_CASES=$(abspath $(MPE2_CASES))) \
	  $(if $(wildcard $(RLIABLE_CASES)),RLIABLE_CASES=$(abspath $(RLIABLE_CASES))) \
	  RAYON_NUM_THREADS=1 cargo test --no-fail-fast
	# The build without gemm's AVX-512 kernels (src/learn/matmul.rs; on a CPU without AVX-512F
	# the default build is the same): its products and update rounds against the ordered product
	# and candle, to the tests' tolerances.
	RAYON_NUM_THREADS=1 cargo test --no-default-features --test matmul --test fastmlp

# compare --plan under GNU parallel and a one-node Slurm cluster started by the script (as root).
test-cluster: tools-cluster
	cargo build --release --quiet --bin maddpg-e
	bash tests/cluster/engines.sh

test-wasm: tools-rust
	wasm-pack test --node
	$(RELAXED_ENV) NODE_ARGS=--experimental-wasm-relaxed-simd wasm-pack test --node -- \
	  --test matmul --test fastmlp

test-browser: tools-chromium dist pkg-relaxed
	node --test --test-concurrency=1 tests/browser/

# --- benchmarks ----------------------------------------------------------------------------
# The benchmarks time a CLI built for this machine's CPU (AVX2 and FMA where it has them), in its
# own target directory so that the portable build's cache stays. Rust never fuses or reorders
# float operations on its own, so its results are bit for bit the portable build's (README,
# "Host-tuned build"); `make native` builds it for training runs too. The default build stays
# portable: a binary built on a cluster's login node must run on every compute node.
# NATIVE_AVX2=1: the build without gemm's AVX-512 kernels (`--no-default-features`, the same
# bits; src/learn/matmul.rs), in its own folder; every bench target below then times it.
NATIVE_AVX2 ?=
NATIVE_DIR := target/native$(if $(NATIVE_AVX2),-avx2)
NATIVE_BIN := $(NATIVE_DIR)/release/maddpg-e
native:
	RUSTFLAGS="-C target-cpu=native" cargo build --release --quiet --bin maddpg-e --target-dir $(NATIVE_DIR) \
	  $(if $(NATIVE_AVX2),--no-default-features)

# BENCH_ENV_CYCLES cycles of MPE2 and ours back to back (the host's speed drifts within minutes):
# the ratio within each cycle, then their median.
BENCH_ENV_CYCLES ?= 3
bench-env: $(VENV)/.installed native
	@rm -f target/bench-env-ratios.txt
	@for c in $$(seq $(BENCH_ENV_CYCLES)); do \
	  $(PY) tests/python/mpe2_bench.py 20000 | tee target/bench-mpe2.json && \
	  $(NATIVE_BIN) bench --only env --steps 5000000 | tee target/bench-ours.json && \
	  $(PY) -c 'import json; a = json.load(open("target/bench-mpe2.json"))["steps_per_second"]; b = json.load(open("target/bench-ours.json"))["steps_per_second"]; print("%.0f" % (b / a))' >> target/bench-env-ratios.txt && \
	  echo "cycle $$c: $$(tail -1 target/bench-env-ratios.txt)x MPE2" || exit 1; done
	@$(PY) -c 'import statistics; r = [float(x) for x in open("target/bench-env-ratios.txt")]; print("ratio: %.0fx MPE2 (median of %d cycles, %.0f-%.0f)" % (statistics.median(r), len(r), min(r), max(r)))'

# The page's reference curves: the browser preset's comparison per experiment in results/page-E
# (regenerate one with the command in its summary.md), copied as gather wrote it.
# The paper-scale panel's: each results/paper-E with finished runs, as public/reference/paper-E.json
# (commit a comparison when all its runs have finished: tests/results.rs checks them all).
reference:
	cargo build --release --quiet --bin maddpg-e
	mkdir -p www/public/reference
	@for e in fixed1 fixed2 random; do \
	  target/release/maddpg-e compare --gather results/page-$$e > /dev/null && \
	  cp results/page-$$e/reference.json www/public/reference/$$e.json || exit 1; done
	@for d in results/paper-*; do [ -f $$d/compare.json ] || continue; \
	  if ! target/release/maddpg-e compare --gather $$d > /dev/null; then \
	    echo "reference: $$d skipped"; continue; fi; \
	  cp $$d/reference.json www/public/reference/$$(basename $$d).json; done
	@cells=""; for d in results/map-*; do [ -f $$d/compare.json ] || continue; \
	  case $$d in *-paper) continue;; esac; \
	  target/release/maddpg-e compare --gather $$d > /dev/null 2>&1 && cells="$$cells $$d" \
	    || echo "reference: $$d has no finished run yet; skipped"; done; \
	  [ -z "$$cells" ] || target/release/maddpg-e map $$cells --out www/public/map

# The paper's scale (Tables 4 and 5, docs/RESULTS.md): the `paper` preset, all three algorithms,
# report seeds 11-15, one comparison per experiment in results/paper-E. Resumable: a comparison
# that exists is continued (finished runs kept, the others resume from their checkpoints), a
# missing one is planned first. Two runs at a time (RESULTS_JOBS), under nice (docs/RESULTS.md
# gives each comparison's wall time on two cores).
RESULTS_EXPERIMENTS ?= fixed1 fixed2 random
RESULTS_SEEDS ?= 11-15
RESULTS_JOBS ?= 2
results: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@for e in $(RESULTS_EXPERIMENTS); do d=results/paper-$$e; \
	  [ -f $$d/compare.json ] || target/release/maddpg-e compare --preset paper --experiment $$e \
	    --seeds $(RESULTS_SEEDS) --out $$d --plan > /dev/null; \
	  nice target/release/maddpg-e compare --resume $$d --jobs $(RESULTS_JOBS); done

# The ablations (docs/RESULTS.md): each of SPEC's and the task issue's choices the other way, on
# fixed1 with the paper preset and report seeds 11-15 (the learned target's arm 11-13), one resumable `compare` per arm in
# results/ablation-NAME (planned if missing, then resumed). The baseline arm is
# results/paper-fixed1 itself. The committed arms ran on today's preset; results/u100-ablation-*
# on the one before its update round every 25 steps (every 100; their baseline:
# results/u100-paper-fixed1), results/before29-* on the one before issue 29
# (results/before29-paper-fixed1).
# ABLATIONS="touch causal" runs some. Each arm: name, preset, algorithms, config changes
# (emotion-only changes run MADDPG-E alone; the others do not read the emotion config).
ABLATION_ARMS := \
  "phi0|paper|maddpg-e|--set emotion.phi=0" \
  "delta0|paper|maddpg-e|--set emotion.delta=0" \
  "omega0|paper|maddpg-e|--set emotion.omega=0" \
  "k0|paper|maddpg-e|--set emotion.k=0" \
  "touch|paper|maddpg-e,maddpg|--set task.criterion=touch" \
  "causal|paper|maddpg-e|--set emotion.timing=causal" \
  "rho-unclamped|paper|maddpg-e|--set emotion.rho_min=-100 --set emotion.rho_max=100" \
  "individual|paper|maddpg-e,maddpg|--set reward.mode=individual" \
  "target-random|paper|maddpg-e,maddpg|--set task.target=random" \
  "target-learned|paper|maddpg-e,maddpg|--set task.target=learned" \
  "browser-preset|touch|maddpg-e,maddpg-icm,maddpg|--set task.criterion=contain"
ABLATIONS ?=
ABLATION_SEEDS ?= 11-15
ablations: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@for arm in $(ABLATION_ARMS); do IFS='|' read -r name preset algos sets <<< "$$arm"; \
	  [ -z "$(ABLATIONS)" ] || [[ " $(ABLATIONS) " == *" $$name "* ]] || continue; \
	  d=results/ablation-$$name; \
	  [ -f $$d/compare.json ] || target/release/maddpg-e compare --preset $$preset --experiment fixed1 \
	    --seeds $(ABLATION_SEEDS) --algos $$algos $$sets --out $$d --plan > /dev/null; \
	  nice target/release/maddpg-e compare --resume $$d --jobs $(RESULTS_JOBS); done
	@$(MAKE) --no-print-directory ablations-table

# The ablation table of docs/RESULTS.md, from the gathered arms' runs.csv and compare.json alone
# (`maddpg-e ablations`: each arm against results/paper-fixed1's same algorithm on the arms'
# seeds; the change column is the config fields in which an arm's request differs). The arms at
# 100: ABLATION_PREFIX=u100- (baseline results/u100-paper-fixed1); tests/results.rs checks that
# RESULTS.md holds both tables as the command prints them. An arm not run yet is left out.
ABLATION_PREFIX ?=
ablations-table: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@arms=(); for arm in $(ABLATION_ARMS); do IFS='|' read -r name rest <<< "$$arm"; \
	  d=results/$(ABLATION_PREFIX)ablation-$$name; [ -f $$d/runs.csv ] && arms+=("$$d"); done; \
	  target/release/maddpg-e ablations --baseline results/$(ABLATION_PREFIX)paper-fixed1 "$${arms[@]}"

# Issue 30's map: where does the emotion reward help? At the browser preset's scale, report seeds
# 11-20, the three algorithms and the control (maddpg-2re: MADDPG with r_e counted twice, what
# MADDPG-E learns from when C = 1), one resumable `compare` per cell in
# results/map-TARGET-REWARD-START (planned if missing, then resumed): the target at rest
# (static), on a random walk, or evading; eq. 5's reward (dense) or without its distance term
# (sparse: reward.distance_coef = 0, only r1-r4); fixed1 or random starts. MAP="evade-sparse-random"
# runs some cells; MAP_JOBS runs at a time (two cores: 2); MAP_BIN a copy of the binary, so that
# a rebuild while the map runs changes none of its cells.
MAP_TARGETS := static random evade
MAP_REWARDS := dense sparse
MAP_STARTS := fixed1 random
MAP ?=
MAP_SEEDS ?= 11-20
MAP_JOBS ?= 2
MAP_BIN ?= target/release/maddpg-e
map: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@for s in $(MAP_STARTS); do for t in $(MAP_TARGETS); do for r in $(MAP_REWARDS); do \
	  name=$$t-$$r-$$s; [ -z "$(MAP)" ] || [[ " $(MAP) " == *" $$name "* ]] || continue; \
	  d=results/map-$$name; sets="--set task.target=$$t"; \
	  [ $$r = sparse ] && sets="$$sets --set reward.distance_coef=0"; \
	  [ -f $$d/compare.json ] || $(MAP_BIN) compare --preset browser --experiment $$s \
	    --seeds $(MAP_SEEDS) --algos maddpg-e,maddpg-icm,maddpg,maddpg-2re $$sets --out $$d --plan > /dev/null; \
	  echo "map: $$name"; nice $(MAP_BIN) compare --resume $$d --jobs $(MAP_JOBS) > /dev/null; \
	  done; done; done

# The map's cells at the paper's scale (issue 30): the `paper` preset, report seeds 11-15, the three
# algorithms, one resumable `compare` per cell in results/map-CELL-paper. MAP_PAPER names the
# cells: the two where the browser-scale map differs most (docs/RESULTS.md: P(E > MADDPG) 0.09
# and 0.80 on the average score). The first, evade-dense-random, is Table 5's task itself
# (`make results`' results/paper-random, the same plan and config), so only the second runs by
# default; MAP_PAPER=evade-dense-random runs it as a cell of its own. Both are at the preset's
# update round every 25 steps; at 100, results/u100-map-random-sparse-random-paper and
# results/u100-paper-random.
MAP_PAPER ?= random-sparse-random
MAP_PAPER_SEEDS ?= 11-15
map-paper: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@for cell in $(MAP_PAPER); do IFS=- read -r t r s <<< "$$cell"; d=results/map-$$cell-paper; \
	  sets="--set task.target=$$t"; [ $$r = sparse ] && sets="$$sets --set reward.distance_coef=0"; \
	  [ -f $$d/compare.json ] || $(MAP_BIN) compare --preset paper --experiment $$s \
	    --seeds $(MAP_PAPER_SEEDS) --algos maddpg-e,maddpg-icm,maddpg $$sets --out $$d --plan > /dev/null; \
	  echo "map-paper: $$cell"; nice $(MAP_BIN) compare --resume $$d --jobs $(MAP_JOBS) > /dev/null; done

# Issue 29's ladder of probe tasks: at the `paper` preset's scale, plain MADDPG on random starts,
# rung by rung from MPE's forces to the calibrated task; then which of the browser preset's
# interface choices makes eq. 4's rung learn. One resumable `compare` per rung in
# $(LADDER_OUT)/NAME (probe runs: not committed, their table goes into docs/TUNING.md), and
# beside each rung the `still` and `nearest` teams on the same task (`eval --policy`, 300
# episodes, in the rung's folder as still.json and nearest.json). Each rung prints one row
# (LADDER_ROW). LADDER="ii ii-spec" runs some; tuning seeds by default (LADDER_SEEDS=11-15
# reports); LADDER_FLAGS adds compare flags (`--episodes 10000`). The four rungs run at the
# preset's update round every 25 steps (results/ladder-i ... iv); the probes after them keep the
# 100 the preset had when docs/TUNING.md's tables were made (UPDATE_100; the preset's 25 came
# after, TUNING.md "The update ratio at the paper's scale"), so this reruns those tables.
UPDATE_100 := --set train.update_every=100
SPEC_INTERFACE := --set task.obs_frame=world --set task.obs_target=offset
MPE_RADII := --set world.chaser.radius=0.075 --set world.target.radius=0.05 --set world.obstacle_radius=0.2
LADDER_RUNGS := \
  "i|--set world.dynamics=mpe $(SPEC_INTERFACE) $(MPE_RADII) --set task.target=random --set task.criterion=touch" \
  "ii|--set task.target=random --set task.criterion=touch" \
  "iii|--set task.target=random --set task.criterion=contain" \
  "iv|--set task.criterion=contain" \
  "ii-spec|$(UPDATE_100) $(SPEC_INTERFACE) --set task.target=random --set task.criterion=touch" \
  "ii-offset|$(UPDATE_100) --set task.obs_target=offset --set task.target=random --set task.criterion=touch" \
  "ii-world|$(UPDATE_100) --set task.obs_frame=world --set task.target=random --set task.criterion=touch" \
  "ii-speed|$(UPDATE_100) --set task.chaser_action=speed --set task.target=random --set task.criterion=touch" \
  "iii-mpe-radii|$(UPDATE_100) $(MPE_RADII) --set task.target=random --set task.criterion=contain" \
  "iii-swept|$(UPDATE_100) --set task.swept=true --set task.target=random --set task.criterion=contain"
# One row per rung: each seed's average score (5 x success) over the run's last 5,000 episodes
# (or last sixth), beside the first's, and the seeds on which it is above `still`'s and rising.
define LADDER_ROW
import csv, glob, json, sys
name, d = sys.argv[1:]
still, near = (5 * json.load(open(d + "/" + p + ".json"))["success_rate"] for p in ("still", "nearest"))
rows = []
for sd in sorted(glob.glob(d + "/maddpg/seed*/"), key=lambda s: int(s.rstrip("/").split("seed")[-1])):
    sc = [float(r["score"]) for r in csv.DictReader(open(sd + "episodes.csv"))]
    if not sc: continue
    b = min(5000, max(1, len(sc) // 6))
    rows.append((sd.rstrip("/").split("seed")[-1], sum(sc[:b]) / b, sum(sc[-b:]) / b, len(sc)))
ok = sum(last > still and last > first for _, first, last, _ in rows)
print("rung %-14s still %.2f, nearest %.2f | last %s episodes per seed: %s | above still and rising: %d/%d" % (
    name, still, near, "/".join(sorted({str(min(5000, max(1, n // 6))) for *_, n in rows})),
    ", ".join("%s: %.2f (first %.2f)" % (s, l, f) for s, f, l, _ in rows), ok, len(rows)))
endef
export LADDER_ROW
LADDER ?=
LADDER_SEEDS ?= 1-10
LADDER_OUT ?= runs/ladder
ladder: tools-rust
	cargo build --release --quiet --bin maddpg-e
	@for rung in $(LADDER_RUNGS); do IFS='|' read -r name sets <<< "$$rung"; \
	  [ -z "$(LADDER)" ] || [[ " $(LADDER) " == *" $$name "* ]] || continue; \
	  d=$(LADDER_OUT)/$$name; mkdir -p $(LADDER_OUT); \
	  [ -f $$d/compare.json ] || target/release/maddpg-e compare --preset paper --experiment random \
	    --seeds $(LADDER_SEEDS) --algos maddpg $$sets $(LADDER_FLAGS) --out $$d --plan > /dev/null; \
	  nice target/release/maddpg-e compare --resume $$d --jobs $(RESULTS_JOBS) > /dev/null 2>&1; \
	  target/release/maddpg-e compare --gather $$d > /dev/null 2>&1; \
	  for p in still nearest; do target/release/maddpg-e eval --policy $$p --preset paper \
	    --experiment random --episodes 300 --seed 7 $$sets > $$d/$$p.json; done; \
	  python3 -c "$$LADDER_ROW" $$name $$d; done

# The training benchmark, native and wasm under Node, the same workload (src/experiments/bench.rs):
# target/bench/native.json and target/bench/wasm-node.json, then the wasm/native ratios. With
# BENCH_CHROMIUM=1 also in headless Chromium (the page's wasm package, in a module worker):
# target/bench/wasm-chromium.json. With a BENCH_PYTHON that imports torch, PyTorch's round too.
BENCH_PYTHON ?= python3
BENCH_SCALE ?= 1
BENCH_CHROMIUM ?=
bench: tools-rust native
	@mkdir -p target/bench
	@rm -f target/bench/wasm-chromium.json
	RAYON_NUM_THREADS=1 $(NATIVE_BIN) bench --json --scale $(BENCH_SCALE) --out target/bench/native.json
	wasm-pack build --release --target nodejs --out-dir target/pkg-node
	node bench/wasm-node.mjs $(BENCH_SCALE) target/bench/wasm-node.json
	@if [ -n "$(BENCH_CHROMIUM)" ]; then $(MAKE) --no-print-directory tools-chromium dist && \
	  node tests/browser/bench-wasm.mjs $(BENCH_SCALE) target/bench/wasm-chromium.json; fi
	@python3 -c 'import json; n = json.load(open("target/bench/native.json")); w = json.load(open("target/bench/wasm-node.json")); \
	  r = lambda a, b: "%.2fx" % (a / b); print("wasm/native: env", r(w["env_steps_per_s"], n["env_steps_per_s"]), \
	  "| rounds 1024", r(w["update_rounds_per_s"]["1024"], n["update_rounds_per_s"]["1024"]), \
	  "| rounds 256", r(w["update_rounds_per_s"]["256"], n["update_rounds_per_s"]["256"]), \
	  "| act", r(n["act_us"], w["act_us"]), "| episode", r(n["episode_ms"], w["episode_ms"])); \
	  print("ICM, fast/candle speed-up: bonus native", r(n["icm_bonus_candle_us"], n["icm_bonus_us"]), \
	  "wasm", r(w["icm_bonus_candle_us"], w["icm_bonus_us"]), "| update native", \
	  r(n["icm_update_candle_ms"], n["icm_update_ms"]), "wasm", r(w["icm_update_candle_ms"], w["icm_update_ms"]))'
	@if $(BENCH_PYTHON) -c 'import torch' 2>/dev/null; then \
	  $(BENCH_PYTHON) bench/torch_update.py $(BENCH_SCALE) target/bench/torch.json && \
	  python3 -c 'import json, os; t = json.load(open("target/bench/torch.json")); \
	    r = lambda f: " | ".join("%s %.2fx" % (k, f(k)) for k in ("1024", "256")); \
	    [print(name + "/PyTorch rounds:", r(lambda k: j["update_rounds_per_s"][k] / t["update_rounds_per_s"][k]), \
	      "| act %.2fx" % (t["act_us"] / j["act_us"])) \
	     for name, f in (("native", "native"), ("wasm (Node)", "wasm-node"), ("wasm (Chromium)", "wasm-chromium")) \
	     if os.path.exists("target/bench/%s.json" % f) for j in [json.load(open("target/bench/%s.json" % f))]]'; \
	else echo "PyTorch side skipped: $(BENCH_PYTHON) cannot import torch (pip install -r bench/requirements-torch.txt, or BENCH_PYTHON=...)"; fi

# The speed goals' ratios from runs interleaved in time (bench/ratios.py): BENCH_CYCLES cycles of
# native, wasm (Node) and PyTorch back to back at BENCH_RATIO_SCALE, the median ratio per goal.
# Needs a BENCH_PYTHON that imports torch; with BENCH_CHROMIUM=1 Chromium joins each cycle, and
# with BENCH_RELAXED=1 the opt-in relaxed package (Node, and Chromium with BENCH_CHROMIUM).
BENCH_CYCLES ?= 7
BENCH_RATIO_SCALE ?= 0.3
bench-ratios: tools-rust native
	@$(BENCH_PYTHON) -c 'import torch' 2>/dev/null || { echo "bench-ratios: $(BENCH_PYTHON) cannot import torch (pip install -r bench/requirements-torch.txt in a venv, then BENCH_PYTHON=V/bin/python)"; exit 1; }
	@mkdir -p target/bench
	wasm-pack build --release --target nodejs --out-dir target/pkg-node
	@if [ -n "$(BENCH_CHROMIUM)" ]; then $(MAKE) --no-print-directory tools-chromium dist; fi
	@if [ -n "$(BENCH_RELAXED)" ]; then $(MAKE) --no-print-directory pkg-relaxed; fi
	python3 bench/ratios.py $(BENCH_CYCLES) $(BENCH_RATIO_SCALE) $(NATIVE_BIN) $(BENCH_PYTHON) \
	  target/bench/ratios.json $(if $(BENCH_CHROMIUM),chromium,) $(if $(BENCH_RELAXED),relaxed,)

bench-update: native
	@for b in 1024 256; do RAYON_NUM_THREADS=1 $(NATIVE_BIN) bench --only update --batch $$b --rounds 200; done

# How a round and a step grow with the team: 2 to 8 chasers, one JSON line each.
bench-scaling: native
	@mkdir -p target/bench
	RAYON_NUM_THREADS=1 $(NATIVE_BIN) bench --only scaling --scale $(BENCH_SCALE) | tee target/bench/scaling.jsonl

bench-browser: tools-chromium dist
	node tests/browser/bench-seeds.mjs

bench-first-chart: tools-chromium dist
	node tests/browser/first-chart.mjs
