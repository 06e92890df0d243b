"""Writes the fixtures that check our `mpe` dynamics against MPE2 itself.

For each case we set one initial state in MPE2's simple_tag_v3 (3 adversaries = our chasers,
1 good agent = our target, 2 obstacles), play seeded random continuous actions, and record every
entity's position and velocity after every step. Our action (ax, ay) in [-1, 1]^2 is MPE2's
continuous action [0, max(-ax, 0), max(ax, 0), max(-ay, 0), max(ay, 0)] (simple_env._set_action:
u = (a[2] - a[1], a[4] - a[3]) * accel).

Usage: python mpe2_oracle.py OUT.json   (run by `make test` in a venv with mpe2 installed)
"""

import json
import sys
from importlib.metadata import version

import numpy as np
from mpe2 import simple_tag_v3

STEPS = 50

CASES = [
    # name, chasers, target, obstacles, chaser velocities, target velocity, action scale
    ("fixed1", [[-0.60, 0.30], [0.00, 0.50], [0.50, -0.20]], [0.00, 0.10],
     [[-0.10, -0.15], [0.55, 0.55]], None, None, 1.0),
    ("fixed2", [[0.45, -0.15], [0.60, 0.60], [0.65, -0.52]], [0.65, 0.00],
     [[0.40, 0.45], [0.40, -0.55]], None, None, 1.0),
    # Chasers overlapping each other and the target, one inside an obstacle: the soft contacts fire.
    ("crowded", [[0.00, 0.00], [0.10, 0.00], [0.05, 0.08]], [0.02, 0.03],
     [[0.30, 0.00], [-0.50, -0.50]], None, None, 0.3),
    # The same crowd moving fast at the start, with full-throttle actions: the speed clip fires.
    ("crowded_moving", [[-0.40, -0.40], [-0.30, -0.45], [-0.35, -0.30]], [-0.50, -0.50],
     [[-0.45, -0.45], [0.50, 0.50]], [[0.9, 0.1], [-0.5, 0.7], [0.0, -1.2]], [1.5, 0.0], 1.0),
]


def random_case(rng, name):
    chasers = rng.uniform(-1, 1, (3, 2)).round(6).tolist()
    target = rng.uniform(-1, 1, 2).round(6).tolist()
    obstacles = rng.uniform(-0.9, 0.9, (2, 2)).round(6).tolist()
    return (name, chasers, target, obstacles, None, None, 1.0)


def to_mpe(a):
    ax, ay = a
    return np.array([0.0, max(-ax, 0.0), max(ax, 0.0), max(-ay, 0.0), max(ay, 0.0)],
                    dtype=np.float32)


def run_case(case, seed):
    name, chasers, target, obstacles, cvel, tvel, scale = case
    cvel = cvel or [[0.0, 0.0]] * 3
    tvel = tvel or [0.0, 0.0]
    rng = np.random.default_rng(seed)
    actions = (rng.uniform(-1, 1, (STEPS, 4, 2)) * scale).round(6)
    if name == "crowded_moving":
        actions = np.sign(actions)  # full throttle, every step
    # MPE2's action space is float32: keep every action exactly representable in it.
    actions = actions.astype(np.float32).astype(np.float64)
    env = simple_tag_v3.parallel_env(
        num_good=1, num_adversaries=3, num_obstacles=2, max_cycles=10 * STEPS,
        continuous_actions=True)
    env.reset(seed=seed)
    world = env.unwrapped.world
    for i, agent in enumerate(world.agents):
        pos, vel = (chasers[i], cvel[i]) if i < 3 else (target, tvel)
        agent.state.p_pos = np.array(pos, dtype=np.float64)
        agent.state.p_vel = np.array(vel, dtype=np.float64)
    for j, lm in enumerate(world.landmarks):
        lm.state.p_pos = np.array(obstacles[j], dtype=np.float64)
        lm.state.p_vel = np.zeros(2)
    names = [a.name for a in world.agents]
    expected = []
    for t in range(STEPS):
        env.step({n: to_mpe(actions[t][i]) for i, n in enumerate(names)})
        ag = world.agents
        expected.append({
            "chasers": [a.state.p_pos.tolist() for a in ag[:3]],
            "chaser_velocities": [a.state.p_vel.tolist() for a in ag[:3]],
            "target": ag[3].state.p_pos.tolist(),
            "target_velocity": ag[3].state.p_vel.tolist(),
        })
    env.close()
    return {
        "name": name,
        "input": {
            "dynamics": "mpe",
            "chasers": chasers, "target": target, "obstacles": obstacles,
            "chaser_velocities": cvel, "target_velocity": tvel,
            "actions": actions.tolist(),
        },
        "expected": expected,
    }


def main():
    out = sys.argv[1]
    rng = np.random.default_rng(2023)
    cases = CASES + [random_case(rng, f"random{k}") for k in range(3)]
    doc = {
        "source": f"mpe2 {version('mpe2')}, pettingzoo {version('pettingzoo')}, "
                  f"numpy {version('numpy')}: simple_tag_v3.parallel_env(continuous_actions=True)",
        "steps": STEPS,
        "cases": [run_case(c, seed) for seed, c in enumerate(cases)],
    }
    with open(out, "w") as f:
        json.dump(doc, f)
        f.write("\n")
    print(f"mpe2 oracle: wrote {len(doc['cases'])} cases of {STEPS} steps to {out}")


if __name__ == "__main__":
    main()
