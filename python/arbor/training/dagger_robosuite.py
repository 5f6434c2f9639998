#!/usr/bin/env python3
"""DAgger in robosuite's own Stack: the cloned stack (trees/stack_cloned.yaml, cloned only in
arbor's world) adapted to a world arbor does not simulate. Each round rolls out the learned tree
in robosuite through ``python -m arbor.robosuite`` and labels every state it visits with the
scripted expert's command, ticked in shadow on the same observation (``--expert``; the reactive
stacking tree by default, trees/stack_labeller.yaml, which chooses its primitive from the
state alone), aggregates those
frames with arbor's demonstrations and the earlier rounds', and retrains both policies.

    python -m arbor.training.dagger_robosuite --demos data/demos15 --rounds 3 --rollouts 300 \\
        --work /tmp/dagger-rs --out models

Needs robosuite (``pip install robosuite==1.5.2 mujoco==3.3.7 "numpy<2"``) and PyTorch.
Rollouts run ``--jobs`` shards at once, one robosuite process each; robosuite's conditions are
``arbor.robosuite``'s (its default OSC_POSE gains, ±0.15 m, the Sawyer's base box freed), and an
episode is cut after ``--max-steps`` periods while recording. Round 0 is the shipped tree, as
cloned in arbor's world; the demonstrations are arbor's (``run-tree trees/stack_demo.yaml
--world placement.range_m=0.15 --record``), robosuite's rollouts are all kept. A short
evaluation in robosuite after each round prints its rate; the final one is measured apart, on a
seed no round used, with ``python -m arbor.robosuite``.
"""

import argparse
import json
import os
import subprocess
import sys

from arbor.training import dagger
from arbor.training._run import ROOT

#: The cloned stack's policies, as docs/learned.md trains them.
PICK_OBS = "ee_to_cubeA,gripper_fingers,grip_height,face_yaw_cubeA,goal_face_yaw_cubeA"
PLACE_OBS = "ee_to_cubeB,gripper_fingers"


def robosuite(tree, episodes, seed, jobs, extra, report_dir, tag):
    """Runs ``python -m arbor.robosuite TREE`` in `jobs` shards at once (extra flags per shard:
    ``extra(k)``); returns the shards' reports."""
    procs = []
    for k in range(jobs):
        report = os.path.join(report_dir, f"{tag}.shard{k}.json")
        cmd = [sys.executable, "-m", "arbor.robosuite", tree, "--episodes", str(episodes),
               "--seed", str(seed), "--range", "0.15", "--free-base", "--quiet",
               "--shard", f"{k}/{jobs}", "--json", report, *extra(k)]
        log = open(os.path.join(report_dir, f"{tag}.shard{k}.log"), "w")
        procs.append((subprocess.Popen(cmd, cwd=ROOT, stdout=log, stderr=subprocess.STDOUT), report, log))
    reports = []
    for p, report, log in procs:
        # A run with failed episodes is a result; only a missing report is an error.
        p.wait()
        log.close()
        if not os.path.exists(report):
            sys.exit(f"robosuite shard failed ({p.returncode}): see {log.name}")
        with open(report) as f:
            reports.append(json.load(f))
    return reports


def rate(reports):
    done = sum(r["episodes"] for r in reports)
    wins = sum(r["successes"] for r in reports)
    return wins, done


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--demos", required=True, help="arbor's demonstrations at ±0.15 m (a run-tree --record)")
    ap.add_argument("--demo-episodes", type=int, default=None, help="use only the first N demonstrations")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rollouts", type=int, default=300, help="robosuite episodes labelled per round")
    ap.add_argument("--mix", type=float, default=0.0,
                    help="β decay p: round r's rollouts are driven by the expert with probability p**r each period")
    ap.add_argument("--max-steps", type=int, default=300, help="periods a recorded episode may take (15 s)")
    ap.add_argument("--expert", default="trees/stack_labeller.yaml")
    ap.add_argument("--tree", default="trees/stack_cloned.yaml")
    ap.add_argument("--seed", type=int, default=7100, help="round r's rollouts use seed + r, its evaluation seed + 50 + r")
    ap.add_argument("--eval", type=int, default=100, help="robosuite episodes to evaluate each round on")
    ap.add_argument("--jobs", type=int, default=2, help="robosuite processes at once")
    ap.add_argument("--work", default="/tmp/arbor-dagger-robosuite")
    ap.add_argument("--out", default=None,
                    help="write the last round's models here as pick_robosuite.onnx and place_robosuite.onnx (e.g. models)")
    a = ap.parse_args(argv)

    dagger.PICK_OBS, dagger.PLACE_OBS = PICK_OBS, PLACE_OBS
    dagger.TREE, dagger.ACTIONS = a.tree, ("arm_yaw", "arm_bounded")
    os.makedirs(a.work, exist_ok=True)
    data = [os.path.abspath(a.demos)]
    tree = os.path.join(ROOT, a.tree)
    history = []
    for r in range(1, a.rounds + 1):
        recs = [os.path.join(a.work, f"rollouts{r}.shard{k}") for k in range(a.jobs)]
        beta = a.mix ** r if a.mix > 0 else 0.0

        def record(k):
            return ["--record", recs[k], "--record-all", "--expert", a.expert,
                    "--expert-mix", str(beta), "--max-steps", str(a.max_steps)]

        reports = [os.path.join(a.work, f"rollouts{r}.shard{k}.json") for k in range(a.jobs)]
        if all(os.path.exists(p) for p in recs + reports):
            # A round recorded before (a run resumed in the same --work): its frames are kept.
            wins, done = rate([json.load(open(p)) for p in reports])
        else:
            wins, done = rate(robosuite(tree, a.rollouts, a.seed + r, a.jobs, record, a.work, f"rollouts{r}"))
        print(f"round {r}: rollouts of the round {r - 1} tree (β = {beta:.3f}) stacked {wins}/{done} "
              f"within {a.max_steps} periods", flush=True)
        data += recs
        tree = dagger.train(data, os.path.join(a.work, f"round{r}"), a.demo_episodes, hidden="64,64")
        if a.eval:
            wins, done = rate(robosuite(tree, a.eval, a.seed + 50 + r, a.jobs, lambda k: [], a.work, f"eval{r}"))
            history.append({"round": r, "eval_successes": wins, "eval_episodes": done, "tree": tree})
            print(f"round {r}: the round {r} tree stacks {wins}/{done} in robosuite (seed {a.seed + 50 + r})",
                  flush=True)
    print(json.dumps({"tree": tree, "rounds": history}))
    if a.out:
        # As trees/stack_cloned_robosuite.yaml names them, beside the shipped clone's.
        dagger.copy_models(os.path.dirname(tree), a.out, suffix="_robosuite")


if __name__ == "__main__":
    main()
