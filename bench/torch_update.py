"""The training benchmark's update round and action in PyTorch, for `make bench`'s ratios.

The same workload as `maddpg-e bench` (src/experiments/bench.rs): three chasers, per chaser an
actor obs 18 -> 64 -> 64 -> 2 (ReLU, tanh out) and a centralised critic 60 -> 64 -> 64 -> 1, each
with a target copy; one update round is every critic (eq. 8), every actor (eq. 7, through the
updated critic) and the soft target updates (eq. 9), with Adam, gradient norms clipped to 0.5 per
variable, on random batches; eager mode, one thread. Writes a JSON object with
`update_rounds_per_s` ({"1024": .., "256": ..}) and `act_us` (one action for each chaser).

    python bench/torch_update.py SCALE OUT.json
"""

import json
import sys
import time

import torch
from torch import nn

N, OBS, ACT = 3, 18, 2
GAMMA, TAU, LR, CLIP, REG = 0.98, 0.01, 0.01, 0.5, 1e-3


def mlp(dims):
    layers = []
    for k in range(len(dims) - 1):
        layers.append(nn.Linear(dims[k], dims[k + 1]))
        if k < len(dims) - 2:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class Learners:
    def __init__(self):
        self.actors = [mlp([OBS, 64, 64, ACT]) for _ in range(N)]
        self.critics = [mlp([N * (OBS + ACT), 64, 64, 1]) for _ in range(N)]
        self.t_actors = [mlp([OBS, 64, 64, ACT]) for _ in range(N)]
        self.t_critics = [mlp([N * (OBS + ACT), 64, 64, 1]) for _ in range(N)]
        for t, s in zip(self.t_actors + self.t_critics, self.actors + self.critics):
            t.load_state_dict(s.state_dict())
        self.a_opt = [torch.optim.Adam(a.parameters(), lr=LR) for a in self.actors]
        self.c_opt = [torch.optim.Adam(c.parameters(), lr=LR) for c in self.critics]

    def update(self, obs, act, rew, nxt, done):
        # obs, nxt: [B, N, OBS]; act: [B, N, ACT]; rew: [B, N]; done: [B]
        b = obs.shape[0]
        flat_obs, flat_nxt, flat_act = obs.reshape(b, -1), nxt.reshape(b, -1), act.reshape(b, -1)
        with torch.no_grad():
            nxt_act = torch.cat([torch.tanh(self.t_actors[i](nxt[:, i])) for i in range(N)], 1)
        for i in range(N):
            with torch.no_grad():
                q_next = self.t_critics[i](torch.cat([flat_nxt, nxt_act], 1)).squeeze(1)
                y = rew[:, i] + GAMMA * (1.0 - done) * q_next
            q = self.critics[i](torch.cat([flat_obs, flat_act], 1)).squeeze(1)
            loss = ((q - y) ** 2).mean()
            self.c_opt[i].zero_grad()
            loss.backward()
            for p in self.critics[i].parameters():
                torch.nn.utils.clip_grad_norm_([p], CLIP)
            self.c_opt[i].step()
        for i in range(N):
            pre = self.actors[i](obs[:, i])
            joint = act.clone()
            joint[:, i] = torch.tanh(pre)
            q = self.critics[i](torch.cat([flat_obs, joint.reshape(b, -1)], 1))
            loss = -q.mean() + REG * (pre ** 2).mean()
            self.a_opt[i].zero_grad()
            loss.backward()
            for p in self.actors[i].parameters():
                torch.nn.utils.clip_grad_norm_([p], CLIP)
            self.a_opt[i].step()
        with torch.no_grad():
            for t, s in zip(self.t_actors + self.t_critics, self.actors + self.critics):
                for tp, sp in zip(t.parameters(), s.parameters()):
                    tp.mul_(1 - TAU).add_(sp, alpha=TAU)

    def act(self, obs):
        with torch.no_grad():
            return [torch.tanh(self.actors[i](obs[i])) for i in range(N)]


def main():
    scale = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    out = sys.argv[2] if len(sys.argv) > 2 else None
    torch.set_num_threads(1)
    torch.manual_seed(1)
    L = Learners()
    rounds = {}
    for batch in (1024, 256):
        k = max(2, round(100 * scale * 1024 / batch))
        data = lambda: (torch.rand(batch, N, OBS) * 2 - 1, torch.rand(batch, N, ACT) * 2 - 1,
                        torch.rand(batch, N) * 2 - 1, torch.rand(batch, N, OBS) * 2 - 1,
                        torch.zeros(batch))
        L.update(*data())
        batches = [data() for _ in range(min(k, 20))]
        t0 = time.perf_counter()
        for r in range(k):
            L.update(*batches[r % len(batches)])
        rounds[str(batch)] = k / (time.perf_counter() - t0)
    o = torch.rand(N, 1, OBS)
    calls = max(10, round(20000 * scale))
    L.act(o)
    t0 = time.perf_counter()
    for _ in range(calls):
        L.act(o)
    act_us = (time.perf_counter() - t0) * 1e6 / calls
    res = {"target": "pytorch", "torch": torch.__version__, "threads": torch.get_num_threads(),
           "update_rounds_per_s": rounds, "act_us": act_us,
           "workload": {"scale": scale, "act_calls": calls}}
    text = json.dumps(res)
    print(text)
    if out:
        with open(out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
