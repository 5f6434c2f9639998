#!/usr/bin/env python3
"""DAgger for a learned stacking tree (trees/stack_learned.yaml; trees/stack_cloned.yaml with
`--tree`): roll out the learned leaves, label every state they
visit with the scripted expert's action (trees/stack_demo.yaml ticked in shadow on the same
scene, so the label is the closed-loop primitive's command from that very state), aggregate with
the demonstrations, retrain both policies; N rounds.

    python python/dagger.py --demos /tmp/demos --rounds 3 --rollouts 200 --mix 0.5 --out models

Round 0 is plain behaviour cloning of the demonstrations. Each round records with
`run-tree <tree> --record <round dir> --record-all --expert trees/stack_demo.yaml`.
"""

import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
RUN_TREE = os.environ.get("ARBOR_RUN_TREE", os.path.join(ROOT, "target", "release", "run-tree"))
PICK_OBS = "ee_to_cubeA,gripper_fingers,grip_height"
PLACE_OBS = "ee_to_cubeB,gripper_fingers"
EXPERT = "trees/stack_demo.yaml"
TREE = "trees/stack_learned.yaml"
# train_bc's --action for the pick and the place (arm: seed 001's heads).
ACTIONS = ("arm", "arm")


def sh(cmd, **kw):
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, **kw)
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(cmd)} failed:\n{r.stderr}")
    return r


def train(data, out_dir, episodes=None, hidden="32"):
    """Trains pick and place on `data` (a list of recordings) into out_dir; returns its tree."""
    os.makedirs(out_dir, exist_ok=True)
    jobs = [("pick", "/pick", PICK_OBS, 2.0, ACTIONS[0]), ("place", "/place/", PLACE_OBS, 8.0, ACTIONS[1])]
    for name, sub, obs, beta, action in jobs:
        cmd = [sys.executable, "python/train_bc.py", "--data", *data, "--subtask", sub,
               "--observation", obs, "--out", os.path.join(out_dir, f"{name}.onnx"),
               "--epochs", "20", "--min-steps", "4000", "--beta", str(beta), "--hidden", hidden,
               "--action", action]
        if episodes is not None:
            cmd += ["--episodes", str(episodes)]
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"train_bc failed:\n{r.stderr}")
    # The tree with its models here and its scene where it is.
    src = open(os.path.join(ROOT, TREE)).read()
    tree = src.replace("../scenes/", os.path.join(os.path.abspath(ROOT), "scenes") + "/")
    models = [line.split("../models/")[1].strip() for line in src.splitlines() if "../models/" in line]
    for old, new in zip(models, ["pick.onnx", "place.onnx"]):
        tree = tree.replace("../models/" + old, new)
    # The policies' observations as trained: the pick's names cubeA, the place's cubeB.
    for line in src.splitlines():
        if "observation:" in line:
            obs = PICK_OBS if "cubeA" in line else PLACE_OBS
            tree = tree.replace(line, line.split("observation:")[0] + "observation: " + obs.replace(",", ", "))
    path = os.path.join(out_dir, os.path.basename(TREE))
    open(path, "w").write(tree)
    return path


def evaluate(tree, episodes, seed=1):
    out = tree + f".eval{episodes}.json"
    sh([RUN_TREE, tree, "--episodes", str(episodes), "--seed", str(seed), "--json", out])
    return json.load(open(out))["success_rate"]


def dagger(demos, out_dir, rounds, rollouts, demo_episodes=None, seed=1000, hidden="32", mix=0.0):
    """Round r rolls out the mixture β·expert + (1 − β)·learner with β = mix**r (Ross et al.
    2011's decaying β; round 0, the demonstrations, is β = 1)."""
    data = [demos]
    tree = train(data, os.path.join(out_dir, "round0"), demo_episodes, hidden)
    for r in range(1, rounds + 1):
        rec = os.path.join(out_dir, f"rollouts{r}")
        sh([RUN_TREE, tree, "--episodes", str(rollouts), "--seed", str(seed + r), "--record", rec,
            "--record-all", "--expert", EXPERT, "--expert-mix", str(mix ** r)])
        data.append(rec)
        # The demonstrations stay limited to the first demo_episodes; rollouts are all kept.
        tree = train(data, os.path.join(out_dir, f"round{r}"), demo_episodes, hidden)
    return tree


def main():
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
    args = ap.parse_args()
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
        import shutil
        d = os.path.dirname(tree)
        for f in os.listdir(d):
            if f.endswith((".onnx", ".onnx.data", ".norm.json")):
                shutil.copy(os.path.join(d, f), os.path.join(args.out, f))


if __name__ == "__main__":
    main()
