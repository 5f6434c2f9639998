#!/usr/bin/env python3
"""Learning curves of arbor.training.train_rl runs: success (deterministic actor, episodes of a seed
never trained on) against environment steps, one line a run, with its training time.

    python -m arbor.training.plot_rl docs/rl/*.json -o docs/rl/curves.png
    python -m arbor.training.plot_rl --finetune docs/rl/finetune/defend_*.json --target 85 -o docs/rl/finetune/defend.png

`--finetune` plots arbor.training.finetune_rl runs: the deterministic actor's success on its
evaluation episodes against environment steps, one line a run, labelled by its settings.
"""

import argparse
import json
import os


def label(run):
    r = run["run"]
    tree = os.path.basename(r["tree"]).replace("_agent.yaml", "")
    # trees/pick_agent_seed001.yaml: the wrist held, seed 001's hyperparameters.
    tree = tree.replace("pick_agent_seed001.yaml", "pick, wrist held")
    # trees/pick_agent_above.yaml: seed 001's test of a subtask, from 10 cm above the cube.
    tree = tree.replace("pick_agent_above.yaml", "pick from above, wrist held")
    init = " from cloning" if r.get("init") else ""
    reward = {"stack": "seed 001's shaped reward", "stack_shaped": "seed 001's shaping as a potential, +10 at success",
              "goal": "the sparse goal",
              "stack_absorb": "seed 001's reward, the goal's end absorbing"}[r["reward"]]
    if r.get("reach_c", 1.2) != 1.2:
        reward += f", c1 = {r['reach_c']:g}"
    return f"{tree}: {r['algo'].upper()}{init}, {reward}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("curves", nargs="+")
    ap.add_argument("-o", "--out", required=True)
    ap.add_argument("--finetune", action="store_true", help="the curves are finetune_rl's")
    ap.add_argument("--target", type=float, default=None, help="--finetune: a target success, %%")
    a = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [json.load(open(p)) for p in a.curves]
    if a.finetune:
        return plot_finetune(plt, runs, a.out, a.target)
    fig, axes = plt.subplots(1, 2, figsize=(15, 7), sharey=True)
    for ax, subtask in zip(axes, ["pick", "place"]):
        for run in runs:
            if subtask not in os.path.basename(run["run"]["tree"]):
                continue
            c = run["curve"]
            xs = [p["env_steps"] for p in c]
            ys = [100 * p["success"] for p in c]
            minutes = c[-1]["train_s"] / 60
            style = "-" if run["run"].get("init") else "--"
            ax.plot(xs, ys, style, marker="o", ms=3, label=f"{label(run)} ({minutes:.0f} min)")
        ax.set_title(f"{subtask} leaf, trained in its tree")
        ax.set_xlabel("environment steps (control periods)")
        ax.grid(alpha=0.3)
        # Below the axes: no curve runs under it.
        ax.legend(fontsize=7.5, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    axes[0].set_ylabel("success, % of 20 episodes (seed 9001, never trained on)")
    axes[0].set_ylim(-3, 103)
    fig.suptitle("RL leaves (Stable-Baselines3) at seed 001's ±0.15 m; training time on this 2-core machine")
    fig.tight_layout()
    tmp = a.out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, a.out)


def plot_finetune(plt, runs, out, target):
    fig, ax = plt.subplots(figsize=(10, 4.8))
    for run in runs:
        r = run["run"]
        rows = [p for p in run["curve"] if "eval_success" in p]
        minutes = max(p["train_s"] for p in run["curve"] if "train_s" in p) / 60
        ax.plot([p["env_steps"] for p in rows], [100 * p["eval_success"] for p in rows], marker="o", ms=3,
                label=f"PPO from {os.path.basename(r['init'])}: σ {r['sigma']}, lr {r['lr']}, "
                      f"{r['envs']} envs × {r['n_steps']}, KL ≤ {r['target_kl']}; {r['eval']} episodes an "
                      f"evaluation ({minutes:.0f} min)")
    first = runs[0]["run"]
    if target is not None:
        ax.axhline(target, color="k", ls=":", label=f"target {target:g} %")
    # One evaluation of n episodes scatters by about sqrt(p(1-p)/n).
    p0 = runs[0]["curve"][0]["eval_success"]
    se = 100 * (p0 * (1 - p0) / first["eval"]) ** 0.5
    ax.axhspan(100 * p0 - se, 100 * p0 + se, color="0.85", label=f"the cloned start ± 1 s.e. ({se:.1f} points)")
    ax.set_title(f"{os.path.basename(first['tree'])}: fine-tuned on the reward `{first['reward']}`")
    ax.set_xlabel("environment steps (agent turns, control periods)")
    ax.set_ylabel(f"success, % (seed {first['eval_seed']}, never trained on)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
