#!/usr/bin/env python3
"""Reinforcement learning of a leaf inside its tree (Stable-Baselines3, as seed 001): PPO, SAC or
TD3 train the `agent` leaf of an arbor tree (`arbor.VecEnv`); the actor is exported to ONNX and
run by `run-tree` as a `policy` leaf. Not part of CI (PyTorch).

    python -m arbor.training.train_rl --tree trees/place_agent.yaml --algo ppo --reward stack \\
        --steps 300000 --out models/place_rl.onnx --curve docs/rl/place_ppo.json

Rewards (`--reward`, read off the true state by arbor):
  goal          sparse: 1 at the end of a successful episode, else 0;
  stack         seed 001's shaped reward as the paper writes it, max(r_reach, r_lift, r_stack,
                r_dist), paid every step;
  stack_shaped  the same shaping as a potential (Ng et al. 1999): γΦ(s') − Φ(s) with
                Φ = seed 001's value, plus `--bonus` at a successful end. It pays nothing for
                hovering with the cube, so the optimal policy is the sparse goal's.
  stack_absorb  seed 001's reward paid every step, as `stack`, with the successful end valued
                as if the episode went on in that state: + γ·r/(1 − γ), and `--bonus`.
                Robosuite's episodes run to the horizon whatever happens, arbor's end at the
                goal; without this, seed 001's reward pays the agent to hover short of it.
`--init BC.onnx` starts the actor from a cloned policy (arbor.training.train_bc `--action arm_bounded`, same
observation) and fine-tunes it (seed 002's cloning-then-RL).

Prints JSON lines: success against environment steps (deterministic actor, episodes of a seed
never trained on), then the training time; `--curve` writes them to a JSON file.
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


def won(info):
    """The episode that just ended met its goal (arbor's referee)."""
    return bool(info.get("outcome", {}).get("success", False))


class AbsorbingSuccess:
    """An SB3 VecEnv wrapper for seed 001's per-step reward in an episode that ends at the goal:
    the last reward of a successful episode also pays what staying in that state would have,
    γ·r/(1 − γ), plus a bonus, so ending at the goal is worth at least hovering short of it."""

    def __init__(self, venv, gamma, bonus):
        from stable_baselines3.common.vec_env import VecEnvWrapper

        class Wrapped(VecEnvWrapper):
            def reset(w):
                return w.venv.reset()

            def step_wait(w):
                obs, rew, done, infos = w.venv.step_wait()
                out = rew.copy()
                for i, r in enumerate(rew):
                    if done[i] and won(infos[i]):
                        out[i] = r + gamma * r / (1.0 - gamma) + bonus
                return obs, out, done, infos

        self.env = Wrapped(venv)


class PotentialShaping:
    """An SB3 VecEnv wrapper turning arbor's `stack` value rewards into potential differences
    plus a success bonus. arbor's `stack` reward of a step is Φ(s'); this keeps Φ(s)."""

    def __init__(self, venv, gamma, bonus):
        from stable_baselines3.common.vec_env import VecEnvWrapper

        class Wrapped(VecEnvWrapper):
            def __init__(w):
                super().__init__(venv)
                w.prev = [None] * venv.num_envs

            def reset(w):
                w.prev = [None] * w.num_envs
                return w.venv.reset()

            def step_wait(w):
                obs, rew, done, infos = w.venv.step_wait()
                out = np.zeros_like(rew)
                for i, phi in enumerate(rew):
                    before = w.prev[i] if w.prev[i] is not None else gamma * phi
                    if done[i]:
                        truncated = infos[i].get("TimeLimit.truncated", False)
                        # Φ(terminal) = 0 keeps the shaping policy-invariant; a truncated
                        # episode is bootstrapped by SB3, so its Φ stays.
                        end_phi = phi if truncated else 0.0
                        out[i] = gamma * end_phi - before + (bonus if won(infos[i]) else 0.0)
                        w.prev[i] = None
                    else:
                        out[i] = gamma * phi - before
                        w.prev[i] = phi
                return obs, out, done, infos

        self.env = Wrapped()


class Actor(nn.Module):
    """Observation → the deterministic action in ±1, with the observation normaliser folded in."""

    def __init__(self, model, algo, mean, var, clip):
        super().__init__()
        self.policy = model.policy
        self.algo = algo
        self.register_buffer("mean", torch.as_tensor(mean, dtype=torch.float32))
        self.register_buffer("std", torch.as_tensor(np.sqrt(var + 1e-8), dtype=torch.float32))
        self.clip = clip

    def forward(self, obs):
        x = torch.clamp((obs - self.mean) / self.std, -self.clip, self.clip)
        if self.algo == "ppo":
            p = self.policy
            latent = p.mlp_extractor.forward_actor(p.extract_features(x, p.pi_features_extractor))
            return torch.clamp(p.action_net(latent), -1.0, 1.0)
        return self.policy.actor(x, deterministic=True) if self.algo == "sac" else self.policy.actor(x)


def export(actor, width, path):
    """Written whole or not at all: exported beside the target, then renamed."""
    import onnx

    out_dir = os.path.dirname(os.path.abspath(path))
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out_dir) as scratch:
        tmp = os.path.join(scratch, "actor.onnx")
        # The TorchScript exporter keeps the weights in the file and no stack traces.
        torch.onnx.export(actor.eval(), torch.zeros(1, width), tmp, dynamo=False,
                          input_names=["observation"], output_names=["action"],
                          dynamic_axes={"observation": {0: "batch"}, "action": {0: "batch"}})
        m = onnx.load(tmp)
        with torch.no_grad():
            n_act = actor(torch.zeros(1, width)).shape[1]
        concrete_action(m, n_act)
        m.doc_string = ""
        for n in m.graph.node:
            n.doc_string = ""
        onnx.save(m, tmp)
        os.replace(tmp, path)


def concrete_action(m, n_act):
    """SAC's squashed head leaves the action's width symbolic in the export (`Tanhaction_dim_1`);
    a `policy` leaf checks it against its action port, so it is written as the number it is."""
    dims = m.graph.output[0].type.tensor_type.shape.dim
    dims[1].ClearField("dim_param")
    dims[1].dim_value = n_act


def evaluate(act, tree, episodes, seed, world):
    """Success of the deterministic actor over episodes 0..n of `seed` (arbor.make_env)."""
    env = arbor.make_env(tree, reward="goal", world=world)
    wins = 0
    for i in range(episodes):
        obs, info = env.reset(seed=seed, options={"episode": i})
        while True:
            obs, _, term, trunc, info = env.step(act(obs))
            if term or trunc:
                wins += bool(info["outcome"]["success"])
                break
    return wins / episodes


def init_from_bc(model, path, norm):
    """Starts PPO's actor from a cloned policy: train_bc's MLP (Gemm, ReLU, …, Gemm, Tanh) is
    copied layer for layer into the actor, whose action head gets the same tanh, and the
    cloned policy's observation stats (`<model>.norm.json`) become the frozen normaliser."""
    import onnx
    from onnx import numpy_helper

    m = onnx.load(path)
    weights = {t.name: numpy_helper.to_array(t) for t in m.graph.initializer}
    gemms = [n for n in m.graph.node if n.op_type == "Gemm"]
    if m.graph.node[-1].op_type != "Tanh":
        raise SystemExit(f"--init: {path} has no tanh head (train_bc --action arm_bounded or arm_yaw)")
    head = model.policy.action_net
    model.policy.action_net = nn.Sequential(head, nn.Tanh())
    linears = [mod for mod in model.policy.mlp_extractor.policy_net if isinstance(mod, nn.Linear)] + [head]
    if len(gemms) != len(linears):
        raise SystemExit(f"--init: {path} has {len(gemms)} layers, the actor {len(linears)} (--net)")
    with torch.no_grad():
        for node, lin in zip(gemms, linears):
            w, b = weights[node.input[1]], weights[node.input[2]]
            if w.shape != tuple(lin.weight.shape):
                raise SystemExit(f"--init: layer {node.input[1]} is {w.shape}, the actor's {tuple(lin.weight.shape)}")
            lin.weight.copy_(torch.as_tensor(w))
            lin.bias.copy_(torch.as_tensor(b))
    # The optimiser must see the head's parameters as they now are.
    model.policy.optimizer = model.policy.optimizer_class(model.policy.parameters(),
                                                          lr=model.lr_schedule(1), **model.policy.optimizer_kwargs)
    stats = json.load(open(os.path.splitext(path)[0] + ".norm.json"))["observation"]
    norm.obs_rms.mean = np.asarray(stats["mean"], dtype=np.float64)
    norm.obs_rms.var = np.asarray(stats["std"], dtype=np.float64) ** 2


def main(argv=None):
    from stable_baselines3 import PPO, SAC, TD3
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise
    from stable_baselines3.common.vec_env import VecNormalize

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tree", required=True, help="a tree with one `agent` leaf")
    p.add_argument("--algo", choices=["ppo", "sac", "td3"], default="ppo")
    p.add_argument("--reward", choices=["goal", "stack", "stack_shaped", "stack_absorb"], default="stack_shaped")
    p.add_argument("--reach-c", type=float, default=1.2,
                   help="stack rewards: c1, the reach term's steepness (seed 001's 1.2; robosuite's 10)")
    p.add_argument("--bonus", type=float, default=10.0, help="stack_shaped, stack_absorb: paid at a successful end")
    p.add_argument("--gamma", type=float, default=0.98, help="seed 001's discount")
    p.add_argument("--steps", type=int, default=300_000)
    p.add_argument("--envs", type=int, default=2)
    p.add_argument("--net", default="64,64", help="hidden layers of actor and critic")
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--lr-decay", action="store_true",
                   help="decay the learning rate linearly to 0 over --steps (seed 001's PPO)")
    p.add_argument("--clip", type=float, default=0.2, help="PPO's clip range (seed 001's best: 0.4)")
    p.add_argument("--n-steps", type=int, default=1024,
                   help="PPO's rollout per environment (seed 001's best: 4096 in all)")
    p.add_argument("--batch", type=int, default=256)
    p.add_argument("--ent-coef", type=float, default=0.0)
    p.add_argument("--train-seed", type=int, default=1000)
    p.add_argument("--eval-seed", type=int, default=9001, help="never trained on")
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--eval-every", type=int, default=20_000)
    p.add_argument("--init", default=None, help="a cloned policy (ONNX) to start PPO's actor from")
    p.add_argument("--critic-warmup", type=int, default=20_000,
                   help="with --init: environment steps that train only the critic, the actor held")
    p.add_argument("--seed", type=int, default=0, help="the learner's seed")
    p.add_argument("--grip-init", choices=["none", "closed", "open"], default="none",
                   help="start PPO's gripper head at closed (+1) or open (−1): a place that starts "
                        "with the cube in hand otherwise drops it at its first random step")
    p.add_argument("--log-std", type=float, default=0.0, help="PPO's initial log std of exploration")
    p.add_argument("--world", action="append", default=[], help="KEY=VALUE, as run-tree's --world")
    p.add_argument("--out", default=None, help="export the actor to this ONNX file")
    p.add_argument("--keep-best", action="store_true",
                   help="--out is the actor of the best evaluation (the latest of equals), not the last "
                        "(seed 001 kept its best-performing model; measure it on another seed)")
    p.add_argument("--curve", default=None, help="write the learning curve (JSON) here")
    a = p.parse_args(argv)

    arbor_reward = "goal" if a.reward == "goal" else f"stack:cubeA:cubeB:{a.reach_c}"
    raw = sb3(arbor.VecEnv(a.tree, num_envs=a.envs, seed=a.train_seed, reward=arbor_reward,
                               world=a.world))
    if a.reward == "stack_shaped":
        venv = PotentialShaping(raw, a.gamma, a.bonus).env
    elif a.reward == "stack_absorb":
        venv = AbsorbingSuccess(raw, a.gamma, a.bonus).env
    else:
        venv = raw
    norm = VecNormalize(venv, norm_obs=True, norm_reward=False, clip_obs=10.0, gamma=a.gamma)
    # A cloned actor keeps the stats it was trained with.
    learn_stats = a.init is None
    norm.training = learn_stats
    net = [int(h) for h in a.net.split(",")]
    width = raw.observation_space.shape[0]
    n_act = raw.action_space.shape[0]
    lr = (lambda left: a.lr * left) if a.lr_decay else a.lr
    if a.algo == "ppo":
        model = PPO("MlpPolicy", norm, seed=a.seed, n_steps=a.n_steps, batch_size=a.batch,
                    gamma=a.gamma, learning_rate=lr, ent_coef=a.ent_coef, clip_range=a.clip,
                    policy_kwargs={"net_arch": {"pi": net, "vf": net},
                                   "activation_fn": nn.ReLU if a.init else nn.Tanh,
                                   "log_std_init": a.log_std})
    elif a.algo == "sac":
        model = SAC("MlpPolicy", norm, seed=a.seed, gamma=a.gamma, learning_rate=lr,
                    buffer_size=300_000, learning_starts=5_000, batch_size=256, train_freq=1,
                    gradient_steps=1, policy_kwargs={"net_arch": net})
    else:
        model = TD3("MlpPolicy", norm, seed=a.seed, gamma=a.gamma, learning_rate=lr,
                    buffer_size=300_000, learning_starts=5_000, batch_size=256,
                    action_noise=NormalActionNoise(np.zeros(n_act), 0.2 * np.ones(n_act)),
                    policy_kwargs={"net_arch": net})
    if a.grip_init != "none":
        if a.algo != "ppo":
            raise SystemExit("--grip-init sets PPO's action head")
        with torch.no_grad():
            model.policy.action_net.bias[3] = 1.0 if a.grip_init == "closed" else -1.0
    if a.init:
        if a.algo != "ppo":
            raise SystemExit("--init fine-tunes PPO's actor")
        init_from_bc(model, a.init, norm)

    curve = []
    t0 = time.perf_counter()

    def act_now(obs):
        x = norm.normalize_obs(np.asarray(obs, dtype=np.float32)[None])
        return model.predict(x, deterministic=True)[0][0]

    def save(steps):
        export(Actor(model, a.algo, norm.obs_rms.mean, norm.obs_rms.var, 10.0), width, a.out)
        print(json.dumps({"exported": a.out, "env_steps": int(steps)}), flush=True)

    def point(steps):
        rate = evaluate(act_now, a.tree, a.eval_episodes, a.eval_seed, a.world)
        row = {"env_steps": int(steps), "train_s": round(time.perf_counter() - t0, 1),
               "success": rate, "episodes": a.eval_episodes}
        # The training episodes' mean return and length so far (SB3's last 100).
        infos = list(model.ep_info_buffer or [])
        if infos:
            row["train_return"] = round(float(np.mean([e["r"] for e in infos])), 3)
            row["train_length"] = round(float(np.mean([e["l"] for e in infos])), 1)
        best = max((p["success"] for p in curve), default=-1.0)
        curve.append(row)
        print(json.dumps(row), flush=True)
        if a.curve:
            write_curve(a, curve)
        if a.keep_best and a.out and rate >= best:
            save(steps)

    class Curve(BaseCallback):
        def __init__(self):
            super().__init__()
            self.next = a.eval_every

        def _on_step(self):
            if self.num_timesteps >= self.next:
                self.next += a.eval_every
                norm.training = False
                point(self.num_timesteps)
                norm.training = learn_stats
            if a.init and self.num_timesteps >= a.critic_warmup:
                hold_actor(self.model, False)
            return True

    if a.init:
        point(0)
        hold_actor(model, a.critic_warmup > 0)
    model.learn(a.steps, callback=Curve())
    norm.training = False
    if not curve or curve[-1]["env_steps"] < a.steps:
        point(a.steps)
    print(json.dumps({"train_s_total": round(time.perf_counter() - t0, 1)}), flush=True)
    if a.out and not a.keep_best:
        save(model.num_timesteps)


def hold_actor(model, hold):
    """Freezes (or frees) the actor's weights and its exploration: the critic of a cloned actor
    learns its values first, so the first policy updates follow real advantages."""
    p = model.policy
    for mod in (p.mlp_extractor.policy_net, p.action_net):
        for w in mod.parameters():
            w.requires_grad_(not hold)
    p.log_std.requires_grad_(not hold)


def write_curve(a, curve):
    meta = {"tree": a.tree, "algo": a.algo, "reward": a.reward, "reach_c": a.reach_c, "bonus": a.bonus, "gamma": a.gamma,
            "steps": a.steps, "envs": a.envs, "net": a.net, "lr": a.lr, "lr_decay": a.lr_decay,
            "clip": a.clip, "n_steps": a.n_steps, "batch": a.batch, "ent_coef": a.ent_coef, "train_seed": a.train_seed,
            "eval_seed": a.eval_seed, "init": a.init, "grip_init": a.grip_init, "log_std": a.log_std, "seed": a.seed, "world": a.world}
    tmp = a.curve + ".tmp"
    os.makedirs(os.path.dirname(os.path.abspath(a.curve)), exist_ok=True)
    with open(tmp, "w") as f:
        json.dump({"run": meta, "curve": curve}, f, indent=1)
    os.replace(tmp, a.curve)


if __name__ == "__main__":
    main()
