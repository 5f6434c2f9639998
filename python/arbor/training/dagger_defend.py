#!/usr/bin/env python3
"""The learned air-hockey defend (models/defend.onnx), end to end: demonstrations of the scripted
`defend` (trees/hockey_defend.yaml with its catch line at `--x-catch`), plain cloning, then
DAgger rounds whose rollouts are labelled in shadow by the *reactive* defend
(trees/hockey_defend_reactive.yaml, the same catch line), each round aggregated and retrained.
Not part of CI (PyTorch).

    python -m arbor.training.dagger_defend --work /tmp/defend --x-catch -0.6 \\
        --demos 400:6000 401:24000@1 402:24000@3 --rounds 3 --rollouts 2000 3000 2000 \\
        --hidden 256,256,256 256,256,256 512,512,512 --batch 256 256 1024 --lr 3e-3 3e-3 2e-3 \\
        --epochs 60 30 40 24 --val 0 0 0.02 --eval 2000 --out models/defend.onnx

Per-round options (`--hidden`, `--batch`, `--lr`, `--epochs`, `--val`, `--rollouts`) take one
value per round, the last repeating: above, rounds 0 and 1 train the 256-wide networks whose
rollouts rounds 2 and 3 learn from, and those the 512-wide one.

`--start models/defend.onnx --warm` goes on from a trained model instead: it is round 0 (copied,
not trained), and each later round fine-tunes the round before it (train_bc `--init`) on the
data aggregated so far, with that round's `--epochs` and `--lr`:

    python -m arbor.training.dagger_defend --work /tmp/defend4 --start models/defend.onnx --warm \\
        --demos 400:6000 401:24000 402:24000 --rounds 2 --rollouts 6000 4000 --rollout-seed 700 \\
        --hidden 512,512,512 --batch 1024 --lr 5e-4 --epochs 0 8 --val 0.02 --eval 2000

Every step is a `run-tree` or `train_bc` command, printed before it runs; the trees it
writes (the expert with the catch line, the learned tree on each round's model) live in
`--work`, beside the recordings and models. Prints one JSON line per round with its model and,
with `--eval N`, its success on N episodes of `--eval-seed` (never trained on).
"""

import argparse
import json
import os
import shutil
import sys

from arbor.training._run import ROOT, run_module, run_tree
from arbor.training._trees import copy_tree, set_port

OBS = "puck_position,puck_velocity,puck_at_x-0.6,mallet_to_puck_line,mallet_position,mallet_velocity,mallet_reference"


def tree_copy(src, dst, ports):
    """`src` (a tree of trees/) written as `dst` with its paths made absolute (the scene where it
    is) and each (kind, port, value) of `ports` set on its nodes of that kind; refuses a port
    that no node has."""
    path = os.path.join(ROOT, src)

    def edit(doc):
        for kind, port, value in ports:
            set_port(doc, kind, port, value, src=src)

    return copy_tree(path, dst, edit)


def per_round(values, r):
    """Round r's value of a per-round option: the last one repeats."""
    return values[min(r, len(values) - 1)]


def train(data, out, r, a, init=None):
    warm = ["--init", init] if init else []
    done = run_module(
        "arbor.training.train_bc", "--data", *data,
        "--subtask", "/defend", "--action", "linear", "--residual", "mallet_reference",
        "--hidden", per_round(a.hidden, r), "--epochs", str(per_round(a.epochs, r)),
        "--batch", str(per_round(a.batch, r)), "--lr", str(per_round(a.lr, r)),
        "--val", str(per_round(a.val, r)), "--seed", str(a.train_seed),
        "--out", out, "--observation", a.observation, "--ensemble", str(a.ensemble), *warm)
    # The losses (and held-out losses, with --val) of the epochs train_bc reports.
    for line in done.stderr.splitlines():
        if line.startswith("epoch"):
            print(f"  round {r} {line}", file=sys.stderr)
    return out


def evaluate(tree, a):
    return run_tree(tree, episodes=a.eval, seed=a.eval_seed, report=tree + ".eval.json")["success_rate"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", required=True, help="folder for the trees, recordings and models")
    ap.add_argument("--x-catch", type=float, default=-0.6, help="the experts' catch line, m")
    ap.add_argument("--demos", nargs="+", default=["400:6000"],
                    help="recordings of the scripted defend, each SEED:EPISODES, or "
                         "SEED:EPISODES@R to join the data from round R on")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--rollouts", type=int, nargs="+", default=[2000],
                    help="learner episodes labelled in round 1, 2, …; the last repeats")
    ap.add_argument("--mix", type=float, default=0.3,
                    help="β: each period of a rollout is driven by the expert with this probability")
    ap.add_argument("--rollout-seed", type=int, default=600, help="round r's rollouts use seed + r - 1")
    ap.add_argument("--hidden", nargs="+", default=["512,512,512"],
                    help="hidden layer sizes of round 0, 1, …; the last repeats")
    ap.add_argument("--epochs", type=int, nargs="+", default=[60],
                    help="training epochs of round 0, 1, …; the last repeats")
    ap.add_argument("--train-seed", type=int, default=0)
    ap.add_argument("--batch", type=int, nargs="+", default=[1024],
                    help="training batch of round 0, 1, …; the last repeats")
    ap.add_argument("--lr", type=float, nargs="+", default=[2e-3],
                    help="learning rate of round 0, 1, …; the last repeats")
    ap.add_argument("--val", type=float, nargs="+", default=[0.0],
                    help="fraction of episodes each round's training holds out (train_bc --val)")
    ap.add_argument("--ensemble", type=int, default=1, help="networks a model averages (train_bc --ensemble)")
    ap.add_argument("--observation", default=OBS,
                    help="the network's observation, as the learned tree's `observation` port")
    ap.add_argument("--eval", type=int, default=0, help="episodes to evaluate each round's model on")
    ap.add_argument("--eval-seed", type=int, default=8000)
    ap.add_argument("--start", default=None,
                    help="a trained model (.onnx with its .norm.json) to use as round 0 instead of training one")
    ap.add_argument("--warm", action="store_true",
                    help="each round after 0 starts from the previous round's weights (train_bc --init)")
    ap.add_argument("--out", default=None, help="copy the last round's model here (with .data, .norm.json)")
    a = ap.parse_args(argv)

    os.makedirs(a.work, exist_ok=True)
    w = os.path.abspath(a.work)
    line = ("defend", "x_catch", a.x_catch)
    expert = tree_copy("trees/hockey_defend.yaml", os.path.join(w, "expert.yaml"), [line])
    shadow = tree_copy("trees/hockey_defend_reactive.yaml", os.path.join(w, "expert_reactive.yaml"), [line])
    demos = []  # (first round, recording)
    for spec in a.demos:
        seed, _, rest = spec.partition(":")
        episodes, _, joins = rest.partition("@")
        if not (seed.isdigit() and episodes.isdigit() and (joins or "0").isdigit()):
            sys.exit(f"--demos {spec}: expected SEED:EPISODES or SEED:EPISODES@ROUND, e.g. 401:24000@1")
        rec = os.path.join(w, f"demos_{seed}")
        if not os.path.exists(rec):
            run_tree(expert, "--record", rec, episodes=episodes, seed=seed)
        demos.append((int(joins or 0), rec))
    rollouts = []
    model = tree = None
    for r in range(a.rounds + 1):
        if r > 0:
            rec = os.path.join(w, f"rollouts{r}")
            if not os.path.exists(rec):
                run_tree(tree, "--record", rec, "--record-all", "--expert", shadow, "--expert-mix", str(a.mix),
                         episodes=per_round(a.rollouts, r - 1), seed=a.rollout_seed + r - 1)
            rollouts.append(rec)
        data = [d for joins, d in demos if joins <= r] + rollouts
        previous = model
        model = os.path.join(w, f"round{r}.onnx")
        if not os.path.exists(model):
            if r == 0 and a.start:
                install(a.start, model)
            else:
                train(data, model, r, a, previous if a.warm else None)
        tree = tree_copy("trees/hockey_defend_learned.yaml", os.path.join(w, f"round{r}.yaml"),
                         [("policy", "model", model), ("policy", "observation", a.observation.replace(",", ", "))])
        row = {"round": r, "model": model, "data": [os.path.basename(d) for d in data]}
        if a.eval:
            row.update(success=evaluate(tree, a), episodes=a.eval, seed=a.eval_seed)
        print(json.dumps(row), flush=True)
    if a.out:
        install(model, a.out)


def install(model, out):
    """Copies a trained model (its .onnx, weights sidecar and .norm.json) to `out`."""
    import onnx

    install_graph(onnx.load(model), os.path.splitext(model)[0] + ".norm.json", out)


def install_graph(m, norm, out):
    """Writes the ONNX graph `m` with the observation stats `norm` as `out`. The .onnx names its
    sidecar, so it is saved naming `<out>.data`, into a scratch folder beside the target; then
    each file is renamed into place, the .onnx last."""
    import tempfile

    import onnx

    out = os.path.abspath(out)
    base = os.path.basename(out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with tempfile.TemporaryDirectory(dir=os.path.dirname(out)) as scratch:
        onnx.save_model(m, os.path.join(scratch, base), save_as_external_data=True,
                        all_tensors_to_one_file=True, location=base + ".data", size_threshold=0)
        shutil.copy(norm, os.path.join(scratch, "norm.json"))
        os.replace(os.path.join(scratch, base + ".data"), out + ".data")
        os.replace(os.path.join(scratch, "norm.json"), os.path.splitext(out)[0] + ".norm.json")
        os.replace(os.path.join(scratch, base), out)


if __name__ == "__main__":
    main()
