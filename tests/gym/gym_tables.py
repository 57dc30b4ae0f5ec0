"""Print gymnasium's transition tables as JSON, for tests/tests/gym_oracle.rs.

FrozenLake-v1 4x4 (slippery and not) and Taxi-v3: P[s][a] as lists of [probability, next state,
reward, terminated], their initial-state distributions and their registered step limits. Needs
gymnasium (`.ci/run` installs gymnasium==1.2.3 in target/gym-venv); exits non-zero without it.
"""

import json
import sys

import gymnasium as gym


def table(env):
    """P[s][a] of an unwrapped toy-text env, as plain lists.

    Probabilities are written as Python's repr (the shortest string that reads back to the same
    double), as strings, so the test parses them with Rust's correctly rounded parser and can
    compare them bit for bit.
    """
    p = env.unwrapped.P
    return [
        [[[repr(float(q)), int(s2), float(r), bool(t)] for (q, s2, r, t) in p[s][a]] for a in range(env.action_space.n)]
        for s in range(env.observation_space.n)
    ]


def describe(env):
    return {
        "table": table(env),
        "initial": [repr(float(x)) for x in env.unwrapped.initial_state_distrib],
        "max_episode_steps": env.spec.max_episode_steps,
    }


def main():
    out = {
        "gymnasium": gym.__version__,
        "frozen_lake_slippery": describe(gym.make("FrozenLake-v1", map_name="4x4", is_slippery=True)),
        "frozen_lake_not_slippery": describe(gym.make("FrozenLake-v1", map_name="4x4", is_slippery=False)),
        "taxi": describe(gym.make("Taxi-v3")),
    }
    # Reset's samples come from the initial distribution: record which states 5000 resets reach.
    taxi = gym.make("Taxi-v3")
    seen = set()
    for seed in range(5000):
        state, _ = taxi.reset(seed=seed)
        seen.add(int(state))
    out["taxi"]["reset_states"] = sorted(seen)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
