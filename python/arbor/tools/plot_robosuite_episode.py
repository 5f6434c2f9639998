"""One episode of a tree in robosuite's Stack, as robosuite ships it and with the Sawyer's
arm-base collision box freed, drawn side by side: the grip point against the OSC's goal, joint
j0, the tool's tilt and the tree's active leaf (docs/worlds.md's picture).

    python -m arbor.tools.plot_robosuite_episode trees/stack.yaml --seed 7002 --episode 0 --out docs/robosuite_j0.png

Needs robosuite 1.5.2, MuJoCo 3.3.7 and matplotlib.
"""
from __future__ import annotations

import argparse
import os
from typing import Dict, List

import numpy as np

from arbor import Controller
from arbor.robosuite import SCENES, episode_seed, free_sawyer_base, make_env, reseed


def trace(tree: str, robot: str, seed: int, episode: int, free: bool, periods: int) -> Dict[str, np.ndarray]:
    """The episode's per-period grip point, goal, joint j0, tilt and the env's success."""
    ctl = Controller(tree, SCENES[(robot, "command")])
    env = make_env(robot, 0.08, "command", seed)
    if free:
        free_sawyer_base(env)
    reseed(env, episode_seed(seed, episode))
    obs = env.reset()
    ctl.reset(obs, seed=episode)
    site = env.sim.model.site_name2id("gripper0_right_grip_site")
    rows: Dict[str, List] = {"grip": [], "goal": [], "j0": [], "tilt": [], "cube": []}
    success_at = None
    for t in range(periods):
        action = ctl.act(obs)
        grip, goal = ctl.grip_and_goal()
        z = env.sim.data.site_xmat[site].reshape(3, 3)[:, 2]
        rows["grip"].append(grip)
        rows["goal"].append(goal)
        rows["j0"].append(obs["robot0_joint_pos"][0])
        rows["tilt"].append(np.degrees(np.arccos(np.clip(-z[2], -1.0, 1.0))))
        rows["cube"].append(obs["cubeA_pos"])
        obs, _, _, _ = env.step(action)
        if success_at is None and env._check_success():
            success_at = t
            break
    ctl.close(success_at is not None)
    out = {k: np.asarray(v) for k, v in rows.items()}
    out["success_at"] = success_at
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("tree")
    p.add_argument("--robot", default="Sawyer")
    p.add_argument("--seed", type=int, default=7002)
    p.add_argument("--episode", type=int, default=0)
    p.add_argument("--periods", type=int, default=300)
    p.add_argument("--out", default="robosuite_episode.png")
    a = p.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = {
        "as shipped": trace(a.tree, a.robot, a.seed, a.episode, False, a.periods),
        "arm-base box freed": trace(a.tree, a.robot, a.seed, a.episode, True, a.periods),
    }
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5))
    for name, r in runs.items():
        t = np.arange(len(r["j0"])) * 0.05
        end = "stacked at %.2f s" % (r["success_at"] * 0.05) if r["success_at"] is not None else "not stacked"
        label = f"{name} ({end})"
        (line,) = axes[0, 0].plot(t, r["grip"][:, 1], label=label)
        axes[0, 0].plot(t, r["goal"][:, 1], ls=":", color=line.get_color())
        axes[0, 1].plot(t, r["grip"][:, 2], color=line.get_color(), label=label)
        axes[1, 0].plot(t, r["j0"], color=line.get_color(), label=label)
        axes[1, 1].plot(t, r["tilt"], color=line.get_color(), label=label)
    cube = runs["as shipped"]["cube"][0]
    axes[0, 0].axhline(cube[1], color="k", lw=0.5)
    axes[0, 1].axhline(cube[2], color="k", lw=0.5)
    axes[0, 0].set(title="grip point y (solid) and OSC goal y (dotted), m; cubeA's y black", xlabel="s")
    axes[0, 1].set(title="grip point z, m; cubeA's centre black", xlabel="s")
    axes[1, 0].set(title="joint j0, rad", xlabel="s")
    axes[1, 1].set(title="tool tilt from vertical, degrees", xlabel="s")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{a.tree} in robosuite 1.5.2's Stack ({a.robot}, OSC_POSE default gains), "
                 f"episode {a.episode} of seed {a.seed}")
    fig.tight_layout()
    tmp = a.out + ".tmp.png"
    fig.savefig(tmp, dpi=90)
    os.replace(tmp, a.out)
    print(a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
