"""The DDQN benchmark of bridge/benches/ddqn.rs in PyTorch (CPU), for the side-by-side ratios.

Same network (dueling MLP 4-64-64 -> V + A - mean A, 16 actions), batch 64, replay buffer of 10,000,
Adam (lr 1e-3, eps 1e-8, no weight decay), Huber loss, gradient-norm clipping at 10, double-DQN targets,
hard target update every 250 updates, epsilon 0.1, one update per step; then batch-1 greedy action
selection (forward + argmax) under torch.no_grad(). Prints one line of JSON.

    target/torch-venv/bin/python3 tools/ddqn_torch_bench.py          (tools/ddqn-bench.sh runs it)
"""

import json
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

INPUTS, ACTIONS, HIDDEN, BATCH, BUFFER = 4, 16, 64, 64, 10_000
WARMUP, STEPS, SELECTS = 500, 5_000, 50_000
GAMMA, PERIOD, EPSILON = 0.95, 250, 0.1


class Dueling(nn.Module):
    def __init__(self):
        super().__init__()
        self.trunk = nn.Sequential(nn.Linear(INPUTS, HIDDEN), nn.ReLU(), nn.Linear(HIDDEN, HIDDEN), nn.ReLU())
        self.value = nn.Linear(HIDDEN, 1)
        self.advantage = nn.Linear(HIDDEN, ACTIONS)

    def forward(self, x):
        h = self.trunk(x)
        a = self.advantage(h)
        return self.value(h) + a - a.mean(dim=1, keepdim=True)


def main():
    torch.set_num_threads(1)
    torch.manual_seed(1)
    rng = np.random.default_rng(2)
    online, target = Dueling(), Dueling()
    target.load_state_dict(online.state_dict())
    opt = torch.optim.Adam(online.parameters(), lr=1e-3, eps=1e-8, weight_decay=0.0)
    obs_buf = np.zeros((BUFFER, INPUTS), np.float32)
    next_buf = np.zeros((BUFFER, INPUTS), np.float32)
    act_buf = np.zeros(BUFFER, np.int64)
    rew_buf = np.zeros(BUFFER, np.float32)
    done_buf = np.zeros(BUFFER, np.float32)
    state = {"len": 0, "head": 0, "updates": 0}
    obs = rng.random(INPUTS, dtype=np.float32)

    def select(o):
        if rng.random() < EPSILON:
            return int(rng.integers(ACTIONS))
        with torch.no_grad():
            return int(online(torch.from_numpy(o).unsqueeze(0)).argmax(dim=1).item())

    def step():
        nonlocal obs
        a = select(obs)
        nxt = rng.random(INPUTS, dtype=np.float32)
        h = state["head"]
        obs_buf[h], next_buf[h], act_buf[h] = obs, nxt, a
        rew_buf[h], done_buf[h] = rng.random(), float(rng.random() < 0.01)
        state["head"] = (h + 1) % BUFFER
        state["len"] = min(state["len"] + 1, BUFFER)
        obs = nxt
        if state["len"] < BATCH:
            return
        idx = rng.integers(state["len"], size=BATCH)
        o, n = torch.from_numpy(obs_buf[idx]), torch.from_numpy(next_buf[idx])
        acts = torch.from_numpy(act_buf[idx]).unsqueeze(1)
        r, d = torch.from_numpy(rew_buf[idx]), torch.from_numpy(done_buf[idx])
        with torch.no_grad():
            best = online(n).argmax(dim=1, keepdim=True)
            y = r + GAMMA * (1.0 - d) * target(n).gather(1, best).squeeze(1)
        q = online(o).gather(1, acts).squeeze(1)
        loss = F.smooth_l1_loss(q, y)
        opt.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(online.parameters(), 10.0)
        opt.step()
        state["updates"] += 1
        if state["updates"] % PERIOD == 0:
            target.load_state_dict(online.state_dict())

    for _ in range(WARMUP):
        step()
    t0 = time.perf_counter()
    for _ in range(STEPS):
        step()
    train = STEPS / (time.perf_counter() - t0)
    probe = torch.from_numpy(rng.random(INPUTS, dtype=np.float32)).unsqueeze(0)
    t0 = time.perf_counter()
    with torch.no_grad():
        for _ in range(SELECTS):
            int(online(probe).argmax(dim=1).item())
    select_us = (time.perf_counter() - t0) * 1e6 / SELECTS
    print(json.dumps({"impl": "pytorch " + torch.__version__, "train_steps_per_s": round(train),
                      "select_us": round(select_us, 2), "updates": state["updates"]}))


if __name__ == "__main__":
    main()
