"""PPO (Stable-Baselines3) on the agent leaf of trees/place_agent.yaml: cubeA starts in the hand,
the agent moves the grip point and the gripper, rewarded by seed 001's shaped stacking reward
(or the sparse goal). The tree and the scene are arbor's; Python only trains. Then the actor is
evaluated on episodes of a seed it never trained on and exported to ONNX, which the tree's
`model:` (or a `policy` leaf) runs under run-tree.

Not part of CI (PyTorch). Run from the repository root:

    pip install ./python "stable-baselines3>=2.3" onnx
    python python/examples/train_ppo_place.py --steps 200000 --out models/place_ppo.onnx

Prints JSON lines: evaluation success against environment steps, the training time, and the
final evaluation.
"""

import argparse
import json
import time

import numpy as np
import torch

import arbor
from arbor.vector import sb3


def evaluate(model, episodes, seed, reward):
    env = arbor.make_env("trees/place_agent.yaml", reward=reward)
    wins = 0
    for i in range(episodes):
        obs, _ = env.reset(seed=seed, options={"episode": i})
        while True:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, term, trunc, info = env.step(action)
            if term or trunc:
                wins += bool(info["outcome"]["success"])
                break
    return wins / episodes


class Actor(torch.nn.Module):
    """The deterministic actor: observation → mean action, clipped to the command's ±1."""

    def __init__(self, policy):
        super().__init__()
        self.policy = policy

    def forward(self, obs):
        features = self.policy.extract_features(obs, self.policy.pi_features_extractor)
        latent = self.policy.mlp_extractor.forward_actor(features)
        return torch.clamp(self.policy.action_net(latent), -1.0, 1.0)


def export(model, path, width):
    actor = Actor(model.policy).eval()
    # The TorchScript exporter: no stack traces or file paths of this machine in the file.
    torch.onnx.export(actor, torch.zeros(1, width), path, input_names=["obs"], output_names=["action"],
                      dynamo=False)


def main():
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=200_000)
    p.add_argument("--envs", type=int, default=2)
    p.add_argument("--reward", default="stack", help="stack (seed 001's shaped) or goal (sparse)")
    p.add_argument("--train-seed", type=int, default=1000)
    p.add_argument("--eval-seed", type=int, default=9000, help="never trained on")
    p.add_argument("--eval-episodes", type=int, default=50)
    p.add_argument("--eval-every", type=int, default=25_000)
    p.add_argument("--out", default=None, help="export the actor to this ONNX file")
    a = p.parse_args()

    venv = sb3(arbor.VecEnv("trees/place_agent.yaml", num_envs=a.envs, seed=a.train_seed, reward=a.reward))
    model = PPO("MlpPolicy", venv, seed=0, verbose=0, n_steps=1024, batch_size=256,
                policy_kwargs={"net_arch": {"pi": [64, 64], "vf": [64, 64]}})
    t0 = time.perf_counter()

    class Curve(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next = a.eval_every

        def _on_step(self):
            if self.num_timesteps >= self.next:
                self.next += a.eval_every
                rate = evaluate(self.model, 20, a.eval_seed + 1, a.reward)
                print(json.dumps({"env_steps": self.num_timesteps, "train_s": round(time.perf_counter() - t0, 1),
                                  "success_20": rate}), flush=True)
            return True

    model.learn(a.steps, callback=Curve())
    train_s = time.perf_counter() - t0
    rate = evaluate(model, a.eval_episodes, a.eval_seed, a.reward)
    print(json.dumps({"env_steps": a.steps, "train_s": round(train_s, 1), "reward": a.reward,
                      "eval_seed": a.eval_seed, "eval_episodes": a.eval_episodes, "success": rate}), flush=True)
    if a.out:
        export(model, a.out, venv.observation_space.shape[0])
        print(json.dumps({"exported": a.out}))


if __name__ == "__main__":
    main()
