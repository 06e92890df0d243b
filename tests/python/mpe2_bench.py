"""Steps per second of MPE2's simple_tag_v3 (3 adversaries, 1 good agent, 2 obstacles), with
random continuous actions, observations and rewards: the reference for `make bench-env`.

Usage: python mpe2_bench.py [STEPS]
"""

import json
import sys
import time

import numpy as np
from mpe2 import simple_tag_v3

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
env = simple_tag_v3.parallel_env(max_cycles=50, continuous_actions=True)
rng = np.random.default_rng(0)
obs, _ = env.reset(seed=0)
t0 = time.perf_counter()
for _ in range(steps):
    acts = {a: rng.uniform(0, 1, 5).astype(np.float32) for a in env.agents}
    obs, rew, term, trunc, _ = env.step(acts)
    if not env.agents:
        obs, _ = env.reset()
secs = time.perf_counter() - t0
print(json.dumps({"env": "mpe2 simple_tag_v3", "steps": steps, "seconds": round(secs, 4),
                  "steps_per_second": round(steps / secs)}))
