#!/usr/bin/env python3
"""A learned choice between subtrees, trained inside its running tree: the ``choose`` node of a
tree (``trees/hockey_play_choose.yaml``) is the agent of ``arbor.VecEnv``, its action the index
of the child to run. Two stages, as seed 002 planned hierarchical RL on top of its leaves:

1. cloning: the scripted choice of ``trees/hockey_play.yaml`` (defend an approaching puck, hit a
   slow one in the own half, else get ready), acted in the environments and recorded, is fitted
   by a classifier with the node's observation;
2. PPO (Stable-Baselines3) from the cloned classifier, on the ``serves`` reward (+1 a serve
   scored, -1 one conceded).

The classifier's scores are exported to ONNX (one per child) for ``run-tree``, which runs the
largest. Not part of CI (PyTorch).

    python -m arbor.training.train_choice --tree trees/hockey_play_choose.yaml \\
        --clone-episodes 200 --ppo-steps 300000 --out models/play_choice.onnx
"""

import argparse
import json
import os
import tempfile
import time

import numpy as np
import torch
from torch import nn

import arbor
from arbor.vector import sb3

# The children of trees/hockey_play_choose.yaml, in order.
DEFEND, HIT, PREPARE, READY = 0, 1, 2, 3


def scripted(obs):
    """trees/hockey_play.yaml's choice from the node's observation (puck position, velocity,
    mallet position, velocity; table frame): its reactive fallback's first branch that holds."""
    x, vx = obs[:, 0], obs[:, 2]
    speed = np.hypot(obs[:, 2], obs[:, 3])
    return np.where(vx < -0.1, DEFEND, np.where((x < 0.0) & (speed < 0.3), HIT, READY))


def net(width, choices, hidden):
    layers, w = [], width
    for h in hidden:
        layers += [nn.Linear(w, h), nn.Tanh()]
        w = h
    return nn.Sequential(*layers), nn.Linear(w, choices)


def clone(tree, episodes, seed, envs, hidden, epochs, smoothing):
    """Acts the scripted choice in `envs` environments for `episodes` episodes and fits it."""
    venv = arbor.VecEnv(tree, num_envs=envs, reward="serves")
    obs, _ = venv.reset(seed=seed)
    xs, ys, done = [], [], 0
    while done < episodes:
        a = scripted(obs)
        xs.append(obs.copy())
        ys.append(a)
        obs, _, term, trunc, _ = venv.step(a)
        done += int(np.sum(term | trunc))
    venv.close()
    x = torch.tensor(np.concatenate(xs), dtype=torch.float32)
    y = torch.tensor(np.concatenate(ys), dtype=torch.long)
    body, head = net(x.shape[1], 4, hidden)
    model = nn.Sequential(body, head)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    g = torch.Generator().manual_seed(0)
    for _ in range(epochs):
        perm = torch.randperm(len(x), generator=g)
        for i in range(0, len(x), 1024):
            b = perm[i:i + 1024]
            # Smoothed labels leave every child some probability: PPO explores from there.
            loss = nn.functional.cross_entropy(model(x[b]), y[b], label_smoothing=smoothing)
            opt.zero_grad()
            loss.backward()
            opt.step()
    with torch.no_grad():
        acc = float((model(x).argmax(1) == y).float().mean())
    return body, head, {"clone_frames": len(x), "clone_accuracy": acc}


def export(body, head, width, path):
    """The scores, written whole or not at all: exported beside the target, then renamed."""
    model = nn.Sequential(body, head).eval()
    out_dir = os.path.dirname(os.path.abspath(path))
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out_dir) as scratch:
        tmp = os.path.join(scratch, "choice.onnx")
        torch.onnx.export(model, torch.zeros(1, width), tmp, dynamo=False,
                          input_names=["observation"], output_names=["scores"])
        os.replace(tmp, path)


def evaluate(tree, episodes, seed, act):
    """Episodes won and serves scored/conceded with `act` choosing (arbor.VecEnv, `seed`)."""
    venv = arbor.VecEnv(tree, num_envs=8, reward="serves")
    obs, _ = venv.reset(seed=seed)
    won = ended = 0
    score = 0.0
    while ended < episodes:
        obs, r, term, trunc, info = venv.step(act(obs))
        score += float(np.sum(r))
        for i in np.flatnonzero(term | trunc):
            if ended < episodes:
                ended += 1
                won += int(bool((info["outcome"][i] or {}).get("success", False)))
    venv.close()
    return won / episodes, score / episodes


def concede_weighted(venv, weight):
    """The serves reward with a conceded serve weighted `weight` times a scored one."""
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class Weighted(VecEnvWrapper):
        def reset(self):
            return self.venv.reset()

        def step_wait(self):
            obs, r, done, infos = self.venv.step_wait()
            return obs, np.where(r < 0, r * weight, r), done, infos

    return Weighted(venv)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tree", default="trees/hockey_play_choose.yaml")
    p.add_argument("--clone-episodes", type=int, default=200)
    p.add_argument("--clone-seed", type=int, default=900)
    p.add_argument("--ppo-steps", type=int, default=300_000)
    p.add_argument("--ppo-seed", type=int, default=910)
    p.add_argument("--envs", type=int, default=8)
    p.add_argument("--hidden", default="64,64")
    p.add_argument("--epochs", type=int, default=30)
    p.add_argument("--smoothing", type=float, default=0.0, help="label smoothing of the cloning")
    p.add_argument("--ent-coef", type=float, default=0.0, help="PPO's entropy bonus")
    p.add_argument("--lr", type=float, default=1e-4, help="PPO's learning rate")
    p.add_argument("--concede-weight", type=float, default=1.0,
                   help="PPO's reward for a serve conceded, in scored serves: one conceded fails a play, one scored is enough")
    p.add_argument("--eval-episodes", type=int, default=100)
    p.add_argument("--eval-seed", type=int, default=920)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    torch.manual_seed(0)
    hidden = [int(h) for h in a.hidden.split(",")]
    t0 = time.time()
    body, head, info = clone(a.tree, a.clone_episodes, a.clone_seed, a.envs, hidden, a.epochs, a.smoothing)
    width = body[0].in_features

    def greedy(b, h):
        def act(obs):
            with torch.no_grad():
                return h(b(torch.as_tensor(obs))).argmax(1).numpy()
        return act

    info["clone_s"] = round(time.time() - t0, 1)
    info["scripted"] = evaluate(a.tree, a.eval_episodes, a.eval_seed, scripted)
    info["cloned"] = evaluate(a.tree, a.eval_episodes, a.eval_seed, greedy(body, head))
    print(json.dumps(info), flush=True)
    if a.ppo_steps > 0:
        from stable_baselines3 import PPO

        venv = sb3(arbor.VecEnv(a.tree, num_envs=a.envs, reward="serves"))
        if a.concede_weight != 1.0:
            venv = concede_weighted(venv, a.concede_weight)
        venv.seed(a.ppo_seed)
        model = PPO("MlpPolicy", venv, n_steps=512, batch_size=1024, n_epochs=4, gamma=0.995,
                    gae_lambda=0.95, learning_rate=a.lr, ent_coef=a.ent_coef, clip_range=0.1, seed=0,
                    policy_kwargs=dict(net_arch=dict(pi=hidden, vf=hidden), activation_fn=nn.Tanh),
                    verbose=0)
        # The cloned classifier is the starting actor.
        model.policy.mlp_extractor.policy_net.load_state_dict(body.state_dict())
        model.policy.action_net.load_state_dict(head.state_dict())
        curve = []
        step = 0
        chunk = max(a.ppo_steps // 5, 1)
        while step < a.ppo_steps:
            model.learn(chunk, reset_num_timesteps=False)
            step += chunk
            b, h = model.policy.mlp_extractor.policy_net, model.policy.action_net
            curve.append({"steps": step, "eval": evaluate(a.tree, a.eval_episodes, a.eval_seed, greedy(b, h)),
                          "train_s": round(time.time() - t0, 1)})
            print(json.dumps(curve[-1]), flush=True)
        body, head = model.policy.mlp_extractor.policy_net, model.policy.action_net
        venv.close()
    export(body, head, width, a.out)
    print(json.dumps({"model": a.out, "train_s": round(time.time() - t0, 1)}))


if __name__ == "__main__":
    main()
