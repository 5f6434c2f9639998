#!/usr/bin/env python3
"""DAgger for a learned stacking tree (trees/stack_learned.yaml; trees/stack_cloned.yaml with
`--tree`): roll out the learned leaves, label every state they
visit with the scripted expert's action (trees/stack_demo.yaml ticked in shadow on the same
scene, so the label is the closed-loop primitive's command from that very state), aggregate with
the demonstrations, retrain both policies; N rounds.

    python -m arbor.training.dagger --demos /tmp/demos --rounds 3 --rollouts 200 --mix 0.5 --out models

Round 0 is plain behaviour cloning of the demonstrations. Each round records with
`run-tree <tree> --record <round dir> --record-all --expert trees/stack_demo.yaml`.
"""

import argparse
import json
import os

from arbor.training._run import ROOT, run_module, run_tree
from arbor.training._trees import copy_tree, nodes

PICK_OBS = "ee_to_cubeA,gripper_fingers,grip_height"
PLACE_OBS = "ee_to_cubeB,gripper_fingers"
EXPERT = "trees/stack_demo.yaml"
TREE = "trees/stack_learned.yaml"
# train_bc's --action for the pick and the place (arm: seed 001's heads).
ACTIONS = ("arm", "arm")


def train(data, out_dir, episodes=None, hidden="32"):
    """Trains pick and place on `data` (a list of recordings) into out_dir; returns its tree."""
    os.makedirs(out_dir, exist_ok=True)
    jobs = [("pick", "/pick", PICK_OBS, 2.0, ACTIONS[0]), ("place", "/place/", PLACE_OBS, 8.0, ACTIONS[1])]
    for name, sub, obs, beta, action in jobs:
        cmd = ["--data", *data, "--subtask", sub,
               "--observation", obs, "--out", os.path.join(out_dir, f"{name}.onnx"),
               "--epochs", "20", "--min-steps", "4000", "--beta", str(beta), "--hidden", hidden,
               "--action", action]
        if episodes is not None:
            cmd += ["--episodes", str(episodes)]
        run_module("arbor.training.train_bc", *cmd, echo=False)
    # The tree with its models here (the pick's, then the place's) and its scene where it is;
    # the policies' observations as trained: the pick's names cubeA, the place's cubeB.
    path = os.path.join(out_dir, os.path.basename(TREE))

    def edit(doc):
        policies = [n for n in nodes(doc, "policy") if "model" in n]
        if len(policies) != 2:
            raise SystemExit(f"{TREE}: expected two policy leaves (the pick's, the place's), "
                             f"found {len(policies)}")
        for n, model in zip(policies, ["pick.onnx", "place.onnx"]):
            n["model"] = model
            if "observation" in n:
                obs = PICK_OBS if "cubeA" in n["observation"] else PLACE_OBS
                n["observation"] = obs.replace(",", ", ")

    return copy_tree(os.path.join(ROOT, TREE), path, edit)


def evaluate(tree, episodes, seed=1):
    report = run_tree(tree, episodes=episodes, seed=seed, report=tree + f".eval{episodes}.json", echo=False)
    return report["success_rate"]


def dagger(demos, out_dir, rounds, rollouts, demo_episodes=None, seed=1000, hidden="32", mix=0.0):
    """Round r rolls out the mixture β·expert + (1 − β)·learner with β = mix**r (Ross et al.
    2011's decaying β; round 0, the demonstrations, is β = 1)."""
    data = [demos]
    tree = train(data, os.path.join(out_dir, "round0"), demo_episodes, hidden)
    for r in range(1, rounds + 1):
        rec = os.path.join(out_dir, f"rollouts{r}")
        run_tree(tree, "--record", rec, "--record-all", "--expert", EXPERT, "--expert-mix", str(mix ** r),
                 episodes=rollouts, seed=seed + r, echo=False)
        data.append(rec)
        # The demonstrations stay limited to the first demo_episodes; rollouts are all kept.
        tree = train(data, os.path.join(out_dir, f"round{r}"), demo_episodes, hidden)
    return tree


def main(argv=None):
    global PICK_OBS, PLACE_OBS, EXPERT, TREE, ACTIONS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--demos", required=True, help="a recording of trees/stack_demo.yaml")
    ap.add_argument("--demo-episodes", type=int, default=None, help="use only the first N demonstrations")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rollouts", type=int, default=200, help="learner episodes labelled per round")
    ap.add_argument("--work", default="/tmp/arbor-dagger")
    ap.add_argument("--out", default=None, help="copy the final models here (e.g. models)")
    ap.add_argument("--eval", type=int, default=200, help="episodes to evaluate the final tree on")
    ap.add_argument("--pick-observation", default=None, help="the pick policy's features")
    ap.add_argument("--place-observation", default=None, help="the place policy's features")
    ap.add_argument("--tree", default=TREE, help="the learned tree: its models are the pick's, then the place's")
    ap.add_argument("--pick-action", default="arm", help="train_bc's --action for the pick (arm_yaw: the wrist too)")
    ap.add_argument("--place-action", default="arm", help="train_bc's --action for the place")
    ap.add_argument("--hidden", default="32", help="hidden layer sizes of both policies")
    ap.add_argument("--seed", type=int, default=1000, help="round r's rollouts use seed + r")
    ap.add_argument("--expert", default=EXPERT,
                    help="the labelling tree (trees/stack_reactive.yaml: chooses from the state alone)")
    ap.add_argument("--mix", type=float, default=0.0,
                    help="β decay p: round r's rollouts are driven by the expert with probability p**r each period")
    args = ap.parse_args(argv)
    if args.pick_observation:
        PICK_OBS = args.pick_observation
    if args.place_observation:
        PLACE_OBS = args.place_observation
    EXPERT, TREE, ACTIONS = args.expert, args.tree, (args.pick_action, args.place_action)
    tree = dagger(args.demos, args.work, args.rounds, args.rollouts, args.demo_episodes,
                  seed=args.seed, hidden=args.hidden, mix=args.mix)
    rate = evaluate(tree, args.eval)
    print(json.dumps({"tree": tree, "success_rate": rate}))
    if args.out:
        copy_models(os.path.dirname(tree), args.out)


def copy_models(src, out, suffix=""):
    """Copies the policies `train` wrote into `src` (``pick`` and ``place``: ONNX, its external
    data, its normalisation) to `out`, each named ``<name><suffix>``; with a suffix the ONNX is
    saved again so that it names its renamed data file."""
    import shutil

    for name in ("pick", "place"):
        to = os.path.join(out, f"{name}{suffix}")
        shutil.copy(os.path.join(src, f"{name}.norm.json"), f"{to}.norm.json")
        if not suffix:
            for ext in (".onnx", ".onnx.data"):
                shutil.copy(os.path.join(src, name + ext), to + ext)
            continue
        import onnx

        model = onnx.load(os.path.join(src, f"{name}.onnx"))
        onnx.save_model(model, f"{to}.onnx", save_as_external_data=True, all_tensors_to_one_file=True,
                        location=os.path.basename(to) + ".onnx.data", size_threshold=0)


if __name__ == "__main__":
    main()
