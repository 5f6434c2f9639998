"""Records tests/fixtures/outside/air_hockey_challenge.json from the Air Hockey Challenge's own env.

    python -m arbor.tools.record_air_hockey_fixture [--out tests/fixtures/outside/air_hockey_challenge.json]

Needs the challenge installed (docs/worlds.md; commit 973b654), so it never runs in CI; the
fixture it writes is committed, and python/tests/test_air_hockey.py checks arbor's adapter
against it there. Two hit and two defend episodes driven by arbor's trees through
``scenes/air_hockey_challenge/3dof.yaml``; for each recorded control period it keeps what the
env gave and computed itself:

- ``obs``: the 12-value observation arbor received (robot base frame);
- ``puck_table``: the puck's x, y in the table frame, read from the env's MuJoCo joints;
- ``ee_table``: the end effector's x, y, z in the table frame, from the challenge's own forward
  kinematics (``air_hockey_challenge.utils.forward_kinematics``) and ``robot_to_world``;
- ``action``: the 2 × 3 action arbor sent (desired q; desired dq);
- ``next_q``: the joint positions the env observed one period later (its cubic and PD having
  tracked the action);
- ``constraints``: the env's ``info["constraints_value"]`` after the step.
"""
from __future__ import annotations

import argparse
import json
import os
from typing import Any, Dict, List

import numpy as np

from ..air_hockey import COMMIT, SCENES, make_env, start
from ..outside import Controller
from ..robosuite import _write, episode_seed

TREES = {"hit": "trees/hockey_hit.yaml", "defend": "trees/hockey_defend.yaml"}


def record(task: str, episodes: int, seed: int, every: int, steps: int) -> List[Dict[str, Any]]:
    from air_hockey_challenge.utils import forward_kinematics, robot_to_world

    env = make_env(task)
    info_robot = env.env_info["robot"]
    base = info_robot["base_frame"][0]
    ctl = Controller(TREES[task], SCENES[3])
    data = env.base_env._data
    out = []
    for k in range(episodes):
        s = episode_seed(seed, k)
        obs = start(env, s)
        ctl.reset({"obs": obs}, seed=s, episode=k)
        frames = []
        for t in range(steps):
            action = ctl.act({"obs": obs}).reshape(2, 3)
            q = obs[6:9].copy()
            ee, _ = forward_kinematics(info_robot["robot_model"], info_robot["robot_data"], q)
            ee_table = robot_to_world(base, ee)[0]
            puck_table = [float(data.joint("puck_x").qpos[0]), float(data.joint("puck_y").qpos[0])]
            before = obs.copy()
            obs, _, absorbing, info = env.step(action)
            if t % every == 0:
                frames.append({
                    "step": t,
                    "obs": before.tolist(),
                    "puck_table": puck_table,
                    "ee_table": [float(x) for x in ee_table],
                    "action": action.tolist(),
                    "next_q": obs[6:9].tolist(),
                    "constraints": {n: np.asarray(v).tolist() for n, v in info["constraints_value"].items()},
                })
            if absorbing:
                break
        ctl.close(bool(info["success"]))
        out.append({"task": task, "seed": s, "frames": frames})
    return out


def main() -> int:
    p = argparse.ArgumentParser(prog="python -m arbor.tools.record_air_hockey_fixture")
    p.add_argument("--out", default="tests/fixtures/outside/air_hockey_challenge.json")
    a = p.parse_args()
    episodes = record("hit", 2, 11, 3, 90) + record("defend", 2, 12, 3, 90)
    doc = {
        "made_by": "python -m arbor.tools.record_air_hockey_fixture",
        "air_hockey_challenge": COMMIT,
        "env": "AirHockeyChallengeWrapper('3dof-hit' | '3dof-defend'), interpolation_order 3",
        "episodes": episodes,
    }
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    _write(a.out, json.dumps(doc, indent=0))
    print(f"wrote {a.out}: {sum(len(e['frames']) for e in episodes)} frames")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
