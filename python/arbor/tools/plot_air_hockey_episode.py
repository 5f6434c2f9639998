"""Draws episodes of a hockey tree in the Air Hockey Challenge's own env (a PNG).

    python -m arbor.tools.plot_air_hockey_episode trees/hockey_defend.yaml --seed 8102 --episodes 0 7 12 --out defend.png

Each episode is run as ``python -m arbor.air_hockey`` runs it (the same episode seeds, so an
episode of a report can be drawn alone) and drawn as two panels: the table from above with the
puck's path, the mallet's (forward kinematics of the observed joints) and its reference; and,
over time, the puck's speed, the puck's and the mallet's x, and the challenge's success band in
x (−0.8 < x ≤ −0.2 for defend). Needs the challenge and matplotlib.
"""
from __future__ import annotations

import argparse
from typing import List

import numpy as np

from ..air_hockey import SCENES, make_env, start, task_of
from ..outside import Controller
from ..robosuite import episode_seed

#: The challenge's table: the playing area's half length and width, the goal's half width, m.
HALF = (0.974, 0.519)
GOAL = 0.125


def run(ctl: Controller, env, seed: int, index: int):
    obs = start(env, seed)
    ctl.reset({"obs": obs}, seed=seed, episode=index)
    puck, mallet, ref, speed = [], [], [], []
    info = {}
    for _ in range(env.info.horizon):
        a = ctl.act({"obs": obs})
        v = ctl.table_view()
        puck.append(v["puck_position"])
        speed.append(np.linalg.norm(v["puck_velocity"]))
        mallet.append(v["mallet_position"])
        ref.append(v["mallet_reference"][:2])
        obs, _, absorbing, info = env.step(a.reshape(2, -1))
        if absorbing:
            break
    puck.append(obs[:2] - [1.51, 0.0])
    speed.append(np.linalg.norm(obs[3:5]))
    ok = bool(info.get("success", 0))
    ctl.close(ok)
    return ok, np.array(puck), np.array(mallet), np.array(ref), np.array(speed)


def main(argv: List[str] = None) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = argparse.ArgumentParser(prog="python -m arbor.tools.plot_air_hockey_episode", description=__doc__.splitlines()[0])
    p.add_argument("tree")
    p.add_argument("--seed", type=int, default=0, help="the run's seed (python -m arbor.air_hockey --seed)")
    p.add_argument("--episodes", type=int, nargs="+", default=[0], help="episode indices in that run")
    p.add_argument("--scene", help="the outside scene file (default: the challenge's for the tree's arm)")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    task, dof = task_of(a.tree)
    ctl = Controller(a.tree, a.scene or SCENES[dof])
    env = make_env(task, dof)
    fig, axes = plt.subplots(len(a.episodes), 2, figsize=(13, 4.2 * len(a.episodes)), squeeze=False)
    for row, k in zip(axes, a.episodes):
        ok, puck, mallet, ref, speed = run(ctl, env, episode_seed(a.seed, k), k)
        ax = row[0]
        ax.add_patch(plt.Rectangle((-HALF[0], -HALF[1]), 2 * HALF[0], 2 * HALF[1], fill=False))
        for x in (-HALF[0], HALF[0]):
            ax.plot([x, x], [-GOAL, GOAL], "k-", lw=4)
        ax.plot(puck[:, 0], puck[:, 1], "r.-", ms=2, lw=0.8, label="puck")
        ax.plot(mallet[:, 0], mallet[:, 1], "b.-", ms=2, lw=0.8, label="mallet (observed joints)")
        ax.plot(ref[:, 0], ref[:, 1], "c-", lw=0.6, label="mallet reference")
        ax.plot(*puck[0], "ro")
        ax.set_aspect("equal")
        ax.set_xlim(-1.05, 1.05)
        ax.set_title(f"{task} episode {k} (seed {a.seed}): {'success' if ok else 'failure'} by the challenge's check")
        ax.legend(loc="lower right", fontsize=7)
        ax = row[1]
        t = np.arange(len(speed)) * 0.02
        ax.plot(t, speed, label="|puck velocity|, m/s")
        ax.plot(t, puck[:, 0], label="puck x, m")
        ax.plot(t[: len(mallet)], mallet[:, 0], label="mallet x, m")
        if task == "defend":
            ax.axhspan(-0.8, -0.2, color="g", alpha=0.1, label="success band in x")
        ax.axhline(0.1, ls=":", c="gray")
        ax.set_xlabel("s")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
