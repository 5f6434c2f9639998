#!/usr/bin/env python3
"""Success of trees/stack_learned.yaml against the number of expert-labelled episodes, for plain
behaviour cloning and for DAgger, as docs/data_efficiency.png and .json.

BC(N) clones the first N demonstrations. DAgger(N) clones the first N/2, then runs 2 rounds of
N/4 learner rollouts each, labelled by the scripted expert: N labelled episodes in all. Every
point is evaluated on the same --eval episodes (seed 1; demonstrations are seed 0).

    python -m arbor.training.data_efficiency --demos /tmp/demos_2400 --eval 200

Like for like with seed 001 (±0.15 m demonstrations and evaluation, the wrist's turn learned):

    python -m arbor.training.data_efficiency --demos DEMOS_015 --tree trees/stack_cloned.yaml \
        --pick-action arm_yaw --place-action arm_bounded --hidden 64,64 \
        --pick-observation ee_to_cubeA,gripper_fingers,grip_height,face_yaw_cubeA,goal_face_yaw_cubeA \
        --json docs/data_efficiency_cloned.json
"""

import argparse
import json
import os

from arbor.training import dagger

ROOT = dagger.ROOT


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--demos", required=True)
    ap.add_argument("--sizes", default="50,100,300,1000,2400")
    ap.add_argument("--eval", type=int, default=200)
    ap.add_argument("--work", default="/tmp/arbor-efficiency")
    ap.add_argument("--pick-observation", default=None,
                    help="the pick policy's features (default: the committed tree's)")
    ap.add_argument("--tag", default="", help="suffix of this sweep's keys in the JSON, e.g. _mis")
    ap.add_argument("--mix", type=float, default=0.0, help="DAgger's β decay (see arbor.training.dagger)")
    ap.add_argument("--methods", default="bc,dagger")
    ap.add_argument("--expert", default=dagger.EXPERT, help="DAgger's labelling tree")
    ap.add_argument("--json", default=os.path.join(ROOT, "docs", "data_efficiency.json"),
                    help="results file, read first: points already in it are not run again; "
                         "its plot is written beside it as .png")
    ap.add_argument("--tree", default=dagger.TREE, help="the learned tree (arbor.training.dagger --tree)")
    ap.add_argument("--pick-action", default="arm")
    ap.add_argument("--place-action", default="arm")
    ap.add_argument("--hidden", default="32")
    ap.add_argument("--place-observation", default=None)
    args = ap.parse_args(argv)
    if args.pick_observation:
        dagger.PICK_OBS = args.pick_observation
    if args.place_observation:
        dagger.PLACE_OBS = args.place_observation
    dagger.EXPERT, dagger.TREE = args.expert, args.tree
    dagger.ACTIONS = (args.pick_action, args.place_action)
    sizes = [int(s) for s in args.sizes.split(",")]
    out_json = args.json
    results = json.load(open(out_json)) if os.path.exists(out_json) else {}
    for n in sizes:
        for method in args.methods.split(","):
            key = f"{method}{args.tag}/{n}"
            if key in results:
                continue
            work = os.path.join(args.work, f"{method}{args.tag}_{n}")
            if method == "bc":
                tree = dagger.train([args.demos], work, n, hidden=args.hidden)
            else:
                tree = dagger.dagger(args.demos, work, 2, max(1, n // 4), demo_episodes=max(1, n // 2),
                                     hidden=args.hidden, mix=args.mix)
            rate = dagger.evaluate(tree, args.eval)
            results[key] = {"success_rate": rate, "episodes": args.eval, "tree": tree}
            print(key, rate, flush=True)
            with open(out_json + ".tmp", "w") as f:
                json.dump(results, f, indent=1)
            os.replace(out_json + ".tmp", out_json)
    if os.path.basename(out_json) == "data_efficiency.json":
        plot(results, sizes, args.eval)
    else:
        plot_one(results, sizes, args.eval, out_json[:-len(".json")] + ".png", args.tree)


# (key, label, style, colour) per panel: the expert whose labels DAgger uses.
PANELS = [
    ("expert: trees/stack_demo.yaml (a sequence)", [
        ("bc", "cloning, pick observes ee_to_cubeA, fingers, grip_height (committed models)", "o-", "tab:blue"),
        ("dagger", "DAgger, same observation", "s--", "tab:blue"),
        ("bc_mis", "cloning, pick also observes misalignment_cubeA", "o-", "tab:green"),
        ("dagger_mis", "DAgger, same observation", "s--", "tab:green"),
        ("dagger_mis_mix", "DAgger, same, rollouts mixed β = 0.5^round", "^:", "tab:purple"),
    ]),
    ("expert: trees/stack_reactive.yaml (reactive)", [
        ("bc_rx", "cloning of the reactive expert (pick observes misalignment_cubeA)", "o-", "tab:orange"),
        ("dagger_rx", "DAgger labelled by the reactive expert", "s--", "tab:orange"),
        ("dagger_rx_mix", "DAgger, rollouts mixed β = 0.5^round", "^:", "tab:red"),
    ]),
]


def plot_one(results, sizes, episodes, png, tree):
    """One panel: cloning and DAgger of one sweep (its own JSON)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    for key, label, style, colour in [
            ("bc", "cloning", "o-", "tab:blue"),
            ("dagger", "DAgger labelled by trees/stack_demo.yaml (a sequence)", "s--", "tab:green"),
            ("dagger_rx", "DAgger labelled by trees/stack_reactive.yaml (reactive)", "^:", "tab:orange")]:
        xs = [n for n in sizes if f"{key}/{n}" in results]
        if xs:
            ax.plot(xs, [100 * results[f"{key}/{n}"]["success_rate"] for n in xs], style,
                    color=colour, label=label)
    ax.axhline(95, color="grey", ls=":", lw=1, label="95 %")
    ax.axhline(67, color="tab:red", ls="--", lw=1, label="seed 001 cloning (67 %)")
    ax.set_xscale("log")
    ax.set_xticks(sizes)
    ax.set_xticklabels([str(s) for s in sizes])
    ax.set_xlabel("expert-labelled episodes")
    ax.set_ylabel(f"full pick-and-place success, % of {episodes} episodes (seed 1)")
    ax.set_ylim(0, 101)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{tree}: ±0.15 m, the wrist's turn learned", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def plot(results, sizes, episodes):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, (title, series) in zip(axes, PANELS):
        for key, label, style, colour in series:
            xs = [n for n in sizes if f"{key}/{n}" in results]
            if not xs:
                continue
            ys = [100 * results[f"{key}/{n}"]["success_rate"] for n in xs]
            ax.plot(xs, ys, style, color=colour, label=label)
        ax.axhline(95, color="grey", ls=":", lw=1)
        ax.axhline(67, color="tab:red", ls="--", lw=1, label="seed 001 cloning (67 %)")
        ax.set_xscale("log")
        ax.set_xticks(sizes)
        ax.set_xticklabels([str(s) for s in sizes])
        ax.set_xlabel("expert-labelled episodes (DAgger: half demonstrations, half rollouts, 2 rounds)", fontsize=8)
        ax.set_ylim(0, 101)
        ax.grid(alpha=0.3)
        ax.legend(loc="center right", fontsize=7)
        ax.set_title(title, fontsize=10)
    axes[0].set_ylabel(f"full pick-and-place success, % of {episodes} episodes")
    fig.suptitle("trees/stack_learned.yaml: 5-32-4 place, 6-32-4 (7-32-4 with misalignment) pick", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(ROOT, "docs", "data_efficiency.png"), dpi=110)


if __name__ == "__main__":
    main()
