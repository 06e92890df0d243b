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


def clip_each(params):
    """Each variable's gradient scaled down to norm CLIP where larger (openai/maddpg)."""
    grads = [p.grad for p in params]
    norms = torch._foreach_norm(grads)
    scales = [torch.clamp(CLIP / (n + 1e-12), max=1.0) for n in norms]
    torch._foreach_mul_(grads, scales)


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
        # One optimizer per kind over every chaser's parameters (the same arithmetic as one per
        # chaser), with PyTorch's multi-tensor (foreach) kernels: the fastest eager set-up found.
        self.a_params = [p for a in self.actors for p in a.parameters()]
        self.c_params = [p for c in self.critics for p in c.parameters()]
        self.a_opt = torch.optim.Adam(self.a_params, lr=LR, foreach=True)
        self.c_opt = torch.optim.Adam(self.c_params, lr=LR, foreach=True)
        self.targets = [p for t in self.t_actors + self.t_critics for p in t.parameters()]
        self.sources = [p for s in self.actors + self.critics for p in s.parameters()]

    def update(self, obs, act, rew, nxt, done):
        # obs, nxt: [B, N, OBS]; act: [B, N, ACT]; rew: [B, N]; done: [B]
        b = obs.shape[0]
        flat_obs, flat_nxt, flat_act = obs.reshape(b, -1), nxt.reshape(b, -1), act.reshape(b, -1)
        with torch.no_grad():
            nxt_act = torch.cat([torch.tanh(self.t_actors[i](nxt[:, i])) for i in range(N)], 1)
        cur_in = torch.cat([flat_obs, flat_act], 1)
        nxt_in = torch.cat([flat_nxt, nxt_act], 1)
        loss = 0.0
        for i in range(N):
            with torch.no_grad():
                q_next = self.t_critics[i](nxt_in).squeeze(1)
                y = rew[:, i] + GAMMA * (1.0 - done) * q_next
            q = self.critics[i](cur_in).squeeze(1)
            loss = loss + ((q - y) ** 2).mean()
        self.c_opt.zero_grad(set_to_none=True)
        loss.backward()
        clip_each(self.c_params)
        self.c_opt.step()
        loss = 0.0
        for i in range(N):
            pre = self.actors[i](obs[:, i])
            joint = act.clone()
            joint[:, i] = torch.tanh(pre)
            q = self.critics[i](torch.cat([flat_obs, joint.reshape(b, -1)], 1))
            loss = loss - q.mean() + REG * (pre ** 2).mean()
        self.a_opt.zero_grad(set_to_none=True)
        loss.backward()
        clip_each(self.a_params)
        self.a_opt.step()
        with torch.no_grad():
            torch._foreach_lerp_(self.targets, self.sources, TAU)  # eq. 9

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
