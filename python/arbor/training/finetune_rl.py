#!/usr/bin/env python3
"""PPO fine-tuning of a cloned policy inside its tree (seed 002's cloning-then-RL), for the
policies `arbor.training.train_bc --action linear --residual FEATURE` makes (models/defend.onnx,
models/hit.onnx): the network that maps the standardised observation to the standardised change
of the command is the actor's mean, trained by PPO on the tree's own reward, and the fine-tuned
weights are written back into the cloned model's ONNX graph, so `run-tree` runs it as the same
`policy` leaf. Not part of CI (PyTorch).

    python -m arbor.training.finetune_rl --tree trees/hockey_defend_agent.yaml --init models/defend.onnx \\
        --reward goal --steps 2000000 --work data/ft --eval 2000 --eval-seed 8000 \\
        --out models/defend.onnx

* The actor: a Gaussian in the cloned network's output space (its action standardisation), mean
  the cloned network, one learnt log-std per component (`--sigma` at the start). The critic is
  a separate MLP on the same standardised observation; it learns alone for `--critic-warmup`
  updates so the first policy updates follow real advantages.
* Rewards are arbor's (`arbor.VecEnv(reward=…)`): `goal` pays 1 at a successful end. The
  scene's horizon ends the task (the referee judges it there), so nothing is bootstrapped.
* Every `--eval-every` updates the deterministic actor (the mean) is written to
  `--work/iter_<k>.onnx` and measured by `run-tree` on `--eval` episodes of `--eval-seed` (never
  trained on: training uses `--train-seed`); the best of these is copied to `--out`.

Prints JSON lines: the training episodes' success, the evaluations, the training time;
`--curve` writes them to a JSON file.
"""

import argparse
import json
import os
import time

import numpy as np
import torch
from torch import nn

import arbor
from arbor.training._run import run_tree
from arbor.training._trees import copy_tree, set_port
from arbor.training.dagger_defend import install, install_graph


class Cloned(nn.Module):
    """A train_bc `--action linear --residual` model as torch: `body` maps the standardised
    observation to the standardised change; `command` turns that into the physical command."""

    def __init__(self, path):
        super().__init__()
        import onnx
        from onnx import numpy_helper

        self.path = path
        self.graph = onnx.load(path)
        init = {t.name: numpy_helper.to_array(t) for t in self.graph.graph.initializer}
        names = sorted({k.rsplit(".", 1)[0] for k in init if k.endswith(".weight")},
                       key=lambda k: int(k.rsplit(".", 1)[1]))
        if not names:
            raise SystemExit(f"--init {path}: no layer weights (`net.<i>.weight`) in its graph")
        layers = []
        self.names = names
        for k, name in enumerate(names):
            w, b = init[name + ".weight"], init[name + ".bias"]
            lin = nn.Linear(w.shape[1], w.shape[0])
            with torch.no_grad():
                lin.weight.copy_(torch.as_tensor(w))
                lin.bias.copy_(torch.as_tensor(b))
            layers.append(lin)
            if k + 1 < len(names):
                layers.append(nn.ReLU())
        self.body = nn.Sequential(*layers)
        # The dynamo exporter folds the residual's indices into the GatherND's constant.
        gather = [n for n in self.graph.graph.node if n.op_type in ("GatherND", "Gather")]
        if "idx" not in init and gather and gather[0].input[1] in init:
            init["idx"] = init[gather[0].input[1]].reshape(-1)
        missing = [k for k in ("am", "asd", "idx", "m", "sd") if k not in init]
        if missing:
            raise SystemExit(f"--init {path}: not a `--action linear --residual` model (no {missing})")
        for k in ("am", "asd", "m", "sd"):
            self.register_buffer(k, torch.as_tensor(init[k], dtype=torch.float32))
        self.register_buffer("idx", torch.as_tensor(init["idx"], dtype=torch.long))
        stats = json.load(open(os.path.splitext(path)[0] + ".norm.json"))["observation"]
        self.register_buffer("obs_mean", torch.as_tensor(stats["mean"], dtype=torch.float32))
        self.register_buffer("obs_std", torch.as_tensor(stats["std"], dtype=torch.float32))

    def standardise(self, obs):
        # As the policy leaf does (src/learn/onnx.rs): no clipping.
        return (obs - self.obs_mean) / torch.where(self.obs_std > 0, self.obs_std, torch.ones_like(self.obs_std))

    def command(self, u, obs_n):
        return u * self.asd + self.am + obs_n[:, self.idx] * self.sd + self.m

    def save(self, out):
        """The cloned graph with this body's weights, installed as `out` beside its stats."""
        import onnx
        from onnx import numpy_helper

        m = onnx.ModelProto()
        m.CopyFrom(self.graph)
        lins = [mod for mod in self.body if isinstance(mod, nn.Linear)]
        new = {}
        for name, lin in zip(self.names, lins):
            new[name + ".weight"] = lin.weight.detach().numpy().astype(np.float32)
            new[name + ".bias"] = lin.bias.detach().numpy().astype(np.float32)
        for t in m.graph.initializer:
            if t.name in new:
                t.CopyFrom(numpy_helper.from_array(new[t.name], t.name))
        install_graph(m, os.path.splitext(self.path)[0] + ".norm.json", out)


def mlp(sizes):
    layers = []
    for a, b in zip(sizes, sizes[1:]):
        layers += [nn.Linear(a, b), nn.Tanh()]
    return nn.Sequential(*layers[:-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tree", required=True, help="a tree with one `agent` leaf")
    ap.add_argument("--learned", default=None,
                    help="the tree run-tree evaluates, its `policy` leaf on --init's model "
                         "(default: --tree, whose agent runs its `model` under run-tree)")
    ap.add_argument("--init", required=True, help="the cloned policy (ONNX) to start from")
    ap.add_argument("--reward", default="goal")
    ap.add_argument("--steps", type=int, default=1_000_000, help="environment steps (agent turns)")
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--n-steps", type=int, default=256, help="agent turns per environment per update")
    ap.add_argument("--epochs", type=int, default=4, help="PPO epochs per update")
    ap.add_argument("--batch", type=int, default=512)
    ap.add_argument("--lr", type=float, default=2e-5, help="the actor's learning rate")
    ap.add_argument("--critic-lr", type=float, default=3e-4)
    ap.add_argument("--critic", default="256,256", help="the critic's hidden layers")
    ap.add_argument("--critic-warmup", type=int, default=5, help="updates that train only the critic")
    ap.add_argument("--sigma", type=float, default=0.05, help="the initial exploration std, in the "
                    "cloned network's standardised output")
    ap.add_argument("--clip", type=float, default=0.1)
    ap.add_argument("--target-kl", type=float, default=0.02)
    ap.add_argument("--gamma", type=float, default=0.99)
    ap.add_argument("--lam", type=float, default=0.95)
    ap.add_argument("--bc", type=float, default=0.0,
                    help="weight of a pull towards the cloned network's mean (squared distance)")
    ap.add_argument("--train-seed", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=0, help="the learner's seed")
    ap.add_argument("--world", action="append", default=[], help="KEY=VALUE, as run-tree's --world")
    ap.add_argument("--work", required=True, help="folder for the evaluated models and trees")
    ap.add_argument("--eval", type=int, default=1000, help="episodes of each evaluation")
    ap.add_argument("--eval-seed", type=int, default=8000)
    ap.add_argument("--eval-every", type=int, default=10, help="updates between evaluations")
    ap.add_argument("--out", default=None, help="the best evaluated model is copied here")
    ap.add_argument("--curve", default=None)
    a = ap.parse_args(argv)

    torch.manual_seed(a.seed)
    rng = np.random.default_rng(a.seed)
    torch.set_num_threads(1)
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)
    policy = Cloned(a.init)
    # --bc's anchor: the cloned network as loaded, held fixed.
    prior = Cloned(a.init).requires_grad_(False) if a.bc > 0 else None
    venv = arbor.VecEnv(a.tree, num_envs=a.envs, seed=a.train_seed, reward=a.reward, world=a.world)
    width = venv.single_observation_space.shape[0]
    n_act = venv.single_action_space.shape[0]
    critic = mlp([width] + [int(h) for h in a.critic.split(",")] + [1])
    log_std = nn.Parameter(torch.full((n_act,), float(np.log(a.sigma))))
    opt_actor = torch.optim.Adam(list(policy.body.parameters()) + [log_std], lr=a.lr)
    opt_critic = torch.optim.Adam(critic.parameters(), lr=a.critic_lr)

    # The evaluated tree runs each candidate in place of the model it names: its one `policy`
    # or `agent` leaf with a `model`.
    learned = a.learned or a.tree
    curve, evals = [], []
    t0 = time.perf_counter()

    def evaluate(k, steps):
        model = os.path.join(work, f"iter_{k}.onnx")
        policy.save(model)
        tree = copy_tree(learned, os.path.join(work, f"iter_{k}.yaml"),
                         lambda doc: set_port(doc, ("policy", "agent"), "model", model, src=learned, count=1))
        rate = run_tree(tree, episodes=a.eval, seed=a.eval_seed, report=tree + ".eval.json")["success_rate"]
        row = {"update": k, "env_steps": steps, "train_s": round(time.perf_counter() - t0, 1),
               "eval_success": rate, "eval_episodes": a.eval, "eval_seed": a.eval_seed, "model": model}
        evals.append(row)
        log(row)
        return rate

    def log(row):
        print(json.dumps(row), flush=True)
        curve.append(row)
        if a.curve:
            tmp = a.curve + ".tmp"
            with open(tmp, "w") as f:
                json.dump({"run": vars(a), "curve": curve}, f, indent=1)
            os.replace(tmp, a.curve)

    obs, _ = venv.reset(seed=a.train_seed)
    T, E = a.n_steps, a.envs
    updates = max(1, a.steps // (T * E))
    steps = 0
    evaluate(0, 0)
    for k in range(1, updates + 1):
        buf_o = np.zeros((T, E, width), np.float32)
        buf_u = np.zeros((T, E, n_act), np.float32)
        buf_lp = np.zeros((T, E), np.float32)
        buf_v = np.zeros((T + 1, E), np.float32)
        buf_r = np.zeros((T, E), np.float32)
        buf_d = np.zeros((T, E), np.float32)
        wins = ends = 0
        std = log_std.exp().detach()
        for t in range(T):
            with torch.no_grad():
                o = torch.as_tensor(obs)
                on = policy.standardise(o)
                mu = policy.body(on)
                u = mu + std * torch.as_tensor(rng.standard_normal(mu.shape), dtype=torch.float32)
                lp = torch.distributions.Normal(mu, std).log_prob(u).sum(-1)
                act = policy.command(u, on).numpy()
                v = critic(on).squeeze(-1)
            obs, rew, term, trunc, infos = venv.step_raw(act)
            rew = rew.astype(np.float32)
            # The scene's horizon is the task's end (the referee judges the outcome there), not
            # a cut: no episode is bootstrapped.
            done = term | trunc
            for i in np.nonzero(done)[0]:
                ends += 1
                wins += bool(infos[i].get("outcome", {}).get("success", False))
            buf_o[t], buf_u[t], buf_lp[t], buf_v[t] = on.numpy(), u.numpy(), lp.numpy(), v.numpy()
            buf_r[t], buf_d[t] = rew, done
        steps += T * E
        with torch.no_grad():
            buf_v[T] = critic(policy.standardise(torch.as_tensor(obs))).squeeze(-1).numpy()
        adv = np.zeros((T, E), np.float32)
        last = np.zeros(E, np.float32)
        for t in reversed(range(T)):
            nonterm = 1.0 - buf_d[t]
            delta = buf_r[t] + a.gamma * buf_v[t + 1] * nonterm - buf_v[t]
            last = delta + a.gamma * a.lam * nonterm * last
            adv[t] = last
        ret = adv + buf_v[:T]
        O = torch.as_tensor(buf_o.reshape(T * E, width))
        U = torch.as_tensor(buf_u.reshape(T * E, n_act))
        LP = torch.as_tensor(buf_lp.reshape(-1))
        A = torch.as_tensor(adv.reshape(-1))
        A = (A - A.mean()) / (A.std() + 1e-8)
        R = torch.as_tensor(ret.reshape(-1))
        train_actor = k > a.critic_warmup
        kl_seen = 0.0
        for _ in range(a.epochs):
            perm = torch.randperm(T * E)
            for s in range(0, T * E, a.batch):
                idx = perm[s:s + a.batch]
                vloss = ((critic(O[idx]).squeeze(-1) - R[idx]) ** 2).mean()
                opt_critic.zero_grad()
                vloss.backward()
                opt_critic.step()
                if not train_actor:
                    continue
                mu = policy.body(O[idx])
                dist = torch.distributions.Normal(mu, log_std.exp())
                lp = dist.log_prob(U[idx]).sum(-1)
                ratio = (lp - LP[idx]).exp()
                pg = -torch.min(ratio * A[idx], ratio.clamp(1 - a.clip, 1 + a.clip) * A[idx]).mean()
                loss = pg
                if a.bc > 0:
                    loss = loss + a.bc * ((mu - prior.body(O[idx])) ** 2).sum(-1).mean()
                opt_actor.zero_grad()
                loss.backward()
                opt_actor.step()
                with torch.no_grad():
                    kl_seen = max(kl_seen, float((LP[idx] - lp).mean()))
            if train_actor and kl_seen > a.target_kl:
                break
        log({"update": k, "env_steps": steps, "train_s": round(time.perf_counter() - t0, 1),
             "train_success": round(wins / max(ends, 1), 4), "episodes": ends,
             "sigma": [round(float(s), 4) for s in log_std.exp()], "kl": round(kl_seen, 5),
             "actor": train_actor})
        if k % a.eval_every == 0 or k == updates:
            evaluate(k, steps)
    log({"train_s_total": round(time.perf_counter() - t0, 1)})
    if a.out:
        best = max(evals, key=lambda r: r["eval_success"])
        install(best["model"], a.out)
        print(json.dumps({"installed": best["model"], "out": a.out, "eval_success": best["eval_success"]}))


if __name__ == "__main__":
    main()
