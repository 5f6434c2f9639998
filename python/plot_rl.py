#!/usr/bin/env python3
"""Learning curves of python/train_rl.py runs: success (deterministic actor, episodes of a seed
never trained on) against environment steps, one line a run, with its training time.

    python python/plot_rl.py docs/rl/*.json -o docs/rl/curves.png
"""

import argparse
import json
import os


def label(run):
    r = run["run"]
    tree = os.path.basename(r["tree"]).replace("_agent.yaml", "")
    init = " from cloning" if r.get("init") else ""
    reward = {"stack": "seed 001's shaped reward", "stack_shaped": "seed 001's shaping as a potential, +10 at success",
              "goal": "the sparse goal"}[r["reward"]]
    return f"{tree}: {r['algo'].upper()}{init}, {reward}"


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("curves", nargs="+")
    ap.add_argument("-o", "--out", required=True)
    a = ap.parse_args()
    runs = [json.load(open(p)) for p in a.curves]
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True)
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
        ax.legend(fontsize=8, loc="center right")
    axes[0].set_ylabel("success, % of 20 episodes (seed 9001, never trained on)")
    axes[0].set_ylim(-3, 103)
    fig.suptitle("RL leaves (Stable-Baselines3) at seed 001's ±0.15 m; training time on this 2-core machine")
    fig.tight_layout()
    tmp = a.out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
