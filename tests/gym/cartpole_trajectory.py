"""Replays CartPole-v1 episodes in gymnasium for tests/tests/cartpole_oracle.rs.

Reads JSON from stdin: a list of episodes, each {"state": [x, x_dot, theta, theta_dot], "actions": [...]}.
Each episode starts from gymnasium.make("CartPole-v1") after reset, its state set to the given one (as
env.unwrapped.state), and steps the actions until the episode ends or they run out. Prints JSON: the gymnasium
version and, per episode, every step's full-precision state (Python repr strings, read back bit for bit),
observation, reward, terminated and truncated.
"""

import json
import sys

import gymnasium as gym
import numpy as np


def main():
    episodes = json.load(sys.stdin)
    out = []
    env = gym.make("CartPole-v1")
    for ep in episodes:
        env.reset(seed=0)
        env.unwrapped.state = np.array(ep["state"], dtype=np.float64)
        steps = []
        for a in ep["actions"]:
            obs, reward, terminated, truncated, _ = env.step(int(a))
            steps.append(
                {
                    "state": [repr(float(v)) for v in env.unwrapped.state],
                    "obs": [repr(float(v)) for v in obs],
                    "reward": float(reward),
                    "terminated": bool(terminated),
                    "truncated": bool(truncated),
                }
            )
            if terminated or truncated:
                break
        out.append(steps)
    json.dump({"gymnasium": gym.__version__, "episodes": out}, sys.stdout)


if __name__ == "__main__":
    main()
